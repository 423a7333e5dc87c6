// Gouraud's vertex colours 16 corners at a time (hsr/CornerLighting.h) against the per-corner
// path: lane by lane against lightCorner (the scalar calls of #37/#38) on random corners, bit
// for bit; and whole Gouraud images with and without the lanes (ShadingOptions::
// simdVertexColors), where the per-corner path is ShadingPass::illuminate itself, bit for bit.
#include "GouraudImages.h"
#include "HsrOracle.h"

#include "core/scene/SceneLoader.h"
#include "hsr/CornerLighting.h"
#include "hsr/ZBufferFast.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

namespace sightline {
namespace {

bool sameBits(const Vec3f& a, const Vec3f& b) {
    return std::bit_cast<std::uint32_t>(a.x) == std::bit_cast<std::uint32_t>(b.x) &&
           std::bit_cast<std::uint32_t>(a.y) == std::bit_cast<std::uint32_t>(b.y) &&
           std::bit_cast<std::uint32_t>(a.z) == std::bit_cast<std::uint32_t>(b.z);
}

// A scene of `lights` random lights (one of them, with `atVertex`, exactly at `vertex`) and one
// random material, with or without a specular term.
Scene randomShadingScene(std::mt19937& rng, int lights, bool specular) {
    std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
    Scene s;
    s.ambient = Vec3d(0.2 + 0.3 * pos(rng), 0.3 * pos(rng), 0.4 * pos(rng));
    for (int l = 0; l < lights; ++l) {
        s.lights.push_back({Vec3d(6 * u(rng), 6 * u(rng), 6 * u(rng)),
                            Vec3d(0.2 + pos(rng), 0.2 + pos(rng), 0.2 + pos(rng))});
    }
    Material m;
    m.color = Vec3d(pos(rng), pos(rng), pos(rng));
    m.ka = 0.05 + 0.3 * pos(rng);
    m.kd = 0.2 + 0.8 * pos(rng);
    m.ks = specular ? 0.1 + 0.8 * pos(rng) : 0.0;
    m.shininess = 1 + 300 * pos(rng) * pos(rng);
    s.materials.push_back(m);
    return s;
}

Vec3f randomDirection(std::mt19937& rng, float length) {
    std::normal_distribution<float> g(0, 1);
    const Vec3f d(g(rng), g(rng), g(rng));
    return d * (length / glm::length(d));
}

TEST(HsrCornerLighting, LanesEqualThePerCornerPathBitForBit) {
    if (!cornerLanesAvailable()) {
        GTEST_SKIP() << "no AVX-512: every corner takes the per-corner path";
    }
    std::mt19937 rng(3738);
    std::uniform_real_distribution<float> u(-1, 1), pos(0, 1);
    std::size_t compared = 0, left = 0, specularLanes = 0, planted = 0;
    for (int round = 0; round < 4000; ++round) {
        const Scene scene = randomShadingScene(rng, 1 + round % 5, round % 3 != 0);
        const SceneShading shading(scene);
        const ShadingMaterial& m = shading.materials()[0];
        // (In float, so that a corner can sit exactly at the eye.)
        const Vec3d eye(Vec3f(4 * u(rng), 4 * u(rng), 4 * u(rng) - 6));
        CornerBatch batch;
        const int count = 1 + int(pos(rng) * CornerBatch::kLanes) % CornerBatch::kLanes;
        Vec3f position[CornerBatch::kLanes], face[CornerBatch::kLanes], normal[CornerBatch::kLanes];
        std::uint32_t special = 0;
        for (int lane = 0; lane < count; ++lane) {
            position[lane] = Vec3f(3 * u(rng), 3 * u(rng), 3 * u(rng));
            face[lane] = randomDirection(rng, 1.0f);
            // Smooth (a vertex normal near the face's, sometimes across it) or flat corners.
            normal[lane] =
                lane % 3 == 0 ? face[lane] : face[lane] + randomDirection(rng, 0.8f * pos(rng));
            // Now and then a corner where a normalisation takes its fallback.
            const int kind = int(pos(rng) * 40);
            if (kind == 0) {
                position[lane] = Vec3f(eye);
            } else if (kind == 1) {
                position[lane] = Vec3f(scene.lights[0].position);
            } else if (kind == 2) {
                face[lane] = Vec3f(0);
            } else if (kind == 3) {
                normal[lane] = Vec3f(0);
            }
            if (kind <= 3) {
                special |= 1u << lane;
                ++planted;
            }
            batch.add(position[lane], face[lane], normal[lane]);
        }
        const std::uint32_t leftLanes = lightCorners(batch, m, shading, eye);
        // Only the planted fallbacks may be left (not every one is: a zero vertex normal
        // where the face normal is zero too, say, is left for the face normal).
        EXPECT_EQ(leftLanes & ~special, 0u) << round;
        EXPECT_EQ(leftLanes >> count, 0u) << round;
        for (int lane = 0; lane < count; ++lane) {
            if ((leftLanes >> lane & 1) != 0) {
                ++left;
                continue;
            }
            const Vec3f expected =
                lightCorner(m, shading, position[lane], face[lane], normal[lane], eye);
            EXPECT_TRUE(sameBits(batch.colorAt(lane), expected))
                << round << " lane " << lane << ": " << batch.colorAt(lane).x << " " << expected.x;
            ++compared;
            specularLanes += m.ks > 0 ? 1 : 0;
        }
    }
    EXPECT_GT(compared, 25000u);
    EXPECT_GT(specularLanes, 15000u);
    EXPECT_GT(planted, 1000u);
    EXPECT_GT(left, planted / 2);
}

using test::jsonVec;

// Spheres, boxes, a flat and a smooth bunny, a checker floor (left to the per-corner path), two
// to four lights, specular and matte materials, the eye at a random place in front.
std::string randomScene(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
    std::ostringstream s;
    s.precision(17);
    s << R"({ "format": "sightline-scene/1", "image": { "width": 176, "height": 112 },)";
    s << R"( "camera": { "eye": )" << jsonVec(5 * u(rng), 1.5 + 2 * pos(rng), -7 - 3 * pos(rng))
      << R"(, "look_at": )" << jsonVec(u(rng), 0.8, u(rng))
      << R"(, "up": [0, 1, 0], "fov_y": 55 },)";
    s << R"( "ambient": [0.3, 0.35, 0.4], "background": [0.1, 0.2, 0.3], "lights": [)";
    const int lights = 2 + int(pos(rng) * 3);
    for (int l = 0; l < lights; ++l) {
        s << (l ? ", " : "") << R"({ "type": "point", "position": )"
          << jsonVec(8 * u(rng), 8 * u(rng), 8 * u(rng)) << R"(, "color": )"
          << jsonVec(0.2 + pos(rng), 0.2 + pos(rng), 0.2 + pos(rng)) << "}";
    }
    s << R"(], "materials": {)";
    s << R"( "shiny": { "color": )" << jsonVec(pos(rng), pos(rng), pos(rng))
      << R"(, "ka": 0.2, "kd": 0.7, "ks": )" << 0.2 + 0.5 * pos(rng) << R"(, "shininess": )"
      << 2 + 200 * pos(rng) << "},";
    s << R"( "matte": { "color": )" << jsonVec(pos(rng), pos(rng), pos(rng))
      << R"(, "ka": 0.15, "kd": 0.9 },)";
    s << R"( "check": { "pattern": { "type": "checker", "colors": [[0.9, 0.9, 0.9],)"
      << R"( [0.1, 0.2, 0.1]], "size": 0.7 }, "ka": 0.1, "kd": 0.8, "ks": 0.3, "shininess": 20 })";
    s << R"( }, "objects": [)";
    s << R"({ "type": "plane", "normal": [0, 1, 0], "offset": -0.5, "material": "check" },)";
    s << R"({ "type": "sphere", "center": [0, 1, 0], "radius": 1.2, "material": "shiny" },)";
    s << R"({ "type": "box", "min": )" << jsonVec(1.5, -0.5, -1 + u(rng))
      << R"(, "max": [2.5, 0.8, 1],)"
      << R"( "material": "matte" },)";
    s << R"({ "type": "mesh", "file": "/usr/share/glmark2/models/bunny.obj", "smooth": )"
      << (pos(rng) < 0.5 ? "true" : "false")
      << R"(, "transform": [ { "scale": 1.2 }, { "translate": )" << jsonVec(-2 + u(rng), 0.2, 0)
      << R"( } ], "material": ")" << (pos(rng) < 0.5 ? "matte" : "shiny") << R"(" })";
    s << "] }";
    return s.str();
}

test::MethodRun renderGouraud(const Scene& scene, bool lanes, int threads,
                              FramebufferPlanes planes) {
    ShadingOptions shading;
    shading.sharedVertexColors = false; // every corner lit per corner or in lanes
    shading.simdVertexColors = lanes;
    return test::renderGouraudImage(scene, shading, threads, 32, planes);
}

TEST(HsrCornerLighting, ImagesWithTheLanesEqualThePerCornerImagesBitForBit) {
    std::mt19937 rng(3839);
    int cases = 0;
    std::uint64_t lanes = 0;
    for (int s = 0; s < 8; ++s) {
        const Scene scene = loadSceneFromText(randomScene(rng), "corners.json");
        const FramebufferPlanes planes =
            s % 2 ? FramebufferPlanes{} : FramebufferPlanes{false, false};
        const test::MethodRun perCorner = renderGouraud(scene, false, 1, planes);
        EXPECT_EQ(perCorner.stats.count("corners lit in lanes"), 0u);
        for (int threads : {1, 2}) {
            const test::MethodRun simd = renderGouraud(scene, true, threads, planes);
            lanes += simd.stats.count("corners lit in lanes");
            EXPECT_TRUE(test::samePlaneBits(simd.image.rgbaPlane(), perCorner.image.rgbaPlane()))
                << s;
            EXPECT_TRUE(test::samePlaneBits(simd.image.depthPlane(), perCorner.image.depthPlane()))
                << s;
            EXPECT_TRUE(
                test::samePlaneBits(simd.image.normalPlane(), perCorner.image.normalPlane()))
                << s;
            EXPECT_TRUE(
                test::samePlaneBits(simd.image.objectIdPlane(), perCorner.image.objectIdPlane()))
                << s;
            ++cases;
        }
        std::size_t covered = 0;
        for (const Vec4f& p : perCorner.image.rgbaPlane()) {
            covered += p.w > 0 ? 1 : 0;
        }
        EXPECT_GE(covered, perCorner.image.pixelCount() / 4) << s;
    }
    EXPECT_EQ(cases, 8 * 2);
    if (cornerLanesAvailable()) {
        EXPECT_GT(lanes, 16u * 2000u); // most corners went through the lanes (46,866)
    }
}

} // namespace
} // namespace sightline

// Gouraud's vertex colours lit once per shared vertex (hsr/SharedVertexColors.h) against the
// per-corner path (#38's model at each corner of each shown triangle, ShadingPass::illuminate):
// the same frame rendered both ways must give the same image bit for bit, on random scenes of
// smooth meshes with shared vertices (spheres, a heightfield, the bunny), several materials
// (with and without a specular term, one checker: left to the per-corner path), lights on both
// sides of the surfaces (inside a sphere, under the heightfield), the eye inside a sphere (its
// inner sides: the shading normal turned the other way), and a light and the eye exactly at
// vertices of the heightfield's grid (where the per-corner normalisations take their
// fallbacks).
#include "GouraudImages.h"
#include "HsrOracle.h"

#include "core/scene/SceneLoader.h"
#include "hsr/ZBufferFast.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <sstream>
#include <string>

namespace sightline {
namespace {

using test::jsonVec;

// A random scene; `special`: 0 none, 1 a light at a heightfield grid vertex, 2 the eye at one,
// 3 the eye inside the big sphere.
std::string randomScene(std::mt19937& rng, int special) {
    std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
    std::ostringstream s;
    s.precision(17);
    Vec3d eye(6 * u(rng), 1.5 + 2 * pos(rng), -7 - 3 * pos(rng));
    Vec3d look(u(rng), 0.8, u(rng));
    if (special == 1) { // looking at the heightfield's corner sample where a light is
        eye = Vec3d(5, 3, -3);
        look = Vec3d(3, 0, 3);
    } else if (special == 2) {
        eye = Vec3d(-3, 0, -3); // the heightfield's corner sample (y = 0 there)
        look = Vec3d(0, 0.5, 0);
    } else if (special == 3) {
        eye = Vec3d(0.2, 1.1, 0.1); // inside the sphere of radius 1.6 around (0, 1, 0)
        look = Vec3d(1, 0.5, 2);
    }
    s << R"({ "format": "sightline-scene/1", "image": { "width": 160, "height": 96 },)";
    s << R"( "camera": { "eye": )" << jsonVec(eye.x, eye.y, eye.z) << R"(, "look_at": )"
      << jsonVec(look.x, look.y, look.z) << R"(, "up": [0, 1, 0], "fov_y": 55 },)";
    s << R"( "ambient": [0.3, 0.35, 0.4], "background": [0.1, 0.2, 0.3], "lights": [)";
    const int lights = 1 + int(pos(rng) * 4);
    for (int l = 0; l < lights; ++l) {
        Vec3d p(8 * u(rng), 8 * u(rng), 8 * u(rng)); // above and below the surfaces
        if (l == 1) {
            p = Vec3d(0.3 * u(rng), 1 + 0.3 * u(rng), 0.3 * u(rng)); // inside the big sphere
        }
        if (special == 1 && l == 0) {
            p = Vec3d(3, 0, 3); // the heightfield's corner sample (y = 0 there)
        }
        s << (l ? ", " : "") << R"({ "type": "point", "position": )" << jsonVec(p.x, p.y, p.z)
          << R"(, "color": )" << jsonVec(0.2 + pos(rng), 0.2 + pos(rng), 0.2 + pos(rng)) << "}";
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
    // y = 0 exactly on the grid's border samples (x or z = ±3): the special positions are
    // vertices.
    s << R"({ "type": "heightfield", "function": "0.4*sin(2*x)*sin(2*z)*(9-x*x)*(9-z*z)/81", "x": [-3, 3], "z": [-3, 3],)"
      << R"( "samples": [25, 19], "material": ")" << (pos(rng) < 0.5 ? "matte" : "shiny")
      << R"(" },)";
    s << R"({ "type": "sphere", "center": [0, 1, 0], "radius": 1.6, "material": "shiny" },)";
    s << R"({ "type": "sphere", "center": )" << jsonVec(2 + u(rng), 1, 1 + u(rng))
      << R"(, "radius": 0.7, "material": "check" },)";
    s << R"({ "type": "mesh", "file": "/usr/share/glmark2/models/bunny.obj", "smooth": true,)"
      << R"( "transform": [ { "scale": 1.2 }, { "translate": )" << jsonVec(-2 + u(rng), 1.2, 2)
      << R"( } ], "material": "matte" })";
    s << "] }";
    return s.str();
}

test::MethodRun renderGouraud(const Scene& scene, bool shared, int threads,
                              FramebufferPlanes planes) {
    ShadingOptions shading;
    shading.sharedVertexColors = shared;
    return test::renderGouraudImage(scene, shading, threads, 64, planes);
}

TEST(HsrShadingShared, SharedVertexColoursGiveThePerCornerImageBitForBit) {
    std::mt19937 rng(3838);
    int cases = 0;
    std::uint64_t lit = 0;
    for (int s = 0; s < 16; ++s) {
        const int special = s % 4;
        const Scene scene = loadSceneFromText(randomScene(rng, special), "shared.json");
        const FramebufferPlanes planes =
            s % 2 ? FramebufferPlanes{} : FramebufferPlanes{false, false};
        const test::MethodRun perCorner = renderGouraud(scene, false, 1, planes);
        EXPECT_EQ(perCorner.stats.count("shared vertices lit"), 0u);
        for (int threads : {1, 2}) {
            const test::MethodRun shared = renderGouraud(scene, true, threads, planes);
            const std::uint64_t n = shared.stats.count("shared vertices lit");
            EXPECT_GT(n, 150u) << s; // the shared path ran (the eye inside a sphere: ~200)
            lit += n;
            EXPECT_TRUE(test::samePlaneBits(shared.image.rgbaPlane(), perCorner.image.rgbaPlane()))
                << s;
            EXPECT_TRUE(
                test::samePlaneBits(shared.image.depthPlane(), perCorner.image.depthPlane()))
                << s;
            EXPECT_TRUE(
                test::samePlaneBits(shared.image.normalPlane(), perCorner.image.normalPlane()))
                << s;
            EXPECT_TRUE(
                test::samePlaneBits(shared.image.objectIdPlane(), perCorner.image.objectIdPlane()))
                << s;
            ++cases;
        }
        // Not a blank frame.
        std::size_t covered = 0;
        for (const Vec4f& p : perCorner.image.rgbaPlane()) {
            covered += p.w > 0 ? 1 : 0;
        }
        EXPECT_GE(covered, perCorner.image.pixelCount() / 16) << s;
    }
    EXPECT_EQ(cases, 16 * 2);
    EXPECT_GE(lit, 32u * 1000u);
}

TEST(HsrShadingShared, ShadowsKeepThePerCornerPath) {
    // Nothing shared where the shadow map needs each triangle's geometric normal.
    std::mt19937 rng(5);
    Scene scene = loadSceneFromText(randomScene(rng, 0), "shared.json");
    ZBufferFastOptions options;
    options.shading.mode = ShadingMode::Gouraud;
    options.shading.shadows = true;
    options.shading.shadowResolution = 64;
    ZBufferFastRenderer renderer(options);
    const test::MethodRun run = test::renderOneFrame(renderer, scene, 1, 64);
    EXPECT_EQ(run.stats.count("shared vertices lit"), 0u);
    options.shading.shadows = false;
    ZBufferFastRenderer plain(options);
    EXPECT_GT(test::renderOneFrame(plain, scene, 1, 64).stats.count("shared vertices lit"), 0u);
}

} // namespace
} // namespace sightline

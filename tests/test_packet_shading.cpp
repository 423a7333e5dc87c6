// The ray tracer's block shading (raytrace/PacketShading.h) against core's scalar #37 shading
// of one hit (localTerm, with the shadow direction and distance worked out the way the
// hit-by-hit path does): on random hits, lights and materials every lane must agree with the
// scalar result to float rounding, have the same "light in front of both normals" verdict, and
// not depend on which other hits share its block.
#include "core/scene/SceneLoader.h"
#include "core/shading/Shading.h"
#include "raytrace/PacketShading.h"
#include "raytrace/WhittedRenderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>

namespace sightline {
namespace {

struct LaneInput {
    Vec3f origin, normal, geometric, view, color;
    ShadingMaterial material;
};

Vec3f randomUnit(std::mt19937& rng) {
    std::normal_distribution<float> g(0.0f, 1.0f);
    for (;;) {
        const Vec3f v(g(rng), g(rng), g(rng));
        const float len = glm::length(v);
        if (len > 1e-3f) {
            return v / len;
        }
    }
}

LaneInput randomLane(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f), box(-10.0f, 10.0f);
    constexpr float kShininess[] = {1.0f, 5.0f, 40.0f, 60.0f, 120.0f, 200.0f};
    LaneInput in;
    in.origin = Vec3f(box(rng), box(rng), box(rng));
    in.normal = randomUnit(rng);
    // Interpolated normals: the geometric normal is the shading one tilted, or the same.
    in.geometric = u(rng) < 0.5f ? in.normal : glm::normalize(in.normal + 0.3f * randomUnit(rng));
    // Views mostly on the normal's side, as at real hits, so that highlights occur.
    in.view = glm::normalize(randomUnit(rng) + 1.5f * in.normal);
    in.color = Vec3f(u(rng), u(rng), u(rng));
    ShadingMaterial& m = in.material;
    m.kd = u(rng);
    m.ks = u(rng) < 0.2f ? 0.0f : u(rng);
    m.shininess = kShininess[std::uniform_int_distribution<int>(0, 5)(rng)];
    m.specularZero = specularZeroBelow(m.shininess);
    return in;
}

void fill(ShadeBlock& block, int lane, const LaneInput& in) {
    block.set(lane, in.origin, in.normal, in.geometric, in.view, in.color, in.material);
}

bool within(float got, float want, float relative, float absolute) {
    return std::abs(got - want) <= std::max(absolute, relative * std::abs(want));
}

TEST(PacketShading, LanesMatchTheScalarLocalTerm) {
    std::mt19937 rng(20261217);
    std::uniform_real_distribution<float> box(-15.0f, 15.0f);
    int compared = 0, lit = 0, specular = 0, unlit = 0, boundary = 0;
    for (int round = 0; round < 4000; ++round) {
        const int lanes = round % 7 == 0 ? 1 + round % kShadeLanes : kShadeLanes;
        ShadeBlock block;
        LaneInput in[kShadeLanes];
        for (int lane = 0; lane < kShadeLanes; ++lane) {
            in[lane] = randomLane(rng);
            fill(block, lane, in[lane]);
        }
        const Vec3f light(box(rng), box(rng), box(rng));
        LightLanes out;
        lightTermsPacket(block, lanes, light, out);
        ASSERT_EQ(out.lit >> lanes, 0u) << "padding lanes must not be lit";
        for (int lane = 0; lane < lanes; ++lane) {
            const LaneInput& x = in[lane];
            // The hit-by-hit path: L = (p − o) · (1 / |p − o|), then core's localTerm.
            Vec3f toLight = light - x.origin;
            const float distance = glm::length(toLight);
            toLight *= 1.0f / distance;
            const std::optional<Vec3f> want =
                localTerm(x.material, x.color, x.normal, x.geometric, toLight, x.view);
            const bool gotLit = (out.lit >> lane & 1u) != 0;
            ++compared;
            EXPECT_TRUE(within(out.distance[lane], distance, 1e-6f, 0.0f));
            EXPECT_TRUE(within(out.lx[lane], toLight.x, 1e-6f, 1e-7f));
            EXPECT_TRUE(within(out.ly[lane], toLight.y, 1e-6f, 1e-7f));
            EXPECT_TRUE(within(out.lz[lane], toLight.z, 1e-6f, 1e-7f));
            // A cosine within rounding of 0 may fall either way on either path.
            if (std::min(std::abs(glm::dot(x.normal, toLight)),
                         std::abs(glm::dot(x.geometric, toLight))) < 1e-5f) {
                ++boundary;
                continue;
            }
            ASSERT_EQ(gotLit, want.has_value()) << "round " << round << " lane " << lane;
            if (!gotLit) {
                ++unlit;
                continue;
            }
            ++lit;
            // (R·V)^n multiplies R·V's relative rounding by n: the tolerance grows with it.
            const Vec3f r = 2.0f * glm::dot(x.normal, toLight) * x.normal - toLight;
            const float cosAlpha = glm::dot(r, x.view);
            const bool hasPower =
                x.material.ks > 0.0f && cosAlpha > x.material.specularZero && cosAlpha > 0.0f;
            specular += hasPower;
            const float rel = 1e-6f * (hasPower ? 1.0f + x.material.shininess : 1.0f);
            EXPECT_TRUE(within(out.r[lane], want->x, rel, 1e-7f))
                << out.r[lane] << " vs " << want->x << " round " << round << " lane " << lane;
            EXPECT_TRUE(within(out.g[lane], want->y, rel, 1e-7f));
            EXPECT_TRUE(within(out.b[lane], want->z, rel, 1e-7f));
        }
    }
    // Every branch was exercised, and the cosine boundary is a rounding-thin band.
    EXPECT_GT(compared, 55000);
    EXPECT_GT(lit, 15000);
    EXPECT_GT(unlit, 15000);
    EXPECT_GT(specular, 3000);
    EXPECT_LT(boundary, compared / 1000);
}

TEST(PacketShading, ALaneDoesNotDependOnItsBlockMates) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> box(-15.0f, 15.0f);
    int checked = 0;
    for (int round = 0; round < 500; ++round) {
        ShadeBlock a, b;
        LaneInput in[kShadeLanes];
        for (int lane = 0; lane < kShadeLanes; ++lane) {
            in[lane] = randomLane(rng);
            fill(a, lane, in[lane]);
        }
        // The same hits one lane further on, with a new hit and fewer lanes around them.
        const int shift = 1 + round % (kShadeLanes - 1);
        for (int lane = 0; lane < kShadeLanes; ++lane) {
            fill(b, lane, lane < shift ? randomLane(rng) : in[lane - shift]);
        }
        const Vec3f light(box(rng), box(rng), box(rng));
        LightLanes outA, outB;
        lightTermsPacket(a, kShadeLanes, light, outA);
        lightTermsPacket(b, kShadeLanes, light, outB);
        for (int lane = 0; lane + shift < kShadeLanes; ++lane) {
            const int m = lane + shift;
            ASSERT_EQ(outA.lit >> lane & 1u, outB.lit >> m & 1u);
            EXPECT_EQ(std::bit_cast<std::uint32_t>(outA.distance[lane]),
                      std::bit_cast<std::uint32_t>(outB.distance[m]));
            EXPECT_EQ(std::bit_cast<std::uint32_t>(outA.lx[lane]),
                      std::bit_cast<std::uint32_t>(outB.lx[m]));
            if (outA.lit >> lane & 1u) {
                ++checked;
                EXPECT_EQ(std::bit_cast<std::uint32_t>(outA.r[lane]),
                          std::bit_cast<std::uint32_t>(outB.r[m]));
                EXPECT_EQ(std::bit_cast<std::uint32_t>(outA.g[lane]),
                          std::bit_cast<std::uint32_t>(outB.g[m]));
                EXPECT_EQ(std::bit_cast<std::uint32_t>(outA.b[lane]),
                          std::bit_cast<std::uint32_t>(outB.b[m]));
            }
        }
    }
    EXPECT_GT(checked, 1000);
}

// The shipped Whitted scene lit by 16 lights on a ring, rendered at 160 x 120.
Scene ringLitScene() {
    Scene scene = loadScene(std::filesystem::path(SIGHTLINE_SOURCE_DIR) / "scenes/whitted.json");
    scene.width = 160;
    scene.height = 120;
    scene.lights.clear();
    for (int k = 0; k < 16; ++k) {
        const double a = 2.0 * std::numbers::pi * k / 16.0;
        scene.lights.push_back(
            {Vec3d(8.0 * std::cos(a), 8.0 + 2.0 * (k % 3), -6.0 + 6.0 * std::sin(a)),
             Vec3d(1.2 / 16.0)});
    }
    return scene;
}

Framebuffer renderWith(const Scene& scene, std::size_t packetLights, int threads, int tile) {
    WhittedRenderer renderer;
    renderer.setPacketShadingLights(packetLights);
    renderer.setScene(scene, {threads, tile, -1});
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer fb(scene.width, scene.height);
    FrameStats stats;
    renderer.renderFrame(camera, fb, stats);
    return fb;
}

// The whole image shaded in blocks against the hit-by-hit shading of the same scene: the same
// hits (AOVs bit for bit), radiance equal to float rounding.
TEST(PacketShading, ImageMatchesHitByHitShading) {
    const Scene scene = ringLitScene();
    const Framebuffer packets = renderWith(scene, 1, 2, 16);
    const Framebuffer scalar = renderWith(scene, std::numeric_limits<std::size_t>::max(), 2, 16);
    EXPECT_EQ(packets.depthPlane(), scalar.depthPlane());
    EXPECT_EQ(packets.normalPlane(), scalar.normalPlane());
    EXPECT_EQ(packets.objectIdPlane(), scalar.objectIdPlane());
    int hits = 0, differ = 0;
    float worst = 0.0f;
    for (std::size_t i = 0; i < packets.pixelCount(); ++i) {
        hits += packets.objectIdPlane()[i] != 0;
        const Vec4f d = glm::abs(packets.rgbaPlane()[i] - scalar.rgbaPlane()[i]);
        const float m = std::max({d.x, d.y, d.z, d.w});
        worst = std::max(worst, m);
        differ += m > 1e-5f;
    }
    EXPECT_GT(hits, int(packets.pixelCount() / 2));
    EXPECT_LE(differ, 0) << "worst " << worst;
}

// Blocks are cut from each tile's ray list: the image must not depend on the tiles or threads.
TEST(PacketShading, ImageIsBitIdenticalForAnyThreadsAndTiles) {
    const Scene scene = ringLitScene();
    const Framebuffer a = renderWith(scene, 1, 1, 64);
    for (auto [threads, tile] : {std::pair{2, 7}, std::pair{2, 16}, std::pair{1, 1}}) {
        const Framebuffer b = renderWith(scene, 1, threads, tile);
        EXPECT_EQ(a.rgbaPlane(), b.rgbaPlane()) << threads << " " << tile;
        EXPECT_EQ(a.normalPlane(), b.normalPlane());
    }
}

Framebuffer renderStats(const Scene& scene, std::size_t packetLights, int threads, int tile,
                        FrameStats& stats) {
    WhittedRenderer renderer;
    renderer.setPacketShadingLights(packetLights);
    renderer.setScene(scene, {threads, tile, -1});
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer fb(scene.width, scene.height);
    renderer.renderFrame(camera, fb, stats);
    return fb;
}

Scene shippedScene(const char* name, int width, int height) {
    Scene scene = loadScene(std::filesystem::path(SIGHTLINE_SOURCE_DIR) / "scenes" / name);
    scene.width = width;
    scene.height = height;
    return scene;
}

// The shipped two-light scenes take the blocks by default (SoA hit records, light terms and
// shadow rays): against the hit-by-hit shading of the same scene, the same ray tree (ray
// counts), the same hits (AOVs bit for bit), radiance equal to float rounding.
TEST(PacketShading, TwoLightScenesMatchHitByHitShading) {
    int scenes = 0;
    for (const char* name : {"whitted.json", "whitted2.json", "quadrics.json", "bodies.json"}) {
        const Scene scene = shippedScene(name, 160, 120);
        ASSERT_GE(scene.lights.size(), WhittedRenderer::kPacketShadingLights) << name;
        FrameStats blockStats, scalarStats;
        const Framebuffer packets =
            renderStats(scene, WhittedRenderer::kPacketShadingLights, 2, 16, blockStats);
        const Framebuffer scalar =
            renderStats(scene, std::numeric_limits<std::size_t>::max(), 2, 16, scalarStats);
        EXPECT_EQ(blockStats.primaryRays, scalarStats.primaryRays) << name;
        EXPECT_EQ(blockStats.shadowRays, scalarStats.shadowRays) << name;
        EXPECT_EQ(blockStats.reflectionRays, scalarStats.reflectionRays) << name;
        EXPECT_EQ(blockStats.refractionRays, scalarStats.refractionRays) << name;
        EXPECT_EQ(packets.depthPlane(), scalar.depthPlane()) << name;
        EXPECT_EQ(packets.normalPlane(), scalar.normalPlane()) << name;
        EXPECT_EQ(packets.objectIdPlane(), scalar.objectIdPlane()) << name;
        int hits = 0, differ = 0;
        float worst = 0.0f;
        for (std::size_t i = 0; i < packets.pixelCount(); ++i) {
            hits += packets.objectIdPlane()[i] != 0;
            const Vec4f d = glm::abs(packets.rgbaPlane()[i] - scalar.rgbaPlane()[i]);
            const float m = std::max({d.x, d.y, d.z, d.w});
            worst = std::max(worst, m);
            differ += m > 1e-5f;
        }
        EXPECT_GT(hits, int(packets.pixelCount() / 4)) << name;
        EXPECT_LE(differ, 0) << name << ": worst " << worst;
        ++scenes;
    }
    EXPECT_EQ(scenes, 4);
}

// Blocks are filled with a generation's hits in tile order: whitted2 (every shape of the
// blocks, transparent and mirror objects: up to five generations) the same bit for bit for
// every tile size from 1 to 64 and one or two threads.
TEST(PacketShading, TwoLightImageIsBitIdenticalForAnyThreadsAndTiles) {
    const Scene scene = shippedScene("whitted2.json", 97, 61);
    FrameStats stats;
    const Framebuffer a = renderStats(scene, WhittedRenderer::kPacketShadingLights, 1, 64, stats);
    int renders = 0;
    for (int tile = 1; tile <= 64; ++tile) {
        const int threads = tile % 2 == 0 ? 2 : 1;
        const Framebuffer b =
            renderStats(scene, WhittedRenderer::kPacketShadingLights, threads, tile, stats);
        EXPECT_EQ(a.rgbaPlane(), b.rgbaPlane()) << threads << " " << tile;
        EXPECT_EQ(a.depthPlane(), b.depthPlane()) << threads << " " << tile;
        EXPECT_EQ(a.normalPlane(), b.normalPlane()) << threads << " " << tile;
        ++renders;
    }
    const Framebuffer two = renderStats(scene, WhittedRenderer::kPacketShadingLights, 2, 64, stats);
    EXPECT_EQ(a.rgbaPlane(), two.rgbaPlane());
    EXPECT_EQ(renders, 64);
}

} // namespace
} // namespace sightline

// The zbuffer's depth test (#32 steps 3a–3b; hsr/ZBufferRenderer.h, hsr/ZBufferFastKernel.h:
// 1/z = a·x + b·y + c in double at the centre, z = 1/(1/z) rounded to float, kept when in front
// of the eye and strictly nearer than the held z), both paths (notes, fast with the SIMD and the
// scalar kernel) against a brute-force Z-buffer written here from that definition: per pixel the
// running minimum of float(z) over the covering triangles in drawing order, changed only where
// strictly smaller, so the first drawn of equal depths keeps the pixel; its "pixels written" is
// the count of those changes. Equal bit for bit (triangle and float Z at every pixel, both
// counters), on soups where every fourth triangle has an exact twin drawn right after it (ties
// the first must win); the chosen triangle is also checked against the long-double planes of
// all covering triangles (nearest to within float rounding) and its Z against the long-double
// 1/w. The existing tests hold the fast path to the notes path and the notes path to the Embree
// oracle within tolerances; this one pins the rule itself, ties included.
#include "TriangleSoup.h"

#include "core/scene/Scene.h"
#include "hsr/Coverage.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ZBufferFast.h"
#include "hsr/ZBufferRenderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace sightline {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// One double and one float rounding (1/w, then to float), with a margin.
constexpr long double kRoundings = 1.2e-7L;

// A soup of `count` random triangles (centres in [−1, 1]³, vertices up to `spread` away) seen
// from (0, 0, −4); every fourth triangle is followed by its exact twin.
Scene soupWithTwins(int count, double spread, int width, int height, std::uint32_t seed) {
    return test::triangleSoup(count, spread, 4, width, height, seed, 4);
}

struct Buffer {
    std::vector<std::uint32_t> ids;
    std::vector<float> depths;
    std::uint64_t tested = 0, written = 0;
};

// The rule from its definition: per pixel the running minimum of float(1/w) over the covering
// triangles in front of the eye (w > 0), in drawing order, strictly decreasing.
Buffer bruteForce(const std::vector<ProjectedTriangle>& triangles, int width, int height) {
    const std::size_t n = std::size_t(width) * std::size_t(height);
    Buffer b;
    b.ids.assign(n, VisibilityBuffer::kNone);
    b.depths.assign(n, kInf);
    TriangleCoverage cover;
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        if (!setupCoverage(triangles[t], width, height, cover)) {
            continue;
        }
        for (int j = cover.y0; j < cover.y1; ++j) {
            for (int i = cover.x0; i < cover.x1; ++i) {
                if (!cover.covers(i, j)) {
                    continue;
                }
                ++b.tested;
                const double w = triangles[t].invZ.at(i + 0.5, j + 0.5);
                const std::size_t p = std::size_t(j) * std::size_t(width) + std::size_t(i);
                if (w > 0 && float(1.0 / w) < b.depths[p]) {
                    b.depths[p] = float(1.0 / w);
                    b.ids[p] = t;
                    ++b.written;
                }
            }
        }
    }
    return b;
}

template <typename R>
void expectEqualsBruteForce(R& renderer, const Scene& scene, const std::string& what,
                            std::uint64_t& overlapped, std::uint64_t& twinTies) {
    RenderSettings settings;
    settings.threads = 2;
    renderer.setScene(scene, settings);
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer image(scene.width, scene.height);
    FrameStats stats;
    renderer.renderFrame(camera, image, stats);
    // The projected triangles the renderer drew, from a pipeline of its own: the same triangles
    // in the same order for any thread count, and the fast path does not keep them.
    PolygonPipeline pipeline;
    pipeline.setScene(scene, {});
    pipeline.setThreads(settings.threads);
    FrameStats pipelineStats;
    pipeline.run(camera, pipelineStats);
    ASSERT_EQ(pipeline.sources(), renderer.pipeline().sources()) << what;
    const std::vector<ProjectedTriangle>& triangles = pipeline.triangles();
    const Buffer expected = bruteForce(triangles, scene.width, scene.height);
    const VisibilityBuffer& v = renderer.visibility();
    ASSERT_EQ(v.trianglePlane().size(), expected.ids.size()) << what;
    std::size_t idDiffs = 0, depthDiffs = 0, shown = 0;
    for (std::size_t p = 0; p < expected.ids.size(); ++p) {
        idDiffs += v.trianglePlane()[p] != expected.ids[p];
        depthDiffs += std::memcmp(&v.depthPlane()[p], &expected.depths[p], sizeof(float)) != 0;
        shown += expected.ids[p] != VisibilityBuffer::kNone;
    }
    EXPECT_EQ(idDiffs, 0u) << what;
    EXPECT_EQ(depthDiffs, 0u) << what;
    EXPECT_EQ(stats.count("pixels tested"), expected.tested) << what;
    EXPECT_EQ(stats.count("pixels written"), expected.written) << what;
    ASSERT_GT(shown, expected.ids.size() / 10) << what;

    // The chosen triangle against the exact planes of all covering ones (long double).
    std::vector<long double> nearest(expected.ids.size(), 0.0L);
    std::vector<int> covering(expected.ids.size(), 0);
    TriangleCoverage cover;
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        if (!setupCoverage(triangles[t], scene.width, scene.height, cover)) {
            continue;
        }
        const InverseDepthPlane& q = triangles[t].invZ;
        for (int j = cover.y0; j < cover.y1; ++j) {
            for (int i = cover.x0; i < cover.x1; ++i) {
                if (cover.covers(i, j)) {
                    const std::size_t p = std::size_t(j) * std::size_t(scene.width) + i;
                    const long double w = (long double)q.a * (i + 0.5L) +
                                          (long double)q.b * (j + 0.5L) + (long double)q.c;
                    nearest[p] = std::fmax(nearest[p], w);
                    ++covering[p];
                }
            }
        }
    }
    for (std::size_t p = 0; p < expected.ids.size(); ++p) {
        const std::uint32_t t = v.trianglePlane()[p];
        if (t == VisibilityBuffer::kNone) {
            continue;
        }
        overlapped += covering[p] > 1;
        const std::uint32_t x = std::uint32_t(p % std::size_t(scene.width));
        const std::uint32_t y = std::uint32_t(p / std::size_t(scene.width));
        const InverseDepthPlane& q = triangles[t].invZ;
        const long double w =
            (long double)q.a * (x + 0.5L) + (long double)q.b * (y + 0.5L) + (long double)q.c;
        ASSERT_GE(w, nearest[p] * (1 - 0x1p-22L)) << what << " pixel " << p;
        ASSERT_LE(std::fabs((long double)v.depthPlane()[p] - 1 / w), kRoundings / w)
            << what << " pixel " << p;
        // A twin drawn right after the shown triangle with the same plane: the first kept it.
        if (t + 1 < triangles.size() && triangles[t + 1].source == triangles[t].source + 1 &&
            std::memcmp(&triangles[t + 1].raster, &triangles[t].raster,
                        sizeof(triangles[t].raster)) == 0) {
            ++twinTies;
        }
    }
}

TEST(HsrZBufferDepth, BothPathsEqualABruteForceZBufferOfTheRule) {
    int runs = 0;
    std::uint64_t overlapped = 0, twinTies = 0;
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        for (const auto& [count, spread] : {std::pair{600, 0.25}, std::pair{6000, 0.04}}) {
            const Scene scene = soupWithTwins(count, spread, 203, 131, seed);
            const std::string what =
                "seed " + std::to_string(seed) + ", " + std::to_string(count) + " triangles";
            ZBufferRenderer notes;
            expectEqualsBruteForce(notes, scene, what + " (notes)", overlapped, twinTies);
            for (bool simd : {true, false}) {
                ZBufferFastOptions options;
                options.simd = simd;
                options.binTileSize = simd ? 64 : 16;
                ZBufferFastRenderer fast(options);
                expectEqualsBruteForce(fast, scene, what + (simd ? " (fast)" : " (fast, scalar)"),
                                       overlapped, twinTies);
            }
            runs += 3;
        }
    }
    EXPECT_EQ(runs, 18);
    EXPECT_GT(overlapped, 40000u); // the depth test decided many pixels
    EXPECT_GT(twinTies, 10000u);   // and many exact ties
}

} // namespace
} // namespace sightline

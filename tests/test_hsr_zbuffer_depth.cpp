// The zbuffer's depth test (#32 steps 3a–3b; hsr/ZBufferRenderer.h, hsr/ZBufferFastKernel.h:
// 1/z = a·x + b·y + c in double at the centre, z = 1/(1/z) rounded to float, kept when in front
// of the eye and strictly nearer than the held z), both paths (notes, fast with the SIMD and the
// scalar kernel) against a brute-force Z-buffer written here from that definition: per pixel the
// running minimum of float(z) over the covering triangles in drawing order, changed only where
// strictly smaller, so the first drawn of equal depths keeps the pixel; its "pixels written" is
// the count of those changes. Equal bit for bit (triangle and float Z at every pixel, both
// counters; the fast path's "pixels written" with the stamp kernels from its own drawing order,
// writtenGrouped), on soups where every fourth triangle has an exact twin drawn right after it
// (ties the first must win); the chosen triangle is also checked against the long-double planes of
// all covering triangles (nearest to within float rounding) and its Z against the long-double
// 1/w. The existing tests hold the fast path to the notes path and the notes path to the Embree
// oracle within tolerances; this one pins the rule itself, ties included.
#include "TriangleSoup.h"

#include "core/scene/Scene.h"
#include "hsr/Coverage.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ZBufferFast.h"
#include "hsr/ZBufferFastKernel.h"
#include "hsr/ZBufferRenderer.h"

#include <gtest/gtest.h>

#include <algorithm>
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

// "pixels written" of the fast path with the AVX-512 stamp kernels, which draws each tile's
// bin in chunks grouped by stamp class (hsr/ZBufferFast.h): the fragments its order-free
// depth test accepts in that order. From the description: each tile's bin is the triangles
// whose candidate box meets it, in increasing index; each chunk of kStampChunk of them is
// reordered (stably) by the group of the box clipped to the tile: boxes up to 4, 8, 16 and 64
// pixels wide (4, 2, 1, 1 rows a step), then by steps 1, 2, 3, 4, 5 or more, boxes wider or
// taller than 64 last; a fragment (w > 0) is kept where (float(1/w), t) is smaller than the
// held pair.
std::uint64_t writtenGrouped(const std::vector<ProjectedTriangle>& triangles, int width, int height,
                             int tileSize) {
    std::vector<TriangleCoverage> covers(triangles.size());
    std::vector<bool> binned(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        binned[t] = setupCoverage(triangles[t], width, height, covers[t]);
    }
    std::uint64_t written = 0;
    for (int ty = 0; ty < height; ty += tileSize) {
        for (int tx = 0; tx < width; tx += tileSize) {
            const int tx1 = std::min(width, tx + tileSize), ty1 = std::min(height, ty + tileSize);
            std::vector<std::uint32_t> bin;
            for (std::uint32_t t = 0; t < triangles.size(); ++t) {
                const TriangleCoverage& c = covers[t];
                if (binned[t] && c.x0 < tx1 && c.x1 > tx && c.y0 < ty1 && c.y1 > ty) {
                    bin.push_back(t);
                }
            }
            auto group = [&](std::uint32_t t) {
                const TriangleCoverage& c = covers[t];
                const int w = std::min(c.x1, tx1) - std::max(c.x0, tx);
                const int h = std::min(c.y1, ty1) - std::max(c.y0, ty);
                if (w > 64 || h > 64) {
                    return 100;
                }
                const int cls = w <= 4 ? 0 : w <= 8 ? 1 : w <= 16 ? 2 : 3;
                const int rows = cls == 0 ? 4 : cls == 1 ? 2 : 1;
                return 5 * cls + std::min((h + rows - 1) / rows, 5);
            };
            for (std::size_t base = 0; base < bin.size(); base += std::size_t(kStampChunk)) {
                const auto end =
                    bin.begin() + std::ptrdiff_t(std::min(bin.size(), base + kStampChunk));
                std::stable_sort(
                    bin.begin() + std::ptrdiff_t(base), end,
                    [&](std::uint32_t a, std::uint32_t b) { return group(a) < group(b); });
            }
            std::vector<std::pair<float, std::uint32_t>> held(
                std::size_t(tx1 - tx) * std::size_t(ty1 - ty), {kInf, 0u});
            for (std::uint32_t t : bin) {
                const TriangleCoverage& c = covers[t];
                for (int j = std::max(c.y0, ty); j < std::min(c.y1, ty1); ++j) {
                    for (int i = std::max(c.x0, tx); i < std::min(c.x1, tx1); ++i) {
                        const double w = triangles[t].invZ.at(i + 0.5, j + 0.5);
                        if (!c.covers(i, j) || !(w > 0)) {
                            continue;
                        }
                        auto& h =
                            held[std::size_t(j - ty) * std::size_t(tx1 - tx) + std::size_t(i - tx)];
                        const std::pair<float, std::uint32_t> fragment{float(1.0 / w), t};
                        if (fragment < h) {
                            h = fragment;
                            ++written;
                        }
                    }
                }
            }
        }
    }
    return written;
}

// `groupedTile` > 0: the fast path with the stamp kernels at that bin tile size, whose
// "pixels written" is writtenGrouped's; otherwise the drawing order's.
template <typename R>
void expectEqualsBruteForce(R& renderer, const Scene& scene, const std::string& what,
                            std::uint64_t& overlapped, std::uint64_t& twinTies,
                            int groupedTile = 0) {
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
    const std::uint64_t written =
        groupedTile > 0 ? writtenGrouped(triangles, scene.width, scene.height, groupedTile)
                        : expected.written;
    EXPECT_EQ(stats.count("pixels written"), written) << what;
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
    int runs = 0, regrouped = 0;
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
                // With the stamp kernels the tiles draw in their grouped order.
                const bool grouped = simd && zfastStampAvailable();
                expectEqualsBruteForce(fast, scene, what + (simd ? " (fast)" : " (fast, scalar)"),
                                       overlapped, twinTies, grouped ? options.binTileSize : 0);
                regrouped += grouped ? 1 : 0;
            }
            runs += 3;
        }
    }
    EXPECT_EQ(runs, 18);
    EXPECT_EQ(regrouped, zfastStampAvailable() ? 6 : 0);
    EXPECT_GT(overlapped, 40000u); // the depth test decided many pixels
    EXPECT_GT(twinTies, 10000u);   // and many exact ties
}

} // namespace
} // namespace sightline

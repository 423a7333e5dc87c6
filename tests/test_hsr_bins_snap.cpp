// The snapping of the fast Z-buffer's bins (hsr/TileBins.cpp: the eight-lane snapEight behind
// TileBins::chunk, its tails of two to seven, and TileBins::lanes) on raster coordinates where
// the rounding to the 1/256 grid is hardest: exactly halfway between two grid points, one unit
// of the last place either side of halfway, and the double just below half a grid step from
// zero (0.5 − 2⁻⁵⁴ grid steps, which rounds to 0 although adding 0.5 to it gives 1.0 in double
// arithmetic), with both signs. Each tile's list and record copies are checked against the
// brute force of tests/BinOracle.h: setupCoverage's boxes (std::llround) and snapTriangle.
#include "tests/BinOracle.h"

#include "hsr/Coverage.h"
#include "hsr/TileBins.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace sightline {
namespace {

constexpr int kWidth = 97, kHeight = 61;

// A raster coordinate near `raster` whose grid value (raster · 256) is a hard case: halfway,
// a unit in the last place off halfway, or (near the image's edges) 0.5 − 2⁻⁵⁴ steps from 0.
double hardCoordinate(std::mt19937& rng, double raster, int& halfway) {
    std::uniform_int_distribution<int> kind(0, 5);
    const double n = std::floor(raster * 256);
    double v = n + 0.5; // exact: |v| < 2^52
    switch (kind(rng)) {
    case 0:
        ++halfway;
        break;
    case 1:
        v = std::nextafter(v, -1e9);
        break;
    case 2:
        v = std::nextafter(v, 1e9);
        break;
    case 3:
        v = std::nextafter(n - 0.5, 1e9);
        break;
    case 4:
        v = 0.49999999999999994; // just below half a step: rounds to 0
        break;
    default:
        v = -0.49999999999999994;
        break;
    }
    return v / 256; // exact: a power of two
}

// Triangles of a few pixels across all over the image (some over its edges), every raster x
// and y a hard coordinate, each with a depth plane of its own.
std::vector<ProjectedTriangle> hardTriangles(std::mt19937& rng, int count, int& halfway) {
    std::uniform_real_distribution<double> x(-2, kWidth + 2), y(-2, kHeight + 2), d(-3, 3),
        unit(-1, 1);
    std::vector<ProjectedTriangle> out(static_cast<std::size_t>(count));
    for (ProjectedTriangle& p : out) {
        const double cx = x(rng), cy = y(rng);
        for (Vec3d& r : p.raster) {
            r = Vec3d(hardCoordinate(rng, cx + d(rng), halfway),
                      hardCoordinate(rng, cy + d(rng), halfway), 1);
        }
        p.invZ = {unit(rng), unit(rng), 2 + unit(rng)};
    }
    return out;
}

TEST(HsrBinsSnap, HalfwayGridCoordinatesSnapAsLlroundThroughEveryPath) {
    tbb::task_arena arena(2);
    int halfway = 0;
    std::uint64_t entriesChecked = 0;
    int binned = 0, nearZero = 0;
    for (const unsigned seed : {3u, 11u}) {
        std::mt19937 rng(seed);
        // 3,005 triangles: the chunk path ends on a tail of five.
        const std::vector<ProjectedTriangle> triangles = hardTriangles(rng, 3005, halfway);
        for (const ProjectedTriangle& t : triangles) {
            for (const Vec3d& r : t.raster) {
                nearZero += std::abs(r.x) < 1.0 / 256 || std::abs(r.y) < 1.0 / 256 ? 1 : 0;
            }
        }
        for (const bool simd : {true, false}) {
            for (const bool viaLanes : {false, true}) {
                const std::string what = "seed " + std::to_string(seed) +
                                         (simd ? ", SIMD" : ", scalar") +
                                         (viaLanes ? ", lanes()" : ", chunk()");
                TileBins bins;
                bins.configure(kWidth, kHeight, 16, 2);
                bins.setSimd(simd);
                if (!viaLanes) {
                    bins.bin(triangles, arena); // chunk() over the whole array
                } else {
                    bins.begin(triangles.size());
                    for (std::size_t i = 0; i < triangles.size(); i += 8) {
                        const int count = int(std::min<std::size_t>(8, triangles.size() - i));
                        alignas(64) double rows[12][8];
                        for (int l = 0; l < 8; ++l) {
                            const ProjectedTriangle& t =
                                triangles[i + std::size_t(std::min(l, count - 1))];
                            for (int k = 0; k < 3; ++k) {
                                rows[3 * k][l] = t.raster[k].x;
                                rows[3 * k + 1][l] = t.raster[k].y;
                                rows[3 * k + 2][l] = t.raster[k].z;
                            }
                            rows[9][l] = t.invZ.a;
                            rows[10][l] = t.invZ.b;
                            rows[11][l] = t.invZ.c;
                        }
                        if (!bins.lanes(&triangles[i], i, count, rows)) {
                            bins.chunk(&triangles[i], i, std::size_t(count));
                        }
                    }
                    bins.bin(arena);
                }
                std::uint64_t entries = 0;
                const std::vector<int> tilesOf = expectBinsAsBruteForce(
                    bins, triangles, kWidth, kHeight, what, entries, [](auto) {});
                ASSERT_FALSE(tilesOf.empty()) << what;
                entriesChecked += entries;
                for (const int n : tilesOf) {
                    binned += n > 0 ? 1 : 0;
                }
            }
        }
    }
    // About a sixth of the 36,060 coordinates exactly halfway, and more than a hundred on the
    // step below half a grid step from zero (0 or −0.5 steps from the image's edge); most
    // triangles binned, so their records were compared.
    EXPECT_GT(halfway, 5000);
    EXPECT_GT(nearZero, 100);
    EXPECT_GT(binned, 4 * 2 * 2000);
    EXPECT_GT(entriesChecked, 4 * 2 * 2000u);
}

} // namespace
} // namespace sightline

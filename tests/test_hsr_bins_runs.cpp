// The fast Z-buffer's bins (hsr/TileBins.h) on triangles that come in runs of the same tile, as
// a mesh's do (the random soups of the other bin tests almost never repeat a tile): every way a
// run can end (the next triangle in another tile, a triangle over several tiles that include
// the run's own, one that is not binned, a group boundary), with each tile's list checked
// against a brute-force overlap of setupCoverage's boxes (Coverage.h) with the tile and each
// copied record against snapTriangle. (A bin() that kept a run's count and write position in
// a register was measured slower and dropped: docs/performance.md; this test held it.)
#include "tests/BinOracle.h"

#include "hsr/Coverage.h"
#include "hsr/TileBins.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace sightline {
namespace {

constexpr int kWidth = 211, kHeight = 149;

// A small triangle (a few pixels) around (cx, cy).
ProjectedTriangle smallTriangle(std::mt19937& rng, double cx, double cy) {
    std::uniform_real_distribution<double> unit(-1, 1);
    ProjectedTriangle p{};
    for (int k = 0; k < 3; ++k) {
        p.raster[k] = Vec3d(cx + 2.5 * unit(rng), cy + 2.5 * unit(rng), 1);
    }
    p.invZ = {unit(rng), unit(rng), 2 + unit(rng)};
    return p;
}

// Runs of 1 to 40 small triangles around one point (so mostly in one tile, some across a
// border), each run ended by a triangle elsewhere, by a large one over the run's point (several
// tiles, the run's among them), by one with no area or no candidate pixel (not binned), or by
// none (the next run's point).
std::vector<ProjectedTriangle> runsOfTriangles(std::mt19937& rng, int count) {
    std::uniform_real_distribution<double> x(0, kWidth), y(0, kHeight), unit(-1, 1);
    std::uniform_int_distribution<int> runLength(1, 40), ending(0, 4);
    std::vector<ProjectedTriangle> out;
    while (int(out.size()) < count) {
        const double cx = x(rng), cy = y(rng);
        for (int n = runLength(rng); n > 0; --n) {
            out.push_back(smallTriangle(rng, cx, cy));
        }
        switch (ending(rng)) {
        case 0: { // over the run's tile and its neighbours
            ProjectedTriangle big = smallTriangle(rng, cx, cy);
            big.raster[0] = Vec3d(cx - 70, cy - 60, 1);
            big.raster[1] = Vec3d(cx + 80, cy - 10, 1);
            big.raster[2] = Vec3d(cx, cy + 75, 1);
            out.push_back(big);
            break;
        }
        case 1: { // no area, in the run's tile
            ProjectedTriangle flat = smallTriangle(rng, cx, cy);
            flat.raster[2] = flat.raster[1];
            out.push_back(flat);
            break;
        }
        case 2: // outside the image: no candidate pixel
            out.push_back(smallTriangle(rng, -20, cy));
            break;
        case 3: // elsewhere
            out.push_back(smallTriangle(rng, x(rng), y(rng)));
            break;
        default:
            break;
        }
    }
    return out;
}

TEST(HsrBinsRuns, RunsOfOneTileEndedEveryWayListEveryTriangleOfEveryTile) {
    tbb::task_arena arena(2);
    int layouts = 0;
    std::uint64_t entriesChecked = 0, runEntries = 0, multiTile = 0;
    for (const unsigned seed : {3u, 11u}) {
        std::mt19937 rng(seed);
        const std::vector<ProjectedTriangle> triangles = runsOfTriangles(rng, 4000);
        for (const int tileSize : {16, 50, 64}) {
            for (const int groups : {1, 2, 5, 16}) {
                const std::string what = "seed " + std::to_string(seed) + ", tile " +
                                         std::to_string(tileSize) + ", groups " +
                                         std::to_string(groups);
                TileBins bins;
                bins.configure(kWidth, kHeight, tileSize, groups);
                bins.bin(triangles, arena);
                // An entry whose predecessor in the frame is in this tile too: a run.
                const auto countRuns = [&](std::span<const std::uint32_t> got) {
                    for (std::size_t k = 1; k < got.size(); ++k) {
                        runEntries += got[k - 1] + 1 == got[k] ? 1 : 0;
                    }
                };
                std::uint64_t entries = 0;
                const std::vector<int> tilesOf = expectBinsAsBruteForce(
                    bins, triangles, kWidth, kHeight, what, entries, countRuns);
                ASSERT_FALSE(tilesOf.empty()) << what;
                for (const int n : tilesOf) {
                    multiTile += n > 1 ? 1 : 0;
                }
                entriesChecked += entries;
                ++layouts;
            }
        }
    }
    EXPECT_EQ(layouts, 24);
    EXPECT_GT(entriesChecked, 100000u);
    EXPECT_GT(runEntries, 50000u); // most entries continue a run
    EXPECT_GT(multiTile, 5000u);   // the runs' tiles were interrupted by larger triangles
}

} // namespace
} // namespace sightline

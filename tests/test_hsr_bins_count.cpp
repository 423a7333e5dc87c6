// The count pass of the fast Z-buffer's bins (hsr/TileBins.h, TileBins::forEachEntry: eight
// tile ranges at a time, triangles over at most 2 × 2 tiles without a branch, larger ones
// through the rectangle loop) on triangles placed so that every kind of range falls in every
// lane of a batch: one tile, two side by side, two above each other, 2 × 2 around a tile
// corner, more than 2 × 2, not binned (no area, or no candidate pixel), in random order, with
// group counts that end groups inside batches. Each tile's list is checked against a
// brute-force overlap of setupCoverage's boxes with the tile (tests/BinOracle.h), which also
// holds the list's place: a wrong count moves every later tile's start.
#include "tests/BinOracle.h"

#include "hsr/Coverage.h"
#include "hsr/TileBins.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace sightline {
namespace {

constexpr int kWidth = 211, kHeight = 149;

// A triangle with the box [cx − w/2, cx + w/2] × [cy − h/2, cy + h/2] (its three corners on the
// box's sides), a depth plane of its own.
ProjectedTriangle boxTriangle(std::mt19937& rng, double cx, double cy, double w, double h) {
    std::uniform_real_distribution<double> unit(-1, 1);
    ProjectedTriangle p{};
    p.raster[0] = Vec3d(cx - w / 2, cy - h / 2, 1);
    p.raster[1] = Vec3d(cx + w / 2, cy - h / 2 + 0.3 * h * (1 + unit(rng)), 1);
    p.raster[2] = Vec3d(cx + 0.4 * w * unit(rng), cy + h / 2, 1);
    p.invZ = {unit(rng), unit(rng), 2 + unit(rng)};
    return p;
}

// `count` triangles of the seven kinds above for tiles of `tile` pixels, in random order.
std::vector<ProjectedTriangle> mixedRanges(std::mt19937& rng, int tile, int count) {
    const int tilesX = (kWidth + tile - 1) / tile, tilesY = (kHeight + tile - 1) / tile;
    std::uniform_int_distribution<int> kind(0, 6), column(0, tilesX - 1), row(0, tilesY - 1);
    std::uniform_int_distribution<int> innerColumn(1, tilesX - 1), innerRow(1, tilesY - 1);
    std::uniform_real_distribution<double> jitter(-1.5, 1.5);
    std::vector<ProjectedTriangle> out;
    const double t = tile;
    while (int(out.size()) < count) {
        // A tile's centre, and a border between two columns or rows.
        const double cx = (column(rng) + 0.5) * t, cy = (row(rng) + 0.5) * t;
        const double bx = innerColumn(rng) * t + jitter(rng), by = innerRow(rng) * t + jitter(rng);
        switch (kind(rng)) {
        case 0: // one tile
            out.push_back(
                boxTriangle(rng, std::min(cx, kWidth - 4.0), std::min(cy, kHeight - 4.0), 5, 4));
            break;
        case 1: // two side by side
            out.push_back(boxTriangle(rng, bx, std::min(cy, kHeight - 4.0), 9, 4));
            break;
        case 2: // two above each other
            out.push_back(boxTriangle(rng, std::min(cx, kWidth - 4.0), by, 4, 9));
            break;
        case 3: // 2 × 2 around a tile corner
            out.push_back(boxTriangle(rng, bx, by, 9, 9));
            break;
        case 4: // wider than two tiles
            out.push_back(boxTriangle(rng, bx, cy, 2.3 * t, 6));
            break;
        case 5: { // no area
            ProjectedTriangle flat = boxTriangle(rng, bx, by, 9, 9);
            flat.raster[2] = flat.raster[1];
            out.push_back(flat);
            break;
        }
        default: // no candidate pixel: outside the image
            out.push_back(boxTriangle(rng, -20, cy, 6, 6));
            break;
        }
    }
    return out;
}

TEST(HsrBinsCount, EveryKindOfTileRangeInEveryLaneGivesTheBruteForceBins) {
    tbb::task_arena arena(2);
    int layouts = 0;
    std::uint64_t entriesChecked = 0;
    std::uint64_t byTiles[5] = {}; // triangles in 1, 2, 3, 4, more tiles
    for (const unsigned seed : {5u, 17u}) {
        for (const int tileSize : {16, 64}) {
            std::mt19937 rng(seed);
            const std::vector<ProjectedTriangle> triangles = mixedRanges(rng, tileSize, 3001);
            for (const int groups : {1, 3, 7}) {
                const std::string what = "seed " + std::to_string(seed) + ", tile " +
                                         std::to_string(tileSize) + ", groups " +
                                         std::to_string(groups);
                TileBins bins;
                bins.configure(kWidth, kHeight, tileSize, groups);
                bins.bin(triangles, arena);
                std::uint64_t entries = 0;
                const std::vector<int> tilesOf = expectBinsAsBruteForce(
                    bins, triangles, kWidth, kHeight, what, entries, [](auto) {});
                ASSERT_FALSE(tilesOf.empty()) << what;
                for (const int n : tilesOf) {
                    if (n > 0) {
                        ++byTiles[std::min(n, 5) - 1];
                    }
                }
                entriesChecked += entries;
                ++layouts;
            }
        }
    }
    EXPECT_EQ(layouts, 12);
    EXPECT_GT(entriesChecked, 40000u);
    // Every kind came up often: 4,000 or more triangles in one, two and four tiles, and 1,000
    // or more larger ones (about one kind in seven: about 70 % of the batches hold one, so both
    // paths run).
    EXPECT_GT(byTiles[0], 4000u);
    EXPECT_GT(byTiles[1], 4000u);
    EXPECT_GT(byTiles[3], 4000u);
    EXPECT_GT(byTiles[2] + byTiles[4], 1000u);
}

} // namespace
} // namespace sightline

// The brute-force oracle of a tile's bin (hsr/TileBins.h), shared by the bin tests: a tile
// lists exactly the triangles whose setupCoverage box (hsr/Coverage.h) meets it, in drawing
// order, each with a copy of its snapTriangle record and its 1/z plane.
#pragma once

#include "hsr/Coverage.h"
#include "hsr/TileBins.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

namespace sightline {

// Checks tile `tile` of `bins` (binned from `triangles` in a width × height image) against
// every triangle; `what` names the case in failures. Returns the tile's list.
inline std::span<const std::uint32_t>
expectTileAsBruteForce(const TileBins& bins, int tile,
                       const std::vector<ProjectedTriangle>& triangles, int width, int height,
                       const std::string& what) {
    const int size = bins.tileSize();
    const int x0 = (tile % bins.tilesX()) * size;
    const int y0 = (tile / bins.tilesX()) * size;
    const int x1 = std::min(width, x0 + size);
    const int y1 = std::min(height, y0 + size);
    std::vector<std::uint32_t> expected;
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        TriangleCoverage c;
        if (setupCoverage(triangles[t], width, height, c) && c.x0 < x1 && c.x1 > x0 && c.y0 < y1 &&
            c.y1 > y0) {
            expected.push_back(t);
        }
    }
    const std::span<const std::uint32_t> got = bins.list(tile);
    EXPECT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), expected)
        << what << ", tile " << tile;
    const std::span<const BinRecord> copies = bins.binned(tile);
    EXPECT_EQ(copies.size(), got.size()) << what << ", tile " << tile;
    for (std::size_t k = 0; k < std::min(got.size(), copies.size()); ++k) {
        const std::uint32_t t = got[k];
        if (t >= triangles.size()) {
            ADD_FAILURE() << what << ", tile " << tile << ": no triangle " << t;
            continue;
        }
        SnappedTriangle s;
        EXPECT_TRUE(snapTriangle(triangles[t], width, height, s)) << what << ", triangle " << t;
        EXPECT_EQ(std::memcmp(&copies[k].snapped, &s, sizeof s), 0) << what << ", triangle " << t;
        EXPECT_EQ(copies[k].invZ.a, triangles[t].invZ.a) << what << ", triangle " << t;
        EXPECT_EQ(copies[k].invZ.b, triangles[t].invZ.b) << what << ", triangle " << t;
        EXPECT_EQ(copies[k].invZ.c, triangles[t].invZ.c) << what << ", triangle " << t;
    }
    return got;
}

// Every tile of `bins` against the brute force (expectTileAsBruteForce), then the frame's
// totals: bins.entries() the lists' length, bins.triangles() the triangles some list holds, and
// some triangle left out (the tests' frames put some off screen). Returns per triangle the
// number of lists holding it; `onList` sees each tile's list; `entries` gets the lists' length.
template <typename OnList>
std::vector<int> expectBinsAsBruteForce(const TileBins& bins,
                                        const std::vector<ProjectedTriangle>& triangles, int width,
                                        int height, const std::string& what, std::uint64_t& entries,
                                        OnList&& onList) {
    std::vector<int> tilesOf(triangles.size(), 0);
    entries = 0;
    for (int tile = 0; tile < bins.tileCount(); ++tile) {
        const std::span<const std::uint32_t> got =
            expectTileAsBruteForce(bins, tile, triangles, width, height, what);
        if (::testing::Test::HasFailure()) {
            ADD_FAILURE() << what << ", tile " << tile;
            return {};
        }
        for (const std::uint32_t t : got) {
            ++tilesOf[t];
        }
        onList(got);
        entries += got.size();
    }
    EXPECT_EQ(bins.entries(), entries) << what;
    const std::uint64_t binned =
        std::uint64_t(std::count_if(tilesOf.begin(), tilesOf.end(), [](int n) { return n > 0; }));
    EXPECT_EQ(bins.triangles(), binned) << what;
    EXPECT_LT(binned, triangles.size()) << what; // some are left out
    return tilesOf;
}

} // namespace sightline

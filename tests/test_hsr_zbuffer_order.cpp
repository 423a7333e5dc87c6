// The fast Z-buffer's order-free depth test (hsr/ZBufferFastKernel.h): a pixel keeps the
// smallest (z, id) key, so of equal depths the smaller id (the first in the notes path's
// drawing order) whatever order the fragments come in. Every kernel (scalar, this build's row
// kernel, the AVX2 row kernel, the stamp kernel and the dispatch) on hand-built ties drawn in
// both orders, with the expected pixels and "written" counts from hsr/Coverage.h's coverage;
// a fragment at +inf or equal to the held key is never written; drawStampChunk's grouped order
// (a small box drawn before a large coplanar one that precedes it in the bin) keeps the
// large one, and equals the per-entry stamp kernel in bin order on random ties, and the scalar
// kernel on triangles too large for the stamps whose boxes meet the tile in a stamp's box;
// splitAndClearKeys against the keys' definition.
#include "hsr/Coverage.h"
#include "hsr/TileBins.h"
#include "hsr/VisibilityBuffer.h"
#include "hsr/ZBufferFastKernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace sightline {
namespace {

using Kernel = std::function<bool(const SnappedTriangle&, const InverseDepthPlane&, std::uint32_t,
                                  const TileTarget&, KernelCounts&)>;

constexpr int kSize = 96; // the image, one tile

// Every kernel of this build, by name.
std::vector<std::pair<std::string, Kernel>> allKernels() {
    std::vector<std::pair<std::string, Kernel>> kernels{{"scalar", drawTriangleScalar}};
#if defined(SIGHTLINE_ZFAST_SIMD)
    kernels.emplace_back("row", drawTriangleSimd);
#endif
#if defined(SIGHTLINE_ZFAST_AVX2)
    kernels.emplace_back("avx2 row", avx2::drawTriangleRow);
#endif
#if defined(SIGHTLINE_ZFAST_STAMP)
    kernels.emplace_back("stamp", drawTriangleStamp);
#endif
    kernels.emplace_back("dispatch",
                         [](const SnappedTriangle& s, const InverseDepthPlane& invZ,
                            std::uint32_t t, const TileTarget& tile, KernelCounts& counts) {
                             return drawTriangleFast(s, invZ, t, tile, counts, true);
                         });
    return kernels;
}

struct Triangle {
    ProjectedTriangle projected;
    SnappedTriangle snapped;
    TriangleCoverage cover;
};

Triangle makeTriangle(Vec3d a, Vec3d b, Vec3d c, InverseDepthPlane plane) {
    Triangle t{};
    t.projected.raster[0] = a;
    t.projected.raster[1] = b;
    t.projected.raster[2] = c;
    t.projected.invZ = plane;
    EXPECT_TRUE(snapTriangle(t.projected, kSize, kSize, t.snapped));
    EXPECT_TRUE(setupCoverage(t.projected, kSize, kSize, t.cover));
    return t;
}

bool covers(const Triangle& t, int i, int j) {
    return i >= t.cover.x0 && i < t.cover.x1 && j >= t.cover.y0 && j < t.cover.y1 &&
           t.cover.covers(i, j);
}

int coveredPixels(const Triangle& t) {
    int n = 0;
    for (int j = 0; j < kSize; ++j) {
        for (int i = 0; i < kSize; ++i) {
            n += covers(t, i, j) ? 1 : 0;
        }
    }
    return n;
}

TileTarget wholeImage(std::vector<std::uint64_t>& keys) {
    keys.assign(std::size_t(kSize) * kSize, kEmptyKey);
    return TileTarget{keys.data(), std::size_t(kSize), 0, 0, kSize, kSize};
}

// A large triangle and a small one inside it on the same plane (z = 2 exactly, equal keys but
// for the ids), and a box of the large one's for drawStampChunk: 56 wide (strips) against 4.
const InverseDepthPlane kPlane{0, 0, 0.5};
Triangle large() {
    return makeTriangle({2, 2, 1}, {60, 4, 1}, {4, 60, 1}, kPlane);
}
Triangle small() {
    return makeTriangle({10, 10, 1}, {13.5, 10, 1}, {10, 13.5, 1}, kPlane);
}

// Pixel ids where `keys` are not empty (kNone elsewhere).
std::uint32_t idAt(const std::vector<std::uint64_t>& keys, int i, int j) {
    const std::uint64_t k = keys[std::size_t(j) * kSize + std::size_t(i)];
    return k == kEmptyKey ? VisibilityBuffer::kNone : std::uint32_t(k);
}

TEST(HsrZBufferOrder, KernelsKeepTheSmallerIdOfEqualDepthsInEitherOrder) {
    const Triangle big = large(), little = small();
    const int bigPixels = coveredPixels(big), littlePixels = coveredPixels(little);
    ASSERT_GT(bigPixels, 1000);
    ASSERT_GE(littlePixels, 6);
    for (const auto& [name, kernel] : allKernels()) {
        for (bool littleFirst : {true, false}) {
            // The notes path draws the large triangle (id 3) before the small one (id 8): the
            // large keeps every pixel of the tie, whichever the kernel sees first.
            std::vector<std::uint64_t> keys;
            const TileTarget tile = wholeImage(keys);
            KernelCounts counts;
            const std::pair<const Triangle*, std::uint32_t> order[2] = {
                littleFirst ? std::pair{&little, 8u} : std::pair{&big, 3u},
                littleFirst ? std::pair{&big, 3u} : std::pair{&little, 8u}};
            for (const auto& [t, id] : order) {
                EXPECT_TRUE(kernel(t->snapped, t->projected.invZ, id, tile, counts)) << name;
            }
            const std::string what = name + (littleFirst ? ", small first" : ", large first");
            int wrong = 0;
            for (int j = 0; j < kSize; ++j) {
                for (int i = 0; i < kSize; ++i) {
                    const std::uint32_t expected = covers(big, i, j)      ? 3u
                                                   : covers(little, i, j) ? 8u
                                                                          : VisibilityBuffer::kNone;
                    wrong += idAt(keys, i, j) != expected ? 1 : 0;
                }
            }
            EXPECT_EQ(wrong, 0) << what;
            EXPECT_EQ(counts.tested, std::uint64_t(bigPixels + littlePixels)) << what;
            // Small first: both written everywhere (the large one's smaller id wins the tie);
            // large first: the small one loses every pixel.
            EXPECT_EQ(counts.written, std::uint64_t(bigPixels + (littleFirst ? littlePixels : 0)))
                << what;
        }
    }
}

TEST(HsrZBufferOrder, KernelsNeverWriteAnEqualKeyOrAnInfiniteDepth) {
    const Triangle big = large();
    // 1/z = 1e-300 > 0 in front of the eye, but z rounds to +inf in float: never kept, as
    // with the float test (inf < inf is false).
    const Triangle far = makeTriangle({2, 2, 1}, {60, 4, 1}, {4, 60, 1}, {0, 0, 1e-300});
    const int pixels = coveredPixels(big);
    for (const auto& [name, kernel] : allKernels()) {
        std::vector<std::uint64_t> keys;
        const TileTarget tile = wholeImage(keys);
        KernelCounts counts;
        kernel(far.snapped, far.projected.invZ, 0, tile, counts);
        EXPECT_EQ(counts.tested, std::uint64_t(pixels)) << name;
        EXPECT_EQ(counts.written, 0u) << name << ": a fragment at +inf";
        EXPECT_EQ(std::count(keys.begin(), keys.end(), kEmptyKey), std::ptrdiff_t(keys.size()))
            << name;
        // The same triangle twice with the same id: the second's keys equal the held ones.
        kernel(big.snapped, big.projected.invZ, 5, tile, counts);
        kernel(big.snapped, big.projected.invZ, 5, tile, counts);
        EXPECT_EQ(counts.written, std::uint64_t(pixels)) << name << ": an equal key";
        const std::uint64_t expected = (std::uint64_t(0x40000000u) << 32) | 5u; // z = 2.0f
        EXPECT_EQ(std::count(keys.begin(), keys.end(), expected), std::ptrdiff_t(pixels)) << name;
    }
}

TEST(HsrZBufferOrder, SplitAndClearKeysFollowsTheKeysDefinition) {
    std::mt19937 rng(3);
    std::uniform_int_distribution<std::uint32_t> bits(0, 0x7F7FFFFFu), id(0, 100000);
    for (std::size_t n : {std::size_t(0), std::size_t(7), std::size_t(37), std::size_t(128)}) {
        std::vector<std::uint64_t> keys(n);
        for (std::size_t i = 0; i < n; ++i) {
            keys[i] = i % 3 == 0 ? kEmptyKey : (std::uint64_t(bits(rng)) << 32) | id(rng);
        }
        std::vector<std::uint32_t> ids(n, 1);
        std::vector<float> depths(n, 1.0f);
        const std::vector<std::uint64_t> original = keys;
        splitAndClearKeys(keys.data(), n, ids.data(), depths.data());
        EXPECT_EQ(std::count(keys.begin(), keys.end(), kEmptyKey), std::ptrdiff_t(n)) << n;
        keys = original;
        for (std::size_t i = 0; i < n; ++i) {
            std::uint32_t depthBits;
            std::memcpy(&depthBits, &depths[i], sizeof(float));
            if (i % 3 == 0) {
                EXPECT_EQ(ids[i], VisibilityBuffer::kNone) << i;
                EXPECT_EQ(depths[i], std::numeric_limits<float>::infinity()) << i;
            } else {
                EXPECT_EQ(ids[i], std::uint32_t(keys[i] & 0xFFFFFFFFu)) << i;
                EXPECT_EQ(depthBits, std::uint32_t(keys[i] >> 32)) << i;
            }
        }
    }
}

#if defined(SIGHTLINE_ZFAST_STAMP)

BinRecord record(const Triangle& t) {
    BinRecord r;
    r.snapped = t.snapped;
    r.invZ = t.projected.invZ;
    return r;
}

// A whole bin through drawStampChunk, chunk after chunk as the fast path draws it (ids: the
// bin positions).
void drawInChunks(const std::vector<BinRecord>& bin, const TileTarget& tile, KernelCounts& counts,
                  std::vector<std::uint8_t>& covered) {
    for (std::size_t base = 0; base < bin.size(); base += kStampChunk) {
        const int n = int(std::min<std::size_t>(kStampChunk, bin.size() - base));
        drawStampChunk(bin.data() + base, n, int(bin.size() - base) - n, std::uint32_t(base),
                       nullptr, tile, counts, covered.data() + base);
    }
}

// The oracle side: a bin drawn entry by entry in bin order by `kernel` (ids: the bin
// positions), its answers in `covered`.
void drawEachEntry(const Kernel& kernel, const std::vector<BinRecord>& bin, const TileTarget& tile,
                   KernelCounts& counts, std::vector<std::uint8_t>& covered) {
    for (std::size_t k = 0; k < bin.size(); ++k) {
        covered[k] = kernel(bin[k].snapped, bin[k].invZ, std::uint32_t(k), tile, counts);
    }
}

// The bin [large, small]: the grouping draws the small box (4 wide, one stamp) before the
// strips of the large one, yet the large one (position 0) keeps the tie, and "written" counts
// both in that order.
TEST(HsrZBufferOrder, ChunkGroupingKeepsTheFirstDrawnOfEqualDepths) {
    const Triangle big = large(), little = small();
    const int bigPixels = coveredPixels(big), littlePixels = coveredPixels(little);
    const BinRecord bin[2] = {record(big), record(little)};
    const std::uint32_t globalIds[2] = {40, 41};
    for (const std::uint32_t* ids : {static_cast<const std::uint32_t*>(nullptr), globalIds}) {
        std::vector<std::uint64_t> keys;
        const TileTarget tile = wholeImage(keys);
        KernelCounts counts;
        std::uint8_t covered[2] = {0, 0};
        drawStampChunk(bin, 2, 0, 7, ids, tile, counts, covered);
        const std::uint32_t first = ids != nullptr ? 40u : 7u;
        int wrong = 0;
        for (int j = 0; j < kSize; ++j) {
            for (int i = 0; i < kSize; ++i) {
                wrong += idAt(keys, i, j) != (covers(big, i, j) ? first : VisibilityBuffer::kNone);
            }
        }
        EXPECT_EQ(wrong, 0);
        EXPECT_EQ(covered[0], 1); // both boxes inside the tile
        EXPECT_EQ(covered[1], 1);
        EXPECT_EQ(counts.tested, std::uint64_t(bigPixels + littlePixels));
        EXPECT_EQ(counts.written, std::uint64_t(bigPixels + littlePixels));
    }
}

// Random bins of boxes of every class (1–70 pixels across, some past the tile's edges) on few
// depth planes (ties everywhere), in chunks as the fast path draws them, against the stamp
// kernel entry by entry in bin order: the same keys, "tested" and answers; "written" between
// the pixels shown and "tested".
TEST(HsrZBufferOrder, ChunksEqualTheStampKernelInBinOrder) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> where(-10, kSize + 10), unit(0, 1);
    std::uniform_int_distribution<int> level(1, 3);
    std::uint64_t ties = 0;
    int leavingTiles = 0;
    for (int run = 0; run < 20; ++run) {
        std::vector<BinRecord> bin;
        while (bin.size() < 700) {
            const double cx = where(rng), cy = where(rng);
            const double size = 1 + 70 * unit(rng) * unit(rng);
            ProjectedTriangle p{};
            for (int k = 0; k < 3; ++k) {
                p.raster[k] = Vec3d(std::round(2 * (cx + size * (unit(rng) - 0.5))) / 2,
                                    std::round(2 * (cy + size * (unit(rng) - 0.5))) / 2, 1);
            }
            p.invZ = {0, 0, 1.0 / level(rng)};
            BinRecord r;
            if (snapTriangle(p, kSize, kSize, r.snapped)) {
                r.invZ = p.invZ;
                bin.push_back(r);
            }
        }
        // The tile [16, 80)² of the image's buffer: boxes inside it and boxes leaving it.
        std::vector<std::uint64_t> expectedKeys, keys;
        TileTarget expectedTile = wholeImage(expectedKeys), tile = wholeImage(keys);
        for (TileTarget* t : {&expectedTile, &tile}) {
            t->x0 = t->y0 = 16;
            t->x1 = t->y1 = 80;
        }
        KernelCounts expectedCounts, counts;
        std::vector<std::uint8_t> expectedCovered(bin.size()), covered(bin.size());
        drawEachEntry(drawTriangleStamp, bin, expectedTile, expectedCounts, expectedCovered);
        drawInChunks(bin, tile, counts, covered);
        EXPECT_TRUE(keys == expectedKeys) << "run " << run;
        // The answers, and 2 where the candidate box leaves the tile.
        for (std::size_t k = 0; k < bin.size(); ++k) {
            const SnappedTriangle& s = bin[k].snapped;
            const bool leaves = s.x0 < 16 || s.y0 < 16 || s.x1 > 80 || s.y1 > 80;
            EXPECT_EQ(int(covered[k]), expectedCovered[k] ? (leaves ? 2 : 1) : 0)
                << "run " << run << ", entry " << k;
            leavingTiles += leaves && expectedCovered[k] ? 1 : 0;
        }
        EXPECT_EQ(counts.tested, expectedCounts.tested) << "run " << run;
        const auto shown = std::uint64_t(std::count_if(
            keys.begin(), keys.end(), [](std::uint64_t k) { return k != kEmptyKey; }));
        EXPECT_GE(counts.written, shown) << "run " << run;
        EXPECT_LE(counts.written, counts.tested) << "run " << run;
        ties += expectedCounts.tested - expectedCounts.written;
    }
    EXPECT_GT(ties, 20000u); // fragments that lost, many of them ties
    EXPECT_GT(leavingTiles, 1000);
}

// Triangles too large for the stamps' 32-bit edge functions (spanning more than 64 pixels, so
// stampEdges' bound fails) whose boxes meet a 16-pixel tile at the corner of a 1024-pixel image
// (so the clipped box is of a stamp class): drawStampChunk must draw them with the row kernel
// exactly. Against the scalar kernel (64-bit edge functions) entry by entry: the same keys,
// "tested" and answers.
TEST(HsrZBufferOrder, ChunksDrawTrianglesTooLargeForStampsExactly) {
    constexpr int kImage = 1024, kTile0 = 1008;
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<BinRecord> bin;
    int tooLarge = 0;
    while (bin.size() < 300) {
        // One corner near the tile, two far away (within the guard band, as clipping leaves
        // them).
        ProjectedTriangle p{};
        p.raster[0] = Vec3d(990 + 35 * unit(rng), 990 + 35 * unit(rng), 1);
        p.raster[1] = Vec3d(-1 + 1026 * unit(rng), -1 + 300 * unit(rng), 1);
        p.raster[2] = Vec3d(-1 + 300 * unit(rng), -1 + 1026 * unit(rng), 1);
        p.invZ = {1e-4 * (unit(rng) - 0.5), 1e-4 * (unit(rng) - 0.5), 0.5 + unit(rng)};
        BinRecord r;
        if (snapTriangle(p, kImage, kImage, r.snapped) && r.snapped.x1 > kTile0 &&
            r.snapped.y1 > kTile0) {
            r.invZ = p.invZ;
            bin.push_back(r);
            const SnappedTriangle& s = r.snapped;
            const int spanX = *std::max_element(s.x, s.x + 3) - *std::min_element(s.x, s.x + 3);
            const int spanY = *std::max_element(s.y, s.y + 3) - *std::min_element(s.y, s.y + 3);
            tooLarge += std::max(spanX, spanY) >= 64 * kCoverageSubpixels ? 1 : 0;
        }
    }
    ASSERT_EQ(tooLarge, int(bin.size()));
    // A buffer of the tile alone: pixels [1008, 1024)².
    std::vector<std::uint64_t> expectedKeys(16 * 16, kEmptyKey), keys(16 * 16, kEmptyKey);
    const auto target = [&](std::vector<std::uint64_t>& buffer) {
        return TileTarget{buffer.data(), 16, kTile0, kTile0, kImage, kImage, kTile0, kTile0};
    };
    const TileTarget expectedTile = target(expectedKeys), tile = target(keys);
    KernelCounts expectedCounts, counts;
    std::vector<std::uint8_t> expectedCovered(bin.size()), covered(bin.size());
    drawEachEntry(drawTriangleScalar, bin, expectedTile, expectedCounts, expectedCovered);
    drawInChunks(bin, tile, counts, covered);
    EXPECT_TRUE(keys == expectedKeys);
    EXPECT_EQ(counts.tested, expectedCounts.tested);
    EXPECT_GT(expectedCounts.tested, 5000u); // most entries cover much of the tile
    int hits = 0;
    for (std::size_t k = 0; k < bin.size(); ++k) {
        // Every candidate box leaves the tile: 2 where it covers a centre.
        EXPECT_EQ(int(covered[k]), expectedCovered[k] ? 2 : 0) << "entry " << k;
        hits += expectedCovered[k] ? 1 : 0;
    }
    EXPECT_GT(hits, 100);
}

#endif

} // namespace
} // namespace sightline

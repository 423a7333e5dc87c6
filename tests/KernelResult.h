// What a run of a fast Z-buffer kernel over a triangle sequence leaves (the whole image's ids
// and depths, the counters, each call's answer), the run itself tile by tile, and the
// bit-for-bit comparison of two runs: shared by the kernel tests
// (tests/test_hsr_zbuffer_kernels.cpp) and the stamp kernel's (tests/test_hsr_zbuffer_stamp.cpp).
#pragma once

#include "hsr/PolygonPipeline.h"
#include "hsr/VisibilityBuffer.h"
#include "hsr/ZBufferFastKernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace sightline::test {

struct KernelResult {
    std::vector<std::uint32_t> ids;
    std::vector<float> depths;
    KernelCounts counts;
    std::vector<std::uint8_t> covered; // per triangle and tile, in call order
};

// `keys` split into r's ids and depths, independently of splitAndClearKeys: the low 32 bits the id,
// kNone where the key is the empty one, the high 32 bits the depth's.
inline void splitKeysInto(const std::vector<std::uint64_t>& keys, KernelResult& r) {
    r.ids.resize(keys.size());
    r.depths.resize(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const auto high = std::uint32_t(keys[i] >> 32);
        r.ids[i] = keys[i] == kEmptyKey ? VisibilityBuffer::kNone : std::uint32_t(keys[i]);
        std::memcpy(&r.depths[i], &high, sizeof(float));
    }
}

// One triangle of a test's sequence: its projection (the 1/z plane) and its snapped record.
struct KernelTriangle {
    ProjectedTriangle projected;
    SnappedTriangle snapped;
};

// The tile of `tileSize` pixels at (tx, ty) of a width × height image, drawn into the whole
// image's key buffer `keys`.
inline TileTarget imageTile(std::vector<std::uint64_t>& keys, int width, int height, int tx, int ty,
                            int tileSize) {
    return TileTarget{keys.data(),
                      std::size_t(width),
                      tx,
                      ty,
                      std::min(width, tx + tileSize),
                      std::min(height, ty + tileSize)};
}

// Every tile of a width × height image drawn with `kernel`, the sequence in order: with
// `local`, into one tile-sized key buffer with the tile's origin, cleared per tile and copied
// out afterwards (hsr/ZBufferFast.cpp); else into the whole image's key buffer. The keys are
// then split into the result's ids and depths. `beforeCall(triangle, tile)` runs before each
// kernel call.
template <typename Kernel, typename BeforeCall>
KernelResult drawKernelTiles(const std::vector<KernelTriangle>& sequence, int width, int height,
                             int tileSize, bool local, const Kernel& kernel,
                             BeforeCall&& beforeCall) {
    KernelResult r;
    std::vector<std::uint64_t> keys(std::size_t(width) * std::size_t(height), kEmptyKey);
    std::vector<std::uint64_t> tileKeys(std::size_t(tileSize) * std::size_t(tileSize));
    for (int ty = 0; ty < height; ty += tileSize) {
        for (int tx = 0; tx < width; tx += tileSize) {
            TileTarget tile = imageTile(keys, width, height, tx, ty, tileSize);
            if (local) {
                tile.stride = std::size_t(tile.x1 - tile.x0);
                tile.originX = tile.x0;
                tile.originY = tile.y0;
                tile.key = tileKeys.data();
                std::fill(tileKeys.begin(), tileKeys.end(), kEmptyKey);
            }
            for (std::uint32_t t = 0; t < sequence.size(); ++t) {
                beforeCall(sequence[t], tile);
                r.covered.push_back(
                    kernel(sequence[t].snapped, sequence[t].projected.invZ, t, tile, r.counts));
            }
            if (!local) {
                continue;
            }
            for (int j = tile.y0; j < tile.y1; ++j) {
                for (int i = tile.x0; i < tile.x1; ++i) {
                    keys[std::size_t(j) * std::size_t(width) + std::size_t(i)] =
                        tileKeys[tile.rowStart(j) + std::size_t(i - tile.x0)];
                }
            }
        }
    }
    splitKeysInto(keys, r);
    return r;
}

// `actual` against `expected` in every id, every depth's bits, both counters and every answer.
inline void expectSameKernelResult(const KernelResult& expected, const KernelResult& actual,
                                   const std::string& what) {
    ASSERT_EQ(expected.ids.size(), actual.ids.size()) << what;
    std::size_t idDiffs = 0, depthDiffs = 0;
    for (std::size_t i = 0; i < expected.ids.size(); ++i) {
        idDiffs += expected.ids[i] != actual.ids[i];
        depthDiffs += std::memcmp(&expected.depths[i], &actual.depths[i], sizeof(float)) != 0;
    }
    EXPECT_EQ(idDiffs, 0u) << what;
    EXPECT_EQ(depthDiffs, 0u) << what;
    EXPECT_EQ(expected.counts.tested, actual.counts.tested) << what;
    EXPECT_EQ(expected.counts.written, actual.counts.written) << what;
    EXPECT_TRUE(expected.covered == actual.covered) << what;
}

} // namespace sightline::test

// What a run of a fast Z-buffer kernel over a triangle sequence leaves (the whole image's ids
// and depths, the counters, each call's answer), and the bit-for-bit comparison of two runs:
// shared by the kernel tests (tests/test_hsr_zbuffer_kernels.cpp) and the stamp kernel's
// (tests/test_hsr_zbuffer_stamp.cpp).
#pragma once

#include "hsr/ZBufferFastKernel.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace sightline::test {

struct KernelResult {
    std::vector<std::uint32_t> ids;
    std::vector<float> depths;
    KernelCounts counts;
    std::vector<std::uint8_t> covered; // per triangle and tile, in call order
};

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

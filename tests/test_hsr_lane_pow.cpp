// powf in 16 AVX-512 lanes (hsr/LanePow.h) against libm's std::pow(float, float) itself, bit for
// bit: every float in [0.5, 1] for the shininesses of the scenes and a few more, random x in
// (0, 1] and beyond with random exponents, x next to 1; with the number of lanes the vector
// path takes checked against an independent bound on y·log2 x (in long double), and the
// special cases (subnormal x, zero, negative x, infinities, NaN, underflowing results) shown to
// leave the vector path and still get libm's bits through pow16's fallback.
#include "hsr/LanePow.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <random>

namespace sightline {
namespace {

#if defined(__AVX512F__)

struct Tally {
    std::uint64_t lanes = 0, vector = 0, mismatches = 0;
};

std::uint32_t bitsOf(float f) {
    return std::bit_cast<std::uint32_t>(f);
}

// Whether glibc's main path surely computes x^y, by y·log2 x in long double: inside
// [−149, 126) by a margin the double log2 of glibc's powf cannot cross (its error is ~2^−33
// relative).
bool surelyMainPath(float x, float y) {
    if (!(x >= std::numeric_limits<float>::min()) || !(x <= std::numeric_limits<float>::max()) ||
        !std::isfinite(y) || y == 0) {
        return false;
    }
    const long double t = (long double)y * std::log2((long double)x);
    return t > -149.0L + 1e-6L && t < 126.0L - 1e-6L;
}
bool surelySpecial(float x, float y) {
    if (!(x >= std::numeric_limits<float>::min()) || !(x <= std::numeric_limits<float>::max()) ||
        !std::isfinite(y) || y == 0) {
        return true;
    }
    const long double t = (long double)y * std::log2((long double)x);
    return t < -149.0L - 1e-6L || t > 126.0L + 1e-6L;
}

// The 16 floats at `x` through powf16 and pow16: the vector lanes and pow16's lanes against
// std::pow, the vector path's choice against the bounds above.
void check16(const float (&x)[16], float y, Tally& tally) {
    __mmask16 exact = 0xFFFF;
    const __m512 in = _mm512_loadu_ps(x);
    alignas(64) float vector[16], full[16];
    _mm512_store_ps(vector, lanes::powf16(in, y, exact));
    _mm512_store_ps(full, lanes::pow16(in, y, 0xFFFF));
    for (int lane = 0; lane < 16; ++lane) {
        const float want = std::pow(x[lane], y);
        const bool taken = (exact >> lane) & 1;
        ++tally.lanes;
        tally.vector += taken;
        const bool wrong =
            (taken && bitsOf(vector[lane]) != bitsOf(want)) || bitsOf(full[lane]) != bitsOf(want) ||
            (taken && surelySpecial(x[lane], y)) || (!taken && surelyMainPath(x[lane], y));
        if (wrong && tally.mismatches++ < 5) {
            ADD_FAILURE() << std::hexfloat << "x " << x[lane] << " y " << y << ": libm " << want
                          << ", lanes " << vector[lane] << (taken ? " (taken)" : " (not taken)")
                          << ", pow16 " << full[lane];
        }
    }
}

// Every `stride`-th float from `first` to `last` (bits, inclusive) for the exponent y.
Tally sweep(std::uint32_t first, std::uint32_t last, std::uint32_t stride, float y) {
    Tally tally;
    float x[16];
    int n = 0;
    for (std::uint64_t b = first; b <= last; b += stride) {
        x[n++] = std::bit_cast<float>(std::uint32_t(b));
        if (n == 16) {
            check16(x, y, tally);
            n = 0;
        }
    }
    for (; n != 0 && n < 16; ++n) {
        x[n] = 1.0f; // the tail's padding: x = 1 is exact (1, in the vector path)
    }
    if (n == 16) {
        check16(x, y, tally);
    }
    return tally;
}

// The number of floats x in [first, last] (bits, every stride-th) with y·log2 x ≥ −149, by the
// long-double bound (an independent count of the lanes the vector path must take).
std::uint64_t mainPathCount(std::uint32_t first, std::uint32_t last, std::uint32_t stride,
                            float y) {
    std::uint64_t n = 0;
    for (std::uint64_t b = first; b <= last; b += stride) {
        n += (long double)y * std::log2((long double)std::bit_cast<float>(std::uint32_t(b))) >=
             -149.0L;
    }
    return n;
}

constexpr std::uint32_t kHalf = 0x3f000000u, kOne = 0x3f800000u;

TEST(HsrLanePow, EveryFloatFromHalfToOneMatchesLibmForTheShininesses) {
    // All 2^23 + 1 floats in [0.5, 1] for 50 (the bunny's), every 7th for the others (the full
    // sweep for all of them, and for all x ≤ 1: DISABLED_EveryFloatUpToOneMatchesLibm).
    for (const float y : {50.0f, 1.0f, 5.0f, 30.0f, 200.0f, 1000.0f}) {
        const std::uint32_t stride = y == 50.0f ? 1 : 7;
        const Tally t = sweep(kHalf, kOne, stride, y);
        EXPECT_EQ(t.mismatches, 0u) << "y " << y;
        // The padding of the last group counts as a vector lane.
        const std::uint64_t count = (kOne - kHalf) / stride + 1;
        const std::uint64_t padding = t.lanes - count;
        if (y <= 50.0f) {
            EXPECT_EQ(t.vector, t.lanes) << "y " << y; // y·log2 x ≥ −50: all in the vector path
        } else {
            const std::uint64_t main = mainPathCount(kHalf, kOne, stride, y) + padding;
            EXPECT_LE(t.vector, main + 2) << "y " << y;
            EXPECT_GE(t.vector + 2, main) << "y " << y;
            EXPECT_LT(t.vector, t.lanes) << "y " << y; // 0.5^200 underflows: some fall back
        }
    }
}

TEST(HsrLanePow, RandomBasesAndExponentsMatchLibm) {
    std::mt19937 rng(20261217);
    // x in (0, 1] over its bits (every binade alike), then any positive finite x; y random in
    // (0, 2000) and in (−40, 40).
    std::uniform_int_distribution<std::uint32_t> unitBits(0x00800000u, kOne),
        anyBits(1, 0x7f7fffffu);
    std::uniform_real_distribution<float> shininess(0.0f, 2000.0f), signedY(-40.0f, 40.0f);
    Tally unit, any;
    for (int group = 0; group < 40000; ++group) {
        float x[16];
        for (float& v : x) {
            v = std::bit_cast<float>(unitBits(rng));
        }
        check16(x, group % 2 ? shininess(rng) : signedY(rng), unit);
        for (float& v : x) {
            v = std::bit_cast<float>(anyBits(rng));
        }
        check16(x, signedY(rng), any);
    }
    EXPECT_EQ(unit.mismatches, 0u);
    EXPECT_EQ(any.mismatches, 0u);
    // Most random lanes are in the main path; many (tiny x, big y) are not.
    EXPECT_GT(unit.vector, unit.lanes / 20);
    EXPECT_LT(unit.vector, unit.lanes);
    EXPECT_GT(any.vector, any.lanes / 10);
    EXPECT_LT(any.vector, any.lanes);
}

TEST(HsrLanePow, BasesNextToOneTakeTheVectorPathAndMatchLibm) {
    // glibc's powf has no special path near 1: the 2^16 floats below 1, 1 itself and 2^16 above.
    for (const float y : {1.0f, 7.5f, 50.0f, 200.0f, 1000.0f, 1e6f, 3e7f}) {
        const Tally t = sweep(kOne - (1u << 16), kOne + (1u << 16), 1, y);
        EXPECT_EQ(t.mismatches, 0u) << "y " << y;
        if (y <= 1000.0f) {
            EXPECT_EQ(t.vector, t.lanes) << "y " << y;
        }
    }
    float ones[16];
    std::fill(std::begin(ones), std::end(ones), 1.0f);
    __mmask16 exact = 0xFFFF;
    alignas(64) float out[16];
    _mm512_store_ps(out, lanes::powf16(_mm512_loadu_ps(ones), 123.0f, exact));
    EXPECT_EQ(exact, 0xFFFF);
    EXPECT_EQ(out[7], 1.0f);
}

TEST(HsrLanePow, SpecialCasesFallBackToLibm) {
    const float inf = std::numeric_limits<float>::infinity();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float tiny = std::numeric_limits<float>::denorm_min();
    const float x[16] = {
        tiny, 0x1p-130f, 0x1.fffffcp-127f, 0.0f,  -0.0f, -0.5f, -1.0f, inf, -inf, nan,
        0.5f, 0.9f,      1e-30f,           0.25f, 0.3f,  0.7f};
    // y = 1000: 0.5^1000 and below underflow (glibc's uflow paths), 0.9^1000 ≈ 2^−152 too;
    // 0.7^1000 as well. Every lane of this group is libm's special or underflow case.
    for (const float y : {1000.0f, 3.0f, 2.0f, 0.5f, -3.0f, 0.0f, -0.0f, inf, -inf, nan}) {
        Tally t;
        check16(x, y, t);
        EXPECT_EQ(t.mismatches, 0u) << "y " << y;
    }
    __mmask16 exact = 0xFFFF;
    const __m512 in = _mm512_loadu_ps(x);
    lanes::powf16(in, 1000.0f, exact);
    EXPECT_EQ(exact, 0) << "every lane's result is special or below 2^-149 for y = 1000";
    exact = 0xFFFF;
    lanes::powf16(in, 3.0f, exact);
    // Only the positive normal x with x^3 ≥ 2^−149: 0.5, 0.9, 0.25, 0.3, 0.7 (1e−30^3 underflows).
    EXPECT_EQ(exact, 0xFC00 & ~(1u << 12));
    for (const float y : {0.0f, inf, nan}) {
        exact = 0xFFFF;
        lanes::powf16(in, y, exact);
        EXPECT_EQ(exact, 0) << "y " << y;
    }
    // A lane outside `lanes` is +0 whatever x is.
    alignas(64) float out[16];
    _mm512_store_ps(out, lanes::pow16(in, 2.0f, 0x0400));
    EXPECT_EQ(bitsOf(out[10]), bitsOf(0.25f));
    EXPECT_EQ(bitsOf(out[11]), 0u);
    EXPECT_EQ(bitsOf(out[0]), 0u);
}

// Every positive float x ≤ 1 (2^30 of them) for the scenes' shininesses: too slow for the suite
// (about 90 s per exponent on the session's loaded machine), run by hand (docs/performance.md,
// session 11):
// build/tests/sightline_tests --gtest_also_run_disabled_tests
// --gtest_filter='HsrLanePow.DISABLED_*'
TEST(HsrLanePow, DISABLED_EveryFloatUpToOneMatchesLibm) {
    for (const float y : {50.0f, 200.0f, 1.0f, 5.0f, 30.0f, 1000.0f}) {
        const Tally t = sweep(1, kOne, 1, y);
        EXPECT_EQ(t.mismatches, 0u) << "y " << y;
        std::printf("y %g: %llu lanes, %llu in the vector path\n", double(y),
                    (unsigned long long)t.lanes, (unsigned long long)t.vector);
        std::fflush(stdout);
    }
}

#else

TEST(HsrLanePow, NeedsAvx512) {
    GTEST_SKIP() << "no AVX-512: the lighting calls std::pow per corner";
}

#endif

} // namespace
} // namespace sightline

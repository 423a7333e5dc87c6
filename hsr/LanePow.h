// std::pow(float, float) in 16 AVX-512 lanes with libm's bits: glibc's powf (2.28 and later,
// the algorithm of Arm's optimized-routines: x = 2^k·z, log2 x from a 16-entry table of
// 1/c, log2 c and a degree-5 polynomial in r = z/c − 1, then exp2 of y·log2 x from a 32-entry
// table of 2^(j/32) and a cubic, all in double), operation for operation as the FMA build that
// glibc's ifunc picks on an AVX-512 machine (__powf_fma) does them: `objdump -d` of libm.so.6's
// __powf_fma shows every a·b + c below as one vfmadd (the plain products are vmulsd). Used by
// localTerm16 (hsr/LaneMath.h) for the specular power (#40), where it replaces a libm call per
// lane.
//
// powf16 returns the power in the lanes it can vouch for: x a positive normal float and the
// product y·log2 x in [−149, 126), where glibc's powf itself goes the same main path (below
// −149 it returns its underflow results, from 126 up its overflow checks; subnormal x, zero,
// infinities, NaN and negative x take its special paths). The other lanes are the caller's
// (std::pow per lane: pow16 below): `exact` says which are which. Only with AVX-512F.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>

namespace sightline::lanes {

// glibc's __powf_log2_data (sysdeps/ieee754/flt-32/e_powf_log2_data.c), transcribed from the
// source and checked against the .rodata of Debian 12's libm.so.6: 1/c and log2 c for the 16
// subintervals of z in [0x3f330000, 2·0x3f330000) (as floats' bits), then the coefficients of
// the polynomial for log2(1 + r), highest power first.
struct PowLog2Table {
    double invc[16];
    double logc[16];
    double poly[5];
};
inline constexpr PowLog2Table kPowLog2 = {
    {0x1.661ec79f8f3bep+0, 0x1.571ed4aaf883dp+0, 0x1.49539f0f010bp+0, 0x1.3c995b0b80385p+0,
     0x1.30d190c8864a5p+0, 0x1.25e227b0b8eap+0, 0x1.1bb4a4a1a343fp+0, 0x1.12358f08ae5bap+0,
     0x1.0953f419900a7p+0, 0x1p+0, 0x1.e608cfd9a47acp-1, 0x1.ca4b31f026aap-1, 0x1.b2036576afce6p-1,
     0x1.9c2d163a1aa2dp-1, 0x1.886e6037841edp-1, 0x1.767dcf5534862p-1},
    {-0x1.efec65b963019p-2, -0x1.b0b6832d4fca4p-2, -0x1.7418b0a1fb77bp-2, -0x1.39de91a6dcf7bp-2,
     -0x1.01d9bf3f2b631p-2, -0x1.97c1d1b3b7afp-3, -0x1.2f9e393af3c9fp-3, -0x1.960cbbf788d5cp-4,
     -0x1.a6f9db6475fcep-5, 0x0p+0, 0x1.338ca9f24f53dp-4, 0x1.476a9543891bap-3,
     0x1.e840b4ac4e4d2p-3, 0x1.40645f0c6651cp-2, 0x1.88e9c2c1b9ff8p-2, 0x1.ce0a44eb17bccp-2},
    {0x1.27616c9496e0bp-2, -0x1.71969a075c67ap-2, 0x1.ec70a6ca7baddp-2, -0x1.7154748bef6c8p-1,
     0x1.71547652ab82bp0},
};

// glibc's __exp2f_data (sysdeps/ieee754/flt-32/e_exp2f_data.c), transcribed and checked as
// above: bits(2^(j/32)) − (j << 47) for j = 0..31, the shift 1.5·2^47 that rounds y·log2 x to
// a multiple of 1/32, and the cubic's coefficients for 2^r − 1, highest power first.
struct PowExp2Table {
    std::uint64_t bits[32];
    double shift;
    double poly[3];
};
inline constexpr PowExp2Table kPowExp2 = {
    {0x3ff0000000000000, 0x3fefd9b0d3158574, 0x3fefb5586cf9890f, 0x3fef9301d0125b51,
     0x3fef72b83c7d517b, 0x3fef54873168b9aa, 0x3fef387a6e756238, 0x3fef1e9df51fdee1,
     0x3fef06fe0a31b715, 0x3feef1a7373aa9cb, 0x3feedea64c123422, 0x3feece086061892d,
     0x3feebfdad5362a27, 0x3feeb42b569d4f82, 0x3feeab07dd485429, 0x3feea47eb03a5585,
     0x3feea09e667f3bcd, 0x3fee9f75e8ec5f74, 0x3feea11473eb0187, 0x3feea589994cce13,
     0x3feeace5422aa0db, 0x3feeb737b0cdc5e5, 0x3feec49182a3f090, 0x3feed503b23e255d,
     0x3feee89f995ad3ad, 0x3feeff76f2fb5e47, 0x3fef199bdd85529c, 0x3fef3720dcef9069,
     0x3fef5818dcfba487, 0x3fef7c97337b9b5f, 0x3fefa4afa2a490da, 0x3fefd0765b6e4540},
    0x1.8p+47,
    {0x1.c6af84b912394p-5, 0x1.ebfce50fac4f3p-3, 0x1.62e42ff0c52d6p-1},
};

// x^y for 8 lanes in double: `z` and `k` (x = 2^k·z) and `index` (the log2 table's entry, in
// 64-bit lanes); in `exact` the lanes whose y·log2 x is in [−149, 126).
inline __m256 powHalf8(__m512d z, __m512d k, __m512i index, __m512d y, __mmask8& exact) {
    const PowLog2Table& lt = kPowLog2;
    const __m512d invc =
        _mm512_permutex2var_pd(_mm512_loadu_pd(lt.invc), index, _mm512_loadu_pd(lt.invc + 8));
    const __m512d logc =
        _mm512_permutex2var_pd(_mm512_loadu_pd(lt.logc), index, _mm512_loadu_pd(lt.logc + 8));
    // log2 x = log2(1 + r) + log2 c + k, the polynomial pipelined as glibc's log2_inline.
    const __m512d r = _mm512_fmadd_pd(z, invc, _mm512_set1_pd(-1.0));
    const __m512d y0 = _mm512_add_pd(logc, k);
    const __m512d r2 = _mm512_mul_pd(r, r);
    const __m512d high = _mm512_fmadd_pd(r, _mm512_set1_pd(lt.poly[0]), _mm512_set1_pd(lt.poly[1]));
    const __m512d middle =
        _mm512_fmadd_pd(r, _mm512_set1_pd(lt.poly[2]), _mm512_set1_pd(lt.poly[3]));
    const __m512d r4 = _mm512_mul_pd(r2, r2);
    __m512d q = _mm512_fmadd_pd(r, _mm512_set1_pd(lt.poly[4]), y0);
    q = _mm512_fmadd_pd(middle, r2, q);
    const __m512d logx = _mm512_fmadd_pd(high, r4, q);
    const __m512d ylogx = _mm512_mul_pd(y, logx);
    exact = _mm512_cmp_pd_mask(ylogx, _mm512_set1_pd(-149.0), _CMP_GE_OQ) &
            _mm512_cmp_pd_mask(ylogx, _mm512_set1_pd(126.0), _CMP_LT_OQ);

    // 2^(y·log2 x) = 2^(j/32)·2^(i) · 2^r' with y·log2 x = (32i + j)/32 + r' (glibc's
    // exp2_inline: the shift's rounding, the table entry plus the integer part in the exponent
    // bits, the cubic; the sign bias is 0 for positive x).
    const PowExp2Table& et = kPowExp2;
    const __m512d shift = _mm512_set1_pd(et.shift);
    const __m512d shifted = _mm512_add_pd(ylogx, shift);
    const __m512i ki = _mm512_castpd_si512(shifted);
    const __m512d rest = _mm512_sub_pd(ylogx, _mm512_sub_pd(shifted, shift));
    const __m512i low =
        _mm512_permutex2var_epi64(_mm512_loadu_si512(et.bits), ki, _mm512_loadu_si512(et.bits + 8));
    const __m512i high16 = _mm512_permutex2var_epi64(_mm512_loadu_si512(et.bits + 16), ki,
                                                     _mm512_loadu_si512(et.bits + 24));
    const __m512i entry =
        _mm512_mask_mov_epi64(low, _mm512_test_epi64_mask(ki, _mm512_set1_epi64(16)), high16);
    const __m512d s = _mm512_castsi512_pd(
        _mm512_add_epi64(entry, _mm512_maskz_slli_epi64(__mmask8(0xFF), ki, 52 - 5)));
    const __m512d cubic =
        _mm512_fmadd_pd(rest, _mm512_set1_pd(et.poly[0]), _mm512_set1_pd(et.poly[1]));
    const __m512d rest2 = _mm512_mul_pd(rest, rest);
    __m512d power = _mm512_fmadd_pd(rest, _mm512_set1_pd(et.poly[2]), _mm512_set1_pd(1.0));
    power = _mm512_fmadd_pd(cubic, rest2, power);
    return _mm512_maskz_cvtpd_ps(__mmask8(0xFF), _mm512_mul_pd(power, s));
}

// x^y in the lanes of `exact` (on return: the lanes of `exact` on entry where the lanes equal
// std::pow(x, y) bit for bit); the other lanes hold unspecified values. y is one float for all
// lanes; where it is zero, infinite or NaN no lane is exact.
inline __m512 powf16(__m512 x, float y, __mmask16& exact) {
    const std::uint32_t iy = std::bit_cast<std::uint32_t>(y);
    if (2 * iy - 1 >= 2u * 0x7f800000u - 1) { // glibc's zeroinfnan(y)
        exact = 0;
        return x;
    }
    // Positive normal x: ix − 0x00800000 < 0x7f000000 unsigned (glibc's first test).
    const __mmask16 all = 0xFFFF;
    const __m512i ix = _mm512_castps_si512(x);
    exact &= _mm512_cmplt_epu32_mask(_mm512_sub_epi32(ix, _mm512_set1_epi32(0x00800000)),
                                     _mm512_set1_epi32(0x7f000000));
    // x = 2^k·z with z's bits in [0x3f330000, 2·0x3f330000), and the table index of z.
    const __m512i tmp = _mm512_sub_epi32(ix, _mm512_set1_epi32(0x3f330000));
    const __m512i index =
        _mm512_and_si512(_mm512_maskz_srli_epi32(all, tmp, 23 - 4), _mm512_set1_epi32(15));
    const __m512i top = _mm512_and_si512(tmp, _mm512_set1_epi32(std::int32_t(0xff800000u)));
    const __m512 z = _mm512_castsi512_ps(_mm512_sub_epi32(ix, top));
    const __m512i k = _mm512_maskz_srai_epi32(all, top, 23);
    const __m512d yd = _mm512_set1_pd(double(y));
    // The two halves of 8 lanes (AVX-512F's extracts only; the zero-masking forms, as in
    // hsr/LaneMath.h, keep g++ 12 from warning about the undefined lanes of the plain ones).
    const __mmask8 eight = 0xFF;
    const __mmask8 four = 0xF;
    const auto halfOf = [four](__m512i v, int upper) {
        return upper ? _mm512_maskz_extracti64x4_epi64(four, v, 1)
                     : _mm512_maskz_extracti64x4_epi64(four, v, 0);
    };
    __mmask8 exactLow = 0, exactHigh = 0;
    __m256 half[2];
    for (int upper = 0; upper < 2; ++upper) {
        const __m512i zBits = _mm512_castps_si512(z);
        half[upper] =
            powHalf8(_mm512_maskz_cvtps_pd(eight, _mm256_castsi256_ps(halfOf(zBits, upper))),
                     _mm512_maskz_cvtepi32_pd(eight, halfOf(k, upper)),
                     _mm512_maskz_cvtepi32_epi64(eight, halfOf(index, upper)), yd,
                     upper ? exactHigh : exactLow);
    }
    exact &= __mmask16(exactLow | (unsigned(exactHigh) << 8));
    return _mm512_castpd_ps(
        _mm512_maskz_insertf64x4(__mmask8(0xFF), _mm512_castpd256_pd512(_mm256_castps_pd(half[0])),
                                 _mm256_castps_pd(half[1]), 1));
}

// std::pow(x, y) bit for bit in the lanes of `lanes`, +0 in the others: powf16 where it
// vouches for its lanes, libm's powf per lane in the rest (none for the inputs of the lighting
// but the rare results below 2^−149 or so).
inline __m512 pow16(__m512 x, float y, __mmask16 lanes) {
    __mmask16 exact = lanes;
    const __m512 vector = powf16(x, y, exact);
    const __m512 power = _mm512_maskz_mov_ps(exact, vector);
    const std::uint32_t rest = lanes & ~exact;
    if (rest == 0) {
        return power;
    }
    alignas(64) float base[16], scalar[16];
    _mm512_store_ps(base, x);
    _mm512_store_ps(scalar, power);
    for (std::uint32_t left = rest; left != 0; left &= left - 1) {
        const int lane = __builtin_ctz(left);
        scalar[lane] = std::pow(base[lane], y);
    }
    return _mm512_load_ps(scalar);
}

} // namespace sightline::lanes

#endif

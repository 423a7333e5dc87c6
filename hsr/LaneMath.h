// The float operations of the per-corner and per-vertex lighting (core/shading/Shading.h, with
// its fused multiply-adds written out: core/math/Fma.h) in 16 AVX-512 lanes, each lane rounding
// as the scalar code does in any build, -O0 included: shared by the corner lanes
// (hsr/CornerLighting.h) and the shared vertices' lanes (hsr/SharedVertexColors.h). Only with
// AVX-512F.
#pragma once

#include "core/math/Math.h"
#include "core/shading/Shading.h"
#include "hsr/LanePow.h"

#include <cmath>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>

namespace sightline::lanes {

// fmaDot: x·x' rounded, then y·y' and z·z' fused in turn.
inline __m512 dot16(const __m512 (&a)[3], const __m512 (&b)[3]) {
    return _mm512_fmadd_ps(a[2], b[2], _mm512_fmadd_ps(a[1], b[1], _mm512_mul_ps(a[0], b[0])));
}

// normalizedOr without its fallback: v·(1/|v|) with |v| = fmaLength(v), and in `valid` the
// lanes where |v| is positive and finite (the others are the caller's).
inline void normalize16(__m512 (&v)[3], __mmask16& valid) {
    const __m512 len = _mm512_maskz_sqrt_ps(__mmask16(0xFFFF), dot16(v, v));
    valid &= _mm512_cmp_ps_mask(len, _mm512_setzero_ps(), _CMP_GT_OQ) &
             _mm512_cmp_ps_mask(len, _mm512_set1_ps(kInfinity), _CMP_LT_OQ);
    const __m512 inverse = _mm512_div_ps(_mm512_set1_ps(1.0f), len);
    for (__m512& c : v) {
        c = _mm512_mul_ps(c, inverse);
    }
}

// −v in the lanes of `mask` by the sign bit, as the scalar negation.
inline __m512 negate16(__m512 v, __mmask16 mask) {
    const __m512i sign = _mm512_set1_epi32(std::int32_t(0x80000000u));
    return _mm512_castsi512_ps(
        _mm512_mask_xor_epi32(_mm512_castps_si512(v), mask, _mm512_castps_si512(v), sign));
}

// Vec3f(Vec3d(p) − e) for the 16 floats at `p`: the difference in double, rounded to float
// once. The two rounded halves are joined in a register: stored as two 32-byte halves and
// reloaded whole, the 64-byte load could not take its data from the two pending stores and
// stalled (11 % of lightLanes' samples on that load: docs/performance.md, "#10: the fused
// tiles' Gouraud shading, part 3").
inline __m512 minusInDouble(const float* p, double e) {
    const __m512d eye = _mm512_set1_pd(e);
    const auto half = [&](int upper) {
        const __m512d d = _mm512_maskz_cvtps_pd(__mmask8(0xFF), _mm256_loadu_ps(p + 8 * upper));
        return _mm512_maskz_cvtpd_ps(__mmask8(0xFF), _mm512_sub_pd(d, eye));
    };
    return _mm512_castpd_ps(
        _mm512_maskz_insertf64x4(__mmask8(0xFF), _mm512_castpd256_pd512(_mm256_castps_pd(half(0))),
                                 _mm256_castps_pd(half(1)), 1));
}

// localTerm's value for one light (#37's diffuse kd·(n·L)·C, #40's specular ks·(R·V)^shininess
// with R = 2(n·L)n − L where R·V > 0) in 16 lanes, for the unit shading normal `normal`,
// cosTheta = normal·toLight, the unit `toLight` and `view`; the specular term only in the lanes
// of `specularMask` (the lanes that keep the light), libm's powf (in lanes: hsr/LanePow.h) only
// above the material's specularZero (+0 below: localTerm's shortcut). Lanes outside the mask hold
// the diffuse term alone.
inline void localTerm16(const ShadingMaterial& m, __m512 cosTheta, const __m512 (&normal)[3],
                        const __m512 (&toLight)[3], const __m512 (&view)[3], __mmask16 specularMask,
                        __m512 (&local)[3]) {
    const __m512 kdCos = _mm512_mul_ps(_mm512_set1_ps(m.kd), cosTheta);
    for (int c = 0; c < 3; ++c) {
        local[c] = _mm512_mul_ps(kdCos, _mm512_set1_ps(m.color[c]));
    }
    if (!(m.ks > 0.0f)) {
        return;
    }
    const __m512 zero = _mm512_setzero_ps();
    const __m512 twoCos = _mm512_mul_ps(_mm512_set1_ps(2.0f), cosTheta);
    __m512 r[3];
    for (int c = 0; c < 3; ++c) {
        r[c] = _mm512_fmsub_ps(twoCos, normal[c], toLight[c]); // localTerm's fmaSub
    }
    const __m512 cosAlpha = dot16(r, view);
    const __mmask16 specular = specularMask & _mm512_cmp_ps_mask(cosAlpha, zero, _CMP_GT_OQ);
    const __mmask16 powered =
        specular & _mm512_cmp_ps_mask(cosAlpha, _mm512_set1_ps(m.specularZero), _CMP_GT_OQ);
    // libm's powf bits, in lanes where hsr/LanePow.h can vouch for them.
    const __m512 power = powered != 0 ? pow16(cosAlpha, m.shininess, powered) : zero;
    // ks·power rounded, then added (localTerm's unfused products).
    const __m512 term = _mm512_mul_ps(_mm512_set1_ps(m.ks), power);
    for (int c = 0; c < 3; ++c) {
        local[c] = _mm512_mask_add_ps(local[c], specular, local[c], term);
    }
}

} // namespace sightline::lanes

#endif

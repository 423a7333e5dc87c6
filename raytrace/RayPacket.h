// A packet of rays (16 or 8, below) in structure-of-arrays form, traced together: SIMD over rays
// (Wald et al., "Interactive Rendering with Coherent Ray Tracing", 2001). The Whitted renderer
// gathers a tile's rays of one generation (primary, shadow, reflected, refracted) into packets of
// neighbours, so the lanes mostly take the same path through the BVH and the same
// objects. Every lane's answer depends on its own ray only, never on its packet mates: the
// image stays the same for any tile size and thread count.
#pragma once

#include "core/math/Ray.h"

// The packet width follows the widest vector unit the build targets: sixteen lanes with
// AVX-512, eight with AVX2 + FMA, and eight lanes answered one by one by the scalar kernels
// elsewhere. SIGHTLINE_PACKET_AVX2=ON (CMake) keeps eight lanes on an AVX-512 machine, for
// comparing the two.
#if defined(__AVX512F__) && !defined(SIGHTLINE_PACKET_AVX2)
#define SIGHTLINE_PACKET_SIMD 512
#include <immintrin.h>
#elif defined(__AVX2__) && defined(__FMA__)
#define SIGHTLINE_PACKET_SIMD 256
#include <immintrin.h>
#endif

#include <cstddef>
#include <cstdint>

namespace sightline {

#if SIGHTLINE_PACKET_SIMD == 512
inline constexpr int kPacketWidth = 16;
#else
inline constexpr int kPacketWidth = 8;
#endif

struct alignas(64) RayPacket {
    static constexpr int kWidth = kPacketWidth;
    static constexpr unsigned kAllLanes = (1u << kWidth) - 1u;
    // Per-lane arrays beside a packet (tMax, results) are aligned like its own.
    static constexpr std::size_t kAlign = 64;

    float ox[kWidth], oy[kWidth], oz[kWidth];
    float dx[kWidth], dy[kWidth], dz[kWidth];
    float tMin[kWidth];

    void set(int lane, const Ray& ray, float tMinLane) {
        ox[lane] = ray.origin.x;
        oy[lane] = ray.origin.y;
        oz[lane] = ray.origin.z;
        dx[lane] = ray.direction.x;
        dy[lane] = ray.direction.y;
        dz[lane] = ray.direction.z;
        tMin[lane] = tMinLane;
    }
    Ray ray(int lane) const {
        return {{ox[lane], oy[lane], oz[lane]}, {dx[lane], dy[lane], dz[lane]}};
    }
    // Unused lanes repeat lane 0, so their arithmetic stays finite (no NaN or denormal
    // slow paths); their results are masked off.
    void padFrom(int count) {
        for (int lane = count; lane < kWidth; ++lane) {
            set(lane, ray(0), tMin[0]);
        }
    }
};

#if SIGHTLINE_PACKET_SIMD == 512

// Short names for the vector operations the packet kernels use: V holds one float per lane, M
// one truth value per lane (a mask register here, a vector of all-ones/zero lanes for AVX2).
namespace simd {

using V = __m512;
using M = __mmask16;

inline V load(const float* p) {
    return _mm512_load_ps(p);
}
inline void store(float* p, V v) {
    _mm512_store_ps(p, v);
}
inline V splat(float x) {
    return _mm512_set1_ps(x);
}
inline V add(V a, V b) {
    return _mm512_add_ps(a, b);
}
inline V sub(V a, V b) {
    return _mm512_sub_ps(a, b);
}
inline V mul(V a, V b) {
    return _mm512_mul_ps(a, b);
}
inline V div(V a, V b) {
    return _mm512_div_ps(a, b);
}
inline V sqrt(V a) {
    return _mm512_maskz_sqrt_ps(__mmask16(0xffff), a);
}
inline V fma(V a, V b, V c) {
    return _mm512_fmadd_ps(a, b, c);
}
// a > b ? a : b and a < b ? a : b: a NaN in `a` keeps `b`, as the scalar kernels' ternaries do
// (and as vmaxps/vminps order their operands).
// (The zero-masking forms: GCC 12's plain _mm512_max_ps/_mm512_min_ps start from an
// "undefined" vector and warn -Wmaybe-uninitialized, GCC bug 105593.)
inline V max(V a, V b) {
    return _mm512_maskz_max_ps(__mmask16(0xffff), a, b);
}
inline V min(V a, V b) {
    return _mm512_maskz_min_ps(__mmask16(0xffff), a, b);
}
inline M lt(V a, V b) {
    return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ);
}
inline M le(V a, V b) {
    return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ);
}
inline M gt(V a, V b) {
    return _mm512_cmp_ps_mask(a, b, _CMP_GT_OQ);
}
inline M ge(V a, V b) {
    return _mm512_cmp_ps_mask(a, b, _CMP_GE_OQ);
}
inline M eq(V a, V b) {
    return _mm512_cmp_ps_mask(a, b, _CMP_EQ_OQ);
}
inline M neq(V a, V b) {
    return _mm512_cmp_ps_mask(a, b, _CMP_NEQ_UQ);
}
inline M andMask(M a, M b) {
    return M(a & b);
}
inline M orMask(M a, M b) {
    return M(a | b);
}
inline M allTrue() {
    return M(0xffff);
}
// mask ? b : a, lane by lane.
inline V select(M mask, V b, V a) {
    return _mm512_mask_blend_ps(mask, a, b);
}
inline M selectMask(M mask, M b, M a) {
    return M((mask & b) | (~mask & a));
}
inline unsigned bits(M mask) {
    return unsigned(mask);
}

} // namespace simd

#elif SIGHTLINE_PACKET_SIMD == 256

namespace simd {

using V = __m256;
using M = __m256;

inline V load(const float* p) {
    return _mm256_load_ps(p);
}
inline void store(float* p, V v) {
    _mm256_store_ps(p, v);
}
inline V splat(float x) {
    return _mm256_set1_ps(x);
}
inline V add(V a, V b) {
    return _mm256_add_ps(a, b);
}
inline V sub(V a, V b) {
    return _mm256_sub_ps(a, b);
}
inline V mul(V a, V b) {
    return _mm256_mul_ps(a, b);
}
inline V div(V a, V b) {
    return _mm256_div_ps(a, b);
}
inline V sqrt(V a) {
    return _mm256_sqrt_ps(a);
}
inline V fma(V a, V b, V c) {
    return _mm256_fmadd_ps(a, b, c);
}
inline V max(V a, V b) {
    return _mm256_max_ps(a, b);
}
inline V min(V a, V b) {
    return _mm256_min_ps(a, b);
}
inline M lt(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_LT_OQ);
}
inline M le(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_LE_OQ);
}
inline M gt(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_GT_OQ);
}
inline M ge(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_GE_OQ);
}
inline M eq(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_EQ_OQ);
}
inline M neq(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_NEQ_UQ);
}
inline M andMask(M a, M b) {
    return _mm256_and_ps(a, b);
}
inline M orMask(M a, M b) {
    return _mm256_or_ps(a, b);
}
inline M allTrue() {
    return _mm256_castsi256_ps(_mm256_set1_epi32(-1));
}
inline V select(M mask, V b, V a) {
    return _mm256_blendv_ps(a, b, mask);
}
inline M selectMask(M mask, M b, M a) {
    return _mm256_blendv_ps(a, b, mask);
}
inline unsigned bits(M mask) {
    return unsigned(_mm256_movemask_ps(mask));
}

} // namespace simd

#endif

#if defined(SIGHTLINE_PACKET_SIMD)
namespace simd {
// a·b + c·d + e·f
inline V dot3(V a, V b, V c, V d, V e, V f) {
    return fma(a, b, fma(c, d, mul(e, f)));
}
// min < t < max
inline M surrounds(V t, V lo, V hi) {
    return andMask(gt(t, lo), lt(t, hi));
}
} // namespace simd
#endif

} // namespace sightline

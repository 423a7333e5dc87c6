// Eight rays in structure-of-arrays form, traced together: SIMD over rays (Wald et al.,
// "Interactive Rendering with Coherent Ray Tracing", 2001). The Whitted renderer gathers a
// tile's rays of one generation (primary, shadow, reflected, refracted) into packets of
// neighbours, so the eight lanes mostly take the same path through the BVH and the same
// objects. Every lane's answer depends on its own ray only, never on its packet mates: the
// image stays the same for any tile size and thread count.
#pragma once

#include "core/Ray.h"

#if defined(__AVX2__) && defined(__FMA__)
#define SIGHTLINE_PACKET_SIMD 1
#include <immintrin.h>
#endif

#include <cstdint>

namespace sightline {

struct alignas(32) RayPacket {
    static constexpr int kWidth = 8;
    static constexpr unsigned kAllLanes = 0xffu;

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

#if defined(SIGHTLINE_PACKET_SIMD)

// Short names for the AVX2 operations the packet kernels use.
namespace simd {

using V = __m256;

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
// a > b ? a : b and a < b ? a : b: a NaN in `a` keeps `b`, as the scalar kernels' ternaries do.
inline V max(V a, V b) {
    return _mm256_max_ps(a, b);
}
inline V min(V a, V b) {
    return _mm256_min_ps(a, b);
}
inline V lt(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_LT_OQ);
}
inline V le(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_LE_OQ);
}
inline V gt(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_GT_OQ);
}
inline V ge(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_GE_OQ);
}
inline V eq(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_EQ_OQ);
}
inline V neq(V a, V b) {
    return _mm256_cmp_ps(a, b, _CMP_NEQ_UQ);
}
inline V andMask(V a, V b) {
    return _mm256_and_ps(a, b);
}
inline V orMask(V a, V b) {
    return _mm256_or_ps(a, b);
}
inline V andNot(V mask, V b) {
    return _mm256_andnot_ps(mask, b);
} // ~mask & b
// mask ? b : a, lane by lane.
inline V select(V mask, V b, V a) {
    return _mm256_blendv_ps(a, b, mask);
}
inline unsigned bits(V mask) {
    return unsigned(_mm256_movemask_ps(mask));
}
// a·b + c·d + e·f
inline V dot3(V a, V b, V c, V d, V e, V f) {
    return _mm256_fmadd_ps(a, b, _mm256_fmadd_ps(c, d, mul(e, f)));
}
// min < t < max
inline V surrounds(V t, V lo, V hi) {
    return andMask(gt(t, lo), lt(t, hi));
}

} // namespace simd

#endif

} // namespace sightline

// The per-shape ray tests, inline so that they compile into the BVH traversal loops.
#pragma once

#include "core/math/Math.h"

#include <algorithm>
#include <utility>

namespace sightline {

// Möller–Trumbore: t and the barycentrics (u, v) of the hit; false on a miss or a parallel ray.
inline bool intersectTriangle(const Vec3f& o, const Vec3f& d, const Vec3f& p0, const Vec3f& e1,
                              const Vec3f& e2, float& t, float& u, float& v) {
    const Vec3f pvec = glm::cross(d, e2);
    const float det = glm::dot(e1, pvec);
    if (det == 0.0f) {
        return false;
    }
    const float invDet = 1.0f / det;
    const Vec3f tvec = o - p0;
    u = glm::dot(tvec, pvec) * invDet;
    if (u < 0.0f || u > 1.0f) {
        return false;
    }
    const Vec3f qvec = glm::cross(tvec, e1);
    v = glm::dot(d, qvec) * invDet;
    if (v < 0.0f || u + v > 1.0f) {
        return false;
    }
    t = glm::dot(e2, qvec) * invDet;
    return true;
}

// Slab test; the (min − o)·(1/d) products are NaN only when o lies on a slab plane of a
// parallel ray, and std::max/min's argument order drops a NaN in favour of the running value.
inline bool intersectSlabs(const Vec3f& o, const Vec3f& d, const Vec3f& lo, const Vec3f& hi,
                           float& tNear, float& tFar) {
    tNear = -kInfinity;
    tFar = kInfinity;
    for (int a = 0; a < 3; ++a) {
        const float inv = 1.0f / d[a];
        float t0 = (lo[a] - o[a]) * inv;
        float t1 = (hi[a] - o[a]) * inv;
        if (t0 > t1) {
            std::swap(t0, t1);
        }
        tNear = t0 > tNear ? t0 : tNear;
        tFar = t1 < tFar ? t1 : tFar;
    }
    return tNear <= tFar;
}

inline bool insideBox(const Vec3f& p, const Vec3f& lo, const Vec3f& hi, float slack) {
    for (int a = 0; a < 3; ++a) {
        const float s = slack * std::max(1.0f, std::max(std::abs(lo[a]), std::abs(hi[a])));
        if (p[a] < lo[a] - s || p[a] > hi[a] + s) {
            return false;
        }
    }
    return true;
}

} // namespace sightline

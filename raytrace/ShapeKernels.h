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

// #23's Cyrus–Beck clip of the ray's line against a convex polyhedron given as planes
// n·p + w ≤ 0 (outward n, planes[k] = (n, w)): a plane the ray runs into (n·d < 0) can only
// raise the entry t, one it leaves through (n·d > 0) only lower the exit t; a parallel ray
// outside a plane misses. The line's part inside is [tEnter, tExit] with the planes that set
// them (−1 for ±infinity); false when that part is empty.
inline bool clipConvex(const Vec3f& o, const Vec3f& d, const Vec4f* planes, unsigned count,
                       float& tEnter, int& enterPlane, float& tExit, int& exitPlane) {
    tEnter = -kInfinity;
    tExit = kInfinity;
    enterPlane = exitPlane = -1;
    for (unsigned k = 0; k < count; ++k) {
        const Vec3f n(planes[k]);
        const float value = glm::dot(n, o) + planes[k].w; // > 0: o is outside this plane
        const float slope = glm::dot(n, d);
        if (slope == 0.0f) {
            if (value > 0.0f) {
                return false;
            }
            continue;
        }
        const float t = -value / slope;
        if (slope < 0.0f) {
            if (t > tEnter) {
                tEnter = t;
                enterPlane = int(k);
            }
        } else if (t < tExit) {
            tExit = t;
            exitPlane = int(k);
        }
    }
    return tEnter <= tExit;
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

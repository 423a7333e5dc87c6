// Brute-force oracles for the #20 bodies, in double precision and without the product's
// intersection code: a polyhedron hit is the nearest point where the ray meets one of its
// planes while satisfying all the others (not #23's entry/exit bookkeeping); a heightfield is
// the triangle grid built here from its samples, by the documented diagonal.
#pragma once

#include "core/scene/Scene.h"
#include "tests/MeshReference.h"

#include <cmath>

namespace sightline::test {

struct PlaneHit {
    double t;
    int plane; // -1 when there is no hit
};

// The nearest t in (0, tMax) at which o + t·d lies on a plane of `planes` (n·p + w ≤ 0 form, any
// normal length) and inside all the others, with a relative slack for the point's rounding.
inline PlaneHit nearestPolyhedronHit(const std::vector<Vec4d>& planes, const Vec3d& o,
                                     const Vec3d& d, double tMax) {
    PlaneHit best{tMax, -1};
    for (std::size_t k = 0; k < planes.size(); ++k) {
        const Vec3d n(planes[k]);
        const double denom = glm::dot(n, d);
        if (denom == 0) {
            continue;
        }
        const double t = -(glm::dot(n, o) + planes[k].w) / denom;
        if (!(t > 0 && t < best.t)) {
            continue;
        }
        const Vec3d p = o + t * d;
        bool inside = true;
        for (std::size_t m = 0; m < planes.size() && inside; ++m) {
            const Vec3d nm(planes[m]);
            const double slack = 1e-9 * glm::length(nm) * (1 + glm::length(p));
            inside = m == k || glm::dot(nm, p) + planes[m].w <= slack;
        }
        if (inside) {
            best = {t, int(k)};
        }
    }
    return best;
}

// The heightfield's grid triangles from its samples: cell (i, j) split along (i, j)–(i+1, j+1).
inline TriangleMesh heightfieldGrid(const Heightfield& h) {
    TriangleMesh m;
    for (int j = 0; j < h.nz; ++j) {
        for (int i = 0; i < h.nx; ++i) {
            m.positions.emplace_back(h.x(i), h.height(i, j), h.z(j));
        }
    }
    for (int j = 0; j + 1 < h.nz; ++j) {
        for (int i = 0; i + 1 < h.nx; ++i) {
            const auto v = std::uint32_t(j * h.nx + i), nx = std::uint32_t(h.nx);
            m.triangles.push_back({v, v + nx, v + nx + 1});
            m.triangles.push_back({v, v + nx + 1, v + 1});
        }
    }
    return m;
}

} // namespace sightline::test

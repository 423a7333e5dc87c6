// The brute-force oracle for meshes: every triangle tested in double precision.
#pragma once

#include "core/geometry/TriangleMesh.h"

namespace sightline::test {

// The nearest t in (0, tMax) at which o + t·d meets a triangle of `mesh` (object space), or
// tMax when none does.
inline double nearestTriangleHit(const TriangleMesh& mesh, const Vec3d& o, const Vec3d& d,
                                 double tMax) {
    for (const auto& tri : mesh.triangles) {
        const Vec3d p0(mesh.positions[tri[0]]);
        const Vec3d e1 = Vec3d(mesh.positions[tri[1]]) - p0;
        const Vec3d e2 = Vec3d(mesh.positions[tri[2]]) - p0;
        const Vec3d pv = glm::cross(d, e2);
        const double det = glm::dot(e1, pv);
        if (det == 0) {
            continue;
        }
        const Vec3d tv = o - p0, qv = glm::cross(tv, e1);
        const double u = glm::dot(tv, pv) / det, v = glm::dot(d, qv) / det;
        const double t = glm::dot(e2, qv) / det;
        if (u >= 0 && v >= 0 && u + v <= 1 && t > 0 && t < tMax) {
            tMax = t;
        }
    }
    return tMax;
}

} // namespace sightline::test

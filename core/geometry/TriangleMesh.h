// An indexed triangle mesh: what OBJ files load into and what tessellation produces for the
// raster methods and the Embree reference.
#pragma once

#include "core/math/Bounds.h"
#include "core/math/Math.h"

#include <array>
#include <cstdint>
#include <vector>

namespace sightline {

struct TriangleMesh {
    std::vector<Vec3f> positions;
    // Per-vertex shading normals, parallel to `positions`; empty means flat (face) normals.
    std::vector<Vec3f> normals;
    std::vector<std::array<std::uint32_t, 3>> triangles;

    std::size_t triangleCount() const { return triangles.size(); }
    Box3d bounds() const {
        Box3d b;
        for (const Vec3f& p : positions) {
            b.expand(Vec3d(p));
        }
        return b;
    }
    // Geometric (face) normal of triangle t, unit length; zero for a degenerate triangle.
    Vec3f faceNormal(std::size_t t) const {
        const auto& tri = triangles[t];
        const Vec3f n = glm::cross(positions[tri[1]] - positions[tri[0]],
                                   positions[tri[2]] - positions[tri[0]]);
        const float len = glm::length(n);
        return len > 0 ? n / len : Vec3f(0);
    }
    // Fills `normals` with area-weighted averages of the adjacent face normals (#38).
    void computeSmoothNormals();
};

} // namespace sightline

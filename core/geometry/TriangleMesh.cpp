#include "core/geometry/TriangleMesh.h"

namespace sightline {

void TriangleMesh::computeSmoothNormals() {
    std::vector<Vec3d> sum(positions.size(), Vec3d(0));
    for (const auto& tri : triangles) {
        // The unnormalised cross product weights each face by twice its area.
        const Vec3d a(positions[tri[0]]), b(positions[tri[1]]), c(positions[tri[2]]);
        const Vec3d n = glm::cross(b - a, c - a);
        for (std::uint32_t v : tri) {
            sum[v] += n;
        }
    }
    normals.resize(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const double len = glm::length(sum[i]);
        normals[i] = len > 0 ? Vec3f(sum[i] / len) : Vec3f(0, 1, 0);
    }
}

} // namespace sightline

// #27: the body matrix of a convex body and its inner-point correction.
#include "hsr/RobertsBody.h"

#include "hsr/ObjectModels.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace sightline {

namespace {

// The object's outward planes (n·p + d ≤ 0 inside) in its own space.
std::vector<Vec4d> objectPlanes(const SceneObject& object) {
    if (const auto* box = std::get_if<BoxShape>(&object.shape)) {
        const Box3d& b = box->box;
        return {{1, 0, 0, -b.max.x}, {-1, 0, 0, b.min.x}, {0, 1, 0, -b.max.y},
                {0, -1, 0, b.min.y}, {0, 0, 1, -b.max.z}, {0, 0, -1, b.min.z}};
    }
    return std::get<PolyhedronShape>(object.shape).solid->planes;
}

} // namespace

bool isRobertsBody(const SceneObject& object) {
    return object.kind() == ShapeKind::Box || object.kind() == ShapeKind::Polyhedron;
}

Vec4d newellPlane(const std::vector<Vec3d>& vertices, const std::vector<std::uint32_t>& loop) {
    // #27's sums, j the next vertex after i around the loop. The notes print b with the
    // factors (x_i − x_j)(z_i + z_j), which is −b; Newell's (z_i − z_j)(x_i + x_j) keeps the
    // normal on the loop's counter-clockwise side for all three axes.
    Vec3d n(0);
    const std::size_t count = loop.size();
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3d& p = vertices[loop[i]];
        const Vec3d& q = vertices[loop[(i + 1) % count]];
        n.x += (p.y - q.y) * (p.z + q.z);
        n.y += (p.z - q.z) * (p.x + q.x);
        n.z += (p.x - q.x) * (p.y + q.y);
    }
    return {n, -glm::dot(n, vertices[loop[0]])};
}

RobertsBody makeRobertsBody(const SceneObject& object, std::uint32_t objectId) {
    // #27: [VT] = [T]⁻¹[V]. In the scene's column-vector form a plane row P maps to P·M⁻¹.
    const Mat4d inverse = object.renderFromObject.inverseMatrix();
    SolidModel solid;
    for (const Vec4d& p : objectPlanes(object)) {
        const Vec4d w = glm::transpose(inverse) * p;
        const double length = glm::length(Vec3d(w));
        solid.planes.push_back({Vec3d(w) / length, w.w / length});
    }
    SolidResult surface = solidToSurface(solid);
    if (!surface.ok) {
        throw std::invalid_argument(surface.error);
    }
    RobertsBody body;
    body.objectId = objectId;
    body.vertices = std::move(surface.value.surface.vertices);
    for (const Vec3d& v : body.vertices) {
        body.bounds.expand(v);
        body.inner += v;
    }
    body.inner /= double(body.vertices.size());
    const Vec4d s = homogeneous(body.inner);
    for (const std::vector<int>& loop : surface.value.surface.faces) {
        std::vector<std::uint32_t> face(loop.begin(), loop.end());
        Vec4d column = newellPlane(body.vertices, face);
        const double length = glm::length(Vec3d(column));
        if (!(length > 0)) {
            continue; // a face of no area carries no plane
        }
        column /= length;
        // #27's correction: the inner point must give a positive component.
        if (glm::dot(s, column) < 0) {
            column = -column;
        }
        body.matrix.push_back(column);
        body.faces.push_back(std::move(face));
    }
    // Edges from the wireframe; the two faces of each from the loops' sides.
    const WireframeModel wire = surfaceToWireframe(surface.value.surface);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> sides; // (edge key, face)
    for (std::uint32_t f = 0; f < body.faces.size(); ++f) {
        const auto& loop = body.faces[f];
        for (std::size_t i = 0; i < loop.size(); ++i) {
            const std::uint32_t u = loop[i], v = loop[(i + 1) % loop.size()];
            sides.emplace_back(std::uint64_t(std::min(u, v)) << 32 | std::max(u, v), f);
        }
    }
    std::sort(sides.begin(), sides.end());
    for (const auto& e : wire.edges) {
        const std::uint64_t key = std::uint64_t(e[0]) << 32 | std::uint64_t(e[1]);
        auto it = std::lower_bound(sides.begin(), sides.end(), std::make_pair(key, 0u));
        if (it == sides.end() || it->first != key) {
            continue; // the side of a face dropped for having no area
        }
        RobertsEdge edge{std::uint32_t(e[0]), std::uint32_t(e[1]), it->second, it->second};
        if (it + 1 != sides.end() && (it + 1)->first == key) {
            edge.face1 = (it + 1)->second;
        }
        body.edges.push_back(edge);
    }
    return body;
}

} // namespace sightline

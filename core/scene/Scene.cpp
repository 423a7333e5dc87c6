#include "core/scene/Scene.h"

namespace sightline {

const char* shapeKindName(ShapeKind kind) {
    switch (kind) {
    case ShapeKind::Plane:
        return "plane";
    case ShapeKind::Sphere:
        return "sphere";
    case ShapeKind::Box:
        return "box";
    case ShapeKind::Quadric:
        return "quadric";
    case ShapeKind::Mesh:
        return "mesh";
    case ShapeKind::Polyhedron:
        return "polyhedron";
    case ShapeKind::Heightfield:
        return "heightfield";
    }
    return "?";
}

double QuadricShape::value(const Vec3d& p) const {
    const auto& q = coefficients;
    return q[0] * p.x * p.x + q[1] * p.y * p.y + q[2] * p.z * p.z + q[3] * p.y * p.z +
           q[4] * p.x * p.z + q[5] * p.x * p.y + q[6] * p.x + q[7] * p.y + q[8] * p.z + q[9];
}

Vec3d QuadricShape::gradient(const Vec3d& p) const {
    const auto& q = coefficients;
    return {2 * q[0] * p.x + q[4] * p.z + q[5] * p.y + q[6],
            2 * q[1] * p.y + q[3] * p.z + q[5] * p.x + q[7],
            2 * q[2] * p.z + q[3] * p.y + q[4] * p.x + q[8]};
}

Box3d SceneObject::objectBounds() const {
    struct Visitor {
        Box3d operator()(const PlaneShape&) const {
            const double inf = std::numeric_limits<double>::infinity();
            return {Vec3d(-inf), Vec3d(inf)};
        }
        Box3d operator()(const SphereShape& s) const {
            return {s.center - Vec3d(s.radius), s.center + Vec3d(s.radius)};
        }
        Box3d operator()(const BoxShape& b) const { return b.box; }
        Box3d operator()(const QuadricShape& q) const { return q.bounds; }
        Box3d operator()(const MeshShape& m) const { return m.mesh ? m.mesh->bounds() : Box3d{}; }
        Box3d operator()(const PolyhedronShape& p) const {
            return p.solid ? p.solid->bounds : Box3d{};
        }
        Box3d operator()(const HeightfieldShape& h) const {
            return h.field ? h.field->bounds : Box3d{};
        }
    };
    return std::visit(Visitor{}, shape);
}

Box3d SceneObject::worldBounds() const {
    if (const auto* s = std::get_if<SphereShape>(&shape)) {
        // The exact box of an affinely transformed sphere: the half-extent along world axis i
        // is r·|row i of the linear part|.
        const Mat3d a(renderFromObject.matrix());
        const Vec3d c = renderFromObject.point(s->center);
        Vec3d half;
        for (int i = 0; i < 3; ++i) {
            half[i] = s->radius * glm::length(Vec3d(a[0][i], a[1][i], a[2][i]));
        }
        return {c - half, c + half};
    }
    const Box3d local = objectBounds();
    return bounded() ? renderFromObject.box(local) : local;
}

BoundingSphere SceneObject::worldSphere() const {
    if (const auto* s = std::get_if<SphereShape>(&shape)) {
        return {renderFromObject.point(s->center), s->radius * renderFromObject.maxStretch()};
    }
    const Box3d b = worldBounds();
    return {b.center(), 0.5 * glm::length(b.extent())};
}

Box3d Scene::boundedExtent() const {
    Box3d extent;
    for (const SceneObject& o : objects) {
        if (o.bounded()) {
            extent.expand(o.worldBounds());
        }
    }
    return extent;
}

} // namespace sightline

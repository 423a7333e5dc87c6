#include "raytrace/SceneGeometry.h"

#include "core/geometry/Tessellation.h"
#include "core/shading/Shading.h"
#include "raytrace/ShapeKernels.h"

#include <algorithm>

namespace sightline {

void MeshAccel::build(const TriangleMesh& mesh) {
    std::vector<BoxF> boxes(mesh.triangles.size());
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        for (std::uint32_t v : mesh.triangles[i]) {
            boxes[i].expand(mesh.positions[v]);
        }
    }
    bvh.build(boxes, 4);
    // Store the triangles in leaf order so a leaf reads contiguous memory.
    triangles.resize(mesh.triangles.size());
    leafOf.resize(mesh.triangles.size());
    for (std::size_t k = 0; k < bvh.order().size(); ++k) {
        const auto& tri = mesh.triangles[bvh.order()[k]];
        const Vec3f p0 = mesh.positions[tri[0]];
        triangles[k] = {p0, mesh.positions[tri[1]] - p0, mesh.positions[tri[2]] - p0,
                        bvh.order()[k]};
        leafOf[bvh.order()[k]] = std::uint32_t(k);
    }
}

void SceneGeometry::build(const Scene& scene) {
    m_objects.clear();
    m_meshAccels.clear();
    m_ownedMeshes.clear();
    m_planes.clear();
    m_objects.reserve(scene.objects.size());
    std::vector<std::pair<const TriangleMesh*, const MeshAccel*>> built;
    for (const SceneObject& so : scene.objects) {
        Object o;
        o.kind = so.kind();
        o.identity = so.renderFromObject.isIdentity();
        const Mat4d inv = so.renderFromObject.inverseMatrix();
        o.objectFromRender.linear = Mat3f(Mat3d(inv));
        o.objectFromRender.offset = Vec3f(Vec3d(inv[3]));
        o.renderFromObject.linear = Mat3f(Mat3d(so.renderFromObject.matrix()));
        o.renderFromObject.offset = Vec3f(Vec3d(so.renderFromObject.matrix()[3]));
        o.normalToRender = Mat3f(glm::transpose(Mat3d(inv)));
        o.transmit = float(scene.materials[std::size_t(so.material)].transmit);
        const Box3d wb = so.worldBounds();
        o.worldBounds = {Vec3f(wb.min), Vec3f(wb.max)};
        if (const auto* p = std::get_if<PlaneShape>(&so.shape)) {
            // Planes are intersected in world space: move the plane, not every ray.
            const Vec3d n = glm::normalize(so.renderFromObject.normal(p->normal));
            const Vec3d onPlane = so.renderFromObject.point(p->normal * p->offset);
            o.a = Vec3f(n);
            o.scalar = float(glm::dot(n, onPlane));
            o.identity = true;
        } else if (const auto* s = std::get_if<SphereShape>(&so.shape)) {
            o.a = Vec3f(s->center);
            o.scalar = float(s->radius * s->radius);
            o.b = Vec3f(float(s->radius));
        } else if (const auto* b = std::get_if<BoxShape>(&so.shape)) {
            o.a = Vec3f(b->box.min);
            o.b = Vec3f(b->box.max);
        } else if (const auto* q = std::get_if<QuadricShape>(&so.shape)) {
            o.a = Vec3f(q->bounds.min);
            o.b = Vec3f(q->bounds.max);
            for (int i = 0; i < 10; ++i) {
                o.q[i] = float(q->coefficients[i]);
            }
        } else if (const auto* poly = std::get_if<PolyhedronShape>(&so.shape)) {
            o.planeFirst = std::uint32_t(m_planes.size());
            o.planeCount = std::uint32_t(poly->solid->planes.size());
            for (const Vec4d& plane : poly->solid->planes) {
                m_planes.emplace_back(plane);
            }
        } else if (const auto* h = std::get_if<HeightfieldShape>(&so.shape)) {
            // Traced as the triangle mesh of its grid (object space), through a mesh BVH; the
            // same triangles, in the same order, as tessellate() gives Embree and the rasters.
            m_ownedMeshes.push_back(std::make_unique<TriangleMesh>(tessellateHeightfield(*h)));
            o.mesh = m_ownedMeshes.back().get();
            m_meshAccels.push_back(std::make_unique<MeshAccel>());
            m_meshAccels.back()->build(*o.mesh);
            o.accel = m_meshAccels.back().get();
        } else if (const auto* m = std::get_if<MeshShape>(&so.shape)) {
            o.mesh = m->mesh.get();
            // Objects that share a mesh share its BVH.
            const auto it = std::find_if(built.begin(), built.end(),
                                         [&](const auto& e) { return e.first == o.mesh; });
            if (it != built.end()) {
                o.accel = it->second;
            } else {
                m_meshAccels.push_back(std::make_unique<MeshAccel>());
                m_meshAccels.back()->build(*o.mesh);
                o.accel = m_meshAccels.back().get();
                built.emplace_back(o.mesh, o.accel);
            }
        }
        m_objects.push_back(o);
    }
}

bool SceneGeometry::intersectMesh(const Object& o, const Ray& r, Interval range, float& t,
                                  std::int32_t& triangle) const {
    const MeshAccel& accel = *o.accel;
    std::int32_t best = -1;
    const bool found = accel.bvh.traverse<false>(r, range, [&](std::uint32_t k, float& tMax) {
        const MeshAccel::Triangle& tri = accel.triangles[k];
        float tt = 0, u = 0, v = 0;
        if (intersectTriangle(r.origin, r.direction, tri.p0, tri.e1, tri.e2, tt, u, v) &&
            tt > range.min && tt < tMax) {
            tMax = tt;
            best = std::int32_t(k);
            return true;
        }
        return false;
    });
    if (found) {
        const MeshAccel::Triangle& tri = accel.triangles[std::size_t(best)];
        float u = 0, v = 0;
        intersectTriangle(r.origin, r.direction, tri.p0, tri.e1, tri.e2, t, u, v);
        triangle = best;
    }
    return found;
}

std::size_t SceneGeometry::polyhedronPlane(const Object& o, const Vec3f& p,
                                           std::int32_t plane) const {
    if (plane >= 0 && std::uint32_t(plane) < o.planeCount) {
        return o.planeFirst + std::size_t(plane);
    }
    // An intersector that does not know the plane (Embree hits the tessellation): the plane p
    // is on is the one with the largest value n·p + w (0 there, negative for the others).
    std::size_t best = o.planeFirst;
    for (std::size_t k = o.planeFirst; k < o.planeFirst + o.planeCount; ++k) {
        const Vec4f& a = m_planes[k];
        const Vec4f& b = m_planes[best];
        if (glm::dot(Vec3f(a), p) + a.w > glm::dot(Vec3f(b), p) + b.w) {
            best = k;
        }
    }
    return best;
}

Vec3f SceneGeometry::refineOnSurface(const Object& o, Vec3f p, std::int32_t triangle) const {
    switch (o.kind) {
    case ShapeKind::Polyhedron: {
        // Onto the plane that was hit: p − (n·p + w) n (unit n).
        const Vec4f& plane = m_planes[polyhedronPlane(o, p, triangle)];
        return p - (glm::dot(Vec3f(plane), p) + plane.w) * Vec3f(plane);
    }
    case ShapeKind::Mesh:
    case ShapeKind::Heightfield: {
        // The barycentric point on the triangle's plane.
        const MeshAccel::Triangle& tri = o.accel->triangles[std::size_t(triangle)];
        const Vec3f n = glm::cross(tri.e1, tri.e2);
        const float n2 = glm::dot(n, n);
        return n2 > 0.0f ? p - (glm::dot(p - tri.p0, n) / n2) * n : p;
    }
    case ShapeKind::Sphere: // placedLane and surfaceLane (SceneGeometryLanes.cpp)
    case ShapeKind::Box:
    case ShapeKind::Quadric:
    case ShapeKind::Plane:
        break;
    }
    return p;
}

void SceneGeometry::objectNormals(const Object& o, const Vec3f& p, std::int32_t triangle,
                                  const Ray& objectRay, Vec3f& shading, Vec3f& geometric) const {
    switch (o.kind) {
    case ShapeKind::Polyhedron:
        shading = geometric = Vec3f(m_planes[polyhedronPlane(o, p, triangle)]);
        return;
    case ShapeKind::Mesh:
    case ShapeKind::Heightfield: {
        const MeshAccel::Triangle& tri = o.accel->triangles[std::size_t(triangle)];
        geometric = glm::cross(tri.e1, tri.e2);
        shading = geometric;
        if (!o.mesh->normals.empty()) {
            float t = 0, u = 0, v = 0;
            intersectTriangle(objectRay.origin, objectRay.direction, tri.p0, tri.e1, tri.e2, t, u,
                              v);
            const auto& idx = o.mesh->triangles[tri.index];
            const auto& n = o.mesh->normals;
            shading = (1.0f - u - v) * n[idx[0]] + u * n[idx[1]] + v * n[idx[2]];
        }
        return;
    }
    case ShapeKind::Sphere: // placedLane and surfaceLane (SceneGeometryLanes.cpp)
    case ShapeKind::Box:
    case ShapeKind::Quadric:
    case ShapeKind::Plane:
        break;
    }
    shading = geometric = o.a;
}

HitRecord SceneGeometry::hitRecord(const Ray& ray, const NearestHit& hit) const {
    const Object& o = m_objects[std::size_t(hit.object)];
    if (takesSurfaceLane(o)) {
        return surfaceRecord(o, ray, hit);
    }
    if (takesPlacedLane(o)) {
        return placedRecord(o, ray, hit);
    }
    HitRecord rec;
    rec.t = hit.t;
    rec.object = std::uint32_t(hit.object);
    Vec3f shading, geometric;
    if (o.kind == ShapeKind::Plane) {
        shading = geometric = o.a;
        // Project o + t·d back onto the plane: its error grows with t, the projection's does not.
        const Vec3f p = ray.at(hit.t);
        rec.position = p - (glm::dot(o.a, p) - o.scalar) * o.a;
    } else {
        const Ray r = toObject(o, ray);
        // Re-project the point onto the analytic surface (pbrt): the error of o + t·d grows
        // with t, the re-projected point's only with its own magnitude, so spawned rays stay
        // outside the surface at any distance from their origin.
        const Vec3f p = refineOnSurface(o, r.at(hit.t), hit.triangle);
        objectNormals(o, p, hit.triangle, r, shading, geometric);
        if (!o.identity) {
            rec.position = o.renderFromObject.point(p);
            shading = o.normalToRender * shading;
            geometric = o.normalToRender * geometric;
        } else {
            rec.position = p;
        }
    }
    // Faced to the ray as core's shading defines it (the N channel of every method).
    const FacedNormals faced =
        (o.kind == ShapeKind::Mesh || o.kind == ShapeKind::Heightfield) && !o.mesh->normals.empty()
            ? faceNormals(geometric, shading, ray.direction)
            : faceNormals(geometric, ray.direction);
    rec.normal = faced.normal;
    rec.geometricNormal = faced.geometricNormal;
    rec.entering = faced.entering;
    return rec;
}

} // namespace sightline

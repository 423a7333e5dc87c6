#include "raytrace/Primitives.h"

#include "raytrace/Quadratic.h"

#include <algorithm>

namespace sightline {

namespace {

// Möller–Trumbore: t and the barycentrics (u, v) of the hit; false on a miss or a parallel ray.
bool intersectTriangle(const Vec3f& o, const Vec3f& d, const Vec3f& p0, const Vec3f& p1,
                       const Vec3f& p2, float& t, float& u, float& v) {
    const Vec3f e1 = p1 - p0, e2 = p2 - p0;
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
bool intersectSlabs(const Vec3f& o, const Vec3f& d, const Vec3f& lo, const Vec3f& hi, float& tNear,
                    float& tFar) {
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

bool insideBox(const Vec3f& p, const Vec3f& lo, const Vec3f& hi, float slack) {
    for (int a = 0; a < 3; ++a) {
        const float s = slack * std::max(1.0f, std::max(std::abs(lo[a]), std::abs(hi[a])));
        if (p[a] < lo[a] - s || p[a] > hi[a] + s) {
            return false;
        }
    }
    return true;
}

} // namespace

void Primitives::build(const Scene& scene) {
    m_objects.clear();
    m_objects.reserve(scene.objects.size());
    for (const SceneObject& so : scene.objects) {
        Object o;
        o.kind = so.kind();
        const Mat4d inv = so.renderFromObject.inverseMatrix();
        o.objectFromRender.linear = Mat3f(Mat3d(inv));
        o.objectFromRender.offset = Vec3f(Vec3d(inv[3]));
        o.normalToRender = Mat3f(glm::transpose(Mat3d(inv)));
        if (const auto* p = std::get_if<PlaneShape>(&so.shape)) {
            // Planes are intersected in world space: move the plane, not every ray.
            const Vec3d n = glm::normalize(so.renderFromObject.normal(p->normal));
            const Vec3d onPlane = so.renderFromObject.point(p->normal * p->offset);
            o.a = Vec3f(n);
            o.scalar = float(glm::dot(n, onPlane));
        } else if (const auto* s = std::get_if<SphereShape>(&so.shape)) {
            o.a = Vec3f(s->center);
            o.scalar = float(s->radius * s->radius);
        } else if (const auto* b = std::get_if<BoxShape>(&so.shape)) {
            o.a = Vec3f(b->box.min);
            o.b = Vec3f(b->box.max);
        } else if (const auto* q = std::get_if<QuadricShape>(&so.shape)) {
            o.a = Vec3f(q->bounds.min);
            o.b = Vec3f(q->bounds.max);
            for (int i = 0; i < 10; ++i) {
                o.q[i] = float(q->coefficients[i]);
            }
        } else if (const auto* m = std::get_if<MeshShape>(&so.shape)) {
            o.mesh = m->mesh.get();
        }
        m_objects.push_back(o);
    }
}

bool Primitives::intersectObject(const Object& o, const Ray& worldRay, Interval range, float& t,
                                 std::int32_t& triangle) const {
    if (o.kind == ShapeKind::Plane) {
        const float denom = glm::dot(o.a, worldRay.direction);
        if (denom == 0.0f) {
            return false;
        }
        t = (o.scalar - glm::dot(o.a, worldRay.origin)) / denom;
        return range.surrounds(t);
    }
    // Affine maps keep the ray parameter, so t found in object space is the world t.
    const Vec3f ro = o.objectFromRender.point(worldRay.origin);
    const Vec3f rd = o.objectFromRender.vector(worldRay.direction);
    switch (o.kind) {
    case ShapeKind::Sphere: {
        const Vec3f oc = ro - o.a;
        float t0, t1;
        if (!solveQuadratic(glm::dot(rd, rd), 2.0f * glm::dot(oc, rd), glm::dot(oc, oc) - o.scalar,
                            t0, t1)) {
            return false;
        }
        t = range.surrounds(t0) ? t0 : t1;
        return range.surrounds(t);
    }
    case ShapeKind::Box: {
        float tNear, tFar;
        if (!intersectSlabs(ro, rd, o.a, o.b, tNear, tFar)) {
            return false;
        }
        t = range.surrounds(tNear) ? tNear : tFar;
        return range.surrounds(t);
    }
    case ShapeKind::Quadric: {
        const float* q = o.q;
        const float a = q[0] * rd.x * rd.x + q[1] * rd.y * rd.y + q[2] * rd.z * rd.z +
                        q[3] * rd.y * rd.z + q[4] * rd.x * rd.z + q[5] * rd.x * rd.y;
        const float b = 2.0f * (q[0] * ro.x * rd.x + q[1] * ro.y * rd.y + q[2] * ro.z * rd.z) +
                        q[3] * (ro.y * rd.z + ro.z * rd.y) + q[4] * (ro.x * rd.z + ro.z * rd.x) +
                        q[5] * (ro.x * rd.y + ro.y * rd.x) + q[6] * rd.x + q[7] * rd.y +
                        q[8] * rd.z;
        const float c = q[0] * ro.x * ro.x + q[1] * ro.y * ro.y + q[2] * ro.z * ro.z +
                        q[3] * ro.y * ro.z + q[4] * ro.x * ro.z + q[5] * ro.x * ro.y + q[6] * ro.x +
                        q[7] * ro.y + q[8] * ro.z + q[9];
        float t0, t1;
        if (!solveQuadratic(a, b, c, t0, t1)) {
            return false;
        }
        // The surface is clipped by its bounds box: the nearer root may be cut away.
        for (float root : {t0, t1}) {
            if (range.surrounds(root) && insideBox(ro + root * rd, o.a, o.b, 1e-6f)) {
                t = root;
                return true;
            }
        }
        return false;
    }
    case ShapeKind::Mesh: {
        const TriangleMesh& mesh = *o.mesh;
        bool found = false;
        float best = range.max;
        for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
            const auto& tri = mesh.triangles[i];
            float tt, u, v;
            if (intersectTriangle(ro, rd, mesh.positions[tri[0]], mesh.positions[tri[1]],
                                  mesh.positions[tri[2]], tt, u, v) &&
                tt > range.min && tt < best) {
                best = tt;
                triangle = std::int32_t(i);
                found = true;
            }
        }
        t = best;
        return found;
    }
    case ShapeKind::Plane:
        break;
    }
    return false;
}

bool Primitives::intersect(const Ray& ray, Interval range, NearestHit& hit) const {
    bool found = false;
    for (std::size_t i = 0; i < m_objects.size(); ++i) {
        float t;
        std::int32_t triangle = -1;
        if (intersectObject(m_objects[i], ray, range, t, triangle)) {
            range.max = t;
            hit = {t, std::int32_t(i), triangle};
            found = true;
        }
    }
    return found;
}

Vec3f Primitives::objectNormal(const Object& o, const Vec3f& p, std::int32_t triangle,
                               const Vec3f& objectOrigin, const Vec3f& objectDir) const {
    switch (o.kind) {
    case ShapeKind::Sphere:
        return p - o.a;
    case ShapeKind::Box: {
        // The face whose slab the point is nearest, relative to the box's half-extent.
        const Vec3f c = 0.5f * (o.a + o.b), h = 0.5f * (o.b - o.a);
        const Vec3f rel = (p - c) / h;
        int axis = 0;
        for (int a = 1; a < 3; ++a) {
            if (std::abs(rel[a]) > std::abs(rel[axis])) {
                axis = a;
            }
        }
        Vec3f n(0.0f);
        n[axis] = rel[axis] < 0 ? -1.0f : 1.0f;
        return n;
    }
    case ShapeKind::Quadric: {
        const float* q = o.q;
        return {2 * q[0] * p.x + q[4] * p.z + q[5] * p.y + q[6],
                2 * q[1] * p.y + q[3] * p.z + q[5] * p.x + q[7],
                2 * q[2] * p.z + q[3] * p.y + q[4] * p.x + q[8]};
    }
    case ShapeKind::Mesh: {
        const TriangleMesh& mesh = *o.mesh;
        const auto& tri = mesh.triangles[std::size_t(triangle)];
        if (mesh.normals.empty()) {
            return glm::cross(mesh.positions[tri[1]] - mesh.positions[tri[0]],
                              mesh.positions[tri[2]] - mesh.positions[tri[0]]);
        }
        float tt, u, v;
        intersectTriangle(objectOrigin, objectDir, mesh.positions[tri[0]], mesh.positions[tri[1]],
                          mesh.positions[tri[2]], tt, u, v);
        return (1.0f - u - v) * mesh.normals[tri[0]] + u * mesh.normals[tri[1]] +
               v * mesh.normals[tri[2]];
    }
    case ShapeKind::Plane:
        break;
    }
    return o.a;
}

HitRecord Primitives::hitRecord(const Ray& ray, const NearestHit& hit) const {
    const Object& o = m_objects[std::size_t(hit.object)];
    HitRecord rec;
    rec.t = hit.t;
    rec.object = std::uint32_t(hit.object);
    rec.position = ray.at(hit.t);
    Vec3f n;
    if (o.kind == ShapeKind::Plane) {
        n = o.a;
    } else {
        const Vec3f ro = o.objectFromRender.point(ray.origin);
        const Vec3f rd = o.objectFromRender.vector(ray.direction);
        n = o.normalToRender * objectNormal(o, ro + hit.t * rd, hit.triangle, ro, rd);
    }
    const float len = glm::length(n);
    // A zero gradient (a cone's apex) has no normal: face the ray instead of producing NaN.
    n = len > 0.0f && std::isfinite(len) ? n / len : -ray.direction;
    rec.normal = glm::dot(n, ray.direction) > 0.0f ? -n : n;
    return rec;
}

} // namespace sightline

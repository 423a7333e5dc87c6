// The scene's objects prepared for ray casting, once per scene: per object the
// object-from-render transform and shape constants in float, and a BVH over each mesh's
// triangles. Both intersection paths (seed and fast) choose *which* object a ray hits; this
// class answers the per-object questions and builds the hit record for the winner.
//
// Intersection is two-step, as in pbrt: the intersectors find only the nearest t, the object
// (and the triangle); `hitRecord` computes point and normals for that one hit.
#pragma once

#include "core/Interval.h"
#include "core/Ray.h"
#include "core/Scene.h"
#include "raytrace/WideBvh.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace sightline {

struct HitRecord {
    float t = kInfinity;
    Vec3f position{0};
    Vec3f normal{0};          // unit shading normal, world space, facing the incoming ray
    Vec3f geometricNormal{0}; // unit, world space, same side as `normal`: for spawn offsets
    std::uint32_t object = 0; // 0-based index into Scene::objects
    bool entering = true;     // the ray arrived from the side the outward normal points to
};

// What an intersector remembers about the nearest hit.
struct NearestHit {
    float t = kInfinity;
    std::int32_t object = -1;
    std::int32_t triangle = -1; // meshes only
};

// A mesh's triangles in BVH leaf order, as (p0, e1 = p1 − p0, e2 = p2 − p0) for Möller–Trumbore.
struct MeshAccel {
    struct Triangle {
        Vec3f p0, e1, e2;
        std::uint32_t index; // into TriangleMesh::triangles
    };
    WideBvh bvh;
    std::vector<Triangle> triangles;

    void build(const TriangleMesh& mesh);
};

class SceneGeometry {
public:
    void build(const Scene& scene);

    std::size_t size() const { return m_objects.size(); }
    ShapeKind kind(std::size_t i) const { return m_objects[i].kind; }
    // Shadow rays pass `transmit` of the light through a transparent object.
    float transmit(std::size_t i) const { return m_objects[i].transmit; }
    const BoxF& worldBounds(std::size_t i) const { return m_objects[i].worldBounds; }

    // The nearest t of object i's surface inside the open interval `range`; for meshes also the
    // triangle. This is the direct test in object space (world space for planes).
    bool intersectObject(std::size_t i, const Ray& ray, Interval range, float& t,
                         std::int32_t& triangle) const;
    HitRecord hitRecord(const Ray& ray, const NearestHit& hit) const;

private:
    struct Affine {
        Mat3f linear{1.0f};
        Vec3f offset{0.0f};
        Vec3f point(const Vec3f& p) const { return linear * p + offset; }
        Vec3f vector(const Vec3f& v) const { return linear * v; }
    };
    struct Object {
        ShapeKind kind = ShapeKind::Sphere;
        bool identity = true; // object space is world space: skip the ray transform
        Affine objectFromRender;
        Affine renderFromObject;
        Mat3f normalToRender{1.0f}; // inverse transpose of renderFromObject's linear part
        // Shape constants in object space (world space for planes).
        Vec3f a{0};       // sphere centre, box/quadric bounds min, plane normal
        Vec3f b{0};       // box/quadric bounds max
        float scalar = 0; // sphere radius², plane offset
        float q[10] = {}; // quadric coefficients
        const TriangleMesh* mesh = nullptr;
        const MeshAccel* accel = nullptr;
        float transmit = 0;
        BoxF worldBounds;
    };

    Ray toObject(const Object& o, const Ray& ray) const {
        return o.identity ? ray
                          : Ray{o.objectFromRender.point(ray.origin),
                                o.objectFromRender.vector(ray.direction)};
    }
    bool intersectMesh(const Object& o, const Ray& objectRay, Interval range, float& t,
                       std::int32_t& triangle) const;
    // The object-space point moved onto the analytic surface.
    Vec3f refineOnSurface(const Object& o, Vec3f p, std::int32_t triangle) const;
    // Unnormalised object-space normals at p: shading (smooth for meshes) and geometric.
    void objectNormals(const Object& o, const Vec3f& p, std::int32_t triangle, const Ray& objectRay,
                       Vec3f& shading, Vec3f& geometric) const;

    std::vector<Object> m_objects;
    std::vector<std::unique_ptr<MeshAccel>> m_meshAccels;
};

} // namespace sightline

// The scene's objects prepared for ray casting: per object, the object-from-render transform
// and shape constants in float, computed once per scene (never per ray).
//
// Intersection is two-step, as in pbrt: `intersect` finds only the nearest t and which object
// (and which triangle) it belongs to; `hitRecord` computes the point and normal for the winner.
#pragma once

#include "core/Interval.h"
#include "core/Ray.h"
#include "core/Scene.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct HitRecord {
    float t = kInfinity;
    Vec3f position{0};
    Vec3f normal{0};          // unit, world space, facing the incoming ray
    std::uint32_t object = 0; // 0-based index into Scene::objects
};

// What `intersect` remembers about the nearest hit.
struct NearestHit {
    float t = kInfinity;
    std::int32_t object = -1;
    std::int32_t triangle = -1; // meshes only
};

class Primitives {
public:
    void build(const Scene& scene);

    // The nearest hit with t inside `range` (open interval); false when there is none.
    bool intersect(const Ray& ray, Interval range, NearestHit& hit) const;
    HitRecord hitRecord(const Ray& ray, const NearestHit& hit) const;

    std::size_t size() const { return m_objects.size(); }

private:
    struct Affine {
        Mat3f linear{1.0f};
        Vec3f offset{0.0f};
        Vec3f point(const Vec3f& p) const { return linear * p + offset; }
        Vec3f vector(const Vec3f& v) const { return linear * v; }
    };
    struct Object {
        ShapeKind kind = ShapeKind::Sphere;
        Affine objectFromRender;
        Mat3f normalToRender{1.0f}; // inverse transpose of renderFromObject's linear part
        // Shape constants in object space (world space for planes).
        Vec3f a{0};       // sphere centre, box/quadric bounds min, plane normal
        Vec3f b{0};       // box/quadric bounds max
        float scalar = 0; // sphere radius², plane offset
        float q[10] = {}; // quadric coefficients
        const TriangleMesh* mesh = nullptr;
    };

    bool intersectObject(const Object& o, const Ray& worldRay, Interval range, float& t,
                         std::int32_t& triangle) const;
    // Unnormalised object-space normal at p (for meshes, of the ray's triangle).
    Vec3f objectNormal(const Object& o, const Vec3f& p, std::int32_t triangle,
                       const Vec3f& objectOrigin, const Vec3f& objectDir) const;

    std::vector<Object> m_objects;
};

} // namespace sightline

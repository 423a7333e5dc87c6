// The scene's objects prepared for ray casting, once per scene: per object the
// object-from-render transform and shape constants in float, and a BVH over each mesh's
// triangles. Both intersection paths (seed and fast) choose *which* object a ray hits; this
// class answers the per-object questions and builds the hit record for the winner.
//
// Intersection is two-step, as in pbrt: the intersectors find only the nearest t, the object
// (and the triangle); `hitRecord` computes point and normals for that one hit.
#pragma once

#include "core/math/Interval.h"
#include "core/math/Ray.h"
#include "core/scene/Scene.h"
#include "raytrace/Quadratic.h"
#include "raytrace/RayPacket.h"
#include "raytrace/ShapeKernels.h"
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

// Hit records of a block of up to kHitLanes hits in SoA (the ray tracer's shading blocks): lane
// i holds what hitRecord gives the block's ray i and its hit, to float rounding.
inline constexpr int kHitLanes = 16;

struct RayLanes {
    alignas(64) float ox[kHitLanes], oy[kHitLanes], oz[kHitLanes];
    alignas(64) float dx[kHitLanes], dy[kHitLanes], dz[kHitLanes];

    void set(int lane, const Ray& ray) {
        ox[lane] = ray.origin.x, oy[lane] = ray.origin.y, oz[lane] = ray.origin.z;
        dx[lane] = ray.direction.x, dy[lane] = ray.direction.y, dz[lane] = ray.direction.z;
    }
    Ray ray(int lane) const {
        return {{ox[lane], oy[lane], oz[lane]}, {dx[lane], dy[lane], dz[lane]}};
    }
};

struct HitRecord;

struct HitLanes {
    alignas(64) float t[kHitLanes];
    alignas(64) float px[kHitLanes], py[kHitLanes], pz[kHitLanes]; // position
    alignas(64) float nx[kHitLanes], ny[kHitLanes], nz[kHitLanes]; // shading normal, faced
    alignas(64) float gx[kHitLanes], gy[kHitLanes], gz[kHitLanes]; // geometric normal, faced
    std::uint32_t object[kHitLanes];
    std::uint32_t entering = 0; // a bit per lane: HitRecord::entering

    inline HitRecord record(int lane) const;
    inline void set(int lane, const HitRecord& rec);
};

// What an intersector remembers about the nearest hit.
struct NearestHit {
    float t = kInfinity;
    std::int32_t object = -1;
    std::int32_t triangle = -1; // meshes and heightfields; for polyhedra the plane, or -1
};

// A mesh's triangles in BVH leaf order, as (p0, e1 = p1 − p0, e2 = p2 − p0) for Möller–Trumbore.
struct MeshAccel {
    struct Triangle {
        Vec3f p0, e1, e2;
        std::uint32_t index; // into TriangleMesh::triangles
    };
    WideBvh bvh;
    std::vector<Triangle> triangles;
    std::vector<std::uint32_t> leafOf; // TriangleMesh triangle index → position in `triangles`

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
    // A plane object's world-space normal · p = offset (unit normal).
    std::pair<Vec3f, float> worldPlane(std::size_t i) const {
        return {m_objects[i].a, m_objects[i].scalar};
    }

    // The nearest t of object i's surface inside the open interval `range`; for meshes and
    // heightfields also the triangle, for polyhedra the plane (entered or left) that was hit. This
    // is the direct test in object space (world space for planes).
    bool intersectObject(std::size_t i, const Ray& ray, Interval range, float& t,
                         std::int32_t& triangle) const;
    // The packet form: of the lanes in `lanes`, those whose ray meets object i's surface inside
    // (packet.tMin[lane], tMax[lane]); their nearest such t goes to tHit[lane] (and the
    // triangle, for meshes, to triangle[lane]); other lanes' entries are left unspecified.
    // Each lane gets what intersectObject gives its ray, to float rounding.
    unsigned intersectPacket(std::size_t i, const RayPacket& packet, unsigned lanes,
                             const float* tMax, float* tHit, std::int32_t* triangle) const;
    HitRecord hitRecord(const Ray& ray, const NearestHit& hit) const;
    // hitRecord for lanes [0, lanes) of a block (lanes ≤ kHitLanes): lane i's ray and hits[i].
    // Spheres, planes, boxes and clipped quadrics (placed or not), every hit of the shipped
    // whitted-class scenes, are computed for all lanes at once in vector code, polyhedra,
    // meshes and heightfields lane by lane by hitRecord; every lane from its own inputs only,
    // equal to hitRecord's answer bit for bit (the same lane functions).
    void hitRecordLanes(const RayLanes& rays, const NearestHit* hits, int lanes,
                        HitLanes& out) const;
    // NearestHit::triangle for a mesh object's triangle given by its index in the TriangleMesh
    // (what another intersector, such as Embree, reports).
    std::int32_t meshHitIndex(std::size_t object, std::uint32_t meshTriangle) const {
        return std::int32_t(m_objects[object].accel->leafOf[meshTriangle]);
    }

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
        Vec3f a{0};                         // sphere centre, box/quadric bounds min, plane normal
        Vec3f b{0};                         // box/quadric bounds max
        float scalar = 0;                   // sphere radius², plane offset
        float q[10] = {};                   // quadric coefficients
        const TriangleMesh* mesh = nullptr; // meshes, and heightfields' grid triangles
        const MeshAccel* accel = nullptr;
        std::uint32_t planeFirst = 0, planeCount = 0; // polyhedra: their range of m_planes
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
    // intersectPacket's scalar form: intersectObject for each lane in turn.
    unsigned intersectLaneByLane(std::size_t i, const RayPacket& packet, unsigned lanes,
                                 const float* tMax, float* tHit, std::int32_t* triangle) const;
    // The index into m_planes of a polyhedron's plane that was hit: `plane` when the intersector
    // recorded it (NearestHit::triangle), else the plane nearest p.
    std::size_t polyhedronPlane(const Object& o, const Vec3f& p, std::int32_t plane) const;
    // Untransformed spheres and planes: their records come from one lane-wise function, the
    // same in hitRecord and hitRecordLanes (SceneGeometryLanes.cpp).
    static bool takesSurfaceLane(const Object& o) {
        return o.kind == ShapeKind::Plane || (o.kind == ShapeKind::Sphere && o.identity);
    }
    HitRecord surfaceRecord(const Object& o, const Ray& ray, const NearestHit& hit) const;
    // Transformed spheres, boxes and clipped quadrics: likewise one lane-wise function of the
    // object's affine maps and constants (SceneGeometryLanes.cpp).
    static bool takesPlacedLane(const Object& o) {
        return o.kind == ShapeKind::Box || o.kind == ShapeKind::Quadric ||
               (o.kind == ShapeKind::Sphere && !o.identity);
    }
    HitRecord placedRecord(const Object& o, const Ray& ray, const NearestHit& hit) const;
    template <typename Inputs>
    static void setPlacedLane(const Object& o, int lane, Inputs& in);
    // The object-space point moved onto the analytic surface.
    Vec3f refineOnSurface(const Object& o, Vec3f p, std::int32_t triangle) const;
    // Unnormalised object-space normals at p: shading (smooth for meshes) and geometric.
    void objectNormals(const Object& o, const Vec3f& p, std::int32_t triangle, const Ray& objectRay,
                       Vec3f& shading, Vec3f& geometric) const;

    std::vector<Object> m_objects;
    std::vector<std::unique_ptr<MeshAccel>> m_meshAccels;
    std::vector<std::unique_ptr<TriangleMesh>> m_ownedMeshes; // heightfields' tessellations
    std::vector<Vec4f> m_planes;                              // polyhedra, object space
};

inline HitRecord HitLanes::record(int lane) const {
    HitRecord rec;
    rec.t = t[lane];
    rec.position = {px[lane], py[lane], pz[lane]};
    rec.normal = {nx[lane], ny[lane], nz[lane]};
    rec.geometricNormal = {gx[lane], gy[lane], gz[lane]};
    rec.object = object[lane];
    rec.entering = (entering >> lane & 1u) != 0;
    return rec;
}

inline void HitLanes::set(int lane, const HitRecord& rec) {
    t[lane] = rec.t;
    px[lane] = rec.position.x, py[lane] = rec.position.y, pz[lane] = rec.position.z;
    nx[lane] = rec.normal.x, ny[lane] = rec.normal.y, nz[lane] = rec.normal.z;
    gx[lane] = rec.geometricNormal.x, gy[lane] = rec.geometricNormal.y;
    gz[lane] = rec.geometricNormal.z;
    object[lane] = rec.object;
    entering = (entering & ~(1u << lane)) | (rec.entering ? 1u << lane : 0u);
}

// Inline: the traversal loops of both paths call it for every candidate.
inline bool SceneGeometry::intersectObject(std::size_t index, const Ray& worldRay, Interval range,
                                           float& t, std::int32_t& triangle) const {
    const Object& o = m_objects[index];
    if (o.kind == ShapeKind::Plane) {
        const float denom = glm::dot(o.a, worldRay.direction);
        if (denom == 0.0f) {
            return false;
        }
        t = (o.scalar - glm::dot(o.a, worldRay.origin)) / denom;
        return range.surrounds(t);
    }
    // Affine maps keep the ray parameter, so t found in object space is the world t.
    const Ray r = toObject(o, worldRay);
    const Vec3f& ro = r.origin;
    const Vec3f& rd = r.direction;
    switch (o.kind) {
    case ShapeKind::Sphere: {
        // |o + t d − c|² = r²; b is halved (b' = oc·d) to save the factors of 2 and 4.
        const Vec3f oc = ro - o.a;
        const float a = glm::dot(rd, rd);
        const float bh = glm::dot(oc, rd);
        const float c = glm::dot(oc, oc) - o.scalar;
        // Outside the sphere (c > 0) and heading away (b' > 0): both roots are negative.
        if (c > 0.0f && bh > 0.0f && range.min >= 0.0f) {
            return false;
        }
        // Distance² from the centre to the ray's line, computed without cancellation
        // (|oc − (oc·d̂) d̂|², Ray Tracing Gems ch. 7) so grazing rays keep their precision.
        const Vec3f perp = oc - (bh / a) * rd;
        const float disc = a * (o.scalar - glm::dot(perp, perp));
        if (disc < 0.0f) {
            return false;
        }
        const float root = std::sqrt(disc);
        const float q = bh < 0.0f ? -bh + root : -bh - root;
        float t0 = q / a, t1 = q != 0.0f ? c / q : t0;
        if (t0 > t1) {
            std::swap(t0, t1);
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
    case ShapeKind::Polyhedron: {
        // #23 on the ray: entering from outside hits at tEnter, from inside at tExit.
        float tEnter, tExit;
        int enterPlane, exitPlane;
        if (!clipConvex(ro, rd, m_planes.data() + o.planeFirst, o.planeCount, tEnter, enterPlane,
                        tExit, exitPlane)) {
            return false;
        }
        const bool front = range.surrounds(tEnter);
        t = front ? tEnter : tExit;
        triangle = front ? enterPlane : exitPlane;
        return range.surrounds(t);
    }
    case ShapeKind::Mesh:
    case ShapeKind::Heightfield:
        return intersectMesh(o, r, range, t, triangle);
    case ShapeKind::Plane:
        break;
    }
    return false;
}

} // namespace sightline

// The fast path: the bounded objects in an 8-wide SAH BVH (meshes with a BVH of their own
// inside), the unbounded planes tested beside it; shadow rays end at the first opaque blocker.
#pragma once

#include "raytrace/Intersector.h"

#include <vector>

namespace sightline {

class FastIntersector final : public Intersector {
public:
    const char* name() const override { return "fast"; }
    void build(const Scene& scene, const SceneGeometry& geometry) override;
    bool intersect(const Ray& ray, Interval range, NearestHit& hit) const override;
    float visibility(const Ray& ray, Interval range) const override;

    // Packet forms (SIMD over rays) of the two queries for the lanes in `lanes`, each ray in
    // (packet.tMin, tMax) of its lane: the nearest hits (tMax lowered to each hit's t), and
    // the light passed along shadow rays.
    void intersectPacket(const RayPacket& packet, unsigned lanes, float* tMax,
                         NearestHit* hits) const;
    void visibilityPacket(const RayPacket& packet, unsigned lanes, const float* tMax,
                          float* passed) const;

private:
    const SceneGeometry* m_geometry = nullptr;
    WideBvh m_bounded;                    // every object but the planes
    std::vector<std::uint32_t> m_objects; // object index, in BVH leaf order
    // Unbounded objects, tested before the BVH: normal · p = offset in world space.
    struct Plane {
        Vec3f normal;
        float offset;
        std::uint32_t object;
        float transmit;
    };
    std::vector<Plane> m_planes;
};

} // namespace sightline

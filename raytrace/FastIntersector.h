// The fast path: the bounded objects in an SAH BVH (meshes with a BVH of their own inside),
// the unbounded planes tested beside it, shadow rays ending at the first opaque blocker.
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

private:
    const SceneGeometry* m_geometry = nullptr;
    WideBvh m_opaque;      // bounded objects with transmit = 0
    WideBvh m_transparent; // bounded objects with transmit > 0
    std::vector<std::uint32_t> m_opaqueObjects, m_transparentObjects; // BVH primitive → object
    std::vector<std::uint32_t> m_planes;                              // unbounded objects
};

} // namespace sightline

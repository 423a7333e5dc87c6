// What the Whitted renderer asks of an intersection path (Embree's split): `intersect` for the
// nearest hit, `visibility` for shadow rays. Paths differ only in how they choose the hit;
// the hit record always comes from SceneGeometry, so shading is identical across paths.
#pragma once

#include "raytrace/SceneGeometry.h"

namespace sightline {

class Intersector {
public:
    virtual ~Intersector() = default;
    virtual const char* name() const = 0;
    // Per-scene set-up; `geometry` is already built from `scene`, and both outlive the
    // intersector.
    virtual void build(const Scene& scene, const SceneGeometry& geometry) = 0;
    // The nearest hit with t in the open interval `range`.
    virtual bool intersect(const Ray& ray, Interval range, NearestHit& hit) const = 0;
    // The fraction of light that passes along the ray within `range`: 0 when an opaque object
    // blocks it, otherwise the product of `transmit` over the transparent objects it crosses
    // (each object once).
    virtual float visibility(const Ray& ray, Interval range) const = 0;
    // How far off object i's analytic surface this path's own geometry may lie (a chord
    // error): spawned rays must start farther out than this, or they re-hit the intersector's
    // surface. 0 for paths that intersect the analytic shapes.
    virtual float surfaceTolerance(std::size_t /*object*/) const { return 0.0f; }
};

} // namespace sightline

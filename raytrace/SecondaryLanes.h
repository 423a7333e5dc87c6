// The directions and origins of a hit's secondary rays (#36's mirror ray, #42's refracted ray),
// for a block of hits in SoA and for one hit, from one lane-wise function: the reflected
// direction d − 2(d·n)n, Snell's refracted direction (core/shading/Optics.h's refract: the same
// operations in the same order, and its conditions as a flag), and the spawn origins on both
// sides of the surface (spawnOrigin). SecondaryLanes.cpp is compiled without floating-point
// contraction, so the block's loop (vector code) and the one-hit form round alike: the ray
// tracer's block shading and its hit-by-hit shading spawn the same rays bit for bit.
#pragma once

#include "core/math/Math.h"
#include "raytrace/SceneGeometry.h"

#include <cstdint>

namespace sightline {

// One hit's secondary rays, before the weights decide which are traced.
struct SecondaryRay {
    Vec3f reflected{0};    // unit mirror direction
    Vec3f refracted{0};    // unit, valid where `refracts`
    Vec3f outer{0};        // origin on the side the geometric normal points to (reflection)
    Vec3f inner{0};        // origin on the other side (refraction)
    bool refracts = false; // false on total internal reflection or a degenerate direction
};

// A block's secondary rays, lane by lane.
struct SecondaryLanes {
    alignas(64) float rx[kHitLanes], ry[kHitLanes], rz[kHitLanes];
    alignas(64) float tx[kHitLanes], ty[kHitLanes], tz[kHitLanes];
    alignas(64) float ox[kHitLanes], oy[kHitLanes], oz[kHitLanes];
    alignas(64) float ix[kHitLanes], iy[kHitLanes], iz[kHitLanes];
    alignas(64) std::int32_t refracts[kHitLanes];

    SecondaryRay ray(int lane) const {
        return {{rx[lane], ry[lane], rz[lane]},
                {tx[lane], ty[lane], tz[lane]},
                {ox[lane], oy[lane], oz[lane]},
                {ix[lane], iy[lane], iz[lane]},
                refracts[lane] != 0};
    }
};

// Every lane of a block (rays[i] and hits' lane i; `margin` the intersector's surface tolerance
// and `ior` the material's index of refraction per lane, entered from outside where the hit's
// `entering` bit is set): lanes past the block's length are computed from whatever they hold
// and ignored.
void secondaryLanes(const RayLanes& rays, const HitLanes& hits, const float* margin,
                    const float* ior, float sceneScale, SecondaryLanes& out);

// The same for one hit (its ray direction d and record).
SecondaryRay secondaryRay(const Vec3f& d, const HitRecord& hit, float margin, float ior,
                          float sceneScale);

} // namespace sightline

// Where secondary rays start: the hit point pushed off the surface along the geometric normal
// by a distance proportional to the point's own float spacing (Wächter and Binder, "A Fast and
// Robust Method for Avoiding Self-Intersection", Ray Tracing Gems, ch. 6). Because the step is
// counted in ulps of each coordinate, it is the same relative margin at scene scale 1e-3 and at
// 1e4; near the origin, where ulps vanish, a small absolute step takes over. That absolute step
// and the region it applies to are proportional to `sceneScale` (the renderer passes the
// scene's size relative to a unit scene, at most 1), so a scene shrunk to 1e-3 does not get a
// step that is large next to its objects. This replaces a fixed epsilon, which is either acne
// at large scales or light leaks at small ones.
#pragma once

#include "core/math/Math.h"

#include <bit>
#include <cmath>
#include <cstdint>

namespace sightline {

// One coordinate of offsetRayOrigin. The one product that meets a sum is an explicit fused
// multiply-add, so this rounds the same in scalar code and in a vectorised loop over a block of
// hits (the ray tracer's shading blocks), whatever the compiler contracts elsewhere.
inline float offsetCoordinate(float p, float n, float sceneScale) {
    const float kOrigin = sceneScale / 32.0f;
    const float kFloatScale = sceneScale / 65536.0f;
    constexpr float kIntScale = 256.0f;
    const std::int32_t step = std::int32_t(kIntScale * n);
    const std::int32_t bits = std::bit_cast<std::int32_t>(p);
    const float moved = std::bit_cast<float>(bits + (p < 0.0f ? -step : step));
    return std::abs(p) < kOrigin ? std::fma(kFloatScale, n, p) : moved;
}

inline Vec3f offsetRayOrigin(const Vec3f& p, const Vec3f& n, float sceneScale = 1.0f) {
    return {offsetCoordinate(p.x, n.x, sceneScale), offsetCoordinate(p.y, n.y, sceneScale),
            offsetCoordinate(p.z, n.z, sceneScale)};
}

// The origin of a ray spawned at hit point p with unit normal n (on the side the ray leaves
// by): first `margin` along n (an intersector's surface tolerance), then offsetRayOrigin.
inline Vec3f spawnOrigin(const Vec3f& p, const Vec3f& n, float margin, float sceneScale) {
    const Vec3f q(std::fma(margin, n.x, p.x), std::fma(margin, n.y, p.y),
                  std::fma(margin, n.z, p.z));
    return offsetRayOrigin(q, n, sceneScale);
}

} // namespace sightline

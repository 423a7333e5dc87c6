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
#include <cstdint>

namespace sightline {

inline Vec3f offsetRayOrigin(const Vec3f& p, const Vec3f& n, float sceneScale = 1.0f) {
    const float kOrigin = sceneScale / 32.0f;
    const float kFloatScale = sceneScale / 65536.0f;
    constexpr float kIntScale = 256.0f;
    Vec3f out;
    for (int a = 0; a < 3; ++a) {
        const std::int32_t step = std::int32_t(kIntScale * n[a]);
        const std::int32_t bits = std::bit_cast<std::int32_t>(p[a]);
        const float moved = std::bit_cast<float>(bits + (p[a] < 0.0f ? -step : step));
        out[a] = std::abs(p[a]) < kOrigin ? p[a] + kFloatScale * n[a] : moved;
    }
    return out;
}

} // namespace sightline

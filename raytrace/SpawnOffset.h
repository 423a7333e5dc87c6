// Where secondary rays start: the hit point pushed off the surface along the geometric normal
// by a distance proportional to the point's own float spacing (Wächter and Binder, "A Fast and
// Robust Method for Avoiding Self-Intersection", Ray Tracing Gems, ch. 6). Because the step is
// counted in ulps of each coordinate, it is the same relative margin at scene scale 1e-3 and at
// 1e4; near the origin, where ulps vanish, a small absolute step takes over. This replaces a
// fixed epsilon, which is either acne at large scales or light leaks at small ones.
#pragma once

#include "core/Math.h"

#include <bit>
#include <cstdint>

namespace sightline {

inline Vec3f offsetRayOrigin(const Vec3f& p, const Vec3f& n) {
    constexpr float kOrigin = 1.0f / 32.0f;
    constexpr float kFloatScale = 1.0f / 65536.0f;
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

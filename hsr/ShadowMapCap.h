// The cap on the memory of the #41 shadow maps (hsr/ShadowMap.h): the cube maps of all point
// lights together hold at most kMaxShadowTexels floats (256 MiB), so memory does not grow without
// bound with the light count. Where lights × 6 × resolution² would pass that, every light's faces
// get the largest resolution r with lights × 6 × r² <= kMaxShadowTexels (at least 1) instead: a
// function of the requested resolution and the light count alone, so the image is that of asking
// for r, the same for any thread count or tile size. At one texel a face (beyond 11 million
// lights) the maps, 6 floats a light, stay smaller than the scene's own list of lights.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace sightline {

// 64 Mi floats: 256 MiB.
constexpr std::uint64_t kMaxShadowTexels = std::uint64_t(64) << 20;

// The resolution the maps of `lights` lights get when `requested` is asked for: `requested`
// (at least 1), or less where the maps would pass kMaxShadowTexels.
constexpr int cappedShadowResolution(int requested, std::size_t lights) {
    const std::uint64_t r = std::uint64_t(std::max(1, requested));
    if (lights == 0) {
        return int(r);
    }
    const std::uint64_t perFace = kMaxShadowTexels / (6 * std::uint64_t(lights));
    if (r * r <= perFace) {
        return int(r);
    }
    // Integer square root by bisection (no rounding of a double can let r² pass perFace):
    // lo fits (or is 1), hi does not.
    std::uint64_t lo = 1, hi = r;
    while (hi - lo > 1) {
        const std::uint64_t mid = lo + (hi - lo) / 2;
        if (mid * mid <= perFace) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return int(lo);
}

} // namespace sightline

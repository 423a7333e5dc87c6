// Random directions and random rays: for validation ray sets, tests and benchmarks.
#pragma once

#include "core/math/Bounds.h"
#include "core/math/Math.h"
#include "core/math/Ray.h"

#include <random>

namespace sightline {

template <typename Rng>
Vec3d randomUnitVector(Rng& rng) {
    std::normal_distribution<double> n;
    for (;;) {
        const Vec3d v(n(rng), n(rng), n(rng));
        const double len = glm::length(v);
        if (len > 1e-9) {
            return v / len;
        }
    }
}

// A ray aimed at a uniformly random point of `box`, starting from a random direction at twice
// the box's diagonal: every such ray crosses the box, from outside.
template <typename Rng>
RayD randomRayThrough(const Box3d& box, Rng& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    const Vec3d target = box.min + box.extent() * Vec3d(u(rng), u(rng), u(rng));
    const Vec3d origin = target + randomUnitVector(rng) * (2.0 * glm::length(box.extent()) + 1e-6);
    return {origin, glm::normalize(target - origin)};
}

} // namespace sightline

// Uniformly distributed unit vectors (a normalised Gaussian triple): for validation ray sets,
// tests and benchmarks that need random directions.
#pragma once

#include "core/Math.h"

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

} // namespace sightline

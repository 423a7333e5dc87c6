// Mirror reflection and Snell refraction of unit directions (#40, #42).
#pragma once

#include "core/math/Math.h"

#include <algorithm>
#include <cmath>

namespace sightline {

// Mirror direction of the incoming direction d about n: with L = −d this is #40's
// R = 2(n·L)n − L.
inline Vec3f reflect(const Vec3f& d, const Vec3f& n) {
    return d - 2.0f * glm::dot(d, n) * n;
}

// Snell's law for a unit direction d arriving against the unit normal n (n·d < 0), with
// eta = n_from / n_to. Returns false on total internal reflection (sin θt ≥ 1).
inline bool refract(const Vec3f& d, const Vec3f& n, float eta, Vec3f& out) {
    const float cosIn = -glm::dot(d, n);
    const float sin2Out = eta * eta * std::max(0.0f, 1.0f - cosIn * cosIn);
    // NaN (an eta past float range times 0 at normal incidence) counts as no refraction.
    if (!(sin2Out < 1.0f)) {
        return false;
    }
    const float cosOut = std::sqrt(1.0f - sin2Out);
    const Vec3f dir = eta * d + (eta * cosIn - cosOut) * n;
    // With an extreme eta the two terms cancel to zero length, and a normalised zero is NaN:
    // no ray with a NaN component is ever traced.
    const float length2 = glm::dot(dir, dir);
    if (!(length2 > 0.0f) || !std::isfinite(length2)) {
        return false;
    }
    out = dir * (1.0f / std::sqrt(length2));
    return true;
}

} // namespace sightline

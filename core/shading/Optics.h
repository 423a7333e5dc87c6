// Mirror reflection and Snell refraction of unit directions (#40, #42).
#pragma once

#include "core/math/Math.h"

#include <algorithm>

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
    if (sin2Out >= 1.0f) {
        return false;
    }
    const float cosOut = std::sqrt(1.0f - sin2Out);
    out = glm::normalize(eta * d + (eta * cosIn - cosOut) * n);
    return true;
}

} // namespace sightline

// Vector and matrix types: thin aliases over GLM so every folder speaks the same types.
// Scene descriptions and set-up work are in double; per-ray hot loops use float.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>

namespace sightline {

using Vec2f = glm::vec2;
using Vec3f = glm::vec3;
using Vec4f = glm::vec4;
using Vec2d = glm::dvec2;
using Vec3d = glm::dvec3;
using Vec4d = glm::dvec4;
using Mat3d = glm::dmat3;
using Mat4d = glm::dmat4;
using Mat3f = glm::mat3;
using Mat4f = glm::mat4;

constexpr double kPi = 3.14159265358979323846;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

inline double radians(double deg) {
    return deg * (kPi / 180.0);
}

// Whether every component is a finite number (no NaN, no infinity).
template <int N, typename T, glm::qualifier Q>
bool isFinite(const glm::vec<N, T, Q>& v) {
    for (int i = 0; i < N; ++i) {
        if (!std::isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

} // namespace sightline

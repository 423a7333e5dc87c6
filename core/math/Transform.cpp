#include "core/math/Transform.h"

#include <algorithm>

namespace sightline {

Transform Transform::translate(const Vec3d& delta) {
    return {glm::translate(Mat4d(1.0), delta), glm::translate(Mat4d(1.0), -delta)};
}

Transform Transform::scale(const Vec3d& factors) {
    return {glm::scale(Mat4d(1.0), factors), glm::scale(Mat4d(1.0), 1.0 / factors)};
}

Transform Transform::rotate(const Vec3d& axis, double degrees) {
    const Mat4d m = glm::rotate(Mat4d(1.0), radians(degrees), glm::normalize(axis));
    // A rotation's inverse is its transpose: exact, no matrix inversion.
    return {m, glm::transpose(m)};
}

Transform Transform::rotateAbout(const Vec3d& point, const Vec3d& axis, double degrees) {
    return translate(-point).then(rotate(axis, degrees)).then(translate(point));
}

Transform Transform::scaleAbout(const Vec3d& point, const Vec3d& factors) {
    return translate(-point).then(scale(factors)).then(translate(point));
}

Box3d Transform::box(const Box3d& b) const {
    Box3d out;
    for (int i = 0; i < 8; ++i) {
        out.expand(point(b.corner(i)));
    }
    return out;
}

double Transform::maxStretch() const {
    // The spectral norm: the square root of the largest eigenvalue of AᵀA, found with the
    // closed-form eigenvalues of a symmetric 3×3 matrix (trigonometric solution of the cubic).
    const Mat3d a(m_matrix);
    const Mat3d m = glm::transpose(a) * a;
    const double p1 = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
    const double q = (m[0][0] + m[1][1] + m[2][2]) / 3.0;
    if (p1 <= 1e-30 * q * q) {
        return std::sqrt(std::max({m[0][0], m[1][1], m[2][2]}));
    }
    const double p2 = (m[0][0] - q) * (m[0][0] - q) + (m[1][1] - q) * (m[1][1] - q) +
                      (m[2][2] - q) * (m[2][2] - q) + 2.0 * p1;
    const double p = std::sqrt(p2 / 6.0);
    const Mat3d b = (1.0 / p) * (m - q * Mat3d(1.0));
    const double r = std::clamp(glm::determinant(b) / 2.0, -1.0, 1.0);
    const double phi = std::acos(r) / 3.0;
    const double largest = q + 2.0 * p * std::cos(phi);
    return std::sqrt(std::max(largest, 0.0));
}

} // namespace sightline

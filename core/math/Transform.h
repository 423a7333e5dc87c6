// Affine transforms with their inverse kept alongside (pbrt style), so normals and object-space
// queries never invert a matrix per ray. Names follow pbrt: `renderFromObject` maps object
// space into world (render) space; `inverse()` gives `objectFromRender`.
#pragma once

#include "core/math/Bounds.h"
#include "core/math/Math.h"

namespace sightline {

class Transform {
public:
    Transform() = default;
    Transform(const Mat4d& matrix, const Mat4d& inverse) : m_matrix(matrix), m_inverse(inverse) {}

    static Transform translate(const Vec3d& delta);
    static Transform scale(const Vec3d& factors);
    // Right-handed rotation by `degrees` about `axis` (any non-zero length).
    static Transform rotate(const Vec3d& axis, double degrees);
    // Rotation about an axis through `point` (#21): translate, rotate, translate back.
    static Transform rotateAbout(const Vec3d& point, const Vec3d& axis, double degrees);
    // Scaling about a fixed point (#21).
    static Transform scaleAbout(const Vec3d& point, const Vec3d& factors);

    const Mat4d& matrix() const { return m_matrix; }
    const Mat4d& inverseMatrix() const { return m_inverse; }
    Transform inverse() const { return {m_inverse, m_matrix}; }

    // `a * b` applies b first, then a.
    Transform operator*(const Transform& other) const {
        return {m_matrix * other.m_matrix, other.m_inverse * m_inverse};
    }
    // The scene format's order: this transform first, then `next`.
    Transform then(const Transform& next) const { return next * (*this); }

    Vec3d point(const Vec3d& p) const { return Vec3d(m_matrix * Vec4d(p, 1.0)); }
    Vec3d vector(const Vec3d& v) const { return Mat3d(m_matrix) * v; }
    // Normals transform by the inverse transpose; the result is not normalised.
    Vec3d normal(const Vec3d& n) const { return glm::transpose(Mat3d(m_inverse)) * n; }
    // The box around the eight transformed corners.
    Box3d box(const Box3d& b) const;

    bool isIdentity() const { return m_matrix == Mat4d(1.0); }
    // Largest factor by which the transform stretches a length (the spectral norm of its linear
    // part): turns object-space tolerances and radii into world-space ones.
    double maxStretch() const;

private:
    Mat4d m_matrix{1.0};
    Mat4d m_inverse{1.0};
};

} // namespace sightline

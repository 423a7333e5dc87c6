// #43: 2D transforms in homogeneous coordinates (x y w), X = x / w, Y = y / w.
// Convention of the notes (#43): points are ROW vectors multiplied on the left,
//   (x1 y1 1) = (x y 1) * M,   M = | A D 0 |   x1 = A x + B y + C
//                                  | B E 0 |   y1 = D x + E y + F
//                                  | C F 1 |
// so a composition "first M1, then M2" is the product M1 * M2 (#43: M_sum = M1 * M2), and the
// translation sits in the bottom row.
#pragma once

#include "core/math/Math.h"

#include <array>

namespace sightline {

class Transform2d {
public:
    using Rows = std::array<std::array<double, 3>, 3>;

    Transform2d(); // identity
    explicit Transform2d(const Rows& m) : m_m(m) {}

    // x1 = x + dx, y1 = y + dy.
    static Transform2d translate(double dx, double dy);
    // About (xm, ym): x1 = kx x + (1 - kx) xm, y1 = ky y + (1 - ky) ym. (The notes' 3x3 matrix
    // for scaling about the origin shows "k_z" in the corner: OCR damage, it is 1.)
    static Transform2d scale(double kx, double ky, double xm = 0, double ym = 0);
    // About (xc, yc) by theta radians, the notes' matrix ((cos, -sin), (sin, cos)) with row
    // vectors: x1 = xc + (x - xc) cos + (y - yc) sin, y1 = yc + (y - yc) cos - (x - xc) sin.
    // With y up a positive theta turns CLOCKWISE (on a y-down screen: counter-clockwise).
    static Transform2d rotate(double theta, double xc = 0, double yc = 0);

    // "first *this, then next": the matrix product (*this) * next.
    Transform2d then(const Transform2d& next) const;
    friend Transform2d operator*(const Transform2d& a, const Transform2d& b) { return a.then(b); }

    Vec2d apply(const Vec2d& p) const;
    // (x y w) * M for a homogeneous row vector.
    Vec3d applyHomogeneous(const Vec3d& p) const;

    double determinant() const;
    Transform2d inverse() const; // throws std::domain_error when det M = 0

    const Rows& rows() const { return m_m; }
    double at(int row, int column) const { return m_m[std::size_t(row)][std::size_t(column)]; }

private:
    Rows m_m;
};

} // namespace sightline

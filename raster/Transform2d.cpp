// #43: 2D homogeneous transforms, row-vector convention (x1 y1 1) = (x y 1) M.
#include "raster/Transform2d.h"

#include <cmath>
#include <stdexcept>

namespace sightline {

Transform2d::Transform2d() : m_m{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}} {}

Transform2d Transform2d::translate(double dx, double dy) {
    return Transform2d(Rows{{{1, 0, 0}, {0, 1, 0}, {dx, dy, 1}}});
}

Transform2d Transform2d::scale(double kx, double ky, double xm, double ym) {
    // Translate (xm, ym) to the origin, scale, translate back, multiplied out: the bottom row
    // is ((1 - kx) xm, (1 - ky) ym, 1).
    return Transform2d(Rows{{{kx, 0, 0}, {0, ky, 0}, {(1 - kx) * xm, (1 - ky) * ym, 1}}});
}

Transform2d Transform2d::rotate(double theta, double xc, double yc) {
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    // T(-xc, -yc) * R * T(xc, yc) multiplied out; R is the notes' ((c, -s, 0), (s, c, 0)).
    const double cx = xc - xc * c - yc * s;
    const double cy = yc + xc * s - yc * c;
    return Transform2d(Rows{{{c, -s, 0}, {s, c, 0}, {cx, cy, 1}}});
}

Transform2d Transform2d::then(const Transform2d& next) const {
    Rows r{};
    for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 3; ++j) {
            double sum = 0;
            for (std::size_t k = 0; k < 3; ++k) {
                sum += m_m[i][k] * next.m_m[k][j];
            }
            r[i][j] = sum;
        }
    }
    return Transform2d(r);
}

Vec3d Transform2d::applyHomogeneous(const Vec3d& p) const {
    Vec3d r(0.0);
    for (std::size_t j = 0; j < 3; ++j) {
        r[int(j)] = p.x * m_m[0][j] + p.y * m_m[1][j] + p.z * m_m[2][j];
    }
    return r;
}

Vec2d Transform2d::apply(const Vec2d& p) const {
    const Vec3d h = applyHomogeneous(Vec3d(p.x, p.y, 1.0));
    return Vec2d(h.x / h.z, h.y / h.z); // X = x / w, Y = y / w
}

double Transform2d::determinant() const {
    const Rows& m = m_m;
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

Transform2d Transform2d::inverse() const {
    const double det = determinant();
    if (det == 0 || !std::isfinite(det)) {
        throw std::domain_error("transform is singular (det M = 0)");
    }
    const Rows& m = m_m;
    Rows r{};
    for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 3; ++j) {
            // cofactor of (j, i), divided by det: the adjugate
            const std::size_t r0 = (j + 1) % 3, r1 = (j + 2) % 3;
            const std::size_t c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            r[i][j] = (m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) / det;
        }
    }
    return Transform2d(r);
}

} // namespace sightline

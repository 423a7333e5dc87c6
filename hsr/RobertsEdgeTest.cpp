// #28: the t/α inequalities of a segment against one body, solved the notes' way.
#include "hsr/RobertsEdgeTest.h"

#include "core/geometry/Polyhedron.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sightline {

namespace {

// A·t + B·α + C ≥ 0.
struct Constraint {
    double a, b, c;
};

// The most planes a body of the scene format can have, plus the four bounds.
constexpr std::size_t kMaxConstraints = kMaxPolyhedronPlanes + 4;
// The far bound on α, needed only when the eye lies on no plane's outer side (on a face
// plane, or inside the body). α is homogeneous: α = A is the point 1/(1 + A) of the way from the
// eye back to the segment, so this only cuts off what lies within 1e-9 of the eye.
constexpr double kAlphaMax = 1e9;

} // namespace

HiddenInterval hiddenBySegment(std::span<const Vec4d> matrix, std::span<const double> w,
                               const Vec3d& p1, const Vec3d& p2, double margin,
                               EdgeTestCounts& counts) {
    const Vec4d s = Vec4d(p1, 1.0);
    const Vec4d d(p2 - p1, 0.0);
    std::array<Constraint, kMaxConstraints> h;
    std::size_t n = 0;
    bool bounded = false; // some h_j falls as α grows, so α is bounded on 0 ≤ t ≤ 1
    for (std::size_t j = 0; j < matrix.size() && n + 4 < kMaxConstraints; ++j) {
        const double p = glm::dot(s, matrix[j]) - margin;
        const double q = glm::dot(d, matrix[j]);
        const double wj = w[j] - margin;
        // The notes' test of total visibility: both ends outside plane j (p ≤ 0, p + q ≤ 0)
        // and the eye not inside it (w ≤ 0) make h_j ≤ 0 for every t in [0, 1] and α ≥ 0.
        if (p <= 0 && p + q <= 0 && wj <= 0) {
            ++counts.trivial;
            return {};
        }
        h[n++] = {q, wj, p};
        bounded = bounded || wj < 0;
    }
    ++counts.solved;
    h[n++] = {1, 0, 0};  // t ≥ 0
    h[n++] = {-1, 0, 1}; // t ≤ 1
    h[n++] = {0, 1, 0};  // α ≥ 0
    if (!bounded) {
        h[n++] = {0, -1, kAlphaMax}; // α ≤ A: only where no plane bounds α already
    }
    double tMin = std::numeric_limits<double>::infinity();
    double tMax = -tMin;
    for (std::size_t k = 0; k < n; ++k) {
        for (std::size_t l = k + 1; l < n; ++l) {
            const Constraint& u = h[k];
            const Constraint& v = h[l];
            const double det = u.a * v.b - v.a * u.b;
            const double scale = (std::abs(u.a) + std::abs(u.b)) * (std::abs(v.a) + std::abs(v.b));
            if (!(std::abs(det) > 1e-12 * scale)) {
                continue; // parallel lines
            }
            const double t = (u.b * v.c - v.b * u.c) / det;
            const double alpha = (v.a * u.c - u.a * v.c) / det;
            if (t >= tMin && t <= tMax) {
                continue; // inside what is already hidden: cannot widen it
            }
            bool feasible = true;
            for (std::size_t m = 0; m < n && feasible; ++m) {
                const Constraint& c = h[m];
                const double value = c.a * t + c.b * alpha + c.c;
                const double tolerance =
                    1e-9 * (std::abs(c.a * t) + std::abs(c.b * alpha) + std::abs(c.c)) + 1e-15;
                feasible = value >= -tolerance;
            }
            if (feasible) {
                tMin = std::min(tMin, t);
                tMax = std::max(tMax, t);
            }
        }
    }
    if (!(tMax > tMin)) {
        return {};
    }
    return {std::clamp(tMin, 0.0, 1.0), std::clamp(tMax, 0.0, 1.0)};
}

} // namespace sightline

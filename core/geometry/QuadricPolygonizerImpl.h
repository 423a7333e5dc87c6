// Internals of the quadric polygoniser (core/geometry/QuadricPolygonizer.h), shared by
// QuadricPolygonizer.cpp (the grid and the marching-tetrahedra pass) and QuadricRefinement.cpp
// (chord error, hidden pieces, refinement). Not for use elsewhere.
#pragma once

#include "core/geometry/QuadricPolygonizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace sightline::detail {

inline constexpr int kMaxCellsPerAxis = 1024;
inline constexpr int kMaxPasses = 32;
// One pass evaluates Q at every grid vertex: this caps a pass at about a second.
inline constexpr double kMaxGridVertices = double(1 << 25);
// Every triangle's estimate must stay below this fraction of the bound: sampling at a few
// points can miss some of the true maximum between them (a few per cent for well-shaped
// triangles, more near a cone's apex, where the error is not smooth).
inline constexpr double kSafety = 0.85;
inline constexpr std::uint32_t kNone = ~std::uint32_t(0);
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Q(u) = uᵀAu + c·u + d in coordinates u = p − origin local to the bounds box: centring the
// box keeps the evaluation well conditioned for surfaces far from the world origin. The hot
// paths use scalar copies of A (glm's operators cost calls in unoptimised builds).
struct LocalQuadric {
    Mat3d a{0.0};
    Vec3d c{0.0};
    double d = 0;
    double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;

    void set(const Mat3d& m, const Vec3d& linear, double constant) {
        a = m;
        c = linear;
        d = constant;
        xx = m[0][0], yy = m[1][1], zz = m[2][2], xy = m[0][1], xz = m[0][2], yz = m[1][2];
    }
    double value(const Vec3d& u) const {
        return u.x * (xx * u.x + 2 * (xy * u.y + xz * u.z) + c.x) +
               u.y * (yy * u.y + 2 * yz * u.z + c.y) + u.z * (zz * u.z + c.z) + d;
    }
    Vec3d gradient(const Vec3d& u) const {
        return {2 * (xx * u.x + xy * u.y + xz * u.z) + c.x,
                2 * (xy * u.x + yy * u.y + yz * u.z) + c.y,
                2 * (xz * u.x + yz * u.y + zz * u.z) + c.z};
    }
    // The second-order part along v: Q(u + s·v) = Q(u) + s·∇Q(u)·v + s²·form(v).
    double form(const Vec3d& v) const {
        return xx * v.x * v.x + yy * v.y * v.y + zz * v.z * v.z +
               2 * (xy * v.x * v.y + xz * v.x * v.z + yz * v.y * v.z);
    }
};

// The root of a·s² + b·s + c = 0 nearest s = 0, if there is a real one. The larger root comes
// from q = −(b + sign(b)·√disc)/2 and the smaller as c/q, so neither suffers cancellation.
inline std::optional<double> nearestRoot(double a, double b, double c) {
    if (c == 0) {
        return 0.0;
    }
    if (a == 0) {
        if (b == 0) {
            return std::nullopt;
        }
        return -c / b;
    }
    double disc = b * b - 4 * a * c;
    if (!(disc >= 0)) {
        // A line tangent to the surface has disc = 0, which rounding can push below zero.
        if (!(disc >= -1e-12 * (b * b + std::abs(4 * a * c)))) {
            return std::nullopt;
        }
        disc = 0;
    }
    // q ≠ 0: it would need b = 0 and disc = −4ac = 0, but a ≠ 0 and c ≠ 0 here.
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    const double small = c / q, large = q / a;
    return std::abs(small) <= std::abs(large) ? small : large;
}

// The distance to the nearest root of Q on the line through a point u along the unit vector
// dir, given f = Q(u) and g = ∇Q(u); +inf when that line misses the surface. Any surface point
// bounds the distance from above.
inline double rootDistance(const LocalQuadric& q, double f, const Vec3d& g, const Vec3d& dir) {
    const auto s = nearestRoot(q.form(dir), glm::dot(g, dir), f);
    return s ? std::abs(*s) : kInf;
}

// An upper bound of the distance from u to the surface, signed like Q (positive outside): the
// nearest of the roots along the gradient line and along `other` (a unit vector; it takes over
// where the gradient vanishes, as at a cone's apex), and `known`, the distance to some surface
// point (near a cone's apex both lines can miss the surface). ±inf when nothing is known.
inline double signedDistanceBound(const LocalQuadric& q, const Vec3d& u, const Vec3d& other,
                                  double known = kInf) {
    const double f = q.value(u);
    if (f == 0) {
        return 0;
    }
    const Vec3d g = q.gradient(u);
    double best = std::min(known, rootDistance(q, f, g, other));
    const double len = glm::length(g);
    if (len > 0 && std::isfinite(len)) {
        best = std::min(best, rootDistance(q, f, g, g / len));
    }
    return std::copysign(best, f);
}

// Marching tetrahedra's side of a value: Q = 0 counts as outside.
inline bool inside(double f) {
    return f < 0;
}

// One polygonisation: run() alternates marching-tetrahedra passes over the grid with
// measuring them, splitting grid intervals until no triangle or hidden piece asks for more.
// Grid coordinates are kept twice: absolute (vertex positions, so box faces stay exact) and
// local to the box centre (for evaluating Q).
class Polygonizer {
public:
    Polygonizer(const QuadricShape& shape, double maxChordError);
    MeshD run(QuadricPolygonizerStats* stats);

private:
    struct Cell {
        std::uint32_t i, j, k;
    };
    struct Split {
        int parts = 1;   // how many pieces the interval becomes in the next pass
        double need = 1; // the optimistic estimate of the pieces needed, for the early cap check
    };

    void initialGrid(const Box3d& bounds);
    void build();
    void processCell(std::size_t i, std::size_t j, std::size_t k);
    void checkEdgesOwnedByLayer(std::size_t k);
    void checkHiddenEdge(std::size_t i, std::size_t j, std::size_t k, int code);
    void checkHiddenPlanes();
    void checkHiddenPoint();
    double featureSize(const Vec3d& u) const;
    double triangleError(const Vec3d& a, const Vec3d& b, const Vec3d& c) const;
    void measure();
    void applySplits();
    void computeNormals();
    void requestSplit(int axis, std::size_t interval, double ratio);

    std::size_t cellCount(int axis) const { return m_loc[axis].size() - 1; }
    double& value(std::size_t i, std::size_t j, std::size_t k) {
        return m_val[k & 1][j * m_width + i];
    }
    Vec3d absPoint(std::size_t i, std::size_t j, std::size_t k) const {
        return {m_abs[0][i], m_abs[1][j], m_abs[2][k]};
    }
    Vec3d locPoint(std::size_t i, std::size_t j, std::size_t k) const {
        return {m_loc[0][i], m_loc[1][j], m_loc[2][k]};
    }
    std::uint32_t& slot(std::size_t i, std::size_t j, std::size_t k, int code);
    std::uint32_t gridVertex(std::size_t i, std::size_t j, std::size_t k);
    std::uint32_t edgeVertex(int cornerA, int cornerB, std::size_t i, std::size_t j, std::size_t k);
    void emit(std::uint32_t v0, std::uint32_t v1, std::uint32_t v2, const Vec3d& inToOut,
              const Cell& cell);

    LocalQuadric m_q;
    Vec3d m_origin{0.0};
    double m_target = 0; // what every triangle's estimate must meet: kSafety·maxChordError
    bool m_empty = false;
    std::array<std::vector<double>, 3> m_abs, m_loc; // grid planes: absolute and local coords
    std::array<std::vector<Split>, 3> m_split;
    bool m_anySplit = false;

    MeshD m_mesh;
    std::vector<Cell> m_cells; // the cell each triangle came from
    double m_maxError = 0;

    // Slab state: the values of two grid layers and the mesh vertices found on their edges.
    std::size_t m_width = 0;
    std::array<std::vector<double>, 2> m_val;
    std::array<std::vector<std::uint32_t>, 2> m_layerEdge;  // codes 1–3, per layer
    std::array<std::vector<std::uint32_t>, 2> m_gridVertex; // code 0, per layer
    std::vector<std::uint32_t> m_betweenEdge;               // codes 4–7, slab bottom → top
};

} // namespace sightline::detail

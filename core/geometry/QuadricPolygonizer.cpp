#include "core/geometry/QuadricPolygonizerImpl.h"

#include "core/geometry/TessellationLimits.h"

#include <cstdio>
#include <stdexcept>

namespace sightline::detail {
namespace {

// Where along a grid edge Q changes sign: Q(t) = f0 + b·t + a·t² with b = f1 − f0 − a, so the
// quadratic reproduces both (evaluated) end values and has exactly one root in [0, 1].
double edgeRoot(double f0, double f1, double a) {
    const double b = f1 - f0 - a;
    const double linear = f0 / (f0 - f1);
    double best = linear;
    double bestMiss = kInf;
    auto consider = [&](double t) {
        // Distance outside [0, 1]; rounding can push the true root a hair past an end.
        const double miss = std::max({0.0, -t, t - 1});
        if (miss < bestMiss ||
            (miss == bestMiss && std::abs(t - linear) < std::abs(best - linear))) {
            best = t;
            bestMiss = miss;
        }
    };
    if (a != 0) {
        const double disc = b * b - 4 * a * f0;
        if (disc >= 0) {
            const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
            if (q != 0) {
                consider(f0 / q);
                consider(q / a);
            }
        }
    } else if (b != 0) {
        consider(-f0 / b);
    }
    if (bestMiss > 1e-6 || !std::isfinite(best)) {
        best = linear; // no usable root (cannot happen for a true sign change): interpolate
    }
    return std::clamp(best, 0.0, 1.0);
}

// The six Kuhn tetrahedra of a cell, as corner codes (bit 0: +x, bit 1: +y, bit 2: +z). Each
// walks from corner 0 to corner 7 adding one axis at a time, so along every tetrahedron edge
// one corner's bits contain the other's, and all cells cut their shared faces alike.
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                             {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

// Q = s·(w·u + m)² vanishes without changing sign, so marching tetrahedra would see nothing:
// returns the linear factor w·u + m, which has the same zero set, when Q (local coordinates,
// box half-extents `half`) is such a square up to rounding, i.e. when what is left over,
// Q − s·(w·u + m)², moves the zero set by at most `tolerance` within the box. (For example
// (x − 0.3)² written as x² − 0.6x + 0.09 is positive everywhere by 3e-18 in doubles.)
std::optional<std::pair<Vec3d, double>> linearFactorOfSquare(const Mat3d& a, const Vec3d& c,
                                                             double d, const Vec3d& half,
                                                             double tolerance) {
    int k = 0;
    for (int i = 1; i < 3; ++i) {
        if (std::abs(a[i][i]) > std::abs(a[k][k])) {
            k = i;
        }
    }
    const double akk = a[k][k];
    if (akk == 0) {
        return std::nullopt; // a rank-one form has a non-zero diagonal entry
    }
    const double s = akk > 0 ? 1.0 : -1.0;
    const Vec3d w = a[k] / std::sqrt(std::abs(akk)); // column k of s·w·wᵀ is s·w·w_k
    double rest = 0;                                 // the largest entry of A − s·w·wᵀ
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            rest = std::max(rest, std::abs(a[i][j] - s * w[i] * w[j]));
        }
    }
    if (rest > 1e-9 * std::abs(akk)) {
        return std::nullopt;
    }
    const double m = glm::dot(c, w) / (2 * s * glm::dot(w, w));
    const Vec3d cRest = c - 2 * s * m * w;
    const double span = half.x + half.y + half.z;
    // On the zero set (w·u + m)² = −s·(left-over terms), which the box bounds by `leftOver`.
    const double leftOver = std::abs(d - s * m * m) + std::abs(cRest.x) * half.x +
                            std::abs(cRest.y) * half.y + std::abs(cRest.z) * half.z +
                            9 * rest * span * span;
    if (!(std::sqrt(leftOver) <= tolerance * glm::length(w))) {
        return std::nullopt;
    }
    return std::make_pair(w, m);
}

} // namespace

std::string formatNumber(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
    return buffer;
}

Polygonizer::Polygonizer(const QuadricShape& shape, double maxChordError) {
    const auto& k = shape.coefficients;
    if (!(maxChordError > 0) || !std::isfinite(maxChordError)) {
        throw std::invalid_argument("tessellateQuadric: maxChordError must be positive and "
                                    "finite, got " +
                                    formatNumber(maxChordError));
    }
    bool anyVarying = false;
    for (std::size_t i = 0; i < k.size(); ++i) {
        if (!std::isfinite(k[i])) {
            throw std::invalid_argument("tessellateQuadric: non-finite coefficient");
        }
        anyVarying = anyVarying || (i < 9 && k[i] != 0);
    }
    const Box3d& b = shape.bounds;
    if (!isFinite(b.min) || !isFinite(b.max)) {
        throw std::invalid_argument("tessellateQuadric: the bounds must be a finite box");
    }
    if (!anyVarying) {
        if (k[9] == 0) {
            throw std::invalid_argument("tessellateQuadric: all coefficients are zero");
        }
        m_empty = true; // a non-zero constant has no zero set
        return;
    }
    // An empty or flat box clips the surface to nothing of positive area.
    if (!(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z)) {
        m_empty = true;
        return;
    }
    m_target = kSafety * maxChordError;
    // The symmetric matrix of the second-order part (b1 is the yz term, b2 xz, b3 xy), and the
    // quadric in coordinates centred on the box.
    const Mat3d a(k[0], k[5] / 2, k[4] / 2, k[5] / 2, k[1], k[3] / 2, k[4] / 2, k[3] / 2, k[2]);
    const Vec3d c(k[6], k[7], k[8]);
    m_origin = b.center();
    const Vec3d localC = 2.0 * (a * m_origin) + c;
    const double localD = glm::dot(m_origin, a * m_origin) + glm::dot(c, m_origin) + k[9];
    if (const auto factor =
            linearFactorOfSquare(a, localC, localD, 0.5 * b.extent(), 0.1 * m_target)) {
        m_q.set(Mat3d(0.0), factor->first, factor->second);
    } else {
        m_q.set(a, localC, localD);
    }
    initialGrid(b);
}

void Polygonizer::initialGrid(const Box3d& bounds) {
    // A first guess from the chord error of a surface curved like the box size: the sagitta
    // h²/(8R) with R ≈ L/2 gives h ≈ 2√(εL). Refinement fixes what the guess gets wrong.
    const double longest = std::max({bounds.extent().x, bounds.extent().y, bounds.extent().z});
    const double h = std::clamp(2.0 * std::sqrt(m_target * longest), longest / 48, longest / 4);
    for (int axis = 0; axis < 3; ++axis) {
        const double lo = bounds.min[axis], hi = bounds.max[axis];
        const int n = std::clamp(int(std::ceil((hi - lo) / h - 1e-9)), 1, 48);
        m_abs[axis].resize(std::size_t(n) + 1);
        for (int i = 0; i <= n; ++i) {
            m_abs[axis][std::size_t(i)] = lo + (hi - lo) * double(i) / n;
        }
        m_abs[axis].back() = hi; // the outer grid planes are exactly the box faces
    }
}

MeshD Polygonizer::run(QuadricPolygonizerStats* stats) {
    if (m_empty) {
        return {};
    }
    for (int pass = 1; pass <= kMaxPasses; ++pass) {
        for (int axis = 0; axis < 3; ++axis) {
            m_loc[axis].resize(m_abs[axis].size());
            for (std::size_t i = 0; i < m_abs[axis].size(); ++i) {
                m_loc[axis][i] = m_abs[axis][i] - m_origin[axis];
            }
            m_split[axis].assign(cellCount(axis), Split{});
        }
        m_anySplit = false;
        build();
        checkHiddenPlanes();
        checkHiddenPoint();
        measure();
        if (!m_anySplit) {
            computeNormals();
            if (stats) {
                stats->passes = pass;
                for (int axis = 0; axis < 3; ++axis) {
                    stats->cells[axis] = int(cellCount(axis));
                }
                stats->estimatedChordError = m_maxError;
            }
            return std::move(m_mesh);
        }
        applySplits();
    }
    throw std::invalid_argument("tessellateQuadric: no mesh within maxChordError after " +
                                std::to_string(kMaxPasses) + " refinement passes");
}

// ---- The marching-tetrahedra pass ----

std::uint32_t& Polygonizer::slot(std::size_t i, std::size_t j, std::size_t k, int code) {
    const std::size_t index = j * m_width + i;
    if (code == 0) {
        return m_gridVertex[k & 1][index];
    }
    if (code < 4) {
        return m_layerEdge[k & 1][index * 3 + std::size_t(code - 1)];
    }
    return m_betweenEdge[index * 4 + std::size_t(code - 4)]; // owner is in the slab's bottom
}

std::uint32_t Polygonizer::gridVertex(std::size_t i, std::size_t j, std::size_t k) {
    std::uint32_t& s = slot(i, j, k, 0);
    if (s == kNone) {
        s = std::uint32_t(m_mesh.positions.size());
        m_mesh.positions.push_back(absPoint(i, j, k));
    }
    return s;
}

// The mesh vertex on the edge between two corners of cell (i, j, k); one is inside, one not.
std::uint32_t Polygonizer::edgeVertex(int cornerA, int cornerB, std::size_t i, std::size_t j,
                                      std::size_t k) {
    const int lo = std::min(cornerA, cornerB), hi = std::max(cornerA, cornerB);
    const std::size_t i0 = i + (lo & 1), j0 = j + ((lo >> 1) & 1), k0 = k + ((lo >> 2) & 1);
    const std::size_t i1 = i + (hi & 1), j1 = j + ((hi >> 1) & 1), k1 = k + ((hi >> 2) & 1);
    std::uint32_t& s = slot(i0, j0, k0, lo ^ hi);
    if (s != kNone) {
        return s;
    }
    const double f0 = value(i0, j0, k0), f1 = value(i1, j1, k1);
    // A root exactly on a grid vertex: every edge ending there shares that one vertex.
    if (f0 == 0) {
        return s = gridVertex(i0, j0, k0);
    }
    if (f1 == 0) {
        return s = gridVertex(i1, j1, k1);
    }
    const Vec3d p0 = absPoint(i0, j0, k0), p1 = absPoint(i1, j1, k1);
    const double t = edgeRoot(f0, f1, m_q.form(locPoint(i1, j1, k1) - locPoint(i0, j0, k0)));
    // p0 + t·(p1 − p0) keeps every coordinate the two ends share exactly, so a vertex on a box
    // face stays in the face's plane.
    s = std::uint32_t(m_mesh.positions.size());
    m_mesh.positions.push_back(p0 + t * (p1 - p0));
    return s;
}

void Polygonizer::emit(std::uint32_t v0, std::uint32_t v1, std::uint32_t v2, const Vec3d& inToOut,
                       const Cell& cell) {
    if (v0 == v1 || v1 == v2 || v2 == v0) {
        return; // collapsed onto a shared grid vertex
    }
    const Vec3d& p0 = m_mesh.positions[v0];
    const Vec3d n = glm::cross(m_mesh.positions[v1] - p0, m_mesh.positions[v2] - p0);
    // The triangle separates the tetrahedron's inside corners from its outside ones, so the
    // direction between their centroids tells which winding faces outward (along ∇Q).
    if (glm::dot(n, inToOut) < 0) {
        std::swap(v1, v2);
    }
    if (m_mesh.triangles.size() >= kMaxTessellationTriangles) {
        throw std::invalid_argument("tessellateQuadric: maxChordError needs more than " +
                                    std::to_string(kMaxTessellationTriangles) +
                                    " triangles; use a larger one");
    }
    m_mesh.triangles.push_back({v0, v1, v2});
    m_cells.push_back(cell);
}

void Polygonizer::processCell(std::size_t i, std::size_t j, std::size_t k) {
    double f[8];
    int insideCount = 0;
    for (int c = 0; c < 8; ++c) {
        f[c] = value(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        insideCount += inside(f[c]);
    }
    if (insideCount == 0 || insideCount == 8) {
        return;
    }
    const Cell cell{std::uint32_t(i), std::uint32_t(j), std::uint32_t(k)};
    for (const auto& tet : kTets) {
        int in[4], out[4], nIn = 0, nOut = 0;
        Vec3d inSum(0.0), outSum(0.0);
        for (int c : tet) {
            const Vec3d p = absPoint(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
            if (inside(f[c])) {
                in[nIn++] = c;
                inSum += p;
            } else {
                out[nOut++] = c;
                outSum += p;
            }
        }
        if (nIn == 0 || nOut == 0) {
            continue;
        }
        const Vec3d inToOut = outSum / double(nOut) - inSum / double(nIn);
        auto vertex = [&](int a, int b) { return edgeVertex(a, b, i, j, k); };
        if (nIn == 1 || nOut == 1) {
            // One corner against three: a triangle across the three edges from the lone one.
            const int lone = nIn == 1 ? in[0] : out[0];
            const int* others = nIn == 1 ? out : in;
            emit(vertex(lone, others[0]), vertex(lone, others[1]), vertex(lone, others[2]), inToOut,
                 cell);
        } else {
            // Two against two: a quadrilateral ac–ad–bd–bc, split along its shorter diagonal
            // (both diagonals run inside the tetrahedron, so the choice is free).
            const std::uint32_t ac = vertex(in[0], out[0]), ad = vertex(in[0], out[1]);
            const std::uint32_t bd = vertex(in[1], out[1]), bc = vertex(in[1], out[0]);
            const auto& pos = m_mesh.positions;
            if (glm::distance(pos[ac], pos[bd]) <= glm::distance(pos[ad], pos[bc])) {
                emit(ac, ad, bd, inToOut, cell);
                emit(ac, bd, bc, inToOut, cell);
            } else {
                emit(ad, bd, bc, inToOut, cell);
                emit(ad, bc, ac, inToOut, cell);
            }
        }
    }
}

void Polygonizer::build() {
    m_mesh = {};
    m_cells.clear();
    const std::size_t nx = cellCount(0), ny = cellCount(1), nz = cellCount(2);
    m_width = nx + 1;
    const std::size_t layer = m_width * (ny + 1);
    auto startLayer = [&](std::size_t k) {
        std::vector<double>& v = m_val[k & 1];
        v.resize(layer);
        for (std::size_t j = 0; j <= ny; ++j) {
            for (std::size_t i = 0; i <= nx; ++i) {
                v[j * m_width + i] = m_q.value(locPoint(i, j, k));
            }
        }
        m_layerEdge[k & 1].assign(layer * 3, kNone);
        m_gridVertex[k & 1].assign(layer, kNone);
    };
    startLayer(0);
    for (std::size_t k = 0; k < nz; ++k) {
        startLayer(k + 1);
        m_betweenEdge.assign(layer * 4, kNone);
        checkEdgesOwnedByLayer(k);
        for (std::size_t j = 0; j < ny; ++j) {
            for (std::size_t i = 0; i < nx; ++i) {
                processCell(i, j, k);
            }
        }
    }
    checkEdgesOwnedByLayer(nz);
}

// ---- Normals ----

void Polygonizer::computeNormals() {
    const std::size_t count = m_mesh.positions.size();
    m_mesh.normals.assign(count, Vec3d(0.0));
    // Gradients below this are treated as zero (a cone's apex): a typical gradient magnitude.
    double largest = 0;
    for (int i = 0; i < 3; ++i) {
        largest = std::max(
            {largest, std::abs(m_q.a[i][0]), std::abs(m_q.a[i][1]), std::abs(m_q.a[i][2])});
    }
    const double halfDiagonal = 0.5 * glm::length(Vec3d(m_loc[0].back() - m_loc[0].front(),
                                                        m_loc[1].back() - m_loc[1].front(),
                                                        m_loc[2].back() - m_loc[2].front()));
    const double tiny = 1e-12 * (2 * largest * halfDiagonal + glm::length(m_q.c));
    std::vector<bool> singular(count, false);
    bool anySingular = false;
    for (std::size_t v = 0; v < count; ++v) {
        const Vec3d g = m_q.gradient(m_mesh.positions[v] - m_origin);
        const double len = glm::length(g);
        if (len > tiny && std::isfinite(len)) {
            m_mesh.normals[v] = g / len;
        } else {
            singular[v] = anySingular = true;
        }
    }
    if (!anySingular) {
        return;
    }
    // No gradient to go by: average the (outward) faces around the vertex instead.
    for (const auto& tri : m_mesh.triangles) {
        const Vec3d& p0 = m_mesh.positions[tri[0]];
        const Vec3d n = glm::cross(m_mesh.positions[tri[1]] - p0, m_mesh.positions[tri[2]] - p0);
        for (std::uint32_t v : tri) {
            if (singular[v]) {
                m_mesh.normals[v] += n;
            }
        }
    }
    for (std::size_t v = 0; v < count; ++v) {
        if (singular[v]) {
            const double len = glm::length(m_mesh.normals[v]);
            m_mesh.normals[v] =
                len > 0 && std::isfinite(len) ? m_mesh.normals[v] / len : Vec3d(0, 0, 1);
        }
    }
}

MeshD polygonizeQuadric(const QuadricShape& quadric, double maxChordError,
                        QuadricPolygonizerStats* stats) {
    return Polygonizer(quadric, maxChordError).run(stats);
}

} // namespace sightline::detail

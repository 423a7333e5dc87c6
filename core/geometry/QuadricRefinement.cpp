// Refinement for the quadric polygoniser: the chord error of each triangle, the pieces of
// surface the grid can miss, and splitting the grid intervals where either needs it.
#include "core/geometry/QuadricPolygonizerImpl.h"

#include "core/geometry/TessellationLimits.h"

#include <stdexcept>

namespace sightline::detail {
namespace {

// The interval of grid `axis` that holds local coordinate x (inside the box).
std::size_t intervalOf(const std::vector<double>& lines, double x) {
    const auto it = std::upper_bound(lines.begin(), lines.end(), x);
    const std::size_t i = std::size_t(std::max<std::ptrdiff_t>(1, it - lines.begin()));
    return std::min(i, lines.size() - 1) - 1;
}

} // namespace

void Polygonizer::requestSplit(int axis, std::size_t interval, double ratio) {
    // (A non-finite ratio says nothing about how much finer: split 4-fold, predict 2-fold.)
    const double need = std::isfinite(ratio) ? std::sqrt(ratio) : 2.0;
    Split& s = m_split[axis][interval];
    s.parts =
        std::max(s.parts, std::isfinite(ratio) ? std::clamp(int(std::ceil(1.1 * need)), 2, 4) : 4);
    s.need = std::max(s.need, need);
    m_anySplit = true;
}

void Polygonizer::applySplits() {
    for (int axis = 0; axis < 3; ++axis) {
        double predicted = 0;
        std::size_t count = 0;
        for (const Split& s : m_split[axis]) {
            predicted += std::max(1.0, std::ceil(s.need));
            count += std::size_t(s.parts);
        }
        // Chord error falls at best with the square of the cell size, so `need` is optimistic:
        // if even it exceeds the cap, refining further is wasted work.
        if (predicted > kMaxCellsPerAxis || count > std::size_t(kMaxCellsPerAxis)) {
            throw std::invalid_argument(
                "tessellateQuadric: maxChordError " + formatNumber(m_target / kSafety) +
                " is too small for the resolution cap (" + std::to_string(kMaxCellsPerAxis) +
                " grid cells per axis); use a larger one");
        }
        std::vector<double> lines;
        lines.reserve(count + 1);
        const std::vector<double>& old = m_abs[axis];
        for (std::size_t i = 0; i + 1 < old.size(); ++i) {
            const int parts = m_split[axis][i].parts;
            for (int p = 0; p < parts; ++p) {
                lines.push_back(p == 0 ? old[i] : old[i] + (old[i + 1] - old[i]) * p / parts);
            }
        }
        lines.push_back(old.back());
        m_abs[axis] = std::move(lines);
    }
    const double vertices =
        double(m_abs[0].size()) * double(m_abs[1].size()) * double(m_abs[2].size());
    if (vertices > kMaxGridVertices) {
        throw std::invalid_argument(
            "tessellateQuadric: maxChordError " + formatNumber(m_target / kSafety) +
            " is too small for the resolution cap (" +
            std::to_string(std::int64_t(kMaxGridVertices)) + " grid vertices); use a larger one");
    }
}

// ---- Pieces of surface the grid can miss ----

void Polygonizer::checkEdgesOwnedByLayer(std::size_t k) {
    const std::size_t nx = cellCount(0), ny = cellCount(1), nz = cellCount(2);
    for (std::size_t j = 0; j <= ny; ++j) {
        for (std::size_t i = 0; i <= nx; ++i) {
            for (int code = 1; code < 8; ++code) {
                if (((code & 1) && i == nx) || ((code & 2) && j == ny) || ((code & 4) && k == nz)) {
                    continue;
                }
                checkHiddenEdge(i, j, k, code);
            }
        }
    }
}

// Both ends on one side, but the quadratic along the edge dips to the other side in between:
// the edge crosses the surface twice and marching tetrahedra sees neither crossing.
void Polygonizer::checkHiddenEdge(std::size_t i, std::size_t j, std::size_t k, int code) {
    const std::size_t i1 = i + (code & 1), j1 = j + ((code >> 1) & 1), k1 = k + ((code >> 2) & 1);
    const double f0 = value(i, j, k), f1 = value(i1, j1, k1);
    if (inside(f0) != inside(f1)) {
        return;
    }
    const double ex = m_loc[0][i1] - m_loc[0][i], ey = m_loc[1][j1] - m_loc[1][j];
    const double ez = m_loc[2][k1] - m_loc[2][k];
    const double a = m_q.xx * ex * ex + m_q.yy * ey * ey + m_q.zz * ez * ez +
                     2 * (m_q.xy * ex * ey + m_q.xz * ex * ez + m_q.yz * ey * ez);
    // Q(t) = linear interpolation + a·t(t − 1), which lies within a/4 of it: only an edge
    // curving towards the other side by more than its nearer end value can dip across.
    if (inside(f0) ? !(a < 0 && std::max(f0, f1) > a / 4) : !(a > 0 && std::min(f0, f1) < a / 4)) {
        return;
    }
    const double b = f1 - f0 - a;
    const double t = -b / (2 * a);
    if (!(t > 0 && t < 1)) {
        return;
    }
    const double fm = f0 + t * (b + a * t);
    if (fm == 0 || inside(fm) == inside(f0)) {
        return;
    }
    // How far the surface bulges past the edge (the gradient is perpendicular to the edge at
    // the dip): the mesh misses it by about that much. Shallower bulges are left alone, or a
    // near-tangency would refine for ever.
    const Vec3d e(ex, ey, ez);
    const double depth =
        std::abs(signedDistanceBound(m_q, locPoint(i, j, k) + t * e, glm::normalize(e)));
    if (depth <= m_target) {
        return;
    }
    const std::size_t index[3] = {i, j, k};
    for (int axis = 0; axis < 3; ++axis) {
        if (code & (1 << axis)) {
            requestSplit(axis, index[axis], 1.0);
        }
    }
}

// The largest distance to the surface along the axis lines and the gradient line through u:
// about the half-size of a piece of surface around u.
double Polygonizer::featureSize(const Vec3d& u) const {
    const double f = m_q.value(u);
    const Vec3d g = m_q.gradient(u);
    double size = 0;
    bool any = false;
    auto line = [&](const Vec3d& dir) {
        const double s = rootDistance(m_q, f, g, dir);
        if (std::isfinite(s)) {
            size = std::max(size, s);
            any = true;
        }
    };
    for (int axis = 0; axis < 3; ++axis) {
        Vec3d dir(0.0);
        dir[axis] = 1;
        line(dir);
    }
    const double len = glm::length(g);
    if (len > 0 && std::isfinite(len)) {
        line(g / len);
    }
    return any ? size : kInf;
}

// On each grid plane, Q restricted to the plane has (at most) one stationary point; a closed
// curve of surface around it can sit inside one grid face without touching its edges.
void Polygonizer::checkHiddenPlanes() {
    const Mat3d& a = m_q.a;
    for (int axis = 0; axis < 3; ++axis) {
        const int p = (axis + 1) % 3, r = (axis + 2) % 3;
        const double det = 4 * (a[p][p] * a[r][r] - a[p][r] * a[p][r]);
        const double scale = 4 * (std::abs(a[p][p] * a[r][r]) + a[p][r] * a[p][r]);
        if (!(std::abs(det) > 1e-12 * scale)) {
            continue; // no isolated stationary point on these planes
        }
        for (double x : m_loc[axis]) {
            const double rp = -(2 * a[axis][p] * x + m_q.c[p]);
            const double rr = -(2 * a[axis][r] * x + m_q.c[r]);
            Vec3d s(0.0);
            s[axis] = x;
            s[p] = (rp * 2 * a[r][r] - 2 * a[p][r] * rr) / det;
            s[r] = (2 * a[p][p] * rr - 2 * a[p][r] * rp) / det;
            if (!(s[p] >= m_loc[p].front() && s[p] <= m_loc[p].back() && s[r] >= m_loc[r].front() &&
                  s[r] <= m_loc[r].back())) {
                continue;
            }
            const double fs = m_q.value(s);
            const std::size_t ip = intervalOf(m_loc[p], s[p]), ir = intervalOf(m_loc[r], s[r]);
            bool hidden = fs != 0;
            for (int c = 0; c < 4 && hidden; ++c) {
                Vec3d corner = s;
                corner[p] = m_loc[p][ip + (c & 1)];
                corner[r] = m_loc[r][ir + (c >> 1)];
                hidden = inside(m_q.value(corner)) != inside(fs);
            }
            // How far the hidden piece reaches out of the plane (there the gradient is normal to
            // the plane, or zero, as on a cylinder's axis; then the normal line is used).
            Vec3d normal(0.0);
            normal[axis] = 1;
            if (hidden && std::abs(signedDistanceBound(m_q, s, normal)) > m_target) {
                requestSplit(p, ip, 1.0);
                requestSplit(r, ir, 1.0);
            }
        }
    }
}

// A closed component (a small ellipsoid) can sit inside one cell around Q's centre.
void Polygonizer::checkHiddenPoint() {
    const Mat3d& a = m_q.a;
    double largest = 0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            largest = std::max(largest, std::abs(a[i][j]));
        }
    }
    const double det = glm::determinant(a);
    if (!(std::abs(det) > 1e-12 * largest * largest * largest)) {
        return;
    }
    const Vec3d s = glm::inverse(a) * (-0.5 * m_q.c);
    std::size_t cell[3];
    for (int axis = 0; axis < 3; ++axis) {
        if (!(s[axis] >= m_loc[axis].front() && s[axis] <= m_loc[axis].back())) {
            return;
        }
        cell[axis] = intervalOf(m_loc[axis], s[axis]);
    }
    const double fs = m_q.value(s);
    bool hidden = fs != 0;
    for (int c = 0; c < 8 && hidden; ++c) {
        const Vec3d corner =
            locPoint(cell[0] + (c & 1), cell[1] + ((c >> 1) & 1), cell[2] + ((c >> 2) & 1));
        hidden = inside(m_q.value(corner)) != inside(fs);
    }
    if (hidden && featureSize(s) > m_target) {
        for (int axis = 0; axis < 3; ++axis) {
            requestSplit(axis, cell[axis], 1.0);
        }
    }
}

// ---- Chord error ----

// An estimate of the largest distance from the triangle (local coordinates) to the surface.
double Polygonizer::triangleError(const Vec3d& a, const Vec3d& b, const Vec3d& c) const {
    const Vec3d n = glm::cross(b - a, c - a);
    const double len = glm::length(n);
    const Vec3d other = len > 0 ? n / len : Vec3d(0, 0, 1);
    // The vertices are surface points, so the nearest one bounds the distance too.
    auto nearestVertex = [&](const Vec3d& p) {
        return std::sqrt(
            std::min({glm::dot(p - a, p - a), glm::dot(p - b, p - b), glm::dot(p - c, p - c)}));
    };
    // Signed distances on the barycentric grid with spacing 1/4, s[i][j] at (i·a + j·b + l·c)/4.
    double s[5][5] = {};
    double worst = 0;
    for (int i = 0; i <= 4; ++i) {
        for (int j = 0; i + j <= 4; ++j) {
            const int l = 4 - i - j;
            if (i == 4 || j == 4 || l == 4) {
                continue; // the vertices are on the surface
            }
            const Vec3d p = (double(i) * a + double(j) * b + double(l) * c) / 4.0;
            s[i][j] = signedDistanceBound(m_q, p, other, nearestVertex(p));
            worst = std::max(worst, std::abs(s[i][j]));
        }
    }
    // The error of an inscribed triangle is close to the quadratic that vanishes at the vertices
    // and matches the edge midpoints, f = 4(λaλb·mab + λbλc·mbc + λcλa·mca); its interior
    // stationary point is where the true maximum most likely hides between the samples.
    const double mab = s[2][2], mbc = s[0][2], mca = s[2][0];
    const double kk = mab - mbc - mca;
    const double det = 4 * mca * mbc - kk * kk;
    if (det != 0 && std::isfinite(worst)) {
        const double u = (2 * mca * mbc + kk * mbc) / det; // λa
        const double v = (2 * mca * mbc + kk * mca) / det; // λb
        const double w = 1 - u - v;
        if (u >= 0 && v >= 0 && w >= 0) {
            const double model = 4 * (u * v * mab + v * w * mbc + w * u * mca);
            const Vec3d p = u * a + v * b + w * c;
            const double actual = signedDistanceBound(m_q, p, other, nearestVertex(p));
            worst = std::max({worst, std::abs(model), std::abs(actual)});
        }
    }
    return worst;
}

void Polygonizer::measure() {
    m_maxError = 0;
    for (std::size_t t = 0; t < m_mesh.triangles.size(); ++t) {
        const auto& tri = m_mesh.triangles[t];
        const double err =
            triangleError(m_mesh.positions[tri[0]] - m_origin, m_mesh.positions[tri[1]] - m_origin,
                          m_mesh.positions[tri[2]] - m_origin);
        m_maxError = std::max(m_maxError, err);
        if (!(err <= m_target)) {
            const Cell& cell = m_cells[t];
            const std::size_t index[3] = {cell.i, cell.j, cell.k};
            // The error of a small inscribed triangle is about eᵀAe/|∇Q| over its edges e,
            // whose components are bounded by the cell's widths w: axis a takes part through
            // Σ_b |A_ab|·w_a·w_b. Splitting the axes that barely take part (a cylinder's axis)
            // would only add triangles.
            double share[3], largest = 0;
            for (int a = 0; a < 3; ++a) {
                share[a] = 0;
                const double wa = m_loc[a][index[a] + 1] - m_loc[a][index[a]];
                for (int b = 0; b < 3; ++b) {
                    share[a] +=
                        std::abs(m_q.a[a][b]) * wa * (m_loc[b][index[b] + 1] - m_loc[b][index[b]]);
                }
                largest = std::max(largest, share[a]);
            }
            for (int a = 0; a < 3; ++a) {
                if (share[a] >= 0.2 * largest || !std::isfinite(err)) {
                    requestSplit(a, index[a], err / m_target);
                }
            }
        }
    }
}

} // namespace sightline::detail

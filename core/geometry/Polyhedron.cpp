#include "core/geometry/Polyhedron.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace sightline {
namespace {

Vec3d normalOf(const Vec4d& plane) {
    return {plane.x, plane.y, plane.z};
}

double planeValue(const Vec4d& plane, const Vec3d& p) {
    return glm::dot(normalOf(plane), p) + plane.w;
}

std::string numberText(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v + 0.0); // + 0.0: no "-0"
    return buf;
}

// Three planes with normals this close to coplanar (|det| of unit normals) do not meet in one
// well-defined point; their "vertex" would only be rounding noise.
constexpr double kMinTripleDet = 1e-12;

// #20's vertex list: every point where three planes meet and no plane is violated (by more
// than eps), duplicates (four or more planes through one vertex) merged.
std::vector<Vec3d> enumerateVertices(const std::vector<Vec4d>& planes, double eps) {
    std::vector<Vec3d> vertices;
    const std::size_t n = planes.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3d ni = normalOf(planes[i]);
        for (std::size_t j = i + 1; j < n; ++j) {
            const Vec3d nj = normalOf(planes[j]);
            const Vec3d ij = glm::cross(ni, nj);
            for (std::size_t k = j + 1; k < n; ++k) {
                const Vec3d nk = normalOf(planes[k]);
                const double det = glm::dot(ij, nk);
                if (std::abs(det) < kMinTripleDet) {
                    continue;
                }
                // Cramer's rule for n·p = −w on the three planes.
                const Vec3d p = -(planes[i].w * glm::cross(nj, nk) +
                                  planes[j].w * glm::cross(nk, ni) + planes[k].w * ij) /
                                det;
                bool inside = true;
                for (std::size_t m = 0; m < n && inside; ++m) {
                    inside = planeValue(planes[m], p) <= eps;
                }
                if (!inside) {
                    continue;
                }
                const bool known =
                    std::any_of(vertices.begin(), vertices.end(),
                                [&](const Vec3d& q) { return glm::length(q - p) <= 10 * eps; });
                if (!known) {
                    vertices.push_back(p);
                }
            }
        }
    }
    return vertices;
}

// A direction v ≠ 0 with n·v ≤ 0 for every normal: the set (if not empty) runs to infinity
// along it. The recession cone {v : n·v ≤ 0} is {0} exactly when there is none. If the normals
// do not span space, any v perpendicular to all of them is one; otherwise the cone is pointed
// and, were it more than {0}, would have an extreme ray on two independent planes n_i·v = 0,
// n_j·v = 0, i.e. along ±(n_i × n_j). So the pairs' cross products are the only candidates.
std::optional<Vec3d> recessionDirection(const std::vector<Vec4d>& planes) {
    constexpr double kTol = 1e-12;
    const std::size_t n = planes.size();
    double bestDet = 0;
    Vec3d someCross(0.0);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 1; j < n; ++j) {
            const Vec3d c = glm::cross(normalOf(planes[i]), normalOf(planes[j]));
            if (glm::length(c) > glm::length(someCross)) {
                someCross = c;
            }
            for (std::size_t k = j + 1; k < n; ++k) {
                bestDet = std::max(bestDet, std::abs(glm::dot(c, normalOf(planes[k]))));
            }
        }
    }
    if (bestDet < kMinTripleDet) {
        // Rank 2: the line along someCross is perpendicular to every normal. Rank 1: any
        // vector perpendicular to the one normal direction.
        if (glm::length(someCross) > kTol) {
            return glm::normalize(someCross);
        }
        const Vec3d n0 = normalOf(planes[0]);
        const Vec3d helper = std::abs(n0.x) < 0.5 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0);
        return glm::normalize(glm::cross(n0, helper));
    }
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 1; j < n; ++j) {
            const Vec3d c = glm::cross(normalOf(planes[i]), normalOf(planes[j]));
            const double len = glm::length(c);
            if (len <= kTol) {
                continue;
            }
            for (const Vec3d v : {c / len, -c / len}) {
                const bool recedes = std::all_of(planes.begin(), planes.end(), [&](const Vec4d& p) {
                    return glm::dot(normalOf(p), v) <= kTol;
                });
                if (recedes) {
                    return v;
                }
            }
        }
    }
    return std::nullopt;
}

// The vertices on plane k, sorted counter-clockwise about its normal.
std::vector<std::uint32_t> faceOf(const Vec4d& plane, const std::vector<Vec3d>& vertices,
                                  double eps) {
    std::vector<std::uint32_t> face;
    Vec3d centroid(0.0);
    for (std::size_t v = 0; v < vertices.size(); ++v) {
        if (std::abs(planeValue(plane, vertices[v])) <= 10 * eps) {
            face.push_back(std::uint32_t(v));
            centroid += vertices[v];
        }
    }
    if (face.size() < 3) {
        return {};
    }
    centroid /= double(face.size());
    // A right-handed frame (e1, e2, n): increasing angle runs counter-clockwise about n.
    const Vec3d n = normalOf(plane);
    const Vec3d helper = std::abs(n.x) < 0.5 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0);
    const Vec3d e1 = glm::normalize(glm::cross(n, helper)), e2 = glm::cross(n, e1);
    const auto angle = [&](std::uint32_t v) {
        const Vec3d r = vertices[v] - centroid;
        return std::atan2(glm::dot(r, e2), glm::dot(r, e1));
    };
    std::sort(face.begin(), face.end(),
              [&](std::uint32_t a, std::uint32_t b) { return angle(a) < angle(b); });
    return face;
}

} // namespace

double Polyhedron::value(const Vec3d& p) const {
    double worst = -std::numeric_limits<double>::infinity();
    for (const Vec4d& plane : planes) {
        worst = std::max(worst, planeValue(plane, p));
    }
    return worst;
}

PolyhedronShape makePolyhedron(const std::vector<Vec4d>& input) {
    if (input.size() < 4) {
        throw std::invalid_argument("a polyhedron needs at least 4 planes, got " +
                                    std::to_string(input.size()));
    }
    if (input.size() > kMaxPolyhedronPlanes) {
        throw std::invalid_argument("a polyhedron has at most " +
                                    std::to_string(kMaxPolyhedronPlanes) + " planes, got " +
                                    std::to_string(input.size()));
    }
    Polyhedron shape;
    double scale = 0; // the largest distance of a plane from the origin
    for (std::size_t k = 0; k < input.size(); ++k) {
        const Vec4d& p = input[k];
        if (!isFinite(p)) {
            throw std::invalid_argument("plane " + std::to_string(k) + " has a non-finite number");
        }
        const double len = glm::length(normalOf(p));
        if (!(len > 0) || !std::isfinite(len)) {
            throw std::invalid_argument("plane " + std::to_string(k) + " has a zero normal");
        }
        shape.planes.push_back(p / len);
        scale = std::max(scale, std::abs(p.w / len));
    }
    const auto& planes = shape.planes;
    if (const auto v = recessionDirection(planes)) {
        // Unbounded, unless empty: tell the two apart inside a box far beyond every plane.
        const double reach = 1e6 * std::max(scale, 1.0);
        std::vector<Vec4d> boxed = planes;
        for (int a = 0; a < 3; ++a) {
            for (double s : {-1.0, 1.0}) {
                Vec4d b(0.0);
                b[a] = s;
                b.w = -reach;
                boxed.push_back(b);
            }
        }
        if (enumerateVertices(boxed, 1e-10 * reach).empty()) {
            throw std::invalid_argument("the polyhedron is empty: no point satisfies every plane");
        }
        throw std::invalid_argument("the polyhedron is unbounded: it extends to infinity along [" +
                                    numberText(v->x) + ", " + numberText(v->y) + ", " +
                                    numberText(v->z) + "]");
    }
    // Bounded: scale > 0 unless every plane passes through the origin, which leaves the point 0.
    const double eps = 1e-10 * scale;
    shape.vertices = scale > 0 ? enumerateVertices(planes, eps) : std::vector<Vec3d>{};
    if (scale > 0 && shape.vertices.empty()) {
        throw std::invalid_argument("the polyhedron is empty: no point satisfies every plane");
    }
    for (const Vec3d& v : shape.vertices) {
        shape.bounds.expand(v);
    }
    Vec3d centroid(0.0);
    for (const Vec3d& v : shape.vertices) {
        centroid += v;
    }
    centroid /= double(std::max<std::size_t>(1, shape.vertices.size()));
    double volume = 0;
    for (const Vec4d& plane : planes) {
        shape.faces.push_back(faceOf(plane, shape.vertices, eps));
        const auto& f = shape.faces.back();
        for (std::size_t i = 1; i + 1 < f.size(); ++i) {
            const Vec3d a = shape.vertices[f[0]] - centroid, b = shape.vertices[f[i]] - centroid,
                        c = shape.vertices[f[i + 1]] - centroid;
            volume += glm::dot(a, glm::cross(b, c)) / 6;
        }
    }
    const double size = shape.vertices.empty() ? 0 : glm::length(shape.bounds.extent());
    if (shape.vertices.size() < 4 || !(volume > 1e-9 * size * size * size)) {
        throw std::invalid_argument(
            "the polyhedron has zero volume (its planes leave only a " +
            std::string(shape.vertices.size() < 3 ? "point or a segment" : "flat polygon") + ")");
    }
    return {std::make_shared<const Polyhedron>(std::move(shape))};
}

} // namespace sightline

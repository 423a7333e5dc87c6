#include "core/geometry/Tessellation.h"

#include "core/geometry/QuadricPolygonizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sightline {
namespace {

using detail::formatNumber;
using detail::MeshD;

// ---- Shared helpers ----

// How far rounding to float can move a vertex inside `box`: each coordinate by at most
// 2⁻²⁴·|x| (round to nearest). The chord-error budget reserves this much.
double floatRounding(const Box3d& box) {
    const Vec3d m = glm::max(glm::abs(box.min), glm::abs(box.max));
    return std::sqrt(3.0) * 0x1p-24 * std::max({m.x, m.y, m.z});
}

// The part of maxChordError left to the tessellation once the float rounding is reserved.
double chordBudget(const char* function, double maxChordError, double rounding) {
    if (!(maxChordError > 0) || !std::isfinite(maxChordError)) {
        throw std::invalid_argument(std::string(function) +
                                    ": maxChordError must be positive and finite, got " +
                                    formatNumber(maxChordError));
    }
    if (!std::isfinite(rounding)) {
        throw std::invalid_argument(std::string(function) + ": the shape's bounds must be finite");
    }
    // Keep at least half the budget for the tessellation itself.
    if (!(maxChordError > 2 * rounding)) {
        throw std::invalid_argument(std::string(function) + ": maxChordError " +
                                    formatNumber(maxChordError) +
                                    " is too small for float vertices this far from the origin "
                                    "(rounding alone moves them by up to " +
                                    formatNumber(rounding) + "; use more than twice that)");
    }
    return maxChordError - rounding;
}

TriangleMesh toFloat(const MeshD& mesh) {
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    TriangleMesh out;
    out.positions.reserve(mesh.positions.size());
    for (const Vec3d& p : mesh.positions) {
        if (!isFinite(p) || glm::any(glm::greaterThan(glm::abs(p), Vec3d(kFloatMax)))) {
            throw std::invalid_argument("tessellate: a vertex is outside the float range");
        }
        out.positions.emplace_back(p);
    }
    out.normals.reserve(mesh.normals.size());
    for (const Vec3d& n : mesh.normals) {
        out.normals.emplace_back(n); // unit length and finite by construction
    }
    out.triangles = mesh.triangles;
    return out;
}

// Unit vector along n, or `fallback` where n is zero or not finite.
Vec3d normalizeOr(const Vec3d& n, const Vec3d& fallback) {
    const double len = glm::length(n);
    return len > 0 && std::isfinite(len) ? n / len : fallback;
}

// A mirroring transform (negative determinant) turns counter-clockwise into clockwise.
bool mirrors(const Transform& t) {
    return glm::determinant(Mat3d(t.matrix())) < 0;
}

void flipWinding(std::vector<std::array<std::uint32_t, 3>>& triangles) {
    for (auto& tri : triangles) {
        std::swap(tri[1], tri[2]);
    }
}

// Applies renderFromObject to an object-space mesh: points, normals by the inverse transpose.
void transformMesh(MeshD& mesh, const Transform& t) {
    for (Vec3d& p : mesh.positions) {
        p = t.point(p);
    }
    for (Vec3d& n : mesh.normals) {
        n = normalizeOr(t.normal(n), Vec3d(0, 0, 1));
    }
    if (mirrors(t)) {
        flipWinding(mesh.triangles);
    }
}

// ---- Sphere ----

// The point of triangle abc nearest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3d closestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) {
        return a;
    }
    const Vec3d bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) {
        return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        return a + (d1 / (d1 - d3)) * ab;
    }
    const Vec3d cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) {
        return c;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        return a + (d2 / (d2 - d6)) * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    }
    const double denom = 1 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

// A triangle with its vertices on the unit sphere lies inside the ball, so its point farthest
// from the sphere is its point nearest the centre: the exact chord error is 1 − that distance.
double unitChordError(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    return 1 - glm::length(closestPointOnTriangle(Vec3d(0.0), a, b, c));
}

// The latitude/longitude grid: `lat` bands from the north pole (+z) down, 2·lat segments.
struct UvGrid {
    int lat;
    int lon() const { return 2 * lat; }
    Vec3d point(int ring, int segment) const {
        const double theta = kPi * ring / lat, phi = 2 * kPi * segment / lon();
        return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
    }
    std::size_t triangles() const { return 2 * std::size_t(lon()) * std::size_t(lat - 1); }
    // All triangles of a band are congruent (the band is rotationally symmetric), so one
    // quadrilateral per band gives the exact chord error of the whole grid.
    double chordError() const {
        double worst = 0;
        for (int r = 0; r < lat; ++r) {
            const Vec3d a = point(r, 0), b = point(r, 1), c = point(r + 1, 0), d = point(r + 1, 1);
            if (r > 0) {
                worst = std::max(worst, unitChordError(c, b, a));
            }
            if (r + 1 < lat) {
                worst = std::max(worst, unitChordError(c, d, b));
            }
        }
        return worst;
    }
};

MeshD sphereMesh(const SphereShape& sphere, double budget) {
    if (!isFinite(sphere.center) || !(sphere.radius > 0) || !std::isfinite(sphere.radius)) {
        throw std::invalid_argument("tessellateSphere: the radius must be positive and the "
                                    "centre finite");
    }
    const double target = budget / sphere.radius; // on the unit sphere
    // The smallest grid within the bound: an equatorial quad of side Δ has a chord error of
    // about Δ²/4, so start near lat = π/(2√target) and step to the exact minimum.
    int maxLat = 2;
    while (UvGrid{maxLat + 1}.triangles() <= kMaxTessellationTriangles) {
        ++maxLat;
    }
    const double guess = std::ceil(kPi / (2 * std::sqrt(std::min(target, 1.0))));
    UvGrid grid{std::clamp(int(guess), 2, maxLat)};
    while (grid.lat < maxLat && grid.chordError() > target) {
        ++grid.lat;
    }
    if (grid.chordError() > target) {
        throw std::invalid_argument("tessellateSphere: maxChordError " + formatNumber(budget) +
                                    " (relative " + formatNumber(target) + ") needs more than " +
                                    std::to_string(kMaxTessellationTriangles) +
                                    " triangles; use a larger one");
    }
    while (grid.lat > 2 && UvGrid{grid.lat - 1}.chordError() <= target) {
        --grid.lat;
    }

    MeshD mesh;
    const int lat = grid.lat, lon = grid.lon();
    mesh.normals.push_back({0, 0, 1});
    for (int r = 1; r < lat; ++r) {
        for (int s = 0; s < lon; ++s) {
            mesh.normals.push_back(grid.point(r, s));
        }
    }
    mesh.normals.push_back({0, 0, -1});
    for (const Vec3d& n : mesh.normals) {
        mesh.positions.push_back(sphere.center + sphere.radius * n);
    }
    const std::uint32_t south = std::uint32_t(mesh.positions.size() - 1);
    auto ring = [&](int r, int s) { return std::uint32_t(1 + (r - 1) * lon + s % lon); };
    // Counter-clockwise from outside: with rings a (upper) and c (lower), (c, d, b), (c, b, a).
    for (int s = 0; s < lon; ++s) {
        mesh.triangles.push_back({0, ring(1, s), ring(1, s + 1)});
        for (int r = 1; r + 1 < lat; ++r) {
            const std::uint32_t a = ring(r, s), b = ring(r, s + 1);
            const std::uint32_t c = ring(r + 1, s), d = ring(r + 1, s + 1);
            mesh.triangles.push_back({c, d, b});
            mesh.triangles.push_back({c, b, a});
        }
        mesh.triangles.push_back({south, ring(lat - 1, s + 1), ring(lat - 1, s)});
    }
    return mesh;
}

// ---- Box ----

MeshD boxMesh(const BoxShape& shape) {
    const Box3d& box = shape.box;
    MeshD mesh;
    if (box.empty()) {
        return mesh;
    }
    if (!isFinite(box.min) || !isFinite(box.max)) {
        throw std::invalid_argument("tessellateBox: the box must be finite");
    }
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3; // e_u × e_v = e_axis
        for (int side = 0; side < 2; ++side) {
            Vec3d normal(0.0);
            normal[axis] = side ? 1 : -1;
            const auto first = std::uint32_t(mesh.positions.size());
            // (0,0), (1,0), (1,1), (0,1) in (u, v) runs counter-clockwise about +e_axis; the
            // min face walks it backwards.
            static constexpr int kQuad[2][4][2] = {{{0, 0}, {0, 1}, {1, 1}, {1, 0}},
                                                   {{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
            for (const auto& uv : kQuad[side]) {
                Vec3d p;
                p[axis] = side ? box.max[axis] : box.min[axis];
                p[u] = uv[0] ? box.max[u] : box.min[u];
                p[v] = uv[1] ? box.max[v] : box.min[v];
                mesh.positions.push_back(p);
                mesh.normals.push_back(normal);
            }
            mesh.triangles.push_back({first, first + 1, first + 2});
            mesh.triangles.push_back({first, first + 2, first + 3});
        }
    }
    return mesh;
}

// ---- Plane ----

MeshD planeMesh(const Vec3d& normal, double offset, const Box3d& extent) {
    const double len = glm::length(normal);
    if (!(len > 0) || !std::isfinite(len) || !std::isfinite(offset)) {
        throw std::invalid_argument("tessellatePlane: the plane needs a finite, non-zero normal "
                                    "and a finite offset");
    }
    MeshD mesh;
    if (extent.empty()) {
        return mesh;
    }
    if (!isFinite(extent.min) || !isFinite(extent.max)) {
        throw std::invalid_argument("tessellatePlane: the extent must be a finite box");
    }
    const Vec3d n = normal / len;
    const double d = offset / len;
    const Vec3d m = glm::max(glm::abs(extent.min), glm::abs(extent.max));
    const double tol = 1e-12 * (std::max({m.x, m.y, m.z}) + std::abs(d));

    // Where the plane meets the box's edges: corners on the plane, and crossings of the edges
    // whose ends lie strictly on opposite sides (solved for the one coordinate that varies).
    double side[8];
    for (int i = 0; i < 8; ++i) {
        side[i] = glm::dot(n, extent.corner(i)) - d;
    }
    std::vector<Vec3d> points;
    auto add = [&](const Vec3d& p) {
        for (const Vec3d& q : points) {
            if (glm::distance(p, q) <= tol) {
                return;
            }
        }
        points.push_back(p);
    };
    for (int i = 0; i < 8; ++i) {
        if (std::abs(side[i]) <= tol) {
            add(extent.corner(i));
        }
    }
    for (int i = 0; i < 8; ++i) {
        for (int axis = 0; axis < 3; ++axis) {
            const int j = i | (1 << axis);
            if (j == i || std::abs(side[i]) <= tol || std::abs(side[j]) <= tol ||
                (side[i] < 0) == (side[j] < 0)) {
                continue;
            }
            Vec3d p = extent.corner(i);
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            p[axis] = std::clamp((d - n[u] * p[u] - n[v] * p[v]) / n[axis], extent.min[axis],
                                 extent.max[axis]);
            add(p);
        }
    }
    if (points.size() < 3) {
        return mesh;
    }
    // The points are the corners of a convex polygon: sort them by angle about the centroid in
    // a frame (e1, e2, n) that is right-handed, so the fan runs counter-clockwise about n.
    Vec3d centroid(0.0);
    for (const Vec3d& p : points) {
        centroid += p;
    }
    centroid /= double(points.size());
    const Vec3d helper = std::abs(n.x) < 0.5 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0);
    const Vec3d e1 = glm::normalize(glm::cross(n, helper)), e2 = glm::cross(n, e1);
    std::sort(points.begin(), points.end(), [&](const Vec3d& a, const Vec3d& b) {
        return std::atan2(glm::dot(a - centroid, e2), glm::dot(a - centroid, e1)) <
               std::atan2(glm::dot(b - centroid, e2), glm::dot(b - centroid, e1));
    });
    double area2 = 0;
    for (std::size_t i = 1; i + 1 < points.size(); ++i) {
        area2 += glm::dot(glm::cross(points[i] - points[0], points[i + 1] - points[0]), n);
    }
    if (!(area2 > tol * tol)) {
        return mesh; // the plane only touches an edge or a corner
    }
    mesh.positions = points;
    mesh.normals.assign(points.size(), n);
    for (std::uint32_t i = 1; i + 1 < points.size(); ++i) {
        mesh.triangles.push_back({0, i, i + 1});
    }
    return mesh;
}

// ---- Polyhedron ----

// Each face polygon fanned from its first vertex, with its own copies of the vertices and the
// plane's normal (flat, like the box). The faces are already counter-clockwise from outside.
MeshD polyhedronMesh(const PolyhedronShape& polyhedron) {
    if (!polyhedron.solid) {
        throw std::invalid_argument("tessellate: the polyhedron has no solid");
    }
    const Polyhedron& shape = *polyhedron.solid;
    MeshD mesh;
    for (std::size_t k = 0; k < shape.faces.size() && k < shape.planes.size(); ++k) {
        const auto& face = shape.faces[k];
        if (face.size() < 3) {
            continue;
        }
        const Vec3d n(shape.planes[k]);
        const auto first = std::uint32_t(mesh.positions.size());
        for (std::uint32_t v : face) {
            if (v >= shape.vertices.size()) {
                throw std::invalid_argument("tessellate: a polyhedron face indexes past its "
                                            "vertices");
            }
            mesh.positions.push_back(shape.vertices[v]);
            mesh.normals.push_back(n);
        }
        for (std::uint32_t i = 1; i + 1 < face.size(); ++i) {
            mesh.triangles.push_back({first, first + i, first + i + 1});
        }
    }
    return mesh;
}

// ---- Heightfield ----

// The grid points (x(i), f, z(j)), row by row, with the finite-difference normals; per cell
// (i, j) the diagonal from (i, j) to (i + 1, j + 1) and the triangles (00, 01, 11), (00, 11, 10),
// which run counter-clockwise seen from +y.
MeshD heightfieldMesh(const HeightfieldShape& shape) {
    if (!shape.field || shape.field->nx < 2 || shape.field->nz < 2 ||
        shape.field->heights.size() !=
            std::size_t(shape.field->nx) * std::size_t(shape.field->nz)) {
        throw std::invalid_argument("tessellate: the heightfield has no samples");
    }
    const Heightfield& h = *shape.field;
    MeshD mesh;
    mesh.positions.reserve(h.heights.size());
    mesh.normals.reserve(h.heights.size());
    for (int j = 0; j < h.nz; ++j) {
        for (int i = 0; i < h.nx; ++i) {
            mesh.positions.emplace_back(h.x(i), h.height(i, j), h.z(j));
            mesh.normals.push_back(h.normal(i, j));
        }
    }
    const auto nx = std::uint32_t(h.nx);
    mesh.triangles.reserve(2 * std::size_t(h.nx - 1) * std::size_t(h.nz - 1));
    for (std::uint32_t j = 0; j + 1 < std::uint32_t(h.nz); ++j) {
        for (std::uint32_t i = 0; i + 1 < nx; ++i) {
            const std::uint32_t v00 = j * nx + i, v10 = v00 + 1, v01 = v00 + nx, v11 = v01 + 1;
            mesh.triangles.push_back({v00, v01, v11});
            mesh.triangles.push_back({v00, v11, v10});
        }
    }
    return mesh;
}

// ---- Meshes ----

TriangleMesh transformedMesh(const MeshShape& shape, const Transform& t) {
    TriangleMesh out;
    if (!shape.mesh) {
        return out;
    }
    const TriangleMesh& in = *shape.mesh;
    for (const auto& tri : in.triangles) {
        for (std::uint32_t v : tri) {
            if (v >= in.positions.size()) {
                throw std::invalid_argument("tessellate: a mesh triangle indexes past its "
                                            "vertices");
            }
        }
    }
    MeshD mesh;
    mesh.triangles = in.triangles;
    for (const Vec3f& p : in.positions) {
        mesh.positions.emplace_back(p);
    }
    const bool keepNormals = shape.smooth && in.normals.size() == in.positions.size();
    if (keepNormals) {
        for (const Vec3f& n : in.normals) {
            mesh.normals.emplace_back(n);
        }
    }
    // Zero input normals would come out as (0, 0, 1) here; they are replaced below.
    transformMesh(mesh, t);
    out = toFloat(mesh);
    if (!shape.smooth) {
        out.normals.clear();
        return out;
    }
    if (!keepNormals) {
        out.computeSmoothNormals();
        return out;
    }
    // Keep the file's normals, except those that were zero or not finite: give those the
    // area-weighted average of their faces.
    TriangleMesh averaged;
    bool computed = false;
    for (std::size_t v = 0; v < in.normals.size(); ++v) {
        const float len = glm::length(in.normals[v]);
        if (!(len > 0) || !std::isfinite(len)) {
            if (!computed) {
                averaged.positions = out.positions;
                averaged.triangles = out.triangles;
                averaged.computeSmoothNormals();
                computed = true;
            }
            out.normals[v] = averaged.normals[v];
        }
    }
    return out;
}

} // namespace

// ---- The public functions ----

TriangleMesh tessellateSphere(const SphereShape& sphere, double maxChordError) {
    const Box3d box{sphere.center - Vec3d(sphere.radius), sphere.center + Vec3d(sphere.radius)};
    const double budget = chordBudget("tessellateSphere", maxChordError, floatRounding(box));
    return toFloat(sphereMesh(sphere, budget));
}

TriangleMesh tessellateBox(const BoxShape& box) {
    return toFloat(boxMesh(box));
}

TriangleMesh tessellatePlane(const PlaneShape& plane, const Box3d& extent) {
    return toFloat(planeMesh(plane.normal, plane.offset, extent));
}

TriangleMesh tessellateQuadric(const QuadricShape& quadric, double maxChordError) {
    const double budget =
        chordBudget("tessellateQuadric", maxChordError, floatRounding(quadric.bounds));
    return toFloat(detail::polygonizeQuadric(quadric, budget));
}

TriangleMesh tessellatePolyhedron(const PolyhedronShape& polyhedron) {
    return toFloat(polyhedronMesh(polyhedron));
}

TriangleMesh tessellateHeightfield(const HeightfieldShape& heightfield) {
    return toFloat(heightfieldMesh(heightfield));
}

TriangleMesh tessellate(const SceneObject& object, double maxChordError, const Box3d& planeExtent) {
    const Transform& t = object.renderFromObject;
    for (int c = 0; c < 4; ++c) {
        if (!isFinite(t.matrix()[c]) || !isFinite(t.inverseMatrix()[c])) {
            throw std::invalid_argument("tessellate: the transform is not finite");
        }
    }
    if (const auto* plane = std::get_if<PlaneShape>(&object.shape)) {
        // Move the plane, not the extent: the normal by the inverse transpose, and one point.
        const Vec3d n = normalizeOr(t.normal(plane->normal), Vec3d(0.0));
        const Vec3d onPlane =
            t.point(plane->normal * (plane->offset / glm::dot(plane->normal, plane->normal)));
        return toFloat(planeMesh(n, glm::dot(n, onPlane), planeExtent));
    }
    if (const auto* mesh = std::get_if<MeshShape>(&object.shape)) {
        return transformedMesh(*mesh, t);
    }
    if (const auto* box = std::get_if<BoxShape>(&object.shape)) {
        MeshD m = boxMesh(*box);
        transformMesh(m, t);
        return toFloat(m);
    }
    if (const auto* polyhedron = std::get_if<PolyhedronShape>(&object.shape)) {
        MeshD m = polyhedronMesh(*polyhedron);
        transformMesh(m, t);
        return toFloat(m);
    }
    if (const auto* heightfield = std::get_if<HeightfieldShape>(&object.shape)) {
        MeshD m = heightfieldMesh(*heightfield);
        transformMesh(m, t);
        return toFloat(m);
    }
    // Curved shapes: an affine map stretches distances by at most maxStretch(), so an
    // object-space bound of (budget / stretch) keeps the world-space error within the budget.
    const double stretch = t.maxStretch();
    if (!(stretch > 0) || !std::isfinite(stretch)) {
        throw std::invalid_argument("tessellate: the transform is singular");
    }
    const double budget =
        chordBudget("tessellate", maxChordError, floatRounding(object.worldBounds())) / stretch;
    MeshD m = std::holds_alternative<SphereShape>(object.shape)
                  ? sphereMesh(std::get<SphereShape>(object.shape), budget)
                  : detail::polygonizeQuadric(std::get<QuadricShape>(object.shape), budget);
    transformMesh(m, t);
    return toFloat(m);
}

} // namespace sightline

// Tessellation (core/geometry/Tessellation.h) against independent oracles: exact distances where the
// surface has a closed form (sphere, circular cone), analytic areas, and otherwise the
// foot-point iteration on the implicit surface written out by hand here, never from the
// coefficient array or the implementation's own error estimate.
#include "core/geometry/Tessellation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <utility>

namespace sightline {
namespace {

// ---- Mesh checks ----

Vec3d vertex(const TriangleMesh& m, std::uint32_t v) {
    return Vec3d(m.positions[v]);
}

Vec3d crossOf(const TriangleMesh& m, std::size_t t) {
    const auto& tri = m.triangles[t];
    const Vec3d a = vertex(m, tri[0]);
    return glm::cross(vertex(m, tri[1]) - a, vertex(m, tri[2]) - a);
}

double area(const TriangleMesh& m) {
    double sum = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        sum += 0.5 * glm::length(crossOf(m, t));
    }
    return sum;
}

// Calls visit(p) at the points (i·a + j·b + l·c)/k of every triangle, vertices and edges too.
template <typename Visit>
void forEachSample(const TriangleMesh& m, int k, Visit visit) {
    for (const auto& tri : m.triangles) {
        const Vec3d a = vertex(m, tri[0]), b = vertex(m, tri[1]), c = vertex(m, tri[2]);
        for (int i = 0; i <= k; ++i) {
            for (int j = 0; i + j <= k; ++j) {
                visit((double(i) * a + double(j) * b + double(k - i - j) * c) / double(k));
            }
        }
    }
}

// Closed and consistently oriented: every directed edge once, and its reverse once.
::testing::AssertionResult isClosed(const TriangleMesh& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const auto& tri : m.triangles) {
        for (int e = 0; e < 3; ++e) {
            ++directed[{tri[e], tri[(e + 1) % 3]}];
        }
    }
    for (const auto& [edge, count] : directed) {
        const auto reverse = directed.find({edge.second, edge.first});
        if (count != 1 || reverse == directed.end() || reverse->second != 1) {
            return ::testing::AssertionFailure()
                   << "edge " << edge.first << "-" << edge.second << " used " << count
                   << " times, reverse " << (reverse == directed.end() ? 0 : reverse->second)
                   << " times";
        }
    }
    return ::testing::AssertionSuccess();
}

// The mesh with vertices at equal positions merged (for flat shapes, which duplicate them).
TriangleMesh welded(const TriangleMesh& m) {
    std::map<std::array<float, 3>, std::uint32_t> index;
    TriangleMesh out;
    std::vector<std::uint32_t> remap;
    for (const Vec3f& p : m.positions) {
        const auto [it, added] =
            index.insert({{p.x, p.y, p.z}, std::uint32_t(out.positions.size())});
        if (added) {
            out.positions.push_back(p);
        }
        remap.push_back(it->second);
    }
    for (const auto& tri : m.triangles) {
        out.triangles.push_back({remap[tri[0]], remap[tri[1]], remap[tri[2]]});
    }
    return out;
}

void expectUnitFiniteNormals(const TriangleMesh& m) {
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (const Vec3f& n : m.normals) {
        ASSERT_TRUE(isFinite(n));
        ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
    }
    for (const Vec3f& p : m.positions) {
        ASSERT_TRUE(isFinite(p));
    }
}

// ---- Distance oracles ----

struct Implicit {
    std::function<double(const Vec3d&)> f;
    std::function<Vec3d(const Vec3d&)> grad;
};

// Newton steps along the gradient onto f = 0.
Vec3d projectOnto(const Implicit& s, Vec3d x) {
    for (int i = 0; i < 50; ++i) {
        const double fx = s.f(x);
        const Vec3d g = s.grad(x);
        const double g2 = glm::dot(g, g);
        if (fx == 0 || !(g2 > 0)) {
            break;
        }
        const Vec3d step = (fx / g2) * g;
        x -= step;
        if (glm::length(step) <= 4e-16 * (1 + glm::length(x))) {
            break;
        }
    }
    return x;
}

// The distance from p to the surface: alternate projecting onto it and sliding along the
// tangent plane towards p, until p − x is normal to the surface at x (the foot point). x is a
// surface point, so the result is never below the true distance.
double footPointDistance(const Implicit& s, const Vec3d& p) {
    Vec3d x = projectOnto(s, p);
    for (int i = 0; i < 200; ++i) {
        const Vec3d g = s.grad(x);
        const double len = glm::length(g);
        if (!(len > 0)) {
            break;
        }
        const Vec3d n = g / len, v = p - x, t = v - glm::dot(v, n) * n;
        if (glm::length(t) <= 1e-10 * glm::length(v) + 1e-15 * glm::length(x)) {
            break;
        }
        x = projectOnto(s, x + t);
    }
    return glm::distance(p, x);
}

// The same bound, cheaper: where the plain projection already lands within `accept` of p, that
// surface point is taken (still a bound from above); only samples beyond it get the foot point.
double distanceBound(const Implicit& s, const Vec3d& p, double accept) {
    const double projected = glm::distance(p, projectOnto(s, p));
    return projected <= accept ? projected : std::min(projected, footPointDistance(s, p));
}

// ---- Sphere ----

TEST(TessellateSphere, WithinChordErrorClosedOutward) {
    for (double r : {1e-3, 1.0, 1e4}) {
        for (double relative : {3e-2, 1e-3}) {
            const double eps = relative * r;
            const SphereShape sphere{Vec3d(0.5, -2, 3) * r, r};
            const TriangleMesh m = tessellateSphere(sphere, eps);
            SCOPED_TRACE(testing::Message() << "r = " << r << ", eps = " << eps);
            ASSERT_GT(m.triangleCount(), 0u);
            expectUnitFiniteNormals(m);
            const double rounding = 0x1p-23 * (r + glm::length(sphere.center));
            for (std::size_t v = 0; v < m.positions.size(); ++v) {
                const Vec3d d = vertex(m, std::uint32_t(v)) - sphere.center;
                ASSERT_NEAR(glm::length(d), r, rounding);
                ASSERT_GT(glm::dot(Vec3d(m.normals[v]), glm::normalize(d)), 1 - 1e-6);
            }
            double worst = 0;
            forEachSample(m, 6, [&](const Vec3d& p) {
                worst = std::max(worst, std::abs(glm::distance(p, sphere.center) - r));
            });
            EXPECT_LE(worst, eps);
            EXPECT_GT(worst, 0.3 * eps) << "far finer than asked";
            for (std::size_t t = 0; t < m.triangleCount(); ++t) {
                const Vec3d centroid =
                    (vertex(m, m.triangles[t][0]) + vertex(m, m.triangles[t][1]) +
                     vertex(m, m.triangles[t][2])) /
                    3.0;
                ASSERT_GT(glm::dot(crossOf(m, t), centroid - sphere.center), 0) << t;
            }
            EXPECT_TRUE(isClosed(m));
            // Inscribed and convex: below the sphere's area, and above it shrunk by the chord
            // error (projecting the mesh centrally onto the sphere covers it).
            const double exact = 4 * kPi * r * r;
            EXPECT_LE(area(m), exact);
            EXPECT_GE(area(m), exact * (1 - relative) * (1 - relative));
        }
    }
}

TEST(TessellateSphere, AreaConvergesAndBadInputThrows) {
    double previous = 0;
    for (double eps : {1e-1, 1e-2, 1e-3, 1e-4}) {
        const double a = area(tessellateSphere({Vec3d(0), 1}, eps));
        EXPECT_GT(a, previous);
        EXPECT_NEAR(a, 4 * kPi, 4 * kPi * 2 * eps);
        previous = a;
    }
    EXPECT_THROW(tessellateSphere({Vec3d(0), 1}, 0), std::invalid_argument);
    EXPECT_THROW(tessellateSphere({Vec3d(0), 1}, -1), std::invalid_argument);
    EXPECT_THROW(tessellateSphere({Vec3d(0), 1}, 1e-7), std::invalid_argument); // over the cap
    EXPECT_THROW(tessellateSphere({Vec3d(0), 0}, 1e-3), std::invalid_argument);
}

// ---- Box ----

TEST(TessellateBox, ExactClosedOutward) {
    const BoxShape box{{Vec3d(-1, 0, 2), Vec3d(3, 0.5, 2.25)}};
    const TriangleMesh m = tessellateBox(box);
    ASSERT_EQ(m.triangleCount(), 12u);
    expectUnitFiniteNormals(m);
    const double a = 4, b = 0.5, c = 0.25;
    EXPECT_NEAR(area(m), 2 * (a * b + b * c + c * a), 1e-12);
    EXPECT_TRUE(isClosed(welded(m))); // faces have their own vertices: compare positions
    for (std::size_t t = 0; t < 12; ++t) {
        const auto& tri = m.triangles[t];
        const Vec3d n = glm::normalize(crossOf(m, t));
        const Vec3d centroid =
            (vertex(m, tri[0]) + vertex(m, tri[1]) + vertex(m, tri[2])) / 3.0 - box.box.center();
        EXPECT_GT(glm::dot(n, centroid), 0);
        for (std::uint32_t v : tri) {
            EXPECT_NEAR(glm::distance(Vec3d(m.normals[v]), n), 0, 1e-6);
            EXPECT_TRUE(box.box.contains(vertex(m, v)));
        }
    }
    EXPECT_EQ(tessellateBox(BoxShape{}).triangleCount(), 0u);
}

// ---- Plane ----

void expectPlanePolygon(const TriangleMesh& m, const Vec3d& n, double offset) {
    expectUnitFiniteNormals(m);
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        EXPECT_NEAR(glm::dot(vertex(m, std::uint32_t(v)), n), offset, 1e-6);
        EXPECT_NEAR(glm::distance(Vec3d(m.normals[v]), n), 0, 1e-6);
    }
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        EXPECT_GT(glm::dot(crossOf(m, t), n), 0);
    }
}

TEST(TessellatePlane, ExactPolygons) {
    const Box3d extent{Vec3d(-1, 0, -1), Vec3d(2, 1, 1)};
    const TriangleMesh rect = tessellatePlane({Vec3d(0, 0, 1), 0.3}, extent);
    expectPlanePolygon(rect, Vec3d(0, 0, 1), 0.3);
    EXPECT_NEAR(area(rect), 3.0 * 1.0, 1e-12);

    // Through a cube's centre, normal (1, 1, 1): the regular hexagon of side a/√2, whose area
    // is (3√3/2)·(a/√2)² = (3√3/4)·a².
    const double a = 2;
    const Box3d cube{Vec3d(0), Vec3d(a)};
    const Vec3d n = glm::normalize(Vec3d(1, 1, 1));
    const TriangleMesh hexagon = tessellatePlane({n, glm::dot(n, cube.center())}, cube);
    expectPlanePolygon(hexagon, n, glm::dot(n, cube.center()));
    EXPECT_EQ(hexagon.positions.size(), 6u);
    EXPECT_NEAR(area(hexagon), 3 * std::sqrt(3.0) / 4 * a * a, 1e-12);

    // Lying in a face, a corner's triangle, touching only a corner, missing.
    EXPECT_NEAR(area(tessellatePlane({Vec3d(0, 0, 1), a}, cube)), a * a, 1e-12);
    EXPECT_NEAR(area(tessellatePlane({n, n.x * a}, cube)), std::sqrt(3.0) / 2 * a * a, 1e-12);
    EXPECT_EQ(tessellatePlane({n, 0}, cube).triangleCount(), 0u);
    EXPECT_EQ(tessellatePlane({n, 10}, cube).triangleCount(), 0u);
    EXPECT_EQ(tessellatePlane({n, 0}, Box3d{}).triangleCount(), 0u);
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THROW(tessellatePlane({n, 0}, Box3d{Vec3d(-inf), Vec3d(inf)}), std::invalid_argument);
}

// ---- Quadrics ----

struct QuadricCase {
    const char* name;
    std::array<double, 10> coefficients; // a1 a2 a3 b1(yz) b2(xz) b3(xy) c1 c2 c3 d
    Box3d bounds;
    Implicit surface;                                  // the same surface, written out
    std::function<double(const Vec3d&)> exactDistance; // where a closed form exists
};

// The rotated ellipsoid |D⁻¹·Rᵀ·p| = 1: its coefficients come from M = R·D⁻²·Rᵀ (with the
// cross terms doubled), the oracle evaluates the product directly.
QuadricCase rotatedEllipsoid() {
    const Mat3d r = Mat3d(glm::rotate(Mat4d(1.0), radians(30.0), glm::normalize(Vec3d(1, 2, 3))));
    const Vec3d axes(1.0, 0.7, 0.5);
    const Mat3d inv2(1 / (axes.x * axes.x), 0, 0, 0, 1 / (axes.y * axes.y), 0, 0, 0,
                     1 / (axes.z * axes.z));
    const Mat3d m = r * inv2 * glm::transpose(r);
    QuadricCase c{"ellipsoid",
                  {m[0][0], m[1][1], m[2][2], 2 * m[1][2], 2 * m[0][2], 2 * m[0][1], 0, 0, 0, -1},
                  {Vec3d(-1.05), Vec3d(1.05)},
                  {},
                  {}};
    const Mat3d rt = glm::transpose(r);
    c.surface.f = [=](const Vec3d& p) {
        const Vec3d q = rt * p / axes;
        return glm::dot(q, q) - 1;
    };
    c.surface.grad = [=](const Vec3d& p) { return 2.0 * (r * ((rt * p) / (axes * axes))); };
    return c;
}

// Distance to the cone x² + y² = z² (apex `a`): in the meridian half-plane (ρ, z) the surface
// is the two rays (t, ±t), t ≥ 0.
double coneDistance(const Vec3d& p, const Vec3d& apex) {
    const Vec3d q = p - apex;
    const Vec2d m(std::hypot(q.x, q.y), q.z);
    double best = std::numeric_limits<double>::infinity();
    for (double s : {1.0, -1.0}) {
        const Vec2d dir = Vec2d(1, s) / std::sqrt(2.0);
        best = std::min(best, glm::distance(m, std::max(0.0, glm::dot(m, dir)) * dir));
    }
    return best;
}

std::vector<QuadricCase> quadricCases() {
    std::vector<QuadricCase> cases;
    cases.push_back(rotatedEllipsoid());
    cases.push_back({"elliptic cylinder",
                     {1 / 0.64, 4, 0, 0, 0, 0, 0, 0, 0, -1},
                     {Vec3d(-1), Vec3d(1)},
                     {[](const Vec3d& p) { return p.x * p.x / 0.64 + p.y * p.y * 4 - 1; },
                      [](const Vec3d& p) { return Vec3d(2 * p.x / 0.64, 8 * p.y, 0); }},
                     {}});
    // The apex is off the grid lines here; the origin (on them) is covered by the area test.
    const Vec3d apex(0.13, -0.21, 0.07);
    cases.push_back({"cone",
                     {1, 1, -1, 0, 0, 0, -2 * apex.x, -2 * apex.y, 2 * apex.z,
                      apex.x * apex.x + apex.y * apex.y - apex.z * apex.z},
                     {Vec3d(-1), Vec3d(1)},
                     {[=](const Vec3d& p) {
                          const Vec3d q = p - apex;
                          return q.x * q.x + q.y * q.y - q.z * q.z;
                      },
                      [=](const Vec3d& p) {
                          const Vec3d q = p - apex;
                          return Vec3d(2 * q.x, 2 * q.y, -2 * q.z);
                      }},
                     [=](const Vec3d& p) { return coneDistance(p, apex); }});
    cases.push_back({"elliptic paraboloid",
                     {1, 2, 0, 0, 0, 0, 0, 0, -1, 0},
                     {Vec3d(-1, -1, -0.1), Vec3d(1, 1, 1.5)},
                     {[](const Vec3d& p) { return p.x * p.x + 2 * p.y * p.y - p.z; },
                      [](const Vec3d& p) { return Vec3d(2 * p.x, 4 * p.y, -1); }},
                     {}});
    cases.push_back({"hyperbolic paraboloid",
                     {0, 0, 0, 0, 0, 1, 0, 0, -1, 0}, // z = xy
                     {Vec3d(-1), Vec3d(1)},
                     {[](const Vec3d& p) { return p.x * p.y - p.z; },
                      [](const Vec3d& p) { return Vec3d(p.y, p.x, -1); }},
                     {}});
    cases.push_back({"hyperboloid of one sheet",
                     {1, 2, -1, 0, 0, 0, 0, 0, 0, -0.25},
                     {Vec3d(-1), Vec3d(1)},
                     {[](const Vec3d& p) { return p.x * p.x + 2 * p.y * p.y - p.z * p.z - 0.25; },
                      [](const Vec3d& p) { return Vec3d(2 * p.x, 4 * p.y, -2 * p.z); }},
                     {}});
    cases.push_back({"hyperboloid of two sheets",
                     {-1, -1, 1, 0, 0, 0, 0, 0, 0, -0.25},
                     {Vec3d(-1), Vec3d(1)},
                     {[](const Vec3d& p) { return p.z * p.z - p.x * p.x - p.y * p.y - 0.25; },
                      [](const Vec3d& p) { return Vec3d(-2 * p.x, -2 * p.y, 2 * p.z); }},
                     {}});
    return cases;
}

QuadricShape shapeOf(const QuadricCase& c) {
    QuadricShape q;
    q.coefficients = c.coefficients;
    q.bounds = c.bounds;
    return q;
}

// Everything a tessellation of the surface must satisfy; returns the largest sampled distance.
double checkSurfaceMesh(const TriangleMesh& m, const Implicit& s, const Box3d& bounds, double eps,
                        const std::function<double(const Vec3d&)>& exact = {}) {
    EXPECT_GT(m.triangleCount(), 0u);
    expectUnitFiniteNormals(m);
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const Vec3d p = vertex(m, std::uint32_t(v));
        EXPECT_TRUE(p.x >= bounds.min.x - 1e-6 && p.x <= bounds.max.x + 1e-6 &&
                    p.y >= bounds.min.y - 1e-6 && p.y <= bounds.max.y + 1e-6 &&
                    p.z >= bounds.min.z - 1e-6 && p.z <= bounds.max.z + 1e-6)
            << p.x << " " << p.y << " " << p.z;
        const Vec3d g = s.grad(p);
        const double len = glm::length(g);
        EXPECT_LE(std::abs(s.f(p)), 1e-5 * len + 1e-12) << "vertex off the surface";
        if (len > 1e-3) { // away from a cone's apex the normal is the gradient's direction
            EXPECT_GT(glm::dot(Vec3d(m.normals[v]), g / len), 0.9999);
        }
    }
    // Outward = along ∇f, wherever that is defined: not at a cone's apex, where a tiny
    // triangle can touch both nappes (its vertices' gradients then disagree), and not for
    // zero-area triangles (three surface points on a grid line, as on the cone's generators
    // through an apex on the grid). A sliver whose vertices lie almost along a curve on the
    // surface can stand nearly perpendicular to it, so its normal may tilt a little past 90°;
    // a flipped triangle would point against ∇f. Area-weighted, the normals follow ∇f closely.
    double weighted = 0, total = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const auto& tri = m.triangles[t];
        const Vec3d a = vertex(m, tri[0]), b = vertex(m, tri[1]), c = vertex(m, tri[2]);
        const Vec3d ga = s.grad(a), gb = s.grad(b), gc = s.grad(c), n = crossOf(m, t);
        if (glm::dot(ga, gb) > 0 && glm::dot(gb, gc) > 0 && glm::dot(gc, ga) > 0 &&
            glm::length(n) > 1e-12) {
            const double cosine =
                glm::dot(glm::normalize(n), glm::normalize(s.grad((a + b + c) / 3.0)));
            EXPECT_GT(cosine, -0.25) << "triangle " << t << " faces inward";
            weighted += glm::length(n) * cosine;
            total += glm::length(n);
        }
    }
    EXPECT_GT(weighted, 0.99 * total);
    double worst = 0;
    forEachSample(m, 5, [&](const Vec3d& p) {
        const double d = exact ? exact(p) : distanceBound(s, p, 0.5 * eps);
        worst = std::max(worst, d);
    });
    EXPECT_LE(worst, eps);
    return worst;
}

TEST(TessellateQuadric, OracleAgreesWithClosedForms) {
    // The foot-point oracle against exact distances to a sphere and a cone, near the surface.
    const Implicit sphere{[](const Vec3d& p) { return glm::dot(p, p) - 1; },
                          [](const Vec3d& p) { return 2.0 * p; }};
    const Implicit cone{[](const Vec3d& p) { return p.x * p.x + p.y * p.y - p.z * p.z; },
                        [](const Vec3d& p) { return Vec3d(2 * p.x, 2 * p.y, -2 * p.z); }};
    for (int i = 0; i < 200; ++i) {
        const double u = 0.37 * i, v = 0.11 * i + 0.3, off = 0.01 * std::sin(1.7 * i);
        const Vec3d dir(std::cos(u) * std::sin(v), std::sin(u) * std::sin(v), std::cos(v));
        const Vec3d p = (1 + off) * dir;
        EXPECT_NEAR(footPointDistance(sphere, p), std::abs(off), 1e-12);
        const Vec3d q(std::cos(u) * 0.6 + off, std::sin(u) * 0.6, 0.6 - off * 0.5);
        EXPECT_NEAR(footPointDistance(cone, q), coneDistance(q, Vec3d(0)), 1e-12);
    }
}

TEST(TessellateQuadric, EveryKindWithinChordError) {
    const double eps = 1e-2;
    for (const QuadricCase& c : quadricCases()) {
        SCOPED_TRACE(c.name);
        const TriangleMesh m = tessellateQuadric(shapeOf(c), eps);
        const double worst = checkSurfaceMesh(m, c.surface, c.bounds, eps, c.exactDistance);
        RecordProperty(std::string(c.name) + " max distance / eps", std::to_string(worst / eps));
        if (std::string(c.name) == "ellipsoid") {
            EXPECT_TRUE(isClosed(m)); // fully inside its bounds
        }
    }
}

TEST(TessellateQuadric, AreasOfSphereAndCylinder) {
    for (double eps : {2e-2, 4e-3}) {
        // Vertices on the surface and triangles inside: projecting radially onto the surface
        // covers it and stretches by at most r / (r − eps).
        const double r = 0.8;
        const TriangleMesh sphere =
            tessellateQuadric({{1, 1, 1, 0, 0, 0, 0, 0, 0, -r * r}, {Vec3d(-1), Vec3d(1)}}, eps);
        EXPECT_TRUE(isClosed(sphere));
        const double sphereArea = 4 * kPi * r * r;
        EXPECT_GE(area(sphere), sphereArea * (1 - eps / r) * (1 - eps / r));
        EXPECT_LE(area(sphere), sphereArea * (1 + eps / r));

        const double h = 0.7;
        const TriangleMesh tube =
            tessellateQuadric({{1, 1, 0, 0, 0, 0, 0, 0, 0, -r * r},
                               {Vec3d(-2 * r, -2 * r, -h), Vec3d(2 * r, 2 * r, h)}},
                              eps);
        const double lateral = 2 * kPi * r * 2 * h;
        EXPECT_GE(area(tube), lateral * (1 - eps / r));
        EXPECT_LE(area(tube), lateral * (1 + eps / r));
        for (const Vec3f& p : tube.positions) {
            EXPECT_NEAR(std::hypot(double(p.x), double(p.y)), r, 1e-6);
        }
    }
}

TEST(TessellateQuadric, ConeApexOnTheGridAndDegenerateQuadrics) {
    const double eps = 1e-2;
    // The apex at the origin is a grid vertex: many triangles meet there, none is NaN.
    const TriangleMesh cone =
        tessellateQuadric({{1, 1, -1, 0, 0, 0, 0, 0, 0, 0}, {Vec3d(-1), Vec3d(1)}}, eps);
    const Implicit coneSurface{[](const Vec3d& p) { return p.x * p.x + p.y * p.y - p.z * p.z; },
                               [](const Vec3d& p) { return Vec3d(2 * p.x, 2 * p.y, -2 * p.z); }};
    checkSurfaceMesh(cone, coneSurface, {Vec3d(-1), Vec3d(1)}, eps,
                     [](const Vec3d& p) { return coneDistance(p, Vec3d(0)); });
    // Inside the cube |z| ≤ 1 keeps ρ = |z| ≤ 1: two whole nappes, each π·1·√2 (radius ×
    // slant height). Inscribed, so within a relative 2·eps / r at the rim.
    EXPECT_NEAR(area(cone), 2 * kPi * std::sqrt(2.0), 2 * kPi * std::sqrt(2.0) * 2 * eps);

    // x² = 1/4: two planes; (x − 0.3)² = 0: a double plane (no sign change, polygonised
    // through its linear factor).
    const TriangleMesh planes =
        tessellateQuadric({{1, 0, 0, 0, 0, 0, 0, 0, 0, -0.25}, {Vec3d(-1), Vec3d(1)}}, eps);
    EXPECT_NEAR(area(planes), 8, 1e-9);
    const TriangleMesh doublePlane =
        tessellateQuadric({{1, 0, 0, 0, 0, 0, -0.6, 0, 0, 0.09}, {Vec3d(-1), Vec3d(1)}}, eps);
    EXPECT_NEAR(area(doublePlane), 4, 1e-9);
    for (const Vec3f& p : doublePlane.positions) {
        EXPECT_NEAR(p.x, 0.3f, 1e-6f);
    }
    // No real points, and a flat box: empty.
    EXPECT_EQ(tessellateQuadric({{1, 1, 1, 0, 0, 0, 0, 0, 0, 1}, {Vec3d(-1), Vec3d(1)}}, eps)
                  .triangleCount(),
              0u);
    EXPECT_EQ(tessellateQuadric(
                  {{1, 1, 1, 0, 0, 0, 0, 0, 0, -1}, {Vec3d(-1, -1, 0), Vec3d(1, 1, 0)}}, eps)
                  .triangleCount(),
              0u);
}

TEST(TessellateQuadric, SmallFeaturesAreFoundAndBadInputThrows) {
    // A sphere of radius 0.02 in a box 100 times larger hides inside one cell of the first grid.
    const double r = 0.02, eps = 1e-3;
    const TriangleMesh small = tessellateQuadric(
        {{1, 1, 1, 0, 0, 0, -0.62, 0, 0, 0.31 * 0.31 - r * r}, {Vec3d(-1), Vec3d(1)}}, eps);
    ASSERT_GT(small.triangleCount(), 0u);
    EXPECT_TRUE(isClosed(small));
    EXPECT_GE(area(small), 4 * kPi * r * r * (1 - eps / r) * (1 - eps / r));

    const QuadricShape unit{{1, 1, 1, 0, 0, 0, 0, 0, 0, -1}, {Vec3d(-1), Vec3d(1)}};
    EXPECT_THROW(tessellateQuadric(unit, 0), std::invalid_argument);
    EXPECT_THROW(tessellateQuadric(unit, 1e-9), std::invalid_argument); // over the cap, fast
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THROW(tessellateQuadric({unit.coefficients, {Vec3d(-inf), Vec3d(inf)}}, 1e-2),
                 std::invalid_argument);
    EXPECT_THROW(tessellateQuadric({{}, unit.bounds}, 1e-2), std::invalid_argument);
}

// ---- World space ----

SceneObject makeObject(Shape shape, const Transform& t) {
    SceneObject object;
    object.shape = std::move(shape);
    object.renderFromObject = t;
    return object;
}

// Scale (non-uniformly), rotate, translate; `mirror` flips x first.
Transform testTransform(bool mirror) {
    return Transform::scale(Vec3d(mirror ? -1.5 : 1.5, 0.5, 2.0))
        .then(Transform::rotate(Vec3d(1, 1, 0.3), 35))
        .then(Transform::translate(Vec3d(1, -2, 0.5)));
}

// y = M·x + b written out (glm's operators are slow in the Debug + sanitizer build).
struct Affine {
    double m[3][3], b[3];
    Vec3d operator()(const Vec3d& x) const {
        return {m[0][0] * x.x + m[0][1] * x.y + m[0][2] * x.z + b[0],
                m[1][0] * x.x + m[1][1] * x.y + m[1][2] * x.z + b[1],
                m[2][0] * x.x + m[2][1] * x.y + m[2][2] * x.z + b[2]};
    }
};

// The object-space surface seen through the transform: f(T⁻¹P), ∇ = T⁻ᵀ·∇f(T⁻¹P).
Implicit worldSurface(const Implicit& object, const Transform& t) {
    const Mat4d inv = t.inverseMatrix(); // column-major: inv[column][row]
    Affine toObject{}, normalMap{};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            toObject.m[r][c] = inv[c][r];
            normalMap.m[r][c] = inv[r][c]; // the transpose
        }
        toObject.b[r] = inv[3][r];
        normalMap.b[r] = 0;
    }
    return {[=](const Vec3d& p) { return object.f(toObject(p)); },
            [=](const Vec3d& p) { return normalMap(object.grad(toObject(p))); }};
}

TEST(Tessellate, WorldSpaceChordErrorUnderTransform) {
    const double eps = 2e-2;
    for (bool mirror : {false, true}) {
        SCOPED_TRACE(mirror ? "mirrored" : "not mirrored");
        const Transform t = testTransform(mirror);
        { // the hyperboloid of one sheet plainly, the ellipsoid mirrored
            const QuadricCase c = quadricCases()[mirror ? 0 : 5];
            SCOPED_TRACE(c.name);
            const SceneObject object = makeObject(shapeOf(c), t);
            const TriangleMesh m = tessellate(object, eps, Box3d{});
            checkSurfaceMesh(m, worldSurface(c.surface, t), object.worldBounds(), eps);
        }
        const SphereShape sphere{Vec3d(0.3, 0, -0.2), 0.7};
        const Implicit sphereSurface{
            [=](const Vec3d& p) { return glm::distance(p, sphere.center) - sphere.radius; },
            [=](const Vec3d& p) { return glm::normalize(p - sphere.center); }};
        const SceneObject object = makeObject(sphere, t);
        const TriangleMesh m = tessellate(object, eps, Box3d{});
        checkSurfaceMesh(m, worldSurface(sphereSurface, t), object.worldBounds(), eps);
        EXPECT_TRUE(isClosed(m));
    }
}

TEST(Tessellate, WorldSpaceFlatShapesAndMeshes) {
    const Transform t = testTransform(true);
    // Box: the transformed corners, faces outward.
    const BoxShape box{{Vec3d(-1, 0, 2), Vec3d(3, 0.5, 2.25)}};
    const TriangleMesh b = tessellate(makeObject(box, t), 1e-3, Box3d{});
    ASSERT_EQ(b.triangleCount(), 12u);
    expectUnitFiniteNormals(b);
    const Vec3d centre = t.point(box.box.center());
    for (std::size_t i = 0; i < 12; ++i) {
        const auto& tri = b.triangles[i];
        const Vec3d c = (vertex(b, tri[0]) + vertex(b, tri[1]) + vertex(b, tri[2])) / 3.0;
        const Vec3d n = glm::normalize(crossOf(b, i));
        EXPECT_GT(glm::dot(n, c - centre), 0);
        EXPECT_GT(glm::dot(Vec3d(b.normals[tri[0]]), n), 1 - 1e-6);
    }
    // Plane: y = 0.5 in object space, through the world-space extent.
    const Box3d extent{Vec3d(-5), Vec3d(5)};
    const TriangleMesh p = tessellate(makeObject(PlaneShape{Vec3d(0, 1, 0), 0.5}, t), 1e-3, extent);
    ASSERT_GT(p.triangleCount(), 0u);
    const Implicit plane = worldSurface(
        {[](const Vec3d& q) { return q.y - 0.5; }, [](const Vec3d&) { return Vec3d(0, 1, 0); }}, t);
    checkSurfaceMesh(p, plane, extent, 1e-6);

    // Meshes: smooth without normals gets them computed, flat loses them.
    auto tetra = std::make_shared<TriangleMesh>();
    tetra->positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    tetra->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    const TriangleMesh smooth = tessellate(makeObject(MeshShape{tetra, {}, true}, t), 1e-3, {});
    expectUnitFiniteNormals(smooth);
    EXPECT_TRUE(isClosed(smooth));
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_NEAR(glm::distance(Vec3d(smooth.positions[i]), t.point(Vec3d(tetra->positions[i]))),
                    0, 1e-6);
    }
    const Vec3d mid = t.point(Vec3d(0.25));
    for (std::size_t i = 0; i < 4; ++i) { // still outward after the mirror
        const auto& tri = smooth.triangles[i];
        EXPECT_GT(glm::dot(crossOf(smooth, i), vertex(smooth, tri[0]) - mid), 0);
    }
    EXPECT_TRUE(tessellate(makeObject(MeshShape{tetra, {}, false}, t), 1e-3, {}).normals.empty());
}

} // namespace
} // namespace sightline

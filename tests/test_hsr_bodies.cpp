// Bodies: #20 solid → surface → wireframe, #24 convexity and splitting. Oracles: the known
// counts of the cube, tetrahedron, octahedron and of random simple polytopes (V = 2F − 4,
// E = 3F − 6, Euler V − E + F = 2); a brute-force enumeration of all plane triples for the
// vertex set; a brute-force plane-side test (planes through three vertices, computed here) and
// Boost.Geometry's is_convex of a prism's base for convexity; volumes by the divergence theorem
// (computed here) for the splits, and the solid with the cutting plane added as the expected
// side of a split.
#include "RasterClipShapes.h"
#include "hsr/BodyConvexity.h"
#include "hsr/ObjectModels.h"

#include <gtest/gtest.h>

#include <boost/geometry.hpp>
#include <boost/geometry/algorithms/is_convex.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace sightline {
namespace {

namespace bg = boost::geometry;

SolidModel cubeSolid(double h = 1) {
    return {{{{1, 0, 0}, -h},
             {{-1, 0, 0}, -h},
             {{0, 1, 0}, -h},
             {{0, -1, 0}, -h},
             {{0, 0, 1}, -h},
             {{0, 0, -1}, -h}}};
}

SolidModel tetraSolid() {
    return {{{{1, 1, 1}, -1}, {{1, -1, -1}, -1}, {{-1, 1, -1}, -1}, {{-1, -1, 1}, -1}}};
}

SolidModel octaSolid() {
    SolidModel s;
    for (int k = 0; k < 8; ++k) {
        s.planes.push_back({{k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1}, -1});
    }
    return s;
}

// A tetrahedron's four tangent planes of the unit sphere (so it is bounded) and `extra` random
// ones: every plane touches the sphere inside the body, so every plane is a face.
SolidModel randomTangentSolid(std::mt19937& rng, int extra) {
    SolidModel s = tetraSolid();
    for (Plane3d& p : s.planes) {
        p = {glm::normalize(p.n), -1};
    }
    std::normal_distribution<double> g(0, 1);
    for (int k = 0; k < extra; ++k) {
        Vec3d n(g(rng), g(rng), g(rng));
        s.planes.push_back({glm::normalize(n + Vec3d(1e-9)), -1});
    }
    return s;
}

// Six times the signed volume, by the divergence theorem on a fan of each face.
double volume(const SurfaceModel& m) {
    double six = 0;
    for (const auto& f : m.faces) {
        const Vec3d& o = m.vertices[std::size_t(f[0])];
        for (std::size_t k = 1; k + 1 < f.size(); ++k) {
            const Vec3d& a = m.vertices[std::size_t(f[k])];
            const Vec3d& b = m.vertices[std::size_t(f[k + 1])];
            six += glm::dot(o, glm::cross(a, b));
        }
    }
    return six / 6;
}

// All plane triples: the points on three independent planes inside every plane, merged.
std::vector<Vec3d> bruteForceVertices(const SolidModel& s, double tol) {
    std::vector<Vec3d> out;
    const std::size_t n = s.planes.size();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 1; j < n; ++j) {
            for (std::size_t k = j + 1; k < n; ++k) {
                const Mat3d rows =
                    glm::transpose(Mat3d(s.planes[i].n, s.planes[j].n, s.planes[k].n));
                if (std::abs(glm::determinant(rows)) < 1e-9) {
                    continue;
                }
                const Vec3d p =
                    glm::inverse(rows) * Vec3d(-s.planes[i].d, -s.planes[j].d, -s.planes[k].d);
                bool inside = true;
                for (const Plane3d& q : s.planes) {
                    inside = inside && q.distance(p) <= tol;
                }
                const bool known = std::any_of(out.begin(), out.end(), [&](const Vec3d& v) {
                    return glm::length(v - p) <= 1e3 * tol;
                });
                if (inside && !known) {
                    out.push_back(p);
                }
            }
        }
    }
    return out;
}

// Brute-force plane-side test: each face's plane through three of its vertices (the pair of
// edges with the largest cross product), every vertex on one side.
bool bruteForceConvex(const SurfaceModel& m, double tol) {
    for (const auto& f : m.faces) {
        Vec3d best(0.0);
        const Vec3d& o = m.vertices[std::size_t(f[0])];
        for (std::size_t a = 1; a < f.size(); ++a) {
            for (std::size_t b = a + 1; b < f.size(); ++b) {
                const Vec3d c = glm::cross(m.vertices[std::size_t(f[a])] - o,
                                           m.vertices[std::size_t(f[b])] - o);
                if (glm::length(c) > glm::length(best)) {
                    best = c;
                }
            }
        }
        const Vec3d n = glm::normalize(best);
        int sign = 0;
        for (const Vec3d& v : m.vertices) {
            const double s = glm::dot(n, v - o);
            const int vs = s > tol ? 1 : (s < -tol ? -1 : 0);
            if (vs != 0 && sign != 0 && vs != sign) {
                return false;
            }
            sign = vs != 0 ? vs : sign;
        }
    }
    return true;
}

// Checks a solid's surface and wireframe; returns {V, E, F}.
std::array<int, 3> checkSolid(const SolidModel& solid, const char* what) {
    const SolidResult r = solidToSurface(solid);
    EXPECT_TRUE(r.ok) << what << ": " << r.error;
    if (!r.ok) {
        return {0, 0, 0};
    }
    const SurfaceModel& s = r.value.surface;
    const WireframeModel w = surfaceToWireframe(s);
    const int v = int(s.vertices.size()), e = int(w.edges.size()), f = int(s.faces.size());
    EXPECT_EQ(v - e + f, 2) << what << ": Euler";
    const double tol = 1e-9;
    for (const Vec3d& p : s.vertices) {
        int on = 0;
        for (const Plane3d& q : solid.planes) {
            EXPECT_LE(q.distance(p), tol) << what;
            on += std::abs(q.distance(p)) <= tol ? 1 : 0;
        }
        EXPECT_GE(on, 3) << what;
    }
    // Against every plane triple.
    const std::vector<Vec3d> brute = bruteForceVertices(solid, 1e-10);
    EXPECT_EQ(brute.size(), s.vertices.size()) << what;
    for (const Vec3d& p : brute) {
        EXPECT_TRUE(std::any_of(s.vertices.begin(), s.vertices.end(), [&](const Vec3d& q) {
            return glm::length(p - q) <= 1e-8;
        })) << what;
    }
    // Faces on their planes, counter-clockwise from outside; each directed edge once and its
    // reverse once (a closed, consistently oriented surface).
    std::map<std::pair<int, int>, int> directed;
    for (std::size_t k = 0; k < s.faces.size(); ++k) {
        const Plane3d& q = solid.planes[std::size_t(r.value.facePlane[k])];
        Vec3d area(0.0);
        const auto& face = s.faces[k];
        for (std::size_t i = 0; i < face.size(); ++i) {
            const Vec3d& a = s.vertices[std::size_t(face[i])];
            const Vec3d& b = s.vertices[std::size_t(face[(i + 1) % face.size()])];
            EXPECT_NEAR(q.distance(a), 0, tol) << what;
            area += glm::cross(a, b);
            ++directed[{face[i], face[(i + 1) % face.size()]}];
        }
        EXPECT_GT(glm::dot(area, q.n), 0) << what << ": face " << k << " clockwise";
    }
    for (const auto& [edge, count] : directed) {
        EXPECT_EQ(count, 1) << what;
        EXPECT_EQ(directed.count({edge.second, edge.first}), 1u) << what;
    }
    EXPECT_EQ(int(directed.size()), 2 * e) << what;
    EXPECT_GT(volume(s), 0) << what;
    return {v, e, f};
}

TEST(HsrBodies, KnownSolids) {
    EXPECT_EQ(checkSolid(cubeSolid(), "cube"), (std::array<int, 3>{8, 12, 6}));
    EXPECT_EQ(checkSolid(tetraSolid(), "tetrahedron"), (std::array<int, 3>{4, 6, 4}));
    // Four planes meet at each vertex: the merging is needed.
    EXPECT_EQ(checkSolid(octaSolid(), "octahedron"), (std::array<int, 3>{6, 12, 8}));
    const SolidResult cube = solidToSurface(cubeSolid(2));
    ASSERT_TRUE(cube.ok);
    EXPECT_NEAR(volume(cube.value.surface), 64, 1e-12);
    const SolidResult octa = solidToSurface(octaSolid());
    ASSERT_TRUE(octa.ok);
    EXPECT_NEAR(volume(octa.value.surface), 4.0 / 3.0, 1e-12);
}

TEST(HsrBodies, RandomSimplePolytopes) {
    std::mt19937 rng(2001);
    int cases = 0;
    for (int i = 0; i < 60; ++i) {
        const int extra = 1 + i % 30;
        const SolidModel s = randomTangentSolid(rng, extra);
        const int f = extra + 4;
        EXPECT_EQ(checkSolid(s, "random"), (std::array<int, 3>{2 * f - 4, 3 * f - 6, f}))
            << "planes " << f;
        ++cases;
    }
    EXPECT_EQ(cases, 60);
}

TEST(HsrBodies, RedundantPlanesAndErrors) {
    SolidModel s = cubeSolid();
    s.planes.push_back({{1, 0, 0}, -5}); // far away
    s.planes.push_back({{1, 1, 0}, -2}); // touches the edge x = y = 1
    s.planes.push_back({{1, 1, 1}, -3}); // touches the corner (1, 1, 1)
    s.planes.push_back({{2, 0, 0}, -2}); // a repeat of x ≤ 1
    const SolidResult r = solidToSurface(s);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.value.surface.faces.size(), 6u);
    EXPECT_EQ(r.value.surface.vertices.size(), 8u);
    EXPECT_EQ(r.value.redundantPlanes, (std::vector<int>{6, 7, 8, 9}));

    SolidModel open = cubeSolid();
    open.planes.pop_back();
    EXPECT_NE(solidToSurface(open).error.find("unbounded"), std::string::npos);
    SolidModel empty = cubeSolid();
    empty.planes.push_back({{1, 0, 0}, 3}); // x ≤ −3
    EXPECT_NE(solidToSurface(empty).error.find("empty"), std::string::npos);
    SolidModel flat = cubeSolid();
    flat.planes[0] = {{1, 0, 0}, 1}; // x ≤ −1 and x ≥ −1
    EXPECT_NE(solidToSurface(flat).error.find("flat"), std::string::npos);
    SolidModel zero = cubeSolid();
    zero.planes[2].n = Vec3d(0.0);
    EXPECT_FALSE(solidToSurface(zero).ok);
    EXPECT_FALSE(solidToSurface(SolidModel{{{{1, 0, 0}, -1}}}).ok);
}

// A prism over a counter-clockwise base; `caps` splits each cap into the given convex pieces
// (index lists into the base), else one cap face each.
SurfaceModel prism(const std::vector<Vec2d>& base, double h,
                   const std::vector<std::vector<int>>& caps = {}) {
    SurfaceModel m;
    const int n = int(base.size());
    for (const Vec2d& p : base) {
        m.vertices.push_back({p.x, p.y, 0});
    }
    for (const Vec2d& p : base) {
        m.vertices.push_back({p.x, p.y, h});
    }
    std::vector<std::vector<int>> pieces = caps;
    if (pieces.empty()) {
        pieces.emplace_back();
        for (int k = 0; k < n; ++k) {
            pieces.back().push_back(k);
        }
    }
    for (const auto& piece : pieces) {
        std::vector<int> bottom(piece.rbegin(), piece.rend()), top;
        for (int k : piece) {
            top.push_back(k + n);
        }
        m.faces.push_back(bottom);
        m.faces.push_back(top);
    }
    for (int k = 0; k < n; ++k) {
        m.faces.push_back({k, (k + 1) % n, (k + 1) % n + n, k + n});
    }
    return m;
}

TEST(HsrBodies, ConvexityAgainstBruteForceAndBoost) {
    std::mt19937 rng(2401);
    using BPoint = bg::model::d2::point_xy<double>;
    int cases = 0, convex = 0;
    for (int i = 0; i < 400; ++i) {
        const Polygon2d star = test::randomStar(rng, 3 + i % 9, 0, 0, 5, 40);
        if (star.size() < 3) {
            continue;
        }
        bg::model::polygon<BPoint, false> b; // counter-clockwise
        for (const Vec2d& p : star) {
            bg::append(b.outer(), BPoint(p.x, p.y));
        }
        bg::correct(b);
        const SurfaceModel m = prism(star, 7);
        const BodyConvexity c = analyzeBodyConvexity(m);
        if (c.shape == BodyShape::Degenerate) {
            continue; // rounding made the base flat (counted below)
        }
        const bool isConvex = c.shape == BodyShape::Convex;
        EXPECT_EQ(isConvex, bruteForceConvex(m, 1e-9)) << "case " << i;
        EXPECT_EQ(isConvex, bg::is_convex(b.outer())) << "case " << i;
        EXPECT_EQ(c.face >= 0, !isConvex);
        convex += isConvex ? 1 : 0;
        ++cases;
    }
    EXPECT_GT(cases, 380);
    EXPECT_GT(convex, 20);
    EXPECT_GT(cases - convex, 100);
    // Flat bodies are degenerate.
    SurfaceModel flat = prism({{0, 0}, {1, 0}, {1, 1}}, 0);
    EXPECT_EQ(analyzeBodyConvexity(flat).shape, BodyShape::Degenerate);
}

TEST(HsrBodies, InnerNormalsPointInside) {
    std::mt19937 rng(2402);
    int cases = 0;
    for (int i = 0; i < 30; ++i) {
        const SolidModel solid = randomTangentSolid(rng, 2 + i);
        const SolidResult r = solidToSurface(solid);
        ASSERT_TRUE(r.ok);
        SurfaceModel m = r.value.surface;
        // The loops' orientation must not matter: reverse every other face.
        for (std::size_t f = 0; f < m.faces.size(); f += 2) {
            std::reverse(m.faces[f].begin(), m.faces[f].end());
        }
        const std::vector<Vec3d> inner = innerNormals(m);
        ASSERT_EQ(inner.size(), m.faces.size());
        for (std::size_t f = 0; f < m.faces.size(); ++f) {
            // Opposite to the outward normal of the plane the face came from.
            const Vec3d out = glm::normalize(solid.planes[std::size_t(r.value.facePlane[f])].n);
            EXPECT_NEAR(glm::dot(inner[f], -out), 1, 1e-12);
            ++cases;
        }
    }
    EXPECT_GT(cases, 300);
    EXPECT_TRUE(innerNormals(prism({{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}}, 1)).empty());
}

TEST(HsrBodies, SplitConvexPolygon) {
    const std::vector<Vec3d> square{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    const PolygonSplit3d s = splitConvexPolygon(square, {{1, 0, 0}, -0.5}, 1e-12);
    EXPECT_EQ(s.back, (std::vector<Vec3d>{{0, 0, 0}, {0.5, 0, 0}, {0.5, 2, 0}, {0, 2, 0}}));
    EXPECT_EQ(s.front, (std::vector<Vec3d>{{0.5, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0.5, 2, 0}}));
    // Through two vertices: the diagonal belongs to both halves.
    const PolygonSplit3d d = splitConvexPolygon(square, {{1, 1, 0}, -2}, 1e-12);
    EXPECT_EQ(d.back.size(), 3u);
    EXPECT_EQ(d.front.size(), 3u);
    // Touching in a vertex only: the other side gets that vertex alone.
    const PolygonSplit3d t = splitConvexPolygon(square, {{1, 1, 0}, 0}, 1e-12);
    EXPECT_EQ(t.back.size(), 1u);
    EXPECT_EQ(t.front.size(), 4u);
}

// The solid with one more plane: what the back side of a split must be.
double solidVolume(SolidModel s) {
    const SolidResult r = solidToSurface(s);
    return r.ok ? volume(r.value.surface) : 0.0;
}

TEST(HsrBodies, SplittingConvexBodiesKeepsVolume) {
    std::mt19937 rng(2403);
    std::normal_distribution<double> g(0, 1);
    std::uniform_real_distribution<double> off(-0.7, 0.7);
    int cases = 0;
    for (int i = 0; i < 200; ++i) {
        const SolidModel solid = randomTangentSolid(rng, 1 + i % 25);
        const SolidResult r = solidToSurface(solid);
        ASSERT_TRUE(r.ok);
        const Plane3d cut{glm::normalize(Vec3d(g(rng), g(rng), g(rng))), off(rng)};
        const BodySplit s = splitBody(r.value.surface, cut);
        ASSERT_TRUE(s.ok) << s.error;
        const double whole = volume(r.value.surface);
        const double back = s.back.faces.empty() ? 0 : volume(s.back);
        const double front = s.front.faces.empty() ? 0 : volume(s.front);
        EXPECT_NEAR(back + front, whole, 1e-10 * whole);
        SolidModel withCut = solid;
        withCut.planes.push_back(cut);
        EXPECT_NEAR(back, solidVolume(withCut), 1e-9 * whole);
        withCut.planes.back() = {-cut.n, -cut.d};
        EXPECT_NEAR(front, solidVolume(withCut), 1e-9 * whole);
        for (const SurfaceModel* part : {&s.back, &s.front}) {
            if (!part->faces.empty()) {
                EXPECT_TRUE(bruteForceConvex(*part, 1e-9));
                EXPECT_EQ(analyzeBodyConvexity(*part).shape, BodyShape::Convex);
                const WireframeModel w = surfaceToWireframe(*part);
                EXPECT_EQ(
                    int(part->vertices.size()) - int(w.edges.size()) + int(part->faces.size()), 2);
            }
        }
        ++cases;
    }
    EXPECT_EQ(cases, 200);
    // A plane that misses the body leaves one side empty.
    const SolidResult cube = solidToSurface(cubeSolid());
    const BodySplit miss = splitBody(cube.value.surface, {{0, 0, 1}, -3});
    ASSERT_TRUE(miss.ok);
    EXPECT_TRUE(miss.front.faces.empty());
    EXPECT_NEAR(volume(miss.back), 8, 1e-12);
}

// The L-shaped prism (the L = [0,2]×[0,1] ∪ [0,1]×[0,2]) and a U (= [0,3]×[0,2] minus
// [1,2]×[1,2]), caps made of convex pieces.
SurfaceModel lPrism() {
    return prism({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 1.5,
                 {{0, 1, 2, 3}, {0, 3, 4, 5}});
}

SurfaceModel uPrism() {
    return prism({{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 1,
                 {{0, 1, 4, 5}, {1, 2, 3, 4}, {0, 5, 6, 7}});
}

TEST(HsrBodies, NonConvexBodiesSplitIntoConvexParts) {
    struct Case {
        SurfaceModel body;
        double volume;
        std::size_t parts;
    };
    const Case cases[] = {{lPrism(), 3 * 1.5, 2}, {uPrism(), 5, 3}};
    int n = 0;
    for (const Case& c : cases) {
        EXPECT_NEAR(volume(c.body), c.volume, 1e-12); // the oracle's own check
        EXPECT_EQ(analyzeBodyConvexity(c.body).shape, BodyShape::NonConvex);
        EXPECT_FALSE(bruteForceConvex(c.body, 1e-9));
        const ConvexParts p = splitIntoConvexParts(c.body);
        ASSERT_TRUE(p.ok) << p.error;
        EXPECT_EQ(p.parts.size(), c.parts);
        double sum = 0;
        for (const SurfaceModel& part : p.parts) {
            EXPECT_TRUE(bruteForceConvex(part, 1e-9));
            EXPECT_GT(volume(part), 0);
            sum += volume(part);
        }
        EXPECT_NEAR(sum, c.volume, 1e-12);
        ++n;
    }
    EXPECT_EQ(n, 2);
    // The L cut by the plane y = 1 of its inner wall: the boxes [0,2]×[0,1] and [0,1]×[1,2].
    const BodySplit s = splitBody(lPrism(), {{0, 1, 0}, -1});
    ASSERT_TRUE(s.ok) << s.error;
    EXPECT_NEAR(volume(s.back), 3, 1e-12);
    EXPECT_NEAR(volume(s.front), 1.5, 1e-12);
    // The U cut by y = 1 has two pieces above the plane: one cap cannot close them.
    EXPECT_FALSE(splitBody(uPrism(), {{0, 1, 0}, -1}).ok);
    // A non-convex face is refused.
    EXPECT_FALSE(
        splitBody(prism({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 1), {{1, 0, 0}, -0.5})
            .ok);
}

} // namespace
} // namespace sightline

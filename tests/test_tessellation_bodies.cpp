// Tessellation of the two #20 body types: the convex polyhedron (faces from plane triples) and
// the heightfield (its sample grid). Oracles: the box tessellation for a cube, the plane
// inequalities themselves and a Monte Carlo volume for random polyhedra, and the function
// evaluated here in C++ for the heightfield's vertices.
#include "core/geometry/Tessellation.h"
#include "core/math/RandomDirection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

namespace sightline {
namespace {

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

// The divergence theorem: Σ a·(b × c)/6 over outward triangles.
double volume(const TriangleMesh& m) {
    double sum = 0;
    for (const auto& tri : m.triangles) {
        sum += glm::dot(vertex(m, tri[0]), glm::cross(vertex(m, tri[1]), vertex(m, tri[2]))) / 6;
    }
    return sum;
}

// Closed and consistently oriented once equal positions are merged: every directed edge once
// and its reverse once.
bool isClosedWelded(const TriangleMesh& m) {
    std::map<std::array<float, 3>, std::uint32_t> index;
    std::vector<std::uint32_t> remap;
    for (const Vec3f& p : m.positions) {
        remap.push_back(index.insert({{p.x, p.y, p.z}, std::uint32_t(index.size())}).first->second);
    }
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const auto& tri : m.triangles) {
        for (int e = 0; e < 3; ++e) {
            ++directed[{remap[tri[e]], remap[tri[(e + 1) % 3]]}];
        }
    }
    for (const auto& [edge, count] : directed) {
        const auto reverse = directed.find({edge.second, edge.first});
        if (count != 1 || reverse == directed.end() || reverse->second != 1) {
            return false;
        }
    }
    return !directed.empty();
}

std::vector<Vec4d> cubePlanes(const Vec3d& lo, const Vec3d& hi) {
    return {{1, 0, 0, -hi.x}, {-1, 0, 0, lo.x}, {0, 1, 0, -hi.y},
            {0, -1, 0, lo.y}, {0, 0, 1, -hi.z}, {0, 0, -1, lo.z}};
}

TEST(TessellatePolyhedron, CubeEqualsTessellateBox) {
    const Vec3d lo(-1, 0.5, 2), hi(3, 1, 2.25);
    // Planes of any length: makePolyhedron normalises them.
    std::vector<Vec4d> planes = cubePlanes(lo, hi);
    planes[2] *= 7.0;
    const TriangleMesh poly = tessellatePolyhedron(makePolyhedron(planes));
    const TriangleMesh box = tessellateBox(BoxShape{{lo, hi}});
    ASSERT_EQ(poly.triangleCount(), 12u);
    EXPECT_NEAR(area(poly), area(box), 1e-12);
    EXPECT_NEAR(volume(poly), volume(box), 1e-12);
    EXPECT_NEAR(volume(poly), 4 * 0.5 * 0.25, 1e-12);
    EXPECT_TRUE(isClosedWelded(poly));
    // The same corner set.
    std::map<std::array<float, 3>, int> corners;
    for (const Vec3f& p : poly.positions) {
        ++corners[{p.x, p.y, p.z}];
    }
    for (const Vec3f& p : box.positions) {
        EXPECT_EQ(corners.count({p.x, p.y, p.z}), 1u);
    }
    EXPECT_EQ(corners.size(), 8u);
}

TEST(TessellatePolyhedron, RandomConvexPolyhedraSatisfyEveryPlane) {
    // Tangent planes of the unit sphere at random points: n·p − 1 ≤ 0, scaled and moved.
    std::mt19937 rng(2024);
    std::uniform_int_distribution<int> count(4, 24);
    std::uniform_real_distribution<double> shift(-5, 5), unit(0, 1);
    int built = 0, refused = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const int n = count(rng);
        const Vec3d centre(shift(rng), shift(rng), shift(rng));
        const double scale = std::pow(10.0, 2 * unit(rng) - 1);
        std::vector<Vec4d> planes;
        for (int k = 0; k < n; ++k) {
            const Vec3d normal = randomUnitVector(rng);
            planes.emplace_back(normal, -(glm::dot(normal, centre) + scale));
        }
        PolyhedronShape shape;
        try {
            shape = makePolyhedron(planes);
        } catch (const std::invalid_argument&) {
            ++refused; // few random normals need not surround the centre: unbounded
            continue;
        }
        ++built;
        const TriangleMesh m = tessellatePolyhedron(shape);
        ASSERT_GE(m.triangleCount(), 4u);
        // Every vertex satisfies every (input, unnormalised) plane and lies on at least three.
        for (const Vec3f& p : m.positions) {
            int on = 0;
            for (const Vec4d& plane : planes) {
                const double value = glm::dot(Vec3d(plane), Vec3d(p)) + plane.w;
                EXPECT_LE(value, 1e-5 * (scale + glm::length(centre)));
                on += std::abs(value) <= 1e-5 * (scale + glm::length(centre));
            }
            EXPECT_GE(on, 3);
        }
        // Outward, flat normals: each triangle's winding agrees with its vertices' normals,
        // which are one of the planes' normals.
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
            const Vec3d c = crossOf(m, t);
            const Vec3d n(m.normals[m.triangles[t][0]]);
            EXPECT_GT(glm::dot(c, n), 0.999 * glm::length(c)) << "triangle " << t;
            const bool isPlane = std::any_of(planes.begin(), planes.end(), [&](const Vec4d& pl) {
                return glm::distance(glm::normalize(Vec3d(pl)), n) < 1e-6;
            });
            EXPECT_TRUE(isPlane);
        }
        EXPECT_TRUE(isClosedWelded(m)) << "trial " << trial;
        // Monte Carlo volume from the plane inequalities alone, in the vertices' box.
        if (built <= 8) {
            Box3d box;
            for (const Vec3f& p : m.positions) {
                box.expand(Vec3d(p));
            }
            const int samples = 100000;
            int inside = 0;
            for (int s = 0; s < samples; ++s) {
                const Vec3d q = box.min + box.extent() * Vec3d(unit(rng), unit(rng), unit(rng));
                inside += std::all_of(planes.begin(), planes.end(), [&](const Vec4d& pl) {
                    return glm::dot(Vec3d(pl), q) + pl.w <= 0;
                });
            }
            const Vec3d e = box.extent();
            const double expected = e.x * e.y * e.z * inside / samples;
            // Binomial standard deviation of the estimate, five of them.
            const double p = double(inside) / samples;
            const double sigma = e.x * e.y * e.z * std::sqrt(p * (1 - p) / samples);
            EXPECT_NEAR(volume(m), expected, 5 * sigma + 1e-9) << "trial " << trial;
        }
    }
    EXPECT_GE(built, 30);
    EXPECT_EQ(built + refused, 60);
}

TEST(TessellatePolyhedron, BadPlaneSetsThrow) {
    const auto throws = [](const std::vector<Vec4d>& planes, const std::string& phrase) {
        try {
            makePolyhedron(planes);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what()).find(phrase) != std::string::npos;
        }
        return false;
    };
    const std::vector<Vec4d> cube = cubePlanes(Vec3d(-1), Vec3d(1));
    EXPECT_TRUE(throws({cube.begin(), cube.begin() + 3}, "at least 4 planes"));
    // Without its top the cube runs off to +y.
    std::vector<Vec4d> open = cube;
    open.erase(open.begin() + 2);
    EXPECT_TRUE(throws(open, "unbounded"));
    EXPECT_TRUE(throws(open, "[0, 1, 0]"));
    // Slabs in x and y only: unbounded along z (normals of rank 2).
    EXPECT_TRUE(throws({cube.begin(), cube.begin() + 4}, "unbounded"));
    // x ≤ −2 and x ≥ 1 cannot both hold.
    std::vector<Vec4d> empty = cube;
    empty[0] = {1, 0, 0, 2};
    EXPECT_TRUE(throws(empty, "empty"));
    // x ≤ 0 and x ≥ 0: a square.
    std::vector<Vec4d> flat = cube;
    flat[0] = {1, 0, 0, 0};
    flat[1] = {-1, 0, 0, 0};
    EXPECT_TRUE(throws(flat, "zero volume"));
    std::vector<Vec4d> zero = cube;
    zero[4] = {0, 0, 0, -1};
    EXPECT_TRUE(throws(zero, "plane 4 has a zero normal"));
    std::vector<Vec4d> nan = cube;
    nan[5].y = std::nan("");
    EXPECT_TRUE(throws(nan, "plane 5 has a non-finite number"));
    // A redundant plane (touching an edge) gives no face but is fine.
    std::vector<Vec4d> extra = cube;
    extra.push_back({1, 1, 0, -2});
    const PolyhedronShape shape = makePolyhedron(extra);
    EXPECT_EQ(shape.solid->vertices.size(), 8u);
    EXPECT_TRUE(shape.solid->faces.back().empty());
    EXPECT_EQ(tessellatePolyhedron(shape).triangleCount(), 12u);
}

double waves(double x, double z) {
    return 0.5 * std::sin(x) * std::cos(z);
}

TEST(TessellateHeightfield, GridTrianglesAndExactSamples) {
    const int nx = 61, nz = 41;
    const HeightfieldShape h = makeHeightfield("0.5*sin(x)*cos(z)", {-3, 3}, {-2, 2.5}, nx, nz);
    const TriangleMesh m = tessellateHeightfield(h);
    ASSERT_EQ(m.triangleCount(), std::size_t(2 * (nx - 1) * (nz - 1)));
    ASSERT_EQ(m.positions.size(), std::size_t(nx * nz));
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (int j = 0; j < nz; ++j) {
        for (int i = 0; i < nx; ++i) {
            const Vec3f p = m.positions[std::size_t(j * nx + i)];
            // The grid: ends exactly on the range, evenly spaced in between.
            const double x = -3 + 6.0 * i / (nx - 1), z = -2 + 4.5 * j / (nz - 1);
            EXPECT_NEAR(p.x, x, 1e-6);
            EXPECT_NEAR(p.z, z, 1e-6);
            // y is f at the sample, rounded to float once.
            EXPECT_NEAR(p.y, waves(x, z), 6e-8) << i << ", " << j;
            EXPECT_GT(m.normals[std::size_t(j * nx + i)].y, 0.0f);
        }
    }
    EXPECT_EQ(m.positions.front().x, -3.0f);
    EXPECT_EQ(m.positions.back().x, 3.0f);
    EXPECT_EQ(m.positions.back().z, 2.5f);
    // Outward is +y: every triangle winds counter-clockwise seen from above, and covers the
    // rectangle exactly once (the projected areas add up to its area).
    double projected = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const Vec3d c = crossOf(m, t);
        EXPECT_GT(c.y, 0);
        projected += 0.5 * c.y;
    }
    EXPECT_NEAR(projected, 6 * 4.5, 1e-9);
    // The vertex normal on a slope: compare with the analytic gradient (finite differences of
    // a grid this fine are within 1e-2 of it).
    const std::size_t v = 30 + 7 * std::size_t(nx);
    const double x = m.positions[v].x, z = m.positions[v].z;
    const Vec3d analytic =
        glm::normalize(Vec3d(-0.5 * std::cos(x) * std::cos(z), 1, 0.5 * std::sin(x) * std::sin(z)));
    EXPECT_LT(glm::distance(Vec3d(m.normals[v]), analytic), 1e-2);
}

TEST(TessellateHeightfield, FunctionErrors) {
    const auto problem = [](const std::string& f, int nx = 3, int nz = 3) -> std::string {
        try {
            makeHeightfield(f, {-1, 1}, {0, 2}, nx, nz);
        } catch (const HeightfieldError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(problem("sin(x").find("does not parse"), std::string::npos);
    EXPECT_NE(problem("x + y").find("unknown name 'y'"), std::string::npos);
    EXPECT_NE(problem("x, z").find("several expressions"), std::string::npos);
    // log(0) at x = 0 (the middle sample of 3 in [-1, 1]) on every row: the first is [1, 0].
    const std::string log0 = problem("log(x*x)");
    EXPECT_NE(log0.find("not finite"), std::string::npos) << log0;
    EXPECT_NE(log0.find("sample [1, 0]"), std::string::npos) << log0;
    EXPECT_NE(problem("exp(100*z)").find("above 1e30"), std::string::npos);
    EXPECT_NE(problem("x", 1, 3).find("2 to 4096"), std::string::npos);
    EXPECT_NE(problem("x", 2000, 2000).find("more than the 1000000"), std::string::npos);
    EXPECT_EQ(problem("pi*x + z"), "");
}

TEST(Tessellate, PolyhedronAndHeightfieldInWorldSpace) {
    SceneObject o;
    o.renderFromObject = Transform::scale({2, 1, -1}).then(Transform::translate({1, 2, 3}));
    o.shape = makePolyhedron(cubePlanes(Vec3d(-1), Vec3d(1)));
    const TriangleMesh cube = tessellate(o, 1e-3, {});
    EXPECT_NEAR(volume(cube), 16, 1e-9); // still outward under the mirror
    o.shape = makeHeightfield("x*z", {0, 1}, {0, 1}, 3, 4);
    const TriangleMesh field = tessellate(o, 1e-3, {});
    ASSERT_EQ(field.triangleCount(), 12u);
    // y = x·z on the object grid, moved: world y = 2 + x·z, world x = 1 + 2x, z = 3 − z.
    for (const Vec3f& p : field.positions) {
        const double x = (p.x - 1) / 2, z = 3 - p.z;
        EXPECT_NEAR(p.y, 2 + x * z, 1e-6);
    }
    // The mirror flips the winding back: outward stays +y (the normals too).
    for (std::size_t t = 0; t < field.triangleCount(); ++t) {
        EXPECT_GT(crossOf(field, t).y, 0);
    }
    for (const Vec3f& n : field.normals) {
        EXPECT_GT(n.y, 0);
    }
}

} // namespace
} // namespace sightline

// 2D homogeneous transforms (#43), row-vector convention (x1 y1 1) = (x y 1) M. Oracle: the
// notes' closed forms, x1 = x + dx; x1 = kx x + (1 - kx) xm; x1 = xc + (x - xc) cos + (y - yc) sin,
// y1 = yc + (y - yc) cos - (x - xc) sin; the commuting pairs of the notes' table; det = 1 for a
// rotation; thousands of seeded random points and parameters.
#include "CliRunner.h"
#include "TempDirTest.h"
#include "raster/Transform2d.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>

#include <cmath>
#include <random>

namespace sightline {
namespace {

void expectNear(const Vec2d& a, const Vec2d& b, double tol, const char* what) {
    EXPECT_NEAR(a.x, b.x, tol) << what;
    EXPECT_NEAR(a.y, b.y, tol) << what;
}

void expectSameMatrix(const Transform2d& a, const Transform2d& b, double tol, const char* what) {
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            EXPECT_NEAR(a.at(i, j), b.at(i, j), tol) << what << " [" << i << "][" << j << "]";
        }
    }
}

TEST(RasterTransform2d, MatricesHaveTheNotesLayout) {
    const Transform2d t = Transform2d::translate(3, -2);
    EXPECT_EQ(t.at(2, 0), 3); // translation in the bottom row: row vectors
    EXPECT_EQ(t.at(2, 1), -2);
    EXPECT_EQ(t.at(0, 2), 0);
    const Transform2d r = Transform2d::rotate(kPi / 6);
    EXPECT_NEAR(r.at(0, 0), std::cos(kPi / 6), 1e-15);
    EXPECT_NEAR(r.at(0, 1), -std::sin(kPi / 6), 1e-15); // ((cos, -sin), (sin, cos)) as in #43
    EXPECT_NEAR(r.at(1, 0), std::sin(kPi / 6), 1e-15);
    EXPECT_NEAR(r.determinant(), 1, 1e-15);
    // A positive angle turns clockwise with y up: (1, 0) by 90 degrees goes to (0, -1).
    expectNear(Transform2d::rotate(kPi / 2).apply({1, 0}), {0, -1}, 1e-15, "quarter turn");
    expectNear(Transform2d::scale(2, 3, 1, 1).apply({2, 2}), {3, 4}, 0, "scale about (1,1)");
    expectNear(Transform2d::scale(2, 3, 1, 1).apply({1, 1}), {1, 1}, 0, "fixed point");
    expectNear(Transform2d().apply({5, 7}), {5, 7}, 0, "identity");
    // Homogeneous w: X = x / w.
    const Vec3d h = Transform2d().applyHomogeneous({4, 6, 2});
    EXPECT_EQ(h.x / h.z, 2);
}

TEST(RasterTransform2d, RandomAgainstClosedForms) {
    std::mt19937 rng(4301);
    std::uniform_real_distribution<double> u(-50, 50);
    std::uniform_real_distribution<double> k(-3, 3);
    std::uniform_real_distribution<double> angle(-2 * kPi, 2 * kPi);
    for (int iter = 0; iter < 3000; ++iter) {
        const Vec2d p(u(rng), u(rng));
        const double dx = u(rng), dy = u(rng);
        expectNear(Transform2d::translate(dx, dy).apply(p), {p.x + dx, p.y + dy}, 1e-12,
                   "translate");
        const double kx = k(rng), ky = k(rng), xm = u(rng), ym = u(rng);
        expectNear(Transform2d::scale(kx, ky, xm, ym).apply(p),
                   {kx * p.x + (1 - kx) * xm, ky * p.y + (1 - ky) * ym}, 1e-11, "scale");
        const double th = angle(rng), xc = u(rng), yc = u(rng);
        const double c = std::cos(th), s = std::sin(th);
        expectNear(Transform2d::rotate(th, xc, yc).apply(p),
                   {xc + (p.x - xc) * c + (p.y - yc) * s, yc + (p.y - yc) * c - (p.x - xc) * s},
                   1e-11, "rotate");
        // Composition: first M1, then M2 is (x y 1) M1 M2.
        const Transform2d m1 = Transform2d::rotate(th, xc, yc);
        const Transform2d m2 = Transform2d::scale(kx, ky, xm, ym);
        expectNear((m1 * m2).apply(p), m2.apply(m1.apply(p)), 1e-9, "composition");
        const Transform2d m3 = Transform2d::translate(dx, dy);
        expectNear((m1 * m2 * m3).apply(p), m3.apply(m2.apply(m1.apply(p))), 1e-9, "three");
        // The inverse undoes it (where it exists).
        if (std::abs(kx) > 0.05 && std::abs(ky) > 0.05) {
            expectNear((m1 * m2).inverse().apply((m1 * m2).apply(p)), p, 1e-8, "inverse");
        }
    }
}

TEST(RasterTransform2d, CommutingPairsOfTheNotes) {
    std::mt19937 rng(4302);
    std::uniform_real_distribution<double> u(-10, 10);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (int iter = 0; iter < 500; ++iter) {
        const double dx1 = u(rng), dy1 = u(rng), dx2 = u(rng), dy2 = u(rng);
        const Transform2d t1 = Transform2d::translate(dx1, dy1);
        const Transform2d t2 = Transform2d::translate(dx2, dy2);
        expectSameMatrix(t1 * t2, t2 * t1, 1e-12, "translate, translate");
        expectSameMatrix(t1 * t2, Transform2d::translate(dx1 + dx2, dy1 + dy2), 1e-12,
                         "sum of translations");
        const double a1 = angle(rng), a2 = angle(rng);
        const Transform2d r1 = Transform2d::rotate(a1), r2 = Transform2d::rotate(a2);
        expectSameMatrix(r1 * r2, r2 * r1, 1e-12, "rotate, rotate");
        expectSameMatrix(r1 * r2, Transform2d::rotate(a1 + a2), 1e-12, "sum of angles");
        const double kx1 = u(rng), ky1 = u(rng), kx2 = u(rng), ky2 = u(rng);
        const Transform2d s1 = Transform2d::scale(kx1, ky1), s2 = Transform2d::scale(kx2, ky2);
        expectSameMatrix(s1 * s2, s2 * s1, 1e-12, "scale, scale");
        expectSameMatrix(s1 * s2, Transform2d::scale(kx1 * kx2, ky1 * ky2), 1e-10,
                         "product of factors");
        const Transform2d uniform = Transform2d::scale(kx1, kx1);
        expectSameMatrix(uniform * r1, r1 * uniform, 1e-12, "uniform scale, rotate");
    }
    // And a pair that does not commute: translation then rotation.
    const Transform2d t = Transform2d::translate(1, 0), r = Transform2d::rotate(kPi / 2);
    EXPECT_GT(glm::length((t * r).apply({0, 0}) - (r * t).apply({0, 0})), 0.5);
    EXPECT_THROW(Transform2d::scale(0, 1).inverse(), std::domain_error);
}

class RasterTransformCli : public test::TempDirTest {};

TEST_F(RasterTransformCli, ComposesFirstToLast) {
    const test::CliResult r = test::runCli({"raster", "transform", "--points", "1,0 2,2", "--op",
                                            "rotate:90", "--op", "translate:1,1"},
                                           dir());
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    // (1, 0) rotated by 90 degrees (clockwise, #43) is (0, -1), then moved by (1, 1).
    EXPECT_NEAR(j["points"][0][0].get<double>(), 1, 1e-12);
    EXPECT_NEAR(j["points"][0][1].get<double>(), 0, 1e-12);
    EXPECT_NEAR(j["matrix"][2][0].get<double>(), 1, 1e-12); // translation in the bottom row
    const test::CliResult b =
        test::runCli({"raster", "transform", "--points", "1,0", "--op", "shear:1"}, dir());
    EXPECT_EQ(b.status, 2);
    EXPECT_NE(b.err.find("--op"), std::string::npos);
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1);
}

} // namespace
} // namespace sightline

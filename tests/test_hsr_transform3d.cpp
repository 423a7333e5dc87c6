// 3D homogeneous transforms (#21), row-vector convention [x1 y1 z1 1] = [x y z 1]·M. Oracles:
// hand-computed points, the notes' closed forms (x1 = x + dx; x1 = kx·x + (1 − kx)·xM; the three
// axis rotations about a centre), glm::rotate via core's Transform for arbitrary axes, similar
// triangles for the −1/c perspective matrix, and Camera::toRaster for the view + raster
// projection, on seeded random points; every loop asserts how many cases it ran.
#include "core/math/Camera.h"
#include "core/math/Transform.h"
#include "hsr/Transform3d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace sightline {
namespace {

void expectNear(const Vec3d& a, const Vec3d& b, double tol, const char* what) {
    EXPECT_NEAR(a.x, b.x, tol) << what;
    EXPECT_NEAR(a.y, b.y, tol) << what;
    EXPECT_NEAR(a.z, b.z, tol) << what;
}

TEST(HsrTransform3d, MatricesHaveTheNotesLayout) {
    const Transform3d t = Transform3d::translate({3, -2, 5});
    EXPECT_EQ(t.at(3, 0), 3); // translation in the bottom row: row vectors
    EXPECT_EQ(t.at(3, 1), -2);
    EXPECT_EQ(t.at(3, 2), 5);
    EXPECT_EQ(t.at(0, 3), 0);
    const Transform3d rz = Transform3d::rotateZAbout({0, 0, 0}, kPi / 6);
    EXPECT_NEAR(rz.at(0, 1), std::sin(kPi / 6),
                1e-15); // the notes' M_rot.z: sin above the diagonal
    EXPECT_NEAR(rz.at(1, 0), -std::sin(kPi / 6), 1e-15);
    const Transform3d ry = Transform3d::rotateYAbout({0, 0, 0}, kPi / 6);
    EXPECT_NEAR(ry.at(0, 2), -std::sin(kPi / 6), 1e-15);
    const Transform3d p = Transform3d::perspective(4);
    EXPECT_EQ(p.at(2, 3), -0.25); // the −1/c entry
    EXPECT_EQ(p.at(3, 3), 1);
}

TEST(HsrTransform3d, HandComputedRotations) {
    // (1,0,0) by 90° about z through the origin is (0,1,0); through p = (1,1,0), the offset
    // (0,−1,0) turns to (1,0,0), so the point goes to p + (1,0,0) = (2,1,0).
    expectNear(Transform3d::rotateZAbout({0, 0, 0}, kPi / 2).apply({1, 0, 0}), {0, 1, 0}, 1e-15,
               "z through origin");
    expectNear(Transform3d::rotateZAbout({1, 1, 0}, kPi / 2).apply({1, 0, 0}), {2, 1, 0}, 1e-15,
               "z through (1,1,0)");
    expectNear(Transform3d::rotateXAbout({0, 0, 0}, kPi / 2).apply({0, 1, 0}), {0, 0, 1}, 1e-15,
               "x: y turns to z");
    expectNear(Transform3d::rotateYAbout({0, 0, 0}, kPi / 2).apply({0, 0, 1}), {1, 0, 0}, 1e-15,
               "y: z turns to x");
    expectNear(Transform3d::rotateAbout({1, 1, 0}, {0, 0, 2}, kPi / 2).apply({1, 0, 0}), {2, 1, 0},
               1e-15, "any axis = z");
    // A third of a turn about (1,1,1) cycles the axes: x → y → z.
    expectNear(Transform3d::rotateAbout({0, 0, 0}, {1, 1, 1}, 2 * kPi / 3).apply({1, 0, 0}),
               {0, 1, 0}, 1e-15, "(1,1,1) axis");
    expectNear(Transform3d::scaleAbout({1, 2, 3}, {2, 3, 4}).apply({2, 2, 2}), {3, 2, -1}, 1e-15,
               "scale about a centre");
    expectNear(Transform3d::translate({1, 2, 3})
                   .then(Transform3d::rotateZAbout({}, kPi / 2))
                   .apply({0, 0, 0}),
               {-2, 1, 3}, 1e-15, "then: translate first");
}

TEST(HsrTransform3d, ClosedFormsOfTheNotes) {
    std::mt19937 rng(2103);
    std::uniform_real_distribution<double> coord(-10, 10), angle(-2 * kPi, 2 * kPi), k(-3, 3);
    int cases = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3d p(coord(rng), coord(rng), coord(rng)), c(coord(rng), coord(rng), coord(rng));
        const Vec3d d(coord(rng), coord(rng), coord(rng)), f(k(rng), k(rng), k(rng));
        const double th = angle(rng), cs = std::cos(th), sn = std::sin(th);
        expectNear(Transform3d::translate(d).apply(p), p + d, 1e-12, "translate");
        expectNear(
            Transform3d::scaleAbout(c, f).apply(p),
            {f.x * p.x + (1 - f.x) * c.x, f.y * p.y + (1 - f.y) * c.y, f.z * p.z + (1 - f.z) * c.z},
            1e-12, "scale");
        expectNear(Transform3d::rotateXAbout(c, th).apply(p),
                   {p.x, c.y + (p.y - c.y) * cs - (p.z - c.z) * sn,
                    c.z + (p.z - c.z) * cs + (p.y - c.y) * sn},
                   1e-12, "rotate x");
        expectNear(Transform3d::rotateYAbout(c, th).apply(p),
                   {c.x + (p.x - c.x) * cs + (p.z - c.z) * sn, p.y,
                    c.z - (p.x - c.x) * sn + (p.z - c.z) * cs},
                   1e-12, "rotate y");
        expectNear(Transform3d::rotateZAbout(c, th).apply(p),
                   {c.x + (p.x - c.x) * cs - (p.y - c.y) * sn,
                    c.y + (p.x - c.x) * sn + (p.y - c.y) * cs, p.z},
                   1e-12, "rotate z");
        ++cases;
    }
    EXPECT_EQ(cases, 2000);
}

TEST(HsrTransform3d, ArbitraryAxisMatchesGlm) {
    // core's Transform::rotateAbout is glm::rotate between two translations: column vectors,
    // degrees, written independently of the row-vector Rodrigues matrix here.
    std::mt19937 rng(2104);
    std::uniform_real_distribution<double> coord(-10, 10), angle(-2 * kPi, 2 * kPi);
    int cases = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3d p(coord(rng), coord(rng), coord(rng)), c(coord(rng), coord(rng), coord(rng));
        Vec3d axis(coord(rng), coord(rng), coord(rng));
        if (glm::length(axis) < 1e-3) {
            axis = {0, 0, 1};
        }
        const double th = angle(rng);
        const Transform3d r = Transform3d::rotateAbout(c, axis, th);
        expectNear(r.apply(p), Transform::rotateAbout(c, axis, th * 180 / kPi).point(p), 1e-11,
                   "vs glm");
        // Points on the axis stay; distances to the axis point are kept.
        expectNear(r.apply(c + 0.7 * axis), c + 0.7 * axis, 1e-11, "axis fixed");
        EXPECT_NEAR(glm::length(r.apply(p) - c), glm::length(p - c), 1e-11);
        ++cases;
    }
    EXPECT_EQ(cases, 2000);
    EXPECT_THROW(Transform3d::rotateAbout({}, {0, 0, 0}, 1), std::invalid_argument);
}

TEST(HsrTransform3d, PerspectiveIsSimilarTriangles) {
    // Centre of projection (0, 0, c), picture plane z = 0: the ray from the centre through
    // (x, y, z) meets the plane at x·c/(c − z), y·c/(c − z).
    std::mt19937 rng(2105);
    std::uniform_real_distribution<double> coord(-10, 10), dist(1, 20);
    int cases = 0;
    for (int i = 0; i < 2000; ++i) {
        const double c = dist(rng);
        const Vec3d p(coord(rng), coord(rng), c - dist(rng)); // in front of the centre
        const Vec3d q = Transform3d::perspective(c).apply(p);
        const double s = c / (c - p.z);
        EXPECT_NEAR(q.x, p.x * s, 1e-12 * (1 + std::abs(p.x * s)));
        EXPECT_NEAR(q.y, p.y * s, 1e-12 * (1 + std::abs(p.y * s)));
        EXPECT_NEAR(Transform3d::perspective(c).applyHomogeneous(p).w, 1 - p.z / c, 1e-14 * c);
        ++cases;
    }
    EXPECT_EQ(cases, 2000);
    EXPECT_THROW(Transform3d::perspective(0), std::invalid_argument);
}

TEST(HsrTransform3d, ViewAndProjectionMatchTheCamera) {
    std::mt19937 rng(2106);
    std::uniform_real_distribution<double> coord(-10, 10), fov(10, 120), spread(-1, 1);
    std::uniform_int_distribution<int> size(1, 1920);
    int cases = 0;
    for (int cam = 0; cam < 100; ++cam) {
        CameraDesc desc;
        desc.eye = {coord(rng), coord(rng), coord(rng)};
        desc.lookAt = desc.eye + Vec3d(coord(rng), coord(rng), coord(rng));
        desc.up = {spread(rng), 1, spread(rng)};
        desc.fovY = fov(rng);
        if (glm::length(glm::cross(desc.lookAt - desc.eye, desc.up)) < 1e-3) {
            continue;
        }
        const Camera camera(desc, size(rng), size(rng));
        const Transform3d view = Transform3d::view(camera);
        const Transform3d all = view.then(Transform3d::rasterProjection(camera));
        for (int k = 0; k < 50; ++k) {
            const Vec3d p(coord(rng), coord(rng), coord(rng));
            if (camera.depth(p) < 0.1) {
                continue;
            }
            const Vec3d cam3 = camera.toCamera(p);
            expectNear(view.apply(p), cam3, 1e-12 * (1 + glm::length(cam3)), "view");
            const Vec3d want = camera.toRaster(p);
            const Vec3d got = all.toRaster(p);
            for (int a = 0; a < 3; ++a) {
                EXPECT_NEAR(got[a], want[a], 1e-9 * std::max(1.0, std::abs(want[a])))
                    << "axis " << a;
            }
            ++cases;
        }
    }
    EXPECT_GT(cases, 1500);
}

} // namespace
} // namespace sightline

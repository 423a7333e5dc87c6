// Camera rays against directions computed by hand from docs/scene-format.md's formula.
#include "core/math/Camera.h"

#include <gtest/gtest.h>

using namespace sightline;

namespace {

void expectNear(const Vec3d& a, const Vec3d& b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

} // namespace

TEST(Camera, BasisOfAxisAlignedView) {
    // f = +z, up = +y: r = f × up = (−1, 0, 0) (right-handed: +x is on the viewer's left),
    // u = r × f = (0, 1, 0).
    const Camera cam({{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 90}, 2, 2);
    expectNear(cam.forward(), {0, 0, 1}, 1e-15);
    expectNear(cam.right(), {-1, 0, 0}, 1e-15);
    expectNear(cam.up(), {0, 1, 0}, 1e-15);
}

TEST(Camera, CornerPixelOfSquareImage) {
    // fov 90: tan 45° = 1. Pixel (0, 0) of 2×2: sx = −0.5, sy = +0.5, so
    // d = f − 0.5·r + 0.5·u = (0.5, 0.5, 1) / |…|.
    const Camera cam({{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 90}, 2, 2);
    const Vec3d expected = glm::normalize(Vec3d(0.5, 0.5, 1));
    expectNear(Vec3d(cam.generateRay(0, 0).direction), expected, 1e-7);
    expectNear(cam.generateRayD(0.5, 0.5).direction, expected, 1e-15);
    // Pixel (1, 1) mirrors it: (−0.5, −0.5, 1).
    expectNear(Vec3d(cam.generateRay(1, 1).direction), glm::normalize(Vec3d(-0.5, -0.5, 1)), 1e-7);
}

TEST(Camera, AspectRatioScalesHorizontalOnly) {
    // W = 4, H = 2, fov 60: tan 30° = 1/√3, aspect 2. Pixel (3, 1): sx = 0.75, sy = −0.5.
    const Camera cam({{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 60}, 4, 2);
    const double t = 1.0 / std::sqrt(3.0);
    const Vec3d d = Vec3d(0, 0, 1) + 0.75 * t * 2.0 * Vec3d(-1, 0, 0) + (-0.5) * t * Vec3d(0, 1, 0);
    expectNear(Vec3d(cam.generateRay(3, 1).direction), glm::normalize(d), 1e-7);
}

TEST(Camera, GeneralPoseWithNonOrthogonalUp) {
    // eye (1, 2, 3) looking at (4, 2, 3): f = +x. up (0, 1, 1) is not orthogonal to f; the
    // basis is still r = normalize(f × up) = (0, −1, 1)/√2 and u = r × f = (0, 1, 1)/√2.
    const Camera cam({{1, 2, 3}, {4, 2, 3}, {0, 1, 1}, 90}, 3, 3);
    const double s = 1.0 / std::sqrt(2.0);
    expectNear(cam.right(), {0, -s, s}, 1e-15);
    expectNear(cam.up(), {0, s, s}, 1e-15);
    // The centre pixel of an odd image looks straight along f.
    expectNear(Vec3d(cam.generateRay(1, 1).direction), {1, 0, 0}, 1e-7);
    EXPECT_EQ(cam.generateRay(1, 1).origin, Vec3f(1, 2, 3));
    // Pixel (2, 0): sx = 2·2.5/3 − 1 = 2/3, sy = 1 − 2·0.5/3 = 2/3.
    const Vec3d d = Vec3d(1, 0, 0) + (2.0 / 3.0) * Vec3d(0, -s, s) + (2.0 / 3.0) * Vec3d(0, s, s);
    expectNear(Vec3d(cam.generateRay(2, 0).direction), glm::normalize(d), 1e-7);
}

TEST(Camera, DepthIsAlongForwardAxis) {
    const Camera cam({{0, 0, -5}, {0, 0, 0}, {0, 1, 0}, 45}, 64, 48);
    EXPECT_DOUBLE_EQ(cam.depth({3, -2, 1}), 6.0);
    EXPECT_DOUBLE_EQ(cam.depth({0, 0, -5}), 0.0);
}

TEST(Camera, ProjectionInvertsRayGeneration) {
    // A point on pixel (i, j)'s ray projects back onto that pixel's centre.
    const Camera cam({{1, 2, -7}, {0.3, 0.5, 0}, {0.1, 1, 0}, 50}, 64, 48);
    for (int j = 0; j < 48; j += 7) {
        for (int i = 0; i < 64; i += 9) {
            const RayD ray = cam.generateRayD(i + 0.5, j + 0.5);
            const Vec3d raster = cam.toRaster(ray.at(12.5));
            EXPECT_NEAR(raster.x, i + 0.5, 1e-9);
            EXPECT_NEAR(raster.y, j + 0.5, 1e-9);
            EXPECT_NEAR(raster.z, 12.5 * glm::dot(ray.direction, cam.forward()), 1e-9);
        }
    }
}

// The Gouraud pixel loop's per-frame records (hsr/GouraudPixels.h) against the ray tracer's
// construction: for each pixel centre the camera's double-precision primary ray is intersected
// with the triangle's plane, the barycentrics of that point are solved by Cramer's rule, and the
// colour, normal and depth expected there are mixed in double. The records instead use the
// screen-affine form z·(A + B·u + C·v) derived in the header, so the two agree only if the
// derivation (and its per-triangle facing) is right.
#include "core/math/Camera.h"
#include "hsr/GouraudPixels.h"
#include "hsr/VisibilityBuffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace sightline {
namespace {

constexpr int kWidth = 160, kHeight = 120;

struct Case {
    Camera camera;
    SceneTriangle triangle{};
    Vec3f colors[3];
};

// b_k = g_k·(p − v0): the gradients ShadingPass keeps per scene triangle.
void gradients(const SceneTriangle& t, Vec3d& g1, Vec3d& g2) {
    const Vec3d e1 = Vec3d(t.position[1]) - Vec3d(t.position[0]);
    const Vec3d e2 = Vec3d(t.position[2]) - Vec3d(t.position[0]);
    const Vec3d n = glm::cross(e1, e2);
    g1 = glm::cross(e2, n) / glm::dot(n, n);
    g2 = glm::cross(n, e1) / glm::dot(n, n);
}

Case randomCase(std::mt19937& rng, bool flatNormals) {
    std::uniform_real_distribution<double> u(-1, 1), depth(2, 30), fov(25, 70);
    Case c;
    CameraDesc desc;
    desc.eye = Vec3d(5 * u(rng), 5 * u(rng), 5 * u(rng));
    desc.lookAt = desc.eye + Vec3d(u(rng), u(rng), u(rng) + 2.5);
    desc.fovY = fov(rng);
    c.camera = Camera(desc, kWidth, kHeight);
    // A triangle in view: its vertices on rays through random film points, at random depths.
    SceneTriangle& t = c.triangle;
    for (int k = 0; k < 3; ++k) {
        const RayD ray =
            c.camera.generateRayD((0.5 + 0.45 * u(rng)) * kWidth, (0.5 + 0.45 * u(rng)) * kHeight);
        const double z = depth(rng);
        t.position[k] =
            Vec3f(ray.origin + (z / glm::dot(ray.direction, c.camera.forward())) * ray.direction);
        c.colors[k] = Vec3f(0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng));
    }
    const Vec3f face =
        glm::normalize(glm::cross(t.position[1] - t.position[0], t.position[2] - t.position[0]));
    t.faceNormal = face;
    for (int k = 0; k < 3; ++k) {
        t.normal[k] =
            flatNormals ? face : glm::normalize(face + 0.6f * Vec3f(u(rng), u(rng), u(rng)));
    }
    t.objectId = 7;
    return c;
}

TEST(HsrGouraudPixels, RecordsMatchTheRayPlaneIntersectionAtEveryPixelCentre) {
    std::mt19937 rng(3801);
    std::size_t pixels = 0, backFacing = 0, flat = 0;
    int cases = 0;
    for (; cases < 60; ++cases) {
        const bool flatNormals = cases % 4 == 3;
        const Case c = randomCase(rng, flatNormals);
        const SceneTriangle& t = c.triangle;
        const FilmMapping film(c.camera);
        Vec3d g1, g2;
        gradients(t, g1, g2);
        const GouraudTriangle record =
            gouraudTriangle(t, Vec3d(t.position[0]), g1, g2, c.colors, film, 1e-6);
        ASSERT_EQ(record.flags & GouraudTriangle::kExact, 0u);
        EXPECT_EQ((record.flags & GouraudTriangle::kConstantNormal) != 0, flatNormals);
        // The oracle: ray through each pixel centre ∩ the plane, barycentrics by Cramer.
        const Vec3d v0(t.position[0]), e1 = Vec3d(t.position[1]) - v0,
                                       e2 = Vec3d(t.position[2]) - v0;
        const Vec3d n = glm::cross(e1, e2);
        const bool seenFromBehind = glm::dot(n, v0 - c.camera.eye()) > 0;
        backFacing += seenFromBehind ? 1 : 0;
        flat += flatNormals ? 1 : 0;
        Framebuffer image(kWidth, kHeight);
        const std::uint32_t sources[1] = {0};
        for (int j = 0; j < kHeight; ++j) {
            std::vector<std::uint32_t> ids(kWidth, VisibilityBuffer::kNone);
            std::vector<float> depths(kWidth, kInfinity);
            std::vector<Vec3d> expectedColor(kWidth), expectedNormal(kWidth);
            for (int i = 0; i < kWidth; ++i) {
                const RayD ray = c.camera.generateRayD(i + 0.5, j + 0.5);
                const double s = glm::dot(n, v0 - ray.origin) / glm::dot(n, ray.direction);
                const Vec3d p = ray.origin + s * ray.direction;
                const double b1 = glm::dot(glm::cross(p - v0, e2), n) / glm::dot(n, n);
                const double b2 = glm::dot(glm::cross(e1, p - v0), n) / glm::dot(n, n);
                const double b0 = 1 - b1 - b2;
                if (!(s > 0) || std::min({b0, b1, b2}) < -0.05) {
                    continue; // behind the eye, or well outside the triangle
                }
                ids[std::size_t(i)] = 0;
                depths[std::size_t(i)] = float(c.camera.depth(p));
                const double w[3] = {b0, b1, b2};
                Vec3d color(0), normal(0);
                for (int k = 0; k < 3; ++k) {
                    color += w[k] * Vec3d(c.colors[k]);
                    normal += w[k] * Vec3d(t.normal[k]);
                }
                const Vec3d geometric = seenFromBehind ? -Vec3d(t.faceNormal) : Vec3d(t.faceNormal);
                normal = glm::normalize(normal);
                expectedColor[std::size_t(i)] = color;
                expectedNormal[std::size_t(i)] = glm::dot(normal, geometric) < 0 ? -normal : normal;
            }
            ASSERT_EQ(shadeGouraudRow(j, 0, kWidth, ids.data(), depths.data(), sources, &record,
                                      Vec3f(0.1f, 0.2f, 0.3f), image),
                      kWidth);
            for (int i = 0; i < kWidth; ++i) {
                const std::size_t x = std::size_t(i);
                if (ids[x] == VisibilityBuffer::kNone) {
                    ASSERT_EQ(image.objectId(i, j), 0u);
                    ASSERT_EQ(image.rgba(i, j), Vec4f(0.1f, 0.2f, 0.3f, 0.0f));
                    ASSERT_EQ(image.depth(i, j), kInfinity);
                    continue;
                }
                ++pixels;
                ASSERT_EQ(image.objectId(i, j), 7u);
                ASSERT_EQ(image.depth(i, j), depths[x]);
                const Vec4f got = image.rgba(i, j);
                for (int k = 0; k < 3; ++k) {
                    ASSERT_NEAR(got[k], expectedColor[x][k], 2e-5)
                        << "case " << cases << " pixel " << i << "," << j;
                    ASSERT_NEAR(image.normal(i, j)[k], expectedNormal[x][k], 2e-5)
                        << "case " << cases << " pixel " << i << "," << j;
                }
                ASSERT_EQ(got.w, 1.0f);
            }
        }
    }
    EXPECT_EQ(cases, 60);
    EXPECT_GE(pixels, 60u * 200u);
    EXPECT_GE(backFacing, 10u); // both sides of the facing rule are exercised
    EXPECT_GE(flat, 10u);
}

TEST(HsrGouraudPixels, APlaneThroughTheEyeIsLeftToTheGeneralPath) {
    std::mt19937 rng(77);
    Case c = randomCase(rng, false);
    // Move the first vertex so that the eye lies in the plane of the triangle.
    SceneTriangle& t = c.triangle;
    const Vec3d eye = c.camera.eye();
    t.position[0] = Vec3f(eye + 0.5 * (Vec3d(t.position[1]) - eye) +
                          0.5 * (Vec3d(t.position[2]) - eye) + (Vec3d(t.position[1]) - eye));
    t.faceNormal =
        glm::normalize(glm::cross(t.position[1] - t.position[0], t.position[2] - t.position[0]));
    Vec3d g1, g2;
    gradients(t, g1, g2);
    const GouraudTriangle record =
        gouraudTriangle(t, Vec3d(t.position[0]), g1, g2, c.colors, FilmMapping(c.camera), 1e-3);
    EXPECT_NE(record.flags & GouraudTriangle::kExact, 0u);
    Framebuffer image(kWidth, kHeight);
    const std::uint32_t ids[3] = {VisibilityBuffer::kNone, 0, 0};
    const float depths[3] = {kInfinity, 5, 5};
    const std::uint32_t sources[1] = {0};
    EXPECT_EQ(shadeGouraudRow(3, 0, 3, ids, depths, sources, &record, Vec3f(0), image), 1);
}

} // namespace
} // namespace sightline

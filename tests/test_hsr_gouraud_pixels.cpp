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

#include <bit>
#include <cmath>
#include <cstring>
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

// A record with random coefficients of every kind the row loop branches on: flat or smooth
// normals, interpolated normals that vanish or overflow, objectId 0 (background), kExact.
GouraudTriangle randomRecord(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1, 1), ref(-40, 200);
    std::uniform_int_distribution<int> kind(0, 19);
    GouraudTriangle g;
    g.refX = std::floor(ref(rng));
    g.refY = std::floor(ref(rng));
    g.objectId = 1 + std::uint32_t(kind(rng));
    const int k = kind(rng);
    g.flags = k < 6 ? GouraudTriangle::kConstantNormal : 0;
    const auto vec = [&](float scale) { return scale * Vec3f(u(rng), u(rng), u(rng)); };
    g.colorA = vec(1.0f);
    g.colorB = vec(0.01f);
    g.colorC = vec(0.01f);
    g.geometric = glm::normalize(vec(1.0f));
    g.normalA = k < 6 ? glm::normalize(vec(1.0f)) : vec(1.0f);
    g.normalB = vec(0.02f);
    g.normalC = vec(0.02f);
    if (k == 6) { // the mix is exactly 0 at every pixel: the geometric normal
        g.normalA = g.normalB = g.normalC = Vec3f(0);
    } else if (k == 7) { // its squared length overflows: the geometric normal
        g.normalA = Vec3f(3e19f, -3e19f, 1.0f);
    } else if (k == 8) {
        g.objectId = 0;
    } else if (k == 9) {
        g.flags |= GouraudTriangle::kExact;
    } else if (k == 10) { // a mix that is +0 or −0 in some channels
        g.normalA = Vec3f(0, -0.0f, 0.5f);
        g.normalB = g.normalC = Vec3f(0);
    }
    return g;
}

// The AVX-512 row loop (shadeGouraudRow) against the scalar one, bit for bit, on random rows
// of random records, for every choice of optional planes; each loop is called again after the
// kExact pixels it hands back, as ShadingPass does.
TEST(HsrGouraudPixels, TheRowLoopEqualsTheScalarLoopBitForBit) {
    std::mt19937 rng(1038);
    constexpr int kRecords = 300, kProjected = 500, kRowWidth = 203, kRows = 40;
    std::vector<GouraudTriangle> records;
    for (int r = 0; r < kRecords; ++r) {
        records.push_back(randomRecord(rng));
    }
    std::vector<std::uint32_t> sources(kProjected);
    std::uniform_int_distribution<std::uint32_t> record(0, kRecords - 1),
        projected(0, kProjected - 1);
    for (std::uint32_t& s : sources) {
        s = record(rng);
    }
    std::uniform_real_distribution<float> depth(0.5f, 40.0f), unit(0, 1);
    std::size_t pixels = 0, handedBack = 0, smoothPixels = 0;
    int cases = 0;
    for (const FramebufferPlanes planes :
         {FramebufferPlanes{true, true}, FramebufferPlanes{true, false},
          FramebufferPlanes{false, true}, FramebufferPlanes{false, false}}) {
        Framebuffer simd(kRowWidth, kRows), scalar(kRowWidth, kRows);
        simd.setPlanes(planes);
        scalar.setPlanes(planes);
        simd.clear(Vec3f(9));
        scalar.clear(Vec3f(9));
        for (int y = 0; y < kRows; ++y, ++cases) {
            // Runs of one projected triangle (as a rasteriser leaves them) and misses.
            std::vector<std::uint32_t> ids(kRowWidth);
            std::vector<float> depths(kRowWidth);
            for (int x = 0; x < kRowWidth;) {
                const std::uint32_t id =
                    unit(rng) < 0.2f ? VisibilityBuffer::kNone : projected(rng);
                // Every fourth row of one- and two-pixel runs (a soup: the row loop reads
                // such blocks' records whole and transposes them), the others of runs up to 12
                // pixels (their runs broadcast, but with the N plane).
                const int run = 1 + int(unit(rng) * (y % 4 == 3 ? 2 : 12));
                for (int k = 0; k < run && x < kRowWidth; ++k, ++x) {
                    ids[std::size_t(x)] = id;
                    depths[std::size_t(x)] = depth(rng);
                }
            }
            const int x0 = int(unit(rng) * 20), x1 = kRowWidth - int(unit(rng) * 20);
            const Vec3f background(0.25f, 0.5f, 0.75f);
            for (int x = x0; x < x1;) {
                const int a = shadeGouraudRow(y, x, x1, ids.data(), depths.data(), sources.data(),
                                              records.data(), background, simd);
                const int b =
                    shadeGouraudRowScalar(y, x, x1, ids.data(), depths.data(), sources.data(),
                                          records.data(), background, scalar);
                ASSERT_EQ(a, b) << "row " << y << " from " << x;
                handedBack += a < x1 ? 1 : 0;
                x = a + 1;
            }
            for (int x = x0; x < x1; ++x) {
                const std::uint32_t id = ids[std::size_t(x)];
                smoothPixels +=
                    id != VisibilityBuffer::kNone &&
                            (records[sources[id]].flags & GouraudTriangle::kConstantNormal) == 0
                        ? 1
                        : 0;
            }
            pixels += std::size_t(x1 - x0);
        }
        // Every plane, bit for bit (std::memcmp: −0 against +0 and NaN payloads count).
        const auto same = [](const auto& p, const auto& q) {
            // (An absent plane is empty, its data() null: memcmp must not see it.)
            return p.size() == q.size() &&
                   (p.empty() || std::memcmp(p.data(), q.data(), p.size() * sizeof(p[0])) == 0);
        };
        EXPECT_TRUE(same(simd.rgbaPlane(), scalar.rgbaPlane()));
        EXPECT_TRUE(same(simd.depthPlane(), scalar.depthPlane()));
        EXPECT_TRUE(same(simd.normalPlane(), scalar.normalPlane()));
        EXPECT_TRUE(same(simd.objectIdPlane(), scalar.objectIdPlane()));
        EXPECT_EQ(simd.normalPlane().empty(), !planes.normal);
    }
    EXPECT_EQ(cases, 4 * kRows);
    EXPECT_GE(pixels, 4u * kRows * 160u);
    EXPECT_GE(handedBack, 40u); // kExact pixels met inside 16-pixel blocks
    EXPECT_GE(smoothPixels, 10000u);
}

} // namespace
} // namespace sightline

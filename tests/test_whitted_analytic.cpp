// The Whitted tracer against analytic pixel values.
#include "raytrace/WhittedRenderer.h"

#include <gtest/gtest.h>

using namespace sightline;

namespace {

Scene litSphereScene() {
    Scene s;
    s.width = 33;
    s.height = 33;
    s.camera = {{0, 0, -5}, {0, 0, 0}, {0, 1, 0}, 30};
    s.background = {0.2, 0.3, 0.4};
    s.ambient = {1, 1, 1};
    s.lights.push_back({{0, 0, -5}, {1, 1, 1}}); // at the eye
    Material m;
    m.color = {0.5, 0.6, 0.7};
    m.ka = 0.1;
    m.kd = 0.7;
    s.materials = {Material{}, m};
    SceneObject sphere;
    sphere.shape = SphereShape{{0, 0, 0}, 1};
    sphere.material = 1;
    s.objects.push_back(sphere);
    return s;
}

} // namespace

TEST(WhittedAnalytic, CentrePixelOfSphereLitFromTheEye) {
    const Scene scene = litSphereScene();
    WhittedRenderer caster;
    caster.setScene(scene, RenderSettings{1, 8, -1, "fast"});
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer fb(scene.width, scene.height);
    FrameStats stats;
    caster.renderFrame(camera, fb, stats);

    // Centre pixel (16, 16) looks along the axis: n·L = 1, so I = Ia·ka·C + Il·kd·C = 0.8·C.
    const Vec4f c = fb.rgba(16, 16);
    EXPECT_NEAR(c.x, 0.8 * 0.5, 1e-3);
    EXPECT_NEAR(c.y, 0.8 * 0.6, 1e-3);
    EXPECT_NEAR(c.z, 0.8 * 0.7, 1e-3);
    EXPECT_EQ(c.w, 1.0f);
    EXPECT_NEAR(fb.depth(16, 16), 4.0f, 1e-5);
    EXPECT_NEAR(fb.normal(16, 16).z, -1.0f, 1e-5);
    EXPECT_EQ(fb.objectId(16, 16), 1u);
    // A corner misses: background, A = 0, Z = +inf, N = 0, id 0.
    EXPECT_EQ(fb.rgba(0, 0), Vec4f(0.2f, 0.3f, 0.4f, 0.0f));
    EXPECT_TRUE(std::isinf(fb.depth(0, 0)));
    EXPECT_EQ(fb.normal(0, 0), Vec3f(0));
    EXPECT_EQ(fb.objectId(0, 0), 0u);
    EXPECT_EQ(stats.primaryRays, 33u * 33u);
}

TEST(WhittedAnalytic, LambertFalloffAwayFromTheCentre) {
    // Off-centre hits: the intensity is ka·C + kd·C·(n·L) with n·L computed from the exact
    // ray–sphere intersection in double.
    const Scene scene = litSphereScene();
    WhittedRenderer caster;
    caster.setScene(scene, RenderSettings{2, 5, -1, "fast"});
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer fb(scene.width, scene.height);
    FrameStats stats;
    caster.renderFrame(camera, fb, stats);
    int hits = 0;
    for (int y = 0; y < scene.height; ++y) {
        for (int x = 0; x < scene.width; ++x) {
            const RayD r = camera.generateRayD(x + 0.5, y + 0.5);
            const double b = glm::dot(r.origin, r.direction);
            const double disc = b * b - (glm::dot(r.origin, r.origin) - 1.0);
            if (disc < 1e-4) { // skip silhouette pixels, where float and double may disagree
                continue;
            }
            const Vec3d p = r.at(-b - std::sqrt(disc));
            const double nl = glm::dot(glm::normalize(p), glm::normalize(r.origin - p));
            EXPECT_NEAR(fb.rgba(x, y).x, 0.5 * (0.1 + 0.7 * nl), 1e-4) << x << "," << y;
            ++hits;
        }
    }
    EXPECT_GT(hits, 100);
}

TEST(WhittedAnalytic, SameImageForAnyThreadCountAndTileSize) {
    const Scene scene = litSphereScene();
    const Camera camera(scene.camera, scene.width, scene.height);
    auto render = [&](int threads, int tile) {
        WhittedRenderer caster;
        caster.setScene(scene, RenderSettings{threads, tile, -1, "fast"});
        Framebuffer fb(scene.width, scene.height);
        FrameStats stats;
        caster.renderFrame(camera, fb, stats);
        return fb;
    };
    const Framebuffer a = render(1, 64);
    const Framebuffer b = render(2, 3);
    EXPECT_EQ(a.rgbaPlane(), b.rgbaPlane());
    EXPECT_EQ(a.depthPlane(), b.depthPlane());
    EXPECT_EQ(a.objectIdPlane(), b.objectIdPlane());
}

// The #32 Z-buffer against the Embree ray-cast oracle (tests/HsrOracle.h): object ids and depth
// at every pixel centre, on scenes chosen for what breaks polygon methods (interpenetration,
// cyclic overlap, an open surface seen from inside, a floor through the near plane, a polygon
// edge-on to the eye) and on the shipped scenes at small size; the section-plane variant
// against the oracle passing through what lies in front of the plane; thread-count determinism.
#include "HsrOracle.h"

#include "core/scene/SceneLoader.h"
#include "hsr/ZBufferRenderer.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace sightline {
namespace {

using ZBufferRun = test::MethodRun;

ZBufferRun renderZBuffer(const Scene& scene, const ZBufferOptions& options = {}, int threads = 1,
                         int tile = 16) {
    ZBufferRenderer renderer(options);
    return test::renderOneFrame(renderer, scene, threads, tile);
}

using test::loadSmall;
using test::visibleIds;

// The method against the oracle on the same polygons; the scene must show `minIds` distinct
// ids (background included) on at least `minHitFraction` of the pixels, so a blank or
// one-object image cannot pass.
void expectZBufferMatchesOracle(const Scene& scene, std::size_t minIds, double minHitFraction) {
    const ZBufferRun run = renderZBuffer(scene);
    const test::RayCastOracle oracle(scenePolygons(scene, {}));
    const Camera camera(scene.camera, scene.width, scene.height);
    const test::OracleImage reference = oracle.render(camera, {}, run.near);
    const test::OracleComparison c = test::compareWithOracle(reference, run.image);
    ASSERT_EQ(c.pixels, std::size_t(scene.width) * std::size_t(scene.height));
    test::expectMatchesOracle(c, scene.source.c_str());
    EXPECT_GE(visibleIds(run.image).size(), minIds);
    EXPECT_GE(double(reference.hits()), minHitFraction * double(c.pixels));
    EXPECT_GT(run.stats.count("pixels written"), 0u);
    EXPECT_GE(run.stats.count("pixels tested"), run.stats.count("pixels written"));
    EXPECT_GT(run.stats.count("polygons drawn"), 0u);
    EXPECT_LE(run.stats.count("polygons drawn"), run.stats.count("polygons after clip"));
    EXPECT_GT(run.stats.peakBytes, 0u);
    std::set<std::string> stages;
    for (const FrameStats::Stage& s : run.stats.stages()) {
        stages.insert(s.name);
    }
    EXPECT_EQ(stages,
              (std::set<std::string>{"transform", "clip", "project", "visibility", "shading"}));
}

TEST(HsrZBuffer, InterpenetratingBoxesAndSphere) {
    expectZBufferMatchesOracle(loadSmall("tests/scenes/interpenetrating.json", 160, 120), 4, 0.15);
}

TEST(HsrZBuffer, CyclicOverlapOfThreeLongBoxes) {
    expectZBufferMatchesOracle(loadSmall("tests/scenes/cyclic.json", 160, 120), 4, 0.1);
}

TEST(HsrZBuffer, OpenCylinderSeenFromInside) {
    expectZBufferMatchesOracle(loadSmall("tests/scenes/open_cylinder.json", 160, 120), 3, 0.5);
}

TEST(HsrZBuffer, InfiniteFloorThroughTheNearPlane) {
    Scene scene = loadSmall("tests/scenes/floor_near.json", 160, 120);
    expectZBufferMatchesOracle(scene, 4, 0.4);
    // The eye closer to the floor than the near distance (1e-5 of the scene's size): the floor
    // nearer than that (the bottom rows) is cut away, as the oracle's near limit does.
    scene.camera.eye.y = scene.camera.lookAt.y = 2e-5;
    expectZBufferMatchesOracle(scene, 4, 0.3);
}

TEST(HsrZBuffer, PolygonEdgeOnToTheEye) {
    const Scene scene = loadSmall("tests/scenes/edge_on.json", 160, 120);
    expectZBufferMatchesOracle(scene, 2, 0.1);
    // The quad's plane passes through the eye: it may cover a sliver at most.
    const ZBufferRun run = renderZBuffer(scene);
    std::size_t quad = 0;
    for (std::uint32_t id : run.image.objectIdPlane()) {
        quad += id == 1 ? 1 : 0;
    }
    EXPECT_LE(quad, 120u);
}

TEST(HsrZBuffer, WhittedSceneSmall) {
    expectZBufferMatchesOracle(loadSmall("scenes/whitted.json", 160, 120), 6, 0.5);
}

TEST(HsrZBuffer, BunnySceneSmall) {
    expectZBufferMatchesOracle(loadSmall("scenes/bunny.json", 160, 90), 4, 0.5);
}

// The #20 solids and the #25 surface: polyhedra and a heightfield over the floor.
TEST(HsrZBuffer, PolyhedraAndHeightfieldSmall) {
    expectZBufferMatchesOracle(loadSmall("scenes/bodies.json", 160, 120), 5, 0.5);
}

// #32's section variant: pixels whose nearest surface lies in front of the plane show what
// lies behind it, exactly as the oracle finds by passing through the cut-away hits.
void expectSectionMatchesOracle(const Scene& scene, const std::array<double, 4>& plane,
                                std::size_t minChanged) {
    ZBufferOptions options;
    options.section = plane;
    const ZBufferRun run = renderZBuffer(scene, options);
    const test::RayCastOracle oracle(scenePolygons(scene, {}));
    const Camera camera(scene.camera, scene.width, scene.height);
    const test::OracleImage cut = oracle.render(camera, plane, run.near);
    const test::OracleImage whole = oracle.render(camera, {}, run.near);
    test::expectMatchesOracle(test::compareWithOracle(cut, run.image), "section");
    // The cut must have removed something: pixels whose plain hit is in front of the plane.
    std::size_t changed = 0, shownBehind = 0;
    for (std::size_t k = 0; k < cut.objectId.size(); ++k) {
        if (cut.depth[k] != whole.depth[k]) {
            ++changed;
            shownBehind += run.image.depthPlane()[k] > float(whole.depth[k]) ? 1 : 0;
        }
    }
    EXPECT_GE(changed, minChanged);
    EXPECT_GE(double(shownBehind), 0.99 * double(changed));
}

TEST(HsrZBuffer, SectionPlaneCutsAwayTheFrontOfTheInterpenetratingBoxes) {
    const Scene scene = loadSmall("tests/scenes/interpenetrating.json", 160, 120);
    // Normal towards the eye (3, 2.5, -5) through the origin: the near halves go.
    const Vec3d n = glm::normalize(Vec3d(3, 2.5, -5));
    expectSectionMatchesOracle(scene, {n.x, n.y, n.z, 0.0}, 500);
}

TEST(HsrZBuffer, SectionPlaneOnTheWhittedScene) {
    // x + 0.3·z + 0.5 ≤ 0 is kept: the right part of the scene is cut away, floor included.
    expectSectionMatchesOracle(loadSmall("scenes/whitted.json", 160, 120), {1, 0, 0.3, 0.5}, 2000);
}

TEST(HsrZBuffer, SectionKeepsTheSideTheNormalDoesNotPointTo) {
    // A plane in front of everything with its normal towards the eye removes nothing; turned
    // round it removes everything.
    const Scene scene = loadSmall("tests/scenes/interpenetrating.json", 80, 60);
    const Vec3d eye = scene.camera.eye;
    const Vec3d n = glm::normalize(eye);
    const Vec3d mid = 0.5 * eye; // between the eye and the objects (all within 2 of the origin)
    ZBufferOptions keep;
    keep.section = std::array<double, 4>{n.x, n.y, n.z, -glm::dot(n, mid)};
    ZBufferOptions drop;
    drop.section = std::array<double, 4>{-n.x, -n.y, -n.z, glm::dot(n, mid)};
    const ZBufferRun plain = renderZBuffer(scene);
    const ZBufferRun kept = renderZBuffer(scene, keep);
    const ZBufferRun dropped = renderZBuffer(scene, drop);
    EXPECT_EQ(kept.image.objectIdPlane(), plain.image.objectIdPlane());
    EXPECT_GT(visibleIds(plain.image).size(), 1u);
    EXPECT_EQ(visibleIds(dropped.image), std::set<std::uint32_t>{0});
}

TEST(HsrZBuffer, SameImageForAnyThreadCountAndTileSize) {
    const Scene scene = loadSmall("scenes/whitted.json", 120, 90);
    const ZBufferRun one = renderZBuffer(scene, {}, 1, 16);
    const ZBufferRun two = renderZBuffer(scene, {}, 2, 7);
    ASSERT_GT(visibleIds(one.image).size(), 3u);
    EXPECT_EQ(one.image.objectIdPlane(), two.image.objectIdPlane());
    EXPECT_EQ(one.image.depthPlane(), two.image.depthPlane());
    EXPECT_EQ(one.image.rgbaPlane(), two.image.rgbaPlane());
    EXPECT_EQ(one.image.normalPlane(), two.image.normalPlane());
}

TEST(HsrZBuffer, NoNaNAndUnitNormalsWhereHit) {
    const Scene scene = loadSmall("tests/scenes/open_cylinder.json", 80, 60);
    const ZBufferRun run = renderZBuffer(scene);
    std::size_t hits = 0;
    for (int j = 0; j < scene.height; ++j) {
        for (int i = 0; i < scene.width; ++i) {
            const Vec4f c = run.image.rgba(i, j);
            ASSERT_FALSE(std::isnan(c.x) || std::isnan(c.y) || std::isnan(c.z));
            if (run.image.objectId(i, j) != 0) {
                ++hits;
                EXPECT_NEAR(glm::length(run.image.normal(i, j)), 1.0f, 1e-4f);
                EXPECT_EQ(c.w, 1.0f);
            } else {
                EXPECT_EQ(run.image.depth(i, j), kInfinity);
            }
        }
    }
    EXPECT_GT(hits, 1000u);
}

} // namespace
} // namespace sightline

// The polygon pipeline of hsr/ (PolygonPipeline.h, Coverage.h): the coverage rule against
// raster/'s fills (an independent scan conversion with the same top-left rule), shared edges
// covering each pixel centre exactly once, near-plane and guard-band clipping, the exact 1/z
// plane against the camera's own projection, and no growth of the per-frame arrays.
#include "core/scene/SceneLoader.h"
#include "hsr/Coverage.h"
#include "hsr/PolygonPipeline.h"
#include "raster/FillAlgorithms.h"
#include "tests/PipelineTriangles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace sightline {
namespace {

ProjectedTriangle screenTriangle(Vec2d a, Vec2d b, Vec2d c) {
    ProjectedTriangle t{};
    t.raster[0] = Vec3d(a, 1);
    t.raster[1] = Vec3d(b, 1);
    t.raster[2] = Vec3d(c, 1);
    return t;
}

std::vector<Pixel> covered(const ProjectedTriangle& t, int width, int height) {
    std::vector<Pixel> out;
    TriangleCoverage cover;
    if (!setupCoverage(t, width, height, cover)) {
        return out;
    }
    for (int j = cover.y0; j < cover.y1; ++j) {
        for (int i = cover.x0; i < cover.x1; ++i) {
            if (cover.covers(i, j)) {
                out.push_back({i, j});
            }
        }
    }
    return out;
}

// Random triangles, many with vertices on pixel centres and half-pixel lines (exact ties on
// edges), others anywhere on the 1/256 grid or off it, partly outside the image.
TEST(HsrCoverage, EqualsTheRasterFillsWithTheirTopLeftRule) {
    const int width = 40, height = 30;
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> half(-6, 2 * width + 6);
    std::uniform_real_distribution<double> any(-5.0, 45.0);
    int cases = 0, nonEmpty = 0;
    for (int n = 0; n < 3000; ++n) {
        Vec2d v[3];
        for (Vec2d& p : v) {
            p = n % 2 ? Vec2d(half(rng) * 0.5, half(rng) * 0.5 * 0.75) : Vec2d(any(rng), any(rng));
        }
        std::vector<Pixel> mine = covered(screenTriangle(v[0], v[1], v[2]), width, height);
        std::vector<Pixel> fill = fillPolygons(PolygonFillAlgorithm::OrderedEdgeList,
                                               {{v[0], v[1], v[2]}}, width, height);
        auto byRow = [](const Pixel& a, const Pixel& b) {
            return a.y != b.y ? a.y < b.y : a.x < b.x;
        };
        std::sort(mine.begin(), mine.end(), byRow);
        std::sort(fill.begin(), fill.end(), byRow);
        ASSERT_EQ(mine, fill) << "triangle (" << v[0].x << "," << v[0].y << ") (" << v[1].x << ","
                              << v[1].y << ") (" << v[2].x << "," << v[2].y << ")";
        ++cases;
        nonEmpty += mine.empty() ? 0 : 1;
    }
    EXPECT_EQ(cases, 3000);
    EXPECT_GT(nonEmpty, 1500);
}

// A fan of triangles around a pixel centre, every vertex on a pixel centre or a pixel corner:
// the centres on shared edges are covered once, and the union is exactly the fill of the
// outline.
TEST(HsrCoverage, SharedEdgesCoverEveryCentreExactlyOnce) {
    const int width = 32, height = 32;
    const Vec2d centre(16.5, 16.5);
    std::vector<Vec2d> ring;
    const int spokes = 14;
    for (int k = 0; k < spokes; ++k) {
        const double a = 2 * kPi * k / spokes;
        ring.push_back(Vec2d(std::round(16 + 13 * std::cos(a)) + 0.5 * (k % 2),
                             std::round(16 + 13 * std::sin(a)) + 0.5));
    }
    std::vector<int> count(std::size_t(width * height), 0);
    for (int k = 0; k < spokes; ++k) {
        for (const Pixel& p : covered(
                 screenTriangle(centre, ring[std::size_t(k)], ring[std::size_t((k + 1) % spokes)]),
                 width, height)) {
            ++count[std::size_t(p.y * width + p.x)];
        }
    }
    std::vector<int> expected(count.size(), 0);
    for (const Pixel& p :
         fillPolygons(PolygonFillAlgorithm::ActiveEdgeList, {ring}, width, height)) {
        expected[std::size_t(p.y * width + p.x)] = 1;
    }
    EXPECT_EQ(count, expected);
    EXPECT_GT(std::count(expected.begin(), expected.end(), 1), 300);
}

Scene floorScene() {
    return loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/tests/scenes/floor_near.json");
}

// The floor runs under and behind the eye: after clipping, every vertex is at or beyond the
// near plane and inside the guard band, and the 1/z plane gives each vertex's own depth. With
// the eye a fraction of `near` above the floor, the near plane (not only the bottom side plane)
// is what cuts it.
TEST(HsrPipeline, ClipsTheFloorAtTheNearPlaneAndTheGuardBand) {
    int scenes = 0;
    for (const double eyeHeight : {0.02, 2e-5}) {
        SCOPED_TRACE(eyeHeight);
        Scene scene = floorScene();
        scene.camera.eye.y = eyeHeight;
        scene.camera.lookAt.y = eyeHeight;
        PolygonPipeline pipeline;
        pipeline.setScene(scene, {});
        const Camera camera(scene.camera, 160, 120);
        FrameStats stats;
        pipeline.run(camera, stats);
        ASSERT_GT(pipeline.triangles().size(), 0u);
        EXPECT_EQ(stats.count("polygons in"), pipeline.sceneTriangles().size());
        EXPECT_EQ(stats.count("polygons after clip"), pipeline.triangles().size());
        std::size_t floorPieces = 0;
        double nearest = kInfinity;
        for (const ProjectedTriangle& t : pipeline.triangles()) {
            floorPieces += t.objectId == 1 ? 1 : 0;
            for (const Vec3d& r : t.raster) {
                nearest = std::min(nearest, r.z);
                EXPECT_GE(r.x, -1 - 1e-6);
                EXPECT_LE(r.x, 161 + 1e-6);
                EXPECT_GE(r.y, -1 - 1e-6);
                EXPECT_LE(r.y, 121 + 1e-6);
                // The camera's own projection of the vertex's depth, against the plane.
                EXPECT_NEAR(t.invZ.at(r.x, r.y) * r.z, 1.0, 1e-7);
            }
        }
        EXPECT_GE(nearest, pipeline.nearDistance() * (1 - 1e-6));
        if (eyeHeight < pipeline.nearDistance()) {
            EXPECT_LE(nearest, pipeline.nearDistance() * (1 + 1e-6)); // cut by the near plane
        }
        EXPECT_GE(floorPieces, 2u);
        for (const char* stage : {"transform", "clip", "project"}) {
            bool found = false;
            for (const FrameStats::Stage& s : stats.stages()) {
                found = found || std::string(s.name) == stage;
            }
            EXPECT_TRUE(found) << stage;
        }
        ++scenes;
    }
    EXPECT_EQ(scenes, 2);
}

// Depth at a pixel centre from the plane equals the depth of the world point the camera's
// pixel ray meets on the triangle (intersection of the ray with the triangle's plane, double).
TEST(HsrPipeline, InverseDepthPlaneIsExactAtPixelCentres) {
    const Scene scene =
        loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/tests/scenes/interpenetrating.json");
    PolygonPipeline pipeline;
    pipeline.setScene(scene, {});
    const Camera camera(scene.camera, 160, 120);
    FrameStats stats;
    pipeline.run(camera, stats);
    int checked = 0;
    for (const ProjectedTriangle& t : pipeline.triangles()) {
        const SceneTriangle& s = pipeline.sceneTriangles()[t.source];
        const Vec3d a(s.position[0]), b(s.position[1]), c(s.position[2]);
        const Vec3d n = glm::cross(b - a, c - a);
        const double x = std::floor((t.raster[0].x + t.raster[1].x + t.raster[2].x) / 3) + 0.5;
        const double y = std::floor((t.raster[0].y + t.raster[1].y + t.raster[2].y) / 3) + 0.5;
        const RayD ray = camera.generateRayD(x, y);
        const double along = glm::dot(n, ray.direction);
        if (std::abs(along) < 1e-3 * glm::length(n)) {
            continue;
        }
        const double distance = glm::dot(n, a - ray.origin) / along;
        const double z = distance * glm::dot(ray.direction, camera.forward());
        EXPECT_NEAR(1.0 / t.invZ.at(x, y), z, 1e-9 * z);
        ++checked;
    }
    EXPECT_GT(checked, 100);
}

TEST(HsrPipeline, PerFrameArraysDoNotGrowAfterTheFirstFrame) {
    const Scene scene = floorScene();
    PolygonPipeline pipeline;
    pipeline.setScene(scene, {});
    const Camera camera(scene.camera, 160, 120);
    FrameStats first, second;
    pipeline.run(camera, first);
    const std::uint64_t bytes = pipeline.frameBytes();
    const ProjectedTriangle* data = pipeline.triangles().data();
    pipeline.run(camera, second);
    EXPECT_EQ(pipeline.frameBytes(), bytes);
    EXPECT_EQ(pipeline.triangles().data(), data);
    EXPECT_GT(bytes, 0u);
}

// The parallel stages (setThreads) against the serial pipeline: for any thread count the same
// projected triangles, bit for bit and in the scene's order (sources never decrease), on a
// scene of many chunks, seen whole and from close up (where side and near planes clip).
TEST(HsrPipeline, ParallelStagesGiveTheSerialTrianglesInOrder) {
    const Scene scene = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
    int cases = 0;
    for (const double closeness : {1.0, 0.08}) {
        SCOPED_TRACE(closeness);
        CameraDesc desc = scene.camera;
        desc.eye = desc.lookAt + closeness * (desc.eye - desc.lookAt);
        const Camera camera(desc, 320, 240);
        PolygonPipeline serial;
        serial.setScene(scene, {});
        FrameStats stats;
        serial.run(camera, stats);
        const std::vector<ProjectedTriangle>& expected = serial.triangles();
        ASSERT_GT(serial.sceneTriangles().size(), 20000u); // several chunks
        ASSERT_GT(expected.size(), 1000u);
        std::size_t pieces = 0; // fan triangles beyond the first of a clipped source
        for (std::size_t i = 0; i < expected.size(); ++i) {
            ASSERT_EQ(serial.sources()[i], expected[i].source);
            if (i > 0) {
                ASSERT_LE(expected[i - 1].source, expected[i].source);
                pieces += expected[i - 1].source == expected[i].source ? 1 : 0;
            }
        }
        if (closeness < 1.0) {
            EXPECT_GT(pieces, 0u);                                      // some were clipped
            EXPECT_LT(expected.size(), serial.sceneTriangles().size()); // some culled
        }
        for (const int threads : {2, 3, 0}) {
            PolygonPipeline parallel;
            parallel.setScene(scene, {});
            parallel.setThreads(threads);
            FrameStats parallelStats;
            parallel.run(camera, parallelStats);
            const std::vector<ProjectedTriangle>& got = parallel.triangles();
            ASSERT_EQ(got.size(), expected.size()) << threads;
            for (std::size_t i = 0; i < got.size(); ++i) {
                ASSERT_EQ(got[i].source, expected[i].source) << i;
                ASSERT_EQ(parallel.sources()[i], expected[i].source) << i;
                for (int k = 0; k < 3; ++k) {
                    ASSERT_EQ(got[i].raster[k], expected[i].raster[k]) << i;
                }
                ASSERT_EQ(got[i].invZ.a, expected[i].invZ.a);
                ASSERT_EQ(got[i].invZ.b, expected[i].invZ.b);
                ASSERT_EQ(got[i].invZ.c, expected[i].invZ.c);
                ASSERT_EQ(got[i].objectId, expected[i].objectId);
            }
            ++cases;
        }
    }
    EXPECT_EQ(cases, 6);
}

// A mesh's triangles (vertices shared: transformed once per vertex) and the same triangles as a
// soup (setTriangles: three vertices of their own each, transformed where they are used) give
// the same projected triangles bit for bit, serially and in parallel, seen whole and from close
// up (clipped).
TEST(HsrPipeline, SoupAndMeshPathsGiveTheSameTriangles) {
    const Scene scene = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
    int cases = 0;
    for (const double closeness : {1.0, 0.08}) {
        SCOPED_TRACE(closeness);
        CameraDesc desc = scene.camera;
        desc.eye = desc.lookAt + closeness * (desc.eye - desc.lookAt);
        const Camera camera(desc, 320, 240);
        PolygonPipeline mesh;
        mesh.setScene(scene, {});
        FrameStats stats;
        mesh.run(camera, stats);
        ASSERT_GT(mesh.triangles().size(), 1000u);
        for (const int threads : {1, 2, 3}) {
            PolygonPipeline soup;
            soup.setTriangles(scene, mesh.sceneTriangles());
            soup.setThreads(threads);
            FrameStats soupStats;
            soup.run(camera, soupStats);
            expectSameTriangles(mesh, soup, "soup, threads " + std::to_string(threads));
            ++cases;
        }
    }
    EXPECT_EQ(cases, 6);
}

// The AVX-512 stages (classification and projection, eight triangles at a time) against the
// scalar ones (setSimd(false)): the same projected triangles bit for bit, on the bunny as a mesh
// (corners from the per-vertex array) and as a soup (corners transformed where used), seen whole
// and from close up, and on a soup of huge triangles around the eye with triangles whose plane
// passes exactly through it (dropped by both) and a count that is not a multiple of eight.
TEST(HsrPipeline, SimdStagesGiveTheScalarTriangles) {
    const Scene bunny = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
    Scene around;
    around.width = 160;
    around.height = 120;
    around.camera.eye = {0, 0, 0};
    around.camera.lookAt = {0, 0, 1};
    around.camera.fovY = 60;
    around.materials.push_back(Material{});
    std::vector<SceneTriangle> huge;
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> pos(-3, 3);
    for (int i = 0; i < 2003; ++i) {
        SceneTriangle t{};
        for (int k = 0; k < 3; ++k) {
            // Every 5th in the plane y = 0 or x = 0 through the eye, with exact coordinates.
            const Vec3d p(std::round(pos(rng)), std::round(pos(rng)), std::round(pos(rng)) + 1);
            t.position[k] = Vec3f(i % 5 == 0   ? Vec3d(p.x, 0, p.z)
                                  : i % 5 == 1 ? Vec3d(0, p.y, p.z)
                                               : Vec3d(pos(rng), pos(rng), pos(rng)));
        }
        t.objectId = 1;
        huge.push_back(t);
    }
    int cases = 0;
    std::size_t clipped = 0, dropped = 0;
    const auto compare = [&](PolygonPipeline& simd, PolygonPipeline& scalar, const Camera& camera,
                             const std::string& what) {
        scalar.setSimd(false);
        FrameStats a, b;
        simd.run(camera, a);
        scalar.run(camera, b);
        ASSERT_GT(scalar.triangles().size(), 100u) << what;
        expectSameTriangles(scalar, simd, what);
        std::set<std::uint32_t> shown(scalar.sources().begin(), scalar.sources().end());
        clipped += scalar.triangles().size() - shown.size();
        dropped += scalar.sceneTriangles().size() - shown.size();
        ++cases;
    };
    for (const int threads : {1, 2}) {
        for (const double closeness : {1.0, 0.08}) {
            CameraDesc desc = bunny.camera;
            desc.eye = desc.lookAt + closeness * (desc.eye - desc.lookAt);
            const Camera camera(desc, 320, 240);
            PolygonPipeline mesh, meshScalar;
            for (PolygonPipeline* p : {&mesh, &meshScalar}) {
                p->setScene(bunny, {});
                p->setThreads(threads);
            }
            compare(mesh, meshScalar, camera, "bunny mesh " + std::to_string(closeness));
            PolygonPipeline soup, soupScalar;
            for (PolygonPipeline* p : {&soup, &soupScalar}) {
                p->setTriangles(bunny, mesh.sceneTriangles());
                p->setThreads(threads);
            }
            compare(soup, soupScalar, camera, "bunny soup " + std::to_string(closeness));
        }
        const Camera camera(around.camera, around.width, around.height);
        PolygonPipeline simd, scalar;
        for (PolygonPipeline* p : {&simd, &scalar}) {
            p->setTriangles(around, huge);
            p->setThreads(threads);
        }
        compare(simd, scalar, camera, "around the eye");
        // The triangles in a plane through the eye are dropped (edge-on), by both.
        for (const std::uint32_t s : scalar.sources()) {
            ASSERT_GE(s % 5, 2u) << s;
        }
    }
    EXPECT_EQ(cases, 10);
    EXPECT_GT(clipped, 100u); // fan pieces: straddling triangles were clipped
    EXPECT_GT(dropped, 1000u);
}

} // namespace
} // namespace sightline

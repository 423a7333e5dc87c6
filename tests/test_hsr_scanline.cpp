// The #34 scanline methods, `scanline-zbuffer` and `span-scanline`:
//  - the exact edge crossings and the active lists against hsr/Coverage.h's edge functions
//    evaluated at every pixel centre (random triangles, many on the pixel-centre lattice so the
//    top-left rule is exercised);
//  - both methods against the Embree ray-cast oracle (tests/HsrOracle.h) on scenes that break
//    polygon methods: interpenetration, cyclic overlap, an open quadric seen from inside, an
//    infinite floor through the near plane, a polygon edge-on to the eye, and the shipped
//    whitted and bunny scenes; the section plane against the oracle passing through the cut;
//  - both methods against the zbuffer: the same pixels covered, the same triangle in every
//    pixel but where the two candidates are tied in depth;
//  - counters, determinism over thread counts.
#include "CliRunner.h"
#include "HsrOracle.h"
#include "TempDirTest.h"

#include "core/scene/SceneLoader.h"
#include "hsr/Coverage.h"
#include "hsr/ScanlineActiveLists.h"
#include "hsr/ScanlineTables.h"
#include "hsr/ScanlineZBufferRenderer.h"
#include "hsr/SpanScanlineRenderer.h"
#include "hsr/ZBufferRenderer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <random>
#include <set>
#include <string>

namespace sightline {
namespace {

// ---------------------------------------------------------------------------------------------
// Exact crossings: the scanline lists cover exactly the centres Coverage.h's edge functions do.

std::vector<ProjectedTriangle> randomTriangles(std::mt19937& rng, int count, int width,
                                               int height) {
    std::uniform_real_distribution<double> ux(-1.0, width + 1.0), uy(-1.0, height + 1.0);
    std::uniform_int_distribution<int> lattice(0, 3);
    std::vector<ProjectedTriangle> out;
    for (int t = 0; t < count; ++t) {
        ProjectedTriangle p{};
        // A quarter of the triangles have vertices on the half-pixel lattice (edges through
        // pixel centres, horizontal and vertical edges), another quarter are small slivers.
        const int kind = lattice(rng);
        for (int k = 0; k < 3; ++k) {
            double x = ux(rng), y = uy(rng);
            if (kind == 0) {
                x = std::round(2 * x) / 2;
                y = std::round(2 * y) / 2;
            } else if (kind == 1 && k > 0) {
                x = p.raster[0].x + (ux(rng) - width / 2.0) * 0.05;
                y = p.raster[0].y + (uy(rng) - height / 2.0) * 0.3;
            }
            p.raster[k] = Vec3d(x, y, 1);
        }
        p.invZ = {0, 0, 1};
        p.source = p.objectId = std::uint32_t(t);
        out.push_back(p);
    }
    return out;
}

TEST(HsrScanline, CrossingsCoverExactlyTheCentresOfTheEdgeFunctions) {
    std::mt19937 rng(34);
    const int width = 61, height = 47;
    std::size_t covered = 0, checkedTriangles = 0;
    for (int round = 0; round < 20; ++round) {
        const std::vector<ProjectedTriangle> triangles = randomTriangles(rng, 60, width, height);
        ScanlineTables tables;
        tables.build(triangles, width, height);
        ScanlineActiveLists active;
        active.begin(tables, width);
        // What the scanline lists cover, per triangle and pixel.
        std::vector<std::uint8_t> mark(triangles.size() * width * height, 0);
        for (int row = 0; row < height; ++row) {
            active.activate(row);
            for (const ActiveEdgePair& p : active.pairs()) {
                for (int i = p.xStart; i < p.xEnd; ++i) {
                    ++mark[(std::size_t(p.triangle) * height + row) * width + i];
                }
            }
            active.advance(row);
        }
        EXPECT_TRUE(active.empty());
        for (std::uint32_t t = 0; t < triangles.size(); ++t) {
            TriangleCoverage cover;
            const bool any = setupCoverage(triangles[t], width, height, cover);
            checkedTriangles += any ? 1 : 0;
            for (int j = 0; j < height; ++j) {
                for (int i = 0; i < width; ++i) {
                    const bool expected = any && j >= cover.y0 && j < cover.y1 && i >= cover.x0 &&
                                          i < cover.x1 && cover.covers(i, j);
                    const std::uint8_t got = mark[(std::size_t(t) * height + j) * width + i];
                    ASSERT_EQ(got, expected ? 1 : 0)
                        << "round " << round << " triangle " << t << " pixel " << i << "," << j;
                    covered += got;
                }
            }
        }
    }
    EXPECT_GT(checkedTriangles, 900u);
    EXPECT_GT(covered, 100000u);
}

TEST(HsrScanline, EdgeStepsEqualTheDirectCrossingOnEveryRow) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::int64_t> coordinate(-4000000, 4000000);
    std::size_t rows = 0;
    for (int n = 0; n < 500; ++n) {
        ScanlineEdge e;
        e.x0 = coordinate(rng);
        e.y0 = coordinate(rng) / 64;
        e.dx = coordinate(rng);
        e.dy = 1 + std::abs(coordinate(rng)) / 8;
        const int first = int(firstCentreAtOrAfter(e.y0));
        e.start(first);
        for (int row = first; row < first + 40; ++row, ++rows) {
            // Direct: the smallest column c with centre(c)·dy ≥ x·dy at the row's centre.
            const std::int64_t m = e.x0 * e.dy + (scanlineCentre(row) - e.y0) * e.dx;
            const long double x = (long double)m / (long double)e.dy; // grid units
            std::int64_t c = std::int64_t(std::floor((x - 128) / 256)) - 2;
            while (scanlineCentre(c) * e.dy < m) {
                ++c;
            }
            ASSERT_EQ(e.pixel, c) << "edge " << n << " row " << row;
            ASSERT_GE(e.remainder, 0);
            ASSERT_LT(e.remainder, e.denominator);
            e.advance();
        }
    }
    EXPECT_EQ(rows, 500u * 40u);
}

// ---------------------------------------------------------------------------------------------
// The renderers on scenes.

struct MethodRun {
    Framebuffer image;
    FrameStats stats;
    VisibilityBuffer visible;
    std::vector<ProjectedTriangle> triangles;
};

template <typename R>
MethodRun renderWith(const Scene& scene, const ZBufferOptions& options = {}, int threads = 1,
                     int tile = 16) {
    R renderer(options);
    RenderSettings settings;
    settings.threads = threads;
    settings.tileSize = tile;
    renderer.setScene(scene, settings);
    const Camera camera(scene.camera, scene.width, scene.height);
    MethodRun run{Framebuffer(scene.width, scene.height), {}, {}, {}};
    renderer.renderFrame(camera, run.image, run.stats);
    run.visible = renderer.visibility();
    run.triangles = renderer.pipeline().triangles();
    return run;
}

// Scenes of the kinds that break polygon methods, written for these tests.
const char* const kInterpenetrating = R"({
  "format": "sightline-scene/1", "image": {"width": 160, "height": 120},
  "camera": {"eye": [-1.5, 1.9, -3.4], "look_at": [0, 0.1, 0], "up": [0, 1, 0], "fov_y": 45},
  "lights": [{"type": "point", "position": [4, 7, -5], "color": [1, 1, 1]}],
  "objects": [
    {"type": "box", "min": [-1.2, -0.4, -0.8], "max": [1.2, 0.4, 0.8],
     "transform": [{"rotate": {"axis": [0, 1, 0], "deg": -25}}]},
    {"type": "box", "min": [-0.25, -1.3, -0.25], "max": [0.25, 1.3, 0.25],
     "transform": [{"rotate": {"axis": [1, 0, 0.4], "deg": 40}}]},
    {"type": "sphere", "center": [-0.7, 0.5, -0.3], "radius": 0.55}
  ]})";

// Three planks, each lying over the next and under the one before: no depth order exists.
const char* const kCyclic = R"({
  "format": "sightline-scene/1", "image": {"width": 160, "height": 120},
  "camera": {"eye": [-0.2, 9, 0.5], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov_y": 38},
  "lights": [{"type": "point", "position": [1, 10, 2], "color": [1, 1, 1]}],
  "objects": [
    {"type": "box", "min": [-2.4, -0.08, -0.3], "max": [2.4, 0.08, 0.3],
     "transform": [{"rotate": {"axis": [1, 0, 0], "deg": 7}}, {"translate": [0, 0, 0.9]}]},
    {"type": "box", "min": [-2.4, -0.08, -0.3], "max": [2.4, 0.08, 0.3],
     "transform": [{"rotate": {"axis": [1, 0, 0], "deg": 7}}, {"translate": [0, 0, 0.9]},
                   {"rotate": {"axis": [0, 1, 0], "deg": 120}}]},
    {"type": "box", "min": [-2.4, -0.08, -0.3], "max": [2.4, 0.08, 0.3],
     "transform": [{"rotate": {"axis": [1, 0, 0], "deg": 7}}, {"translate": [0, 0, 0.9]},
                   {"rotate": {"axis": [0, 1, 0], "deg": 240}}]}
  ]})";

// An open cylinder x² + z² = 1 cut to |y| ≤ 1, the eye inside it near the wall.
const char* const kOpenCylinder = R"({
  "format": "sightline-scene/1", "image": {"width": 160, "height": 120},
  "camera": {"eye": [0.4, -0.3, -0.5], "look_at": [-0.3, 0.6, 0.8], "up": [0, 1, 0], "fov_y": 75},
  "lights": [{"type": "point", "position": [0, 0.2, 0], "color": [1, 1, 1]}],
  "objects": [
    {"type": "quadric", "coefficients": [1, 0, 1, 0, 0, 0, 0, 0, 0, -1],
     "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]}},
    {"type": "sphere", "center": [-0.2, 2.5, 1.5], "radius": 0.7}
  ]})";

// The eye a hair above an infinite floor: the floor crosses the near plane.
const char* const kFloorNear = R"({
  "format": "sightline-scene/1", "image": {"width": 160, "height": 120},
  "camera": {"eye": [0.2, 0.015, -1], "look_at": [-0.1, 0.015, 3], "up": [0, 1, 0], "fov_y": 55},
  "lights": [{"type": "point", "position": [2, 5, -2], "color": [1, 1, 1]}],
  "materials": {"floor": {"pattern": {"type": "checker",
                "colors": [[0.8, 0.8, 0.8], [0.2, 0.2, 0.2]], "size": 0.5}}},
  "objects": [
    {"type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "floor"},
    {"type": "box", "min": [0.5, 0, 3], "max": [1.5, 1, 4]},
    {"type": "sphere", "center": [-1, 0.6, 5], "radius": 0.6}
  ]})";

// A square in the plane y = 1 with the eye in that plane: seen edge-on, behind it a box.
const char* const kEdgeOnScene = R"({
  "format": "sightline-scene/1", "image": {"width": 160, "height": 120},
  "camera": {"eye": [-0.3, 1, -4], "look_at": [0, 1, 0], "up": [0, 1, 0], "fov_y": 50},
  "lights": [{"type": "point", "position": [3, 6, -6], "color": [1, 1, 1]}],
  "objects": [
    {"type": "mesh", "file": "square.obj", "smooth": false},
    {"type": "box", "min": [-1.4, 0.2, 2], "max": [1.6, 2.1, 2.8]}
  ]})";
const char* const kEdgeOnObj = "v -1 1 -1\nv 1 1 -1\nv 1 1 1\nv -1 1 1\nf 1 4 3 2\n";

Scene sceneFromText(const char* text, const std::string& name) {
    return loadSceneFromText(text, std::string(SIGHTLINE_SOURCE_DIR) + "/tests/" + name);
}

using test::loadSmall;
using test::visibleIds;

// Both methods against the oracle; the scene must show `minIds` distinct ids (background
// included) and the oracle must hit `minHitFraction` of the pixels, so a blank image fails.
void expectBothMatchOracle(const Scene& scene, std::size_t minIds, double minHitFraction) {
    const test::RayCastOracle oracle(scenePolygons(scene, {}));
    const Camera camera(scene.camera, scene.width, scene.height);
    const test::OracleImage reference = oracle.render(camera);
    const std::size_t pixels = std::size_t(scene.width) * std::size_t(scene.height);
    EXPECT_GE(double(reference.hits()), minHitFraction * double(pixels));
    const MethodRun runs[2] = {renderWith<ScanlineZBufferRenderer>(scene),
                               renderWith<SpanScanlineRenderer>(scene)};
    const char* names[2] = {"scanline-zbuffer", "span-scanline"};
    for (int m = 0; m < 2; ++m) {
        SCOPED_TRACE(names[m]);
        const test::OracleComparison c = test::compareWithOracle(reference, runs[m].image);
        ASSERT_EQ(c.pixels, pixels);
        test::expectMatchesOracle(c, scene.source.c_str());
        EXPECT_GE(visibleIds(runs[m].image).size(), minIds);
        EXPECT_GT(runs[m].stats.count("polygons drawn"), 0u);
        EXPECT_EQ(runs[m].stats.count("active edges max"),
                  2 * runs[m].stats.count("active polygons max"));
        EXPECT_GT(runs[m].stats.count("active polygons max"), 0u);
    }
    EXPECT_GT(runs[0].stats.count("pixels written"), 0u);
    EXPECT_GE(runs[0].stats.count("pixels tested"), runs[0].stats.count("pixels written"));
    EXPECT_GE(runs[1].stats.count("spans"), runs[1].stats.count("intervals"));
}

TEST(HsrScanline, InterpenetratingBoxesAndSphere) {
    expectBothMatchOracle(sceneFromText(kInterpenetrating, "interpenetrating.json"), 4, 0.2);
}

TEST(HsrScanline, CyclicOverlapOfThreePlanks) {
    expectBothMatchOracle(sceneFromText(kCyclic, "cyclic.json"), 4, 0.1);
}

TEST(HsrScanline, OpenCylinderSeenFromInside) {
    expectBothMatchOracle(sceneFromText(kOpenCylinder, "open_cylinder.json"), 2, 0.8);
}

TEST(HsrScanline, InfiniteFloorThroughTheNearPlane) {
    expectBothMatchOracle(sceneFromText(kFloorNear, "floor_near.json"), 4, 0.4);
}

class HsrScanlineEdgeOn : public test::TempDirTest {};

TEST_F(HsrScanlineEdgeOn, PolygonEdgeOnToTheEye) {
    test::writeText(dir() / "square.obj", kEdgeOnObj);
    const Scene scene = loadSceneFromText(kEdgeOnScene, dir() / "edge_on.json");
    expectBothMatchOracle(scene, 2, 0.1);
    // The square's plane passes through the eye: a sliver at most.
    for (const MethodRun& run :
         {renderWith<ScanlineZBufferRenderer>(scene), renderWith<SpanScanlineRenderer>(scene)}) {
        std::size_t square = 0;
        for (std::uint32_t id : run.image.objectIdPlane()) {
            square += id == 1 ? 1 : 0;
        }
        EXPECT_LE(square, 160u);
    }
}

TEST(HsrScanline, WhittedSceneSmall) {
    expectBothMatchOracle(loadSmall("scenes/whitted.json", 160, 120), 6, 0.5);
}

TEST(HsrScanline, BunnySceneSmall) {
    expectBothMatchOracle(loadSmall("scenes/bunny.json", 160, 90), 4, 0.5);
}

// Two thin plates crossing in an X under the eye: on every row their depths cross inside one
// interval, which only a split at the crossing gets right.
const char* const kCrossedPlates = R"({
  "format": "sightline-scene/1", "image": {"width": 160, "height": 120},
  "camera": {"eye": [0, 6, 0], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov_y": 40},
  "lights": [{"type": "point", "position": [1, 8, 1], "color": [1, 1, 1]}],
  "objects": [
    {"type": "box", "min": [-2, -0.02, -1.5], "max": [2, 0.02, 1.5],
     "transform": [{"rotate": {"axis": [0, 0, 1], "deg": 25}}]},
    {"type": "box", "min": [-2, -0.02, -1.5], "max": [2, 0.02, 1.5],
     "transform": [{"rotate": {"axis": [0, 0, 1], "deg": -25}}]}
  ]})";

TEST(HsrScanline, DepthCrossingsSplitTheIntervals) {
    const Scene scene = sceneFromText(kCrossedPlates, "crossed.json");
    expectBothMatchOracle(scene, 3, 0.5);
    const MethodRun span = renderWith<SpanScanlineRenderer>(scene);
    // Each row through the plates has a crossing of the two top faces (and of some side ones).
    EXPECT_GE(span.stats.count("splits at depth crossings"), 60u);
    // One split per row where both plates show, at their crossing: a split at a wrong x would
    // still converge to the same image, but only through more splits.
    std::uint64_t rowsWithBoth = 0;
    for (int j = 0; j < scene.height; ++j) {
        bool seen[3] = {false, false, false};
        for (int i = 0; i < scene.width; ++i) {
            seen[span.image.objectId(i, j) % 3] = true;
        }
        rowsWithBoth += seen[1] && seen[2] ? 1 : 0;
    }
    std::printf("[   info   ] crossed plates: %llu splits, %llu rows with both\n",
                (unsigned long long)span.stats.count("splits at depth crossings"),
                (unsigned long long)rowsWithBoth);
    EXPECT_GE(rowsWithBoth, 60u);
    EXPECT_LE(span.stats.count("splits at depth crossings"), rowsWithBoth + rowsWithBoth / 4);
    // Left of the crossing line x = 0 (the image's middle column) one plate is in front, right
    // of it the other.
    std::size_t side[2][3] = {};
    for (int j = 0; j < scene.height; ++j) {
        for (int i = 0; i < scene.width; ++i) {
            if (std::abs(2 * i + 1 - scene.width) > 6) {
                ++side[i < scene.width / 2 ? 0 : 1][span.image.objectId(i, j) % 3];
            }
        }
    }
    const int leftId = side[0][1] > side[0][2] ? 1 : 2, rightId = 3 - leftId;
    EXPECT_GT(side[0][leftId], 2000u);
    EXPECT_EQ(side[0][rightId], 0u);
    EXPECT_GT(side[1][rightId], 2000u);
    EXPECT_EQ(side[1][leftId], 0u);
}

// Both methods against the zbuffer on the visibility buffers: the same pixels covered; where
// the triangle differs, the two candidates' exact depths there must be tied. Reports the
// fraction of such pixels and of pixels whose Z is bit-identical.
void expectEqualToZBuffer(const Scene& scene, std::size_t minHits) {
    const MethodRun reference = renderWith<ZBufferRenderer>(scene);
    const MethodRun runs[2] = {renderWith<ScanlineZBufferRenderer>(scene),
                               renderWith<SpanScanlineRenderer>(scene)};
    const char* names[2] = {"scanline-zbuffer", "span-scanline"};
    for (int m = 0; m < 2; ++m) {
        SCOPED_TRACE(names[m]);
        const VisibilityBuffer& a = reference.visible;
        const VisibilityBuffer& b = runs[m].visible;
        ASSERT_EQ(b.width(), a.width());
        ASSERT_EQ(b.height(), a.height());
        std::size_t hits = 0, differ = 0, exactZ = 0;
        double maxRelativeZ = 0;
        for (int j = 0; j < a.height(); ++j) {
            for (int i = 0; i < a.width(); ++i) {
                const std::uint32_t ta = a.triangle(i, j), tb = b.triangle(i, j);
                ASSERT_EQ(ta == VisibilityBuffer::kNone, tb == VisibilityBuffer::kNone)
                    << "pixel " << i << "," << j;
                if (ta == VisibilityBuffer::kNone) {
                    continue;
                }
                ++hits;
                if (ta != tb) {
                    ++differ;
                    const double wa = reference.triangles[ta].invZ.at(i + 0.5, j + 0.5);
                    const double wb = reference.triangles[tb].invZ.at(i + 0.5, j + 0.5);
                    EXPECT_LE(std::abs(wa - wb), 1e-6 * std::max(wa, wb))
                        << "not a tie at " << i << "," << j;
                    continue;
                }
                const float za = a.depth(i, j), zb = b.depth(i, j);
                exactZ += za == zb ? 1 : 0;
                maxRelativeZ = std::max(maxRelativeZ, std::abs(double(za) - zb) / za);
            }
        }
        EXPECT_GE(hits, minHits);
        EXPECT_LE(maxRelativeZ, 1e-6);
        std::printf("[   info   ] %s vs zbuffer on %s: %zu hits, %.4f%% other triangle (ties), "
                    "%.4f%% Z bit-identical, max relative Z %.2e\n",
                    names[m], scene.source.c_str(), hits, 100.0 * double(differ) / double(hits),
                    100.0 * double(exactZ) / double(hits - differ), maxRelativeZ);
    }
}

TEST(HsrScanline, EqualToTheZBufferExceptAtTies) {
    expectEqualToZBuffer(sceneFromText(kInterpenetrating, "interpenetrating.json"), 4000);
    expectEqualToZBuffer(sceneFromText(kCyclic, "cyclic.json"), 2000);
    expectEqualToZBuffer(sceneFromText(kOpenCylinder, "open_cylinder.json"), 15000);
    expectEqualToZBuffer(sceneFromText(kFloorNear, "floor_near.json"), 8000);
    expectEqualToZBuffer(sceneFromText(kCrossedPlates, "crossed.json"), 9000);
    expectEqualToZBuffer(loadSmall("scenes/whitted.json", 200, 150), 15000);
    expectEqualToZBuffer(loadSmall("scenes/bunny.json", 200, 112), 11000);
}

// #32's section plane through both methods: what lies in front of the plane is passed through,
// exactly as the oracle does by skipping those hits.
template <typename R>
void expectSectionMatchesOracle(const Scene& scene, const std::array<double, 4>& plane,
                                std::size_t minChanged) {
    ZBufferOptions options;
    options.section = plane;
    const MethodRun run = renderWith<R>(scene, options);
    const test::RayCastOracle oracle(scenePolygons(scene, {}));
    const Camera camera(scene.camera, scene.width, scene.height);
    const test::OracleImage cut = oracle.render(camera, plane);
    const test::OracleImage whole = oracle.render(camera);
    test::expectMatchesOracle(test::compareWithOracle(cut, run.image), "section");
    std::size_t changed = 0;
    for (std::size_t k = 0; k < cut.objectId.size(); ++k) {
        changed += cut.depth[k] != whole.depth[k] ? 1 : 0;
    }
    EXPECT_GE(changed, minChanged);
}

TEST(HsrScanline, SectionPlaneCutsAwayWhatLiesInFront) {
    const Scene boxes = sceneFromText(kInterpenetrating, "interpenetrating.json");
    const Vec3d n = glm::normalize(Vec3d(-1.5, 1.9, -3.4)); // towards the eye, through the origin
    const std::array<double, 4> plane{n.x, n.y, n.z, 0.0};
    expectSectionMatchesOracle<ScanlineZBufferRenderer>(boxes, plane, 1000);
    expectSectionMatchesOracle<SpanScanlineRenderer>(boxes, plane, 1000);
    const Scene whitted = loadSmall("scenes/whitted.json", 160, 120);
    expectSectionMatchesOracle<ScanlineZBufferRenderer>(whitted, {1, 0, 0.3, 0.5}, 2000);
    expectSectionMatchesOracle<SpanScanlineRenderer>(whitted, {1, 0, 0.3, 0.5}, 2000);
}

TEST(HsrScanline, SameImageForAnyThreadCountAndTileSize) {
    const Scene scene = loadSmall("scenes/whitted.json", 120, 90);
    for (int m = 0; m < 2; ++m) {
        const MethodRun one = m == 0 ? renderWith<ScanlineZBufferRenderer>(scene, {}, 1, 16)
                                     : renderWith<SpanScanlineRenderer>(scene, {}, 1, 16);
        const MethodRun two = m == 0 ? renderWith<ScanlineZBufferRenderer>(scene, {}, 2, 7)
                                     : renderWith<SpanScanlineRenderer>(scene, {}, 2, 7);
        ASSERT_GT(visibleIds(one.image).size(), 3u);
        EXPECT_EQ(one.image.objectIdPlane(), two.image.objectIdPlane());
        EXPECT_EQ(one.image.depthPlane(), two.image.depthPlane());
        EXPECT_EQ(one.image.rgbaPlane(), two.image.rgbaPlane());
    }
}

TEST(HsrScanline, StagesAndCountersReported) {
    const Scene scene = sceneFromText(kInterpenetrating, "interpenetrating.json");
    for (const MethodRun& run :
         {renderWith<ScanlineZBufferRenderer>(scene), renderWith<SpanScanlineRenderer>(scene)}) {
        std::set<std::string> stages;
        for (const FrameStats::Stage& s : run.stats.stages()) {
            stages.insert(s.name);
        }
        EXPECT_EQ(stages, (std::set<std::string>{"transform", "clip", "project", "y-groups",
                                                 "visibility", "shading"}));
        EXPECT_GT(run.stats.count("polygons drawn"), 100u);
        EXPECT_GE(run.stats.count("polygons after clip"), run.stats.count("polygons in") / 2);
        EXPECT_LE(run.stats.count("polygons drawn"), run.stats.count("polygons after clip"));
        EXPECT_GT(run.stats.peakBytes, std::uint64_t(scene.width) * scene.height * 8);
    }
    const MethodRun span =
        renderWith<SpanScanlineRenderer>(sceneFromText(kCrossedPlates, "x.json"));
    EXPECT_GT(span.stats.count("intervals"), std::uint64_t(scene.height));
    EXPECT_GT(span.stats.count("splits at depth crossings"), 0u);
}

// The zbuffer's held-out scenes (tests/scenes/) through both methods as well.
TEST(HsrScanline, TheZBufferTestScenes) {
    struct Case {
        const char* file;
        std::size_t minIds;
        double minHits;
    };
    const Case cases[] = {{"interpenetrating.json", 4, 0.15},
                          {"cyclic.json", 4, 0.1},
                          {"open_cylinder.json", 3, 0.5},
                          {"floor_near.json", 4, 0.4},
                          {"edge_on.json", 2, 0.1}};
    int run = 0;
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file);
        expectBothMatchOracle(loadSmall(std::string("tests/scenes/") + c.file, 160, 120), c.minIds,
                              c.minHits);
        expectEqualToZBuffer(loadSmall(std::string("tests/scenes/") + c.file, 160, 120), 1000);
        ++run;
    }
    EXPECT_EQ(run, 5);
}

class HsrScanlineCli : public test::TempDirTest {};

TEST_F(HsrScanlineCli, BothMethodsListedAndRendered) {
    const test::CliResult list = test::runCli({"render", "--method", "list"}, dir());
    EXPECT_EQ(list.status, 0);
    EXPECT_NE(list.out.find("scanline-zbuffer"), std::string::npos);
    EXPECT_NE(list.out.find("span-scanline"), std::string::npos);
    for (const char* method : {"scanline-zbuffer", "span-scanline"}) {
        const auto out = dir() / (std::string(method) + ".exr");
        const test::CliResult r =
            test::runCli({"render", std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/whitted.json",
                          "--method", method, "--width", "64", "--height", "48", "--section",
                          "1,0,0.3,0.5", "-o", out.string()},
                         dir());
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_TRUE(std::filesystem::exists(out)) << method;
    }
}

} // namespace
} // namespace sightline

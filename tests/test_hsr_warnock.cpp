// Warnock's window subdivision (#29–#30). First each classification test of a triangle against
// a window (hsr/WarnockWindow.h) against brute force: Boost.Geometry clips the triangle to the
// window rectangle, and the area of what is left names the class (all of the triangle:
// contained; none: disjoint; all of the window: surrounding; else intersecting); segments and
// points are checked with its intersects/within. Then the method against the Embree ray-cast
// oracle (tests/HsrOracle.h) on the zbuffer tests' scenes, and its determinism and counters.
#include "HsrOracle.h"

// Boost 1.74's rescale policy (inside bg::intersection) trips GCC 12's -Wmaybe-uninitialized in
// Release builds: a false positive in the library, silenced here as test_raster_clip_polygons
// does.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "core/scene/SceneLoader.h"
#include "hsr/WarnockRenderer.h"
#include "hsr/WarnockWindow.h"
#include "hsr/ZBufferRenderer.h"

#include <gtest/gtest.h>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/segment.hpp>

#include <random>
#include <set>
#include <string>

namespace sightline {
namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;
using BgBox = bg::model::box<BgPoint>;
using BgSegment = bg::model::segment<BgPoint>;

BgPolygon bgTriangle(const GridTriangle& t) {
    BgPolygon p;
    for (int k = 0; k < 3; ++k) {
        bg::append(p.outer(), BgPoint(double(t.x[k]), double(t.y[k])));
    }
    bg::append(p.outer(), BgPoint(double(t.x[0]), double(t.y[0])));
    bg::correct(p);
    return p;
}

BgPolygon bgRect(const GridRect& w) {
    BgPolygon p;
    bg::convert(BgBox(BgPoint(double(w.x0), double(w.y0)), BgPoint(double(w.x1), double(w.y1))), p);
    bg::correct(p);
    return p;
}

// The class from exact clipping: the area of triangle ∩ window against both areas. Only for
// cases in general position (no vertex on a window side line, no corner on an edge's line), so
// every contact is a crossing with area.
WindowClass bruteForceClass(const GridTriangle& t, const GridRect& w) {
    const BgPolygon tri = bgTriangle(t), rect = bgRect(w);
    std::vector<BgPolygon> clipped;
    bg::intersection(tri, rect, clipped);
    double area = 0;
    for (const BgPolygon& p : clipped) {
        area += bg::area(p);
    }
    const double triArea = bg::area(tri), rectArea = bg::area(rect);
    const double eps = 1e-9 * std::min(triArea, rectArea);
    if (area <= eps) {
        return WindowClass::Disjoint;
    }
    if (std::abs(area - triArea) <= eps) {
        return WindowClass::Contained;
    }
    if (std::abs(area - rectArea) <= eps) {
        return WindowClass::Surrounding;
    }
    return WindowClass::Intersecting;
}

bool generalPosition(const GridTriangle& t, const GridRect& w) {
    for (int k = 0; k < 3; ++k) {
        if (t.x[k] == w.x0 || t.x[k] == w.x1 || t.y[k] == w.y0 || t.y[k] == w.y1) {
            return false;
        }
        const int n = (k + 1) % 3;
        const std::int64_t cx[4] = {w.x0, w.x1, w.x1, w.x0}, cy[4] = {w.y0, w.y0, w.y1, w.y1};
        for (int c = 0; c < 4; ++c) {
            const std::int64_t f =
                (t.x[n] - t.x[k]) * (cy[c] - t.y[k]) - (t.y[n] - t.y[k]) * (cx[c] - t.x[k]);
            if (f == 0) {
                return false;
            }
        }
    }
    const std::int64_t area =
        (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.y[1] - t.y[0]) * (t.x[2] - t.x[0]);
    return area != 0;
}

struct RandomCase {
    GridTriangle triangle;
    GridRect window;
};

// Windows of 2..64 pixels on a 64-pixel image, triangles of three sizes so that every class
// is frequent; `seed` fixes the cases.
std::vector<RandomCase> randomCases(std::size_t count, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::vector<RandomCase> cases;
    while (cases.size() < count) {
        std::uniform_int_distribution<int> px(0, 62);
        const int x0 = px(rng), y0 = px(rng);
        const int x1 = std::uniform_int_distribution<int>(x0 + 2, 64)(rng);
        const int y1 = std::uniform_int_distribution<int>(y0 + 2, 64)(rng);
        const GridRect w = windowCentres(x0, y0, x1, y1);
        // Small triangles around a point of the window (mostly contained), middle-sized
        // ones anywhere (mostly intersecting or disjoint), large ones (often surrounding).
        const int kind = int(cases.size() % 3);
        const std::int64_t scale = kind == 0 ? 512 : kind == 1 ? 4096 : 32768;
        std::uniform_int_distribution<std::int64_t> anywhere(-4096, 64 * 256 + 4096);
        std::uniform_int_distribution<std::int64_t> inX(w.x0, w.x1), inY(w.y0, w.y1);
        std::uniform_int_distribution<std::int64_t> offset(-scale, scale);
        const std::int64_t cx = kind == 0 ? inX(rng) : anywhere(rng);
        const std::int64_t cy = kind == 0 ? inY(rng) : anywhere(rng);
        std::int64_t x[3], y[3];
        for (int k = 0; k < 3; ++k) {
            x[k] = cx + offset(rng);
            y[k] = cy + offset(rng);
        }
        const GridTriangle t = gridTriangle(x, y);
        if (generalPosition(t, w)) {
            cases.push_back({t, w});
        }
    }
    return cases;
}

constexpr std::size_t kCases = 20000;

TEST(HsrWarnockWindow, ClassificationMatchesClippingByBoostGeometry) {
    const std::vector<RandomCase> cases = randomCases(kCases, 29);
    ASSERT_EQ(cases.size(), kCases);
    std::size_t perClass[kWindowClassCount] = {};
    std::size_t wrongRay = 0, wrongAngles = 0;
    for (const RandomCase& c : cases) {
        const WindowClass expected = bruteForceClass(c.triangle, c.window);
        ++perClass[int(expected)];
        wrongRay += classifyAgainstWindow(c.triangle, c.window, CornerTest::Ray) != expected;
        wrongAngles += classifyAgainstWindow(c.triangle, c.window, CornerTest::Angles) != expected;
    }
    EXPECT_EQ(wrongRay, 0u);
    EXPECT_EQ(wrongAngles, 0u);
    // Every class is well represented, so none of the tests is checked on a handful of cases.
    for (int k = 0; k < kWindowClassCount; ++k) {
        EXPECT_GE(perClass[k], kCases / 40) << "class " << k;
    }
}

TEST(HsrWarnockWindow, BoundingBoxTestsAgainstClipping) {
    const std::vector<RandomCase> cases = randomCases(kCases, 30);
    ASSERT_EQ(cases.size(), kCases);
    std::size_t inside = 0, outside = 0, missedDisjoint = 0;
    for (const RandomCase& c : cases) {
        const WindowClass expected = bruteForceClass(c.triangle, c.window);
        // Inside: exactly the contained ones (a convex set lies in a box iff its box does).
        EXPECT_EQ(boxInsideWindow(c.triangle, c.window), expected == WindowClass::Contained);
        // Outside: only disjoint ones, but not all of them (the notes' unrecognised case).
        if (boxOutsideWindow(c.triangle, c.window)) {
            ++outside;
            EXPECT_EQ(expected, WindowClass::Disjoint);
        } else if (expected == WindowClass::Disjoint) {
            ++missedDisjoint;
        }
        inside += boxInsideWindow(c.triangle, c.window) ? 1 : 0;
    }
    EXPECT_GE(inside, kCases / 20);
    EXPECT_GE(outside, kCases / 20);
    EXPECT_GE(missedDisjoint, kCases / 200);
}

TEST(HsrWarnockWindow, EdgeTestAgainstSegmentIntersection) {
    const std::vector<RandomCase> cases = randomCases(kCases, 31);
    ASSERT_EQ(cases.size(), kCases);
    std::size_t meets = 0, misses = 0, lineCrossesOnly = 0;
    for (const RandomCase& c : cases) {
        const GridTriangle& t = c.triangle;
        const BgBox box(BgPoint(double(c.window.x0), double(c.window.y0)),
                        BgPoint(double(c.window.x1), double(c.window.y1)));
        for (int k = 0; k < 3; ++k) {
            const int n = (k + 1) % 3;
            const BgSegment edge(BgPoint(double(t.x[k]), double(t.y[k])),
                                 BgPoint(double(t.x[n]), double(t.y[n])));
            const bool expected = bg::intersects(edge, bgRect(c.window));
            EXPECT_EQ(edgeMeetsWindow(t, k, c.window), expected);
            meets += expected ? 1 : 0;
            misses += expected ? 0 : 1;
            // Cases where only the notes' "*" (the crossing on the edge) rejects: the line
            // through the edge crosses the window but the edge does not.
            if (!expected) {
                const double dx = double(t.x[n] - t.x[k]), dy = double(t.y[n] - t.y[k]);
                const double l = 1e5; // far beyond the window either way
                const BgSegment line(BgPoint(double(t.x[k]) - dx * l, double(t.y[k]) - dy * l),
                                     BgPoint(double(t.x[k]) + dx * l, double(t.y[k]) + dy * l));
                lineCrossesOnly += bg::intersects(line, box) ? 1 : 0;
            }
        }
    }
    EXPECT_GE(meets, kCases / 4);
    EXPECT_GE(misses, kCases / 4);
    EXPECT_GE(lineCrossesOnly, kCases / 50);
}

TEST(HsrWarnockWindow, CornerTestsAgainstPointInPolygon) {
    const std::vector<RandomCase> cases = randomCases(kCases, 32);
    ASSERT_EQ(cases.size(), kCases);
    std::size_t in = 0, out = 0;
    for (const RandomCase& c : cases) {
        // Every corner of the window: none lies on an edge's line (general position).
        const std::int64_t cx[4] = {c.window.x0, c.window.x1, c.window.x1, c.window.x0};
        const std::int64_t cy[4] = {c.window.y0, c.window.y0, c.window.y1, c.window.y1};
        const BgPolygon tri = bgTriangle(c.triangle);
        for (int k = 0; k < 4; ++k) {
            const bool expected = bg::within(BgPoint(double(cx[k]), double(cy[k])), tri);
            EXPECT_EQ(insideByRay(c.triangle, cx[k], cy[k]), expected);
            EXPECT_EQ(insideByAngles(c.triangle, cx[k], cy[k]), expected);
            in += expected ? 1 : 0;
            out += expected ? 0 : 1;
        }
    }
    EXPECT_GE(in, kCases / 5);
    EXPECT_GE(out, kCases / 5);
}

TEST(HsrWarnockWindow, ContactIsIntersectingNotDisjoint) {
    // The random cases avoid contact; here a triangle only touches the window (pixels 2..5 in
    // both directions), by a vertex at each corner and by an edge along each side. Such a
    // triangle may cover the centre it touches (coverage rule), so it must not be dropped.
    const GridRect w = windowCentres(2, 2, 6, 6);
    const std::int64_t cx[4] = {w.x0, w.x1, w.x1, w.x0}, cy[4] = {w.y0, w.y0, w.y1, w.y1};
    const std::int64_t out[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}; // away from the window
    std::size_t cases = 0;
    for (int c = 0; c < 4; ++c) {
        const std::int64_t dx = out[c][0] * 300, dy = out[c][1] * 300;
        const std::int64_t vx[3] = {cx[c], cx[c] + dx, cx[c] + dx / 3};
        const std::int64_t vy[3] = {cy[c], cy[c] + dy / 3, cy[c] + dy};
        EXPECT_EQ(classifyAgainstWindow(gridTriangle(vx, vy), w), WindowClass::Intersecting) << c;
        const std::int64_t ex[3] = {w.x0 - 500, w.x0, w.x0};
        const std::int64_t ey[3] = {cy[c], w.y0, w.y1}; // edge on the left side, apex outside
        EXPECT_EQ(classifyAgainstWindow(gridTriangle(ex, ey), w), WindowClass::Intersecting) << c;
        cases += 2;
    }
    EXPECT_EQ(cases, 8u);
}

TEST(HsrWarnockWindow, RayThroughAVertexCountsOnce) {
    // The ray from (0, 0) to +x passes through the vertex (10, 0): inside when the triangle
    // spans the ray's line there, outside when both edges at it lie on one side.
    const std::int64_t ax[3] = {10, -5, -5}, ay[3] = {0, 10, -10};
    const std::int64_t bx[3] = {10, 20, 20}, by[3] = {0, 10, 5};
    EXPECT_TRUE(insideByRay(gridTriangle(ax, ay), 0, 0));
    EXPECT_FALSE(insideByRay(gridTriangle(bx, by), 0, 0));
    EXPECT_TRUE(insideByAngles(gridTriangle(ax, ay), 0, 0));
    EXPECT_FALSE(insideByAngles(gridTriangle(bx, by), 0, 0));
}

using WarnockRun = test::MethodRun;

WarnockRun renderWarnock(const Scene& scene, int threads = 1, int tile = 16) {
    WarnockRenderer renderer;
    return test::renderOneFrame(renderer, scene, threads, tile);
}

using test::loadSmall;
using test::visibleIds;

// The counters must describe a subdivision: every window examined ends in one of the four
// outcomes or is split into two to four windows.
void expectConsistentCounters(const FrameStats& s, std::size_t pixels) {
    const std::uint64_t windows = s.count("windows");
    const std::uint64_t ended = s.count("windows background") + s.count("windows one polygon") +
                                s.count("windows surrounder") + s.count("windows pixel");
    ASSERT_GE(windows, ended);
    const std::uint64_t split = windows - ended;
    EXPECT_GE(windows - 1, 2 * split);
    EXPECT_LE(windows - 1, 4 * split);
    EXPECT_LE(s.count("windows pixel"), pixels);
    EXPECT_GT(s.count("window depth"), 0u);
    const std::uint64_t classified =
        s.count("classified disjoint") + s.count("classified contained") +
        s.count("classified intersecting") + s.count("classified surrounding");
    EXPECT_GE(classified, s.count("polygons after clip") > 0 ? windows : 0);
}

// The method against the oracle, as the zbuffer tests do: at least `minIds` distinct ids
// (background included) and `minHitFraction` of the pixels hit, so a blank image cannot pass.
// `minSurrounder`: windows that case 5 (a surrounding polygon in front) must have filled.
void expectWarnockMatchesOracle(const Scene& scene, std::size_t minIds, double minHitFraction,
                                std::uint64_t minSurrounder = 0) {
    const WarnockRun run = renderWarnock(scene);
    const test::RayCastOracle oracle(scenePolygons(scene, {}));
    const Camera camera(scene.camera, scene.width, scene.height);
    const test::OracleImage reference = oracle.render(camera, {}, run.near);
    const test::OracleComparison c = test::compareWithOracle(reference, run.image);
    const std::size_t pixels = std::size_t(scene.width) * std::size_t(scene.height);
    ASSERT_EQ(c.pixels, pixels);
    test::expectMatchesOracle(c, scene.source.c_str());
    EXPECT_GE(visibleIds(run.image).size(), minIds);
    EXPECT_GE(double(reference.hits()), minHitFraction * double(c.pixels));
    EXPECT_GE(run.stats.count("windows surrounder"), minSurrounder);
    expectConsistentCounters(run.stats, pixels);
    EXPECT_GT(run.stats.peakBytes, 0u);
    std::set<std::string> stages;
    for (const FrameStats::Stage& s : run.stats.stages()) {
        stages.insert(s.name);
    }
    EXPECT_EQ(stages,
              (std::set<std::string>{"transform", "clip", "project", "visibility", "shading"}));
    std::string counters;
    for (const FrameStats::Counter& k : run.stats.counters()) {
        counters += std::string(k.name) + "=" + std::to_string(k.value) + " ";
    }
    ::testing::Test::RecordProperty("counters", counters);
}

TEST(HsrWarnock, InterpenetratingBoxesAndSphere) {
    expectWarnockMatchesOracle(loadSmall("tests/scenes/interpenetrating.json", 160, 120), 4, 0.15);
}

TEST(HsrWarnock, CyclicOverlapOfThreeLongBoxes) {
    expectWarnockMatchesOracle(loadSmall("tests/scenes/cyclic.json", 160, 120), 4, 0.1);
}

TEST(HsrWarnock, OpenCylinderSeenFromInside) {
    expectWarnockMatchesOracle(loadSmall("tests/scenes/open_cylinder.json", 160, 120), 3, 0.5);
}

TEST(HsrWarnock, InfiniteFloorThroughTheNearPlane) {
    Scene scene = loadSmall("tests/scenes/floor_near.json", 160, 120);
    expectWarnockMatchesOracle(scene, 4, 0.4);
    scene.camera.eye.y = scene.camera.lookAt.y = 2e-5; // the floor nearer than `near` cut away
    expectWarnockMatchesOracle(scene, 4, 0.3);
}

TEST(HsrWarnock, PolygonEdgeOnToTheEye) {
    const Scene scene = loadSmall("tests/scenes/edge_on.json", 160, 120);
    expectWarnockMatchesOracle(scene, 2, 0.1);
    const WarnockRun run = renderWarnock(scene);
    std::size_t quad = 0;
    for (std::uint32_t id : run.image.objectIdPlane()) {
        quad += id == 1 ? 1 : 0;
    }
    EXPECT_LE(quad, 120u);
}

TEST(HsrWarnock, WhittedSceneSmall) {
    expectWarnockMatchesOracle(loadSmall("scenes/whitted.json", 160, 120), 6, 0.5, 1);
}

TEST(HsrWarnock, BunnySceneSmall) {
    expectWarnockMatchesOracle(loadSmall("scenes/bunny.json", 160, 90), 4, 0.5);
}

TEST(HsrWarnock, SameImageForAnyThreadCountAndTileSize) {
    const Scene scene = loadSmall("scenes/whitted.json", 120, 90);
    const WarnockRun one = renderWarnock(scene, 1, 16);
    const WarnockRun two = renderWarnock(scene, 2, 7);
    ASSERT_GT(visibleIds(one.image).size(), 3u);
    EXPECT_EQ(one.image.objectIdPlane(), two.image.objectIdPlane());
    EXPECT_EQ(one.image.depthPlane(), two.image.depthPlane());
    EXPECT_EQ(one.image.rgbaPlane(), two.image.rgbaPlane());
}

TEST(HsrWarnock, LaterFramesReuseTheirMemory) {
    // After the first frame the lists and stacks have their size: the same frame again needs
    // no more (peakBytes counts their capacities) and gives the same image.
    const Scene scene = loadSmall("scenes/whitted.json", 120, 90);
    WarnockRenderer renderer;
    renderer.setScene(scene, RenderSettings{});
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer first(scene.width, scene.height), second(scene.width, scene.height);
    FrameStats s1, s2;
    renderer.renderFrame(camera, first, s1);
    renderer.renderFrame(camera, second, s2);
    EXPECT_EQ(s1.peakBytes, s2.peakBytes);
    EXPECT_EQ(first.objectIdPlane(), second.objectIdPlane());
    EXPECT_EQ(s1.count("windows"), s2.count("windows"));
}

} // namespace
} // namespace sightline

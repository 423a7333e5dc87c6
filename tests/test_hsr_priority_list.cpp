// The #33 priority list (Newell–Newell–Sancha). First each of the notes' tests a–e on polygon
// pairs against brute force: Boost.Geometry's intersection area of the two projections says
// whether they overlap, and the depths of both polygons sampled densely over that overlap
// (each from its own three vertices, not from the planes the tests use) say whether P is ever
// in front of Q — what "P does not hide Q" means; the sides of a plane by the determinant of
// its three points. Then the cut by a plane against areas and sides, and the method against
// the Embree ray-cast oracle (tests/HsrOracle.h) on the scenes of the other polygon methods,
// its determinism, counters and memory reuse.
#include "CliRunner.h"
#include "HsrOracle.h"
#include "TempDirTest.h"

// Boost 1.74's rescale policy (inside bg::intersection) trips GCC 12's -Wmaybe-uninitialized in
// Release builds: a false positive in the library, silenced as test_hsr_warnock does.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "bench/Sweep.h"
#include "core/scene/SceneLoader.h"
#include "hsr/PriorityListRenderer.h"
#include "hsr/PriorityListTests.h"

#include <gtest/gtest.h>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace sightline {
namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;

// A polygon of a test: three points (x, y, w) on the screen, w = 1/z growing to the eye.
using Tri = std::array<Vec3d, 3>;

// The plane w = a·x + b·y + c through the three points, by Cramer's rule.
InverseDepthPlane planeThrough(const Tri& t) {
    const double det =
        (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[2].x - t[0].x) * (t[1].y - t[0].y);
    const double dw1 = t[1].z - t[0].z, dw2 = t[2].z - t[0].z;
    InverseDepthPlane p;
    p.a = (dw1 * (t[2].y - t[0].y) - dw2 * (t[1].y - t[0].y)) / det;
    p.b = ((t[1].x - t[0].x) * dw2 - (t[2].x - t[0].x) * dw1) / det;
    p.c = t[0].z - p.a * t[0].x - p.b * t[0].y;
    return p;
}

ListPolygon listPolygon(const Tri& t) {
    const double x[3] = {t[0].x, t[1].x, t[2].x}, y[3] = {t[0].y, t[1].y, t[2].y};
    return makeListPolygon(x, y, planeThrough(t), 0);
}

BgPolygon bgTriangle(const Tri& t) {
    BgPolygon p;
    for (int k = 0; k <= 3; ++k) {
        bg::append(p.outer(), BgPoint(t[std::size_t(k % 3)].x, t[std::size_t(k % 3)].y));
    }
    bg::correct(p);
    return p;
}

double overlapArea(const Tri& p, const Tri& q) {
    std::vector<BgPolygon> out;
    bg::intersection(bgTriangle(p), bgTriangle(q), out);
    double area = 0;
    for (const BgPolygon& o : out) {
        area += bg::area(o);
    }
    return area;
}

// Barycentric coordinates of (x, y) in t's projection; all > 0 strictly inside.
Vec3d barycentric(const Tri& t, double x, double y) {
    const double d = (t[1].y - t[2].y) * (t[0].x - t[2].x) + (t[2].x - t[1].x) * (t[0].y - t[2].y);
    const double l0 = ((t[1].y - t[2].y) * (x - t[2].x) + (t[2].x - t[1].x) * (y - t[2].y)) / d;
    const double l1 = ((t[2].y - t[0].y) * (x - t[2].x) + (t[0].x - t[2].x) * (y - t[2].y)) / d;
    return {l0, l1, 1 - l0 - l1};
}

// Brute force: whether P is in front of Q (larger w) anywhere both cover, sampled on a dense
// grid over the overlap of their boxes, each depth from its own vertices.
bool bruteForceHides(const Tri& p, const Tri& q) {
    double x0 = -1e300, x1 = 1e300, y0 = -1e300, y1 = 1e300;
    for (const Tri* t : {&p, &q}) {
        x0 = std::max(x0, std::min({(*t)[0].x, (*t)[1].x, (*t)[2].x}));
        x1 = std::min(x1, std::max({(*t)[0].x, (*t)[1].x, (*t)[2].x}));
        y0 = std::max(y0, std::min({(*t)[0].y, (*t)[1].y, (*t)[2].y}));
        y1 = std::min(y1, std::max({(*t)[0].y, (*t)[1].y, (*t)[2].y}));
    }
    if (x0 >= x1 || y0 >= y1) {
        return false;
    }
    constexpr int kSamples = 160;
    for (int j = 0; j <= kSamples; ++j) {
        for (int i = 0; i <= kSamples; ++i) {
            const double x = x0 + (x1 - x0) * i / kSamples, y = y0 + (y1 - y0) * j / kSamples;
            const Vec3d bp = barycentric(p, x, y), bq = barycentric(q, x, y);
            if (std::min({bp.x, bp.y, bp.z}) <= 1e-9 || std::min({bq.x, bq.y, bq.z}) <= 1e-9) {
                continue; // only where both cover with area
            }
            const double wp = bp.x * p[0].z + bp.y * p[1].z + bp.z * p[2].z;
            const double wq = bq.x * q[0].z + bq.y * q[1].z + bq.z * q[2].z;
            if (wp > wq + 1e-9) {
                return true;
            }
        }
    }
    return false;
}

// The side of the plane through u's points that v lies on, by the determinant, oriented so
// that the eye (w → +∞) is on the negative side: +1 far, −1 near, 0 within `tolerance`.
int bruteForceSide(const Tri& u, const Vec3d& v, double tolerance = 1e-9) {
    Vec3d n = glm::cross(u[1] - u[0], u[2] - u[0]);
    if (n.z < 0) {
        n = -n; // n points to the eye
    }
    const double d = glm::dot(n, v - u[0]) / glm::length(n);
    return d > tolerance ? -1 : (d < -tolerance ? 1 : 0);
}

bool bruteForceAllOnSide(const Tri& u, const Tri& w, int side) {
    for (const Vec3d& v : w) {
        const int s = bruteForceSide(u, v);
        if (s != 0 && s != side) {
            return false;
        }
    }
    return true;
}

// A random triangle on the 1/256 grid (so the grid the tests snap to changes nothing), with
// depths w in [0.4, 2].
Tri randomTri(std::mt19937& rng, double spread, double size) {
    std::uniform_real_distribution<double> centre(0, spread), offset(-size, size), w(0.4, 2);
    const auto grid = [](double v) { return std::round(v * 256) / 256; };
    const double cx = centre(rng), cy = centre(rng);
    Tri t;
    for (Vec3d& v : t) {
        v = Vec3d(grid(cx + offset(rng)), grid(cy + offset(rng)), w(rng));
    }
    return t;
}

double doubleArea2d(const Tri& t) {
    return (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[2].x - t[0].x) * (t[1].y - t[0].y);
}

// Random pairs in general position: no degenerate triangle, no vertex within 1e-6 of the
// other's plane (so the tolerance of the test function decides nothing).
struct Pair {
    Tri p, q;
};
std::vector<Pair> randomPairs(std::size_t count) {
    std::mt19937 rng(33);
    std::vector<Pair> pairs;
    while (pairs.size() < count) {
        const double spread = pairs.size() % 2 == 0 ? 40 : 12;
        Pair pair{randomTri(rng, spread, 8), randomTri(rng, spread, 8)};
        if (std::abs(doubleArea2d(pair.p)) < 1 || std::abs(doubleArea2d(pair.q)) < 1) {
            continue;
        }
        bool general = true;
        for (int s = 0; s < 2; ++s) {
            const Tri& u = s == 0 ? pair.p : pair.q;
            const Tri& w = s == 0 ? pair.q : pair.p;
            for (const Vec3d& v : w) {
                general = general && bruteForceSide(u, v, 1e-6) != 0;
            }
        }
        if (general) {
            pairs.push_back(pair);
        }
    }
    return pairs;
}

TEST(HsrPriorityListTests, EachTestAgainstBruteForceOnRandomPairs) {
    const std::vector<Pair> pairs = randomPairs(3000);
    std::size_t passed[5] = {}, failed[5] = {}, hiding = 0, overlapping = 0;
    for (const Pair& pair : pairs) {
        const ListPolygon p = listPolygon(pair.p), q = listPolygon(pair.q);
        const double area = overlapArea(pair.p, pair.q);
        const bool hides = bruteForceHides(pair.p, pair.q);
        hiding += hides ? 1 : 0;
        overlapping += area > 0 ? 1 : 0;
        const bool result[5] = {testA(p.box, q.box), testB(p.box, q.box), testC(p, q), testD(p, q),
                                testE(p, q)};
        for (int t = 0; t < 5; ++t) {
            (result[t] ? passed : failed)[t] += 1;
            // Whatever test passes, P must not hide Q.
            if (result[t]) {
                EXPECT_FALSE(hides) << "test " << char('a' + t);
            }
        }
        // a, b: the boxes; e: the projections, exactly (no area in common).
        const auto boxApart = [](const Tri& u, const Tri& v, int axis) {
            const auto lo = [axis](const Tri& t) {
                return std::min({t[0][axis], t[1][axis], t[2][axis]});
            };
            const auto hi = [axis](const Tri& t) {
                return std::max({t[0][axis], t[1][axis], t[2][axis]});
            };
            return hi(u) <= lo(v) || hi(v) <= lo(u);
        };
        EXPECT_EQ(result[0], boxApart(pair.p, pair.q, 0));
        EXPECT_EQ(result[1], boxApart(pair.p, pair.q, 1));
        EXPECT_EQ(result[4], !(area > 1e-9));
        // c: P wholly on the far side of Q's plane; d: Q wholly on the near side of P's.
        EXPECT_EQ(result[2], bruteForceAllOnSide(pair.q, pair.p, 1));
        EXPECT_EQ(result[3], bruteForceAllOnSide(pair.p, pair.q, -1));
        // All five fail only where they must: overlapping projections, crossing depths.
        if (firstPassingTest(p, q) < 0) {
            EXPECT_GT(area, 0);
        }
    }
    // Every test both passes and fails often enough for the checks above to mean something.
    for (int t = 0; t < 5; ++t) {
        EXPECT_GE(passed[t], 100u) << "test " << char('a' + t);
        EXPECT_GE(failed[t], 100u) << "test " << char('a' + t);
    }
    EXPECT_GE(hiding, 200u);
    EXPECT_GE(overlapping, 400u);
}

// Hand-made pairs, one per test, where that test is the first to decide; P would hide Q if
// the test were wrong (or is it), which the brute force confirms where it matters.
TEST(HsrPriorityListTests, HandMadePairsEachDecidedByItsTest) {
    struct Case {
        const char* what;
        Tri p, q;
        int first; // the deciding test, −1: none (P may hide Q)
        bool hides;
    };
    const std::vector<Case> cases = {
        {"a: apart in x",
         {{{0, 0, 1.5}, {10, 0, 1.5}, {0, 10, 1.5}}},
         {{{20, 0, 0.5}, {30, 0, 0.5}, {20, 10, 0.5}}},
         0,
         false},
        {"b: apart in y",
         {{{0, 0, 1.5}, {10, 0, 1.5}, {0, 10, 1.5}}},
         {{{0, 20, 0.5}, {10, 20, 0.5}, {0, 30, 0.5}}},
         1,
         false},
        {"c: P beyond Q's plane",
         {{{0, 0, 0.5}, {10, 0, 0.5}, {0, 10, 0.5}}},
         {{{0, 0, 1.0}, {10, 0, 1.2}, {0, 10, 1.1}}},
         2,
         false},
        {"d: Q before P's plane",
         {{{0, 0, 0.5}, {40, 0, 1.3}, {0, 40, 0.5}}},
         {{{2, 2, 0.9}, {6, 2, 0.9}, {2, 6, 0.9}}},
         3,
         false},
        {"e: projections apart",
         {{{0, 0, 0.5}, {10, 0, 1.5}, {0, 10, 0.5}}},
         {{{10, 10, 1.0}, {10, 4, 1.0}, {4, 10, 1.6}}},
         4,
         false},
        {"none: interpenetrating",
         {{{0, 0, 0.5}, {10, 0, 1.5}, {0, 10, 0.5}}},
         {{{0, 0, 1.4}, {10, 0, 0.6}, {0, 10, 1.4}}},
         -1,
         true},
        {"none: P wholly in front",
         {{{0, 0, 1.5}, {10, 0, 1.5}, {0, 10, 1.5}}},
         {{{0, 0, 0.5}, {10, 0, 0.6}, {0, 10, 0.7}}},
         -1,
         true},
    };
    int checked = 0;
    for (const Case& c : cases) {
        const ListPolygon p = listPolygon(c.p), q = listPolygon(c.q);
        EXPECT_EQ(firstPassingTest(p, q), c.first) << c.what;
        EXPECT_EQ(bruteForceHides(c.p, c.q), c.hides) << c.what;
        ++checked;
    }
    EXPECT_EQ(checked, 7);
    // Touching is apart: a shared edge leaves no pixel centre to both (the coverage rule).
    const Tri p{{{0, 0, 1}, {10, 0, 1}, {0, 10, 1}}},
        q{{{10, 0, 1.5}, {0, 10, 1.5}, {10, 10, 1.5}}};
    EXPECT_TRUE(testE(listPolygon(p), listPolygon(q)));
    EXPECT_FALSE(testA(listPolygon(p).box, listPolygon(q).box));
    // A polygon sharing an edge with Q's plane, the rest beyond it: test c passes.
    const Tri r{{{0, 0, 1}, {10, 0, 1}, {5, -8, 0.5}}};
    EXPECT_TRUE(testC(listPolygon(r), listPolygon(p)));
}

TEST(HsrPriorityListTests, CutByAPlaneKeepsTheAreaAndSeparatesTheSides) {
    const std::vector<Pair> pairs = randomPairs(600);
    std::size_t cuts = 0, uncut = 0;
    for (const Pair& pair : pairs) {
        const ListPolygon p = listPolygon(pair.p), q = listPolygon(pair.q);
        ListPolygon pieces[3];
        int count = 0;
        const bool crosses =
            !bruteForceAllOnSide(pair.q, pair.p, 1) && !bruteForceAllOnSide(pair.q, pair.p, -1);
        const bool cut = splitByPlane(p, q.plane, pieces, count);
        if (!cut) {
            // Only a polygon on one side, or one whose piece would be a sliver below the grid.
            uncut += crosses ? 1 : 0;
            continue;
        }
        EXPECT_TRUE(crosses);
        ASSERT_GE(count, 2);
        ASSERT_LE(count, 3);
        double area = 0;
        int sides[2] = {0, 0};
        for (int i = 0; i < count; ++i) {
            const ListPolygon& piece = pieces[i];
            Tri t;
            for (int k = 0; k < 3; ++k) {
                t[std::size_t(k)] =
                    Vec3d(piece.x[k], piece.y[k], p.plane.at(piece.x[k], piece.y[k]));
            }
            area += std::abs(doubleArea2d(t)) / 2;
            // Each piece on one side of Q's plane (by the determinant of Q's points).
            int lo = 1, hi = -1;
            for (const Vec3d& v : t) {
                const int s = bruteForceSide(pair.q, v, 1e-7);
                lo = std::min(lo, s);
                hi = std::max(hi, s);
            }
            EXPECT_FALSE(lo < 0 && hi > 0);
            sides[hi > 0 ? 0 : 1] += 1;
            EXPECT_EQ(piece.plane.a, p.plane.a);
            EXPECT_FALSE(piece.moved);
        }
        EXPECT_GE(sides[0], 1);
        EXPECT_GE(sides[1], 1);
        EXPECT_NEAR(area, std::abs(doubleArea2d(pair.p)) / 2, 1e-9 * (1 + area));
        ++cuts;
    }
    EXPECT_GE(cuts, 100u);
    EXPECT_LE(uncut, cuts / 50);
}

using test::loadSmall;
using test::visibleIds;

test::MethodRun renderList(const Scene& scene, int threads = 1, int tile = 16) {
    PriorityListRenderer renderer;
    return test::renderOneFrame(renderer, scene, threads, tile);
}

// As the other polygon methods' oracle tests: at least `minIds` distinct ids (background
// included) and the oracle hitting at least `minHitFraction` of the pixels, so a blank image
// cannot pass; `minCycles` cyclic overlaps and `minSplits` cuts where the scene needs them.
void expectListMatchesOracle(const Scene& scene, std::size_t minIds, double minHitFraction,
                             std::uint64_t minCycles = 0, std::uint64_t minSplits = 0) {
    const test::MethodRun run = renderList(scene);
    const test::RayCastOracle oracle(scenePolygons(scene, {}));
    const Camera camera(scene.camera, scene.width, scene.height);
    const test::OracleImage reference = oracle.render(camera, {}, run.near);
    const test::OracleComparison c = test::compareWithOracle(reference, run.image);
    ASSERT_EQ(c.pixels, std::size_t(scene.width) * std::size_t(scene.height));
    test::expectMatchesOracle(c, scene.source.c_str());
    EXPECT_GE(visibleIds(run.image).size(), minIds);
    EXPECT_GE(double(reference.hits()), minHitFraction * double(c.pixels));
    const FrameStats& s = run.stats;
    EXPECT_GE(s.count("cyclic overlaps"), minCycles);
    EXPECT_GE(s.count("splits"), minSplits);
    EXPECT_GE(s.count("cyclic overlaps"), s.count("splits")); // a cut only for a cycle
    EXPECT_GT(s.count("polygons painted"), 0u);
    // Every pair put through the tests was decided by one of them or failed them all (a swap,
    // or a cycle).
    const std::uint64_t decided = s.count("tests a") + s.count("tests b") + s.count("tests c") +
                                  s.count("tests d") + s.count("tests e");
    EXPECT_EQ(s.count("overlap tests"), decided + s.count("swaps") + s.count("cyclic overlaps"));
    EXPECT_GT(s.peakBytes, 0u);
    std::set<std::string> stages;
    for (const FrameStats::Stage& st : s.stages()) {
        stages.insert(st.name);
    }
    EXPECT_EQ(stages, (std::set<std::string>{"transform", "clip", "project", "sort", "order",
                                             "paint", "shading"}));
    std::string counters;
    for (const FrameStats::Counter& k : s.counters()) {
        counters += std::string(k.name) + "=" + std::to_string(k.value) + " ";
    }
    ::testing::Test::RecordProperty("counters", counters);
}

TEST(HsrPriorityList, InterpenetratingBoxesAndSphere) {
    // Interpenetrating objects: cycles of two, cut by the plane.
    expectListMatchesOracle(loadSmall("tests/scenes/interpenetrating.json", 160, 120), 4, 0.15, 1,
                            1);
}

TEST(HsrPriorityList, CyclicOverlapOfThreeLongBoxes) {
    expectListMatchesOracle(loadSmall("tests/scenes/cyclic.json", 160, 120), 4, 0.1, 1, 1);
}

TEST(HsrPriorityList, OpenCylinderSeenFromInside) {
    expectListMatchesOracle(loadSmall("tests/scenes/open_cylinder.json", 160, 120), 3, 0.5);
}

TEST(HsrPriorityList, InfiniteFloorThroughTheNearPlane) {
    Scene scene = loadSmall("tests/scenes/floor_near.json", 160, 120);
    expectListMatchesOracle(scene, 4, 0.4);
    // No cycle here, but polygons whose Z_min order is not the painting order: swaps alone
    // put them right (a method that cut instead of swapping would count cycles).
    const test::MethodRun run = renderList(scene);
    EXPECT_GE(run.stats.count("swaps"), 1u);
    EXPECT_EQ(run.stats.count("cyclic overlaps"), 0u);
    EXPECT_EQ(run.stats.count("splits"), 0u);
    scene.camera.eye.y = scene.camera.lookAt.y = 2e-5; // the floor nearer than `near` cut away
    expectListMatchesOracle(scene, 4, 0.3);
}

TEST(HsrPriorityList, PolygonEdgeOnToTheEye) {
    const Scene scene = loadSmall("tests/scenes/edge_on.json", 160, 120);
    expectListMatchesOracle(scene, 2, 0.1);
    const test::MethodRun run = renderList(scene);
    EXPECT_LE(std::size_t(std::count(run.image.objectIdPlane().begin(),
                                     run.image.objectIdPlane().end(), 1u)),
              120u);
}

TEST(HsrPriorityList, WhittedSceneSmall) {
    expectListMatchesOracle(loadSmall("scenes/whitted.json", 160, 120), 6, 0.5);
}

TEST(HsrPriorityList, RandomTrianglesOfTheBenchSweep) {
    // The benchmark's scene: mutually intersecting random triangles, cycles everywhere.
    expectListMatchesOracle(generateSweepScene(SweepGenerator::Triangles, 300, 160, 120), 2, 0.07,
                            20, 20);
}

TEST(HsrPriorityList, SameImageForAnyThreadCountAndTileSize) {
    for (const Scene& scene : {loadSmall("scenes/whitted.json", 120, 90),
                               generateSweepScene(SweepGenerator::Triangles, 200, 120, 90)}) {
        const test::MethodRun one = renderList(scene, 1, 16);
        const test::MethodRun two = renderList(scene, 2, 7);
        ASSERT_GT(visibleIds(one.image).size(), 1u);
        EXPECT_EQ(one.image.objectIdPlane(), two.image.objectIdPlane());
        EXPECT_EQ(one.image.depthPlane(), two.image.depthPlane());
        EXPECT_EQ(one.image.rgbaPlane(), two.image.rgbaPlane());
        EXPECT_EQ(one.stats.count("splits"), two.stats.count("splits"));
    }
}

TEST(HsrPriorityList, LaterFramesReuseTheirMemoryFromTheOtherSide) {
    // The order is the frame's: from below, the same boxes need another one; the second time
    // a view is drawn, no array grows (peakBytes counts their capacities).
    Scene scene = loadSmall("tests/scenes/cyclic.json", 160, 120);
    PriorityListRenderer renderer;
    renderer.setScene(scene, RenderSettings{});
    const test::RayCastOracle oracle(scenePolygons(scene, {}));
    std::vector<std::uint64_t> bytes;
    for (int pass = 0; pass < 2; ++pass) {
        for (const double y : {8.0, -8.0}) {
            scene.camera.eye.y = y;
            const Camera camera(scene.camera, scene.width, scene.height);
            Framebuffer image(scene.width, scene.height);
            FrameStats stats;
            renderer.renderFrame(camera, image, stats);
            const test::OracleImage reference =
                oracle.render(camera, {}, renderer.pipeline().nearDistance());
            test::expectMatchesOracle(test::compareWithOracle(reference, image), "view");
            EXPECT_GE(visibleIds(image).size(), 4u);
            bytes.push_back(stats.peakBytes);
        }
    }
    ASSERT_EQ(bytes.size(), 4u);
    EXPECT_EQ(bytes[2], bytes[3]);
    EXPECT_EQ(bytes[1], bytes[3]);
}

TEST(HsrPriorityList, TerminatesOnStackedCoincidentPolygons) {
    // Every random triangle four times over (coplanar, coincident copies) in one mesh: the
    // tests take coplanar polygons as ordered (c passes), the cycles among the random ones are
    // cut within the budget, and the frame ends with the image of the triangles drawn once.
    Scene scene = generateSweepScene(SweepGenerator::Triangles, 150, 80, 60);
    const Scene single = scene;
    auto& shape = std::get<MeshShape>(scene.objects.at(0).shape);
    auto mesh = std::make_shared<TriangleMesh>(*shape.mesh);
    const std::size_t n = mesh->triangles.size();
    for (int copy = 0; copy < 3; ++copy) {
        for (std::size_t t = 0; t < n; ++t) {
            mesh->triangles.push_back(mesh->triangles[t]);
        }
    }
    shape.mesh = mesh;
    const test::MethodRun run = renderList(scene);
    const test::MethodRun once = renderList(single);
    EXPECT_EQ(run.stats.count("polygons in"), 4 * n);
    EXPECT_LE(run.stats.count("splits"),
              PriorityListRenderer::kSplitsPerPolygon * run.stats.count("polygons after clip") +
                  PriorityListRenderer::kMinSplits);
    EXPECT_GT(run.stats.count("polygons painted"), 0u);
    std::size_t same = 0;
    for (std::size_t i = 0; i < run.image.objectIdPlane().size(); ++i) {
        same += run.image.depthPlane()[i] == once.image.depthPlane()[i] ? 1 : 0;
    }
    EXPECT_GE(double(same), 0.995 * double(run.image.objectIdPlane().size()));
}

class HsrPriorityListCli : public test::TempDirTest {};

TEST_F(HsrPriorityListCli, RenderWritesTheImageAndTheMethodIsListed) {
    const std::string exr = (dir() / "list.exr").string();
    const test::CliResult r =
        test::runCli({"render", std::string(SIGHTLINE_SOURCE_DIR) + "/tests/scenes/cyclic.json",
                      "--method", "priority-list", "--chord-error", "0.01", "-o", exr},
                     dir());
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(exr));
    const test::CliResult list = test::runCli({"render", "--method", "list"}, dir());
    EXPECT_NE(list.out.find("priority-list"), std::string::npos);
}

} // namespace
} // namespace sightline

// floating-horizon (#25). Oracles: the crossing formula against an exact rational intersection
// of the two segments (Cramer's rule on integers); a piece's visible and hidden runs against the
// notes' test y_min < y < y_max evaluated densely along it; the method's verdict on points of
// the curves against a brute-force ray cast from the eye to the point through the heightfield's
// triangles (the export-mesh polygons) — the method is approximate by design (docs/hsr.md), so
// a documented share must agree; determinism; the CLI and its bad input.
#include "CliRunner.h"
#include "TempDirTest.h"

#include "bench/Sweep.h"
#include "core/scene/SceneError.h"
#include "core/scene/SceneLoader.h"
#include "hsr/FloatingHorizonRenderer.h"
#include "hsr/HorizonArrays.h"
#include "hsr/ScenePolygons.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <random>

namespace sightline {
namespace {

std::string sourceFile(const char* name) {
    return std::string(SIGHTLINE_SOURCE_DIR) + "/" + name;
}

// ---- The crossing formula ----

TEST(HorizonCrossing, EqualsTheExactIntersectionOfTheTwoSegments) {
    std::mt19937 rng(25);
    std::uniform_int_distribution<int> coordinate(-1000, 1000);
    int cases = 0;
    while (cases < 2000) {
        const int xn = coordinate(rng), xk = coordinate(rng);
        const int pn = coordinate(rng), pk = coordinate(rng), cn = coordinate(rng),
                  ck = coordinate(rng);
        // Visibility changes over the interval: the current curve is on one side of the
        // previous one at x_n and on the other at x_k.
        if (xn >= xk || !((cn - pn) * (ck - pk) < 0)) {
            continue;
        }
        ++cases;
        // Segments P(t) = (xn, pn) + t·(dx, pk − pn), C(u) = (xn, cn) + u·(dx, ck − cn); their
        // crossing by Cramer's rule: t = cross(C0 − P0, dC) / cross(dP, dC), exact in integers.
        const long long dx = xk - xn;
        const long long dpy = pk - pn, dcy = ck - cn;
        const long long qy = cn - pn; // C0 − P0 = (0, qy)
        const long long cross = dx * dcy - dpy * dx;
        const long long tNum = 0 * dcy - qy * dx; // cross(C0 − P0, dC)
        ASSERT_NE(cross, 0);
        const long double t = (long double)tNum / (long double)cross;
        const long double x = xn + t * dx;
        const long double y = pn + t * dpy;
        const HorizonCrossing c = horizonCrossing(xn, xk, pn, pk, cn, ck);
        EXPECT_NEAR(c.x, double(x), 1e-9 * 1000) << xn << " " << xk << " " << pn << " " << pk;
        EXPECT_NEAR(c.y, double(y), 1e-9 * 1000);
        EXPECT_NEAR(c.ratio, double(t), 1e-12);
    }
    EXPECT_EQ(cases, 2000);
    // A vertical piece (Δx = 0) crosses a horizon level at the horizon's ordinate.
    const HorizonCrossing v = horizonCrossing(7, 7, 3, 3, 1, 9);
    EXPECT_DOUBLE_EQ(v.x, 7);
    EXPECT_DOUBLE_EQ(v.y, 3);
    EXPECT_DOUBLE_EQ(v.ratio, 0.25);
}

// ---- The horizon arrays ----

// The notes' test on the arrays, evaluated directly: the horizons at x by the line between the
// two column centres around it; hidden iff lower < y < upper.
bool hiddenByArrays(const HorizonArrays& h, double x, double y) {
    const double u = x - 0.5;
    const int c = std::clamp(int(std::floor(u)), 0, h.columns() - 1);
    if (u == std::floor(u) || c == h.columns() - 1) {
        return h.defined(c) && h.lower(c) < y && y < h.upper(c);
    }
    if (!h.defined(c) || !h.defined(c + 1)) {
        return false;
    }
    const double t = u - c;
    const double up = (1 - t) * h.upper(c) + t * h.upper(c + 1);
    const double lo = (1 - t) * h.lower(c) + t * h.lower(c + 1);
    return lo < y && y < up;
}

TEST(HorizonArrays, RunsFollowTheNotesTestAlongThePiece) {
    std::mt19937 rng(1974);
    std::uniform_real_distribution<double> xs(-5, 45), ys(0, 30);
    int pieces = 0, checked = 0, crossings = 0, hidden = 0, visible = 0;
    for (int trial = 0; trial < 200; ++trial) {
        HorizonArrays h;
        h.reset(40);
        // A few random polylines make the horizons (leaving some columns without one).
        for (int curve = 0; curve < 3; ++curve) {
            Vec2d p(xs(rng), ys(rng));
            for (int k = 0; k < 4; ++k) {
                const Vec2d q(xs(rng), ys(rng));
                h.include(p, q);
                p = q;
            }
        }
        for (int s = 0; s < 10; ++s) {
            const Vec2d a(xs(rng), ys(rng));
            const Vec2d b =
                s == 0 ? Vec2d(std::floor(a.x) + 0.5, ys(rng)) : Vec2d(xs(rng), ys(rng));
            std::vector<HorizonRun> runs;
            crossings += h.split(a, b, runs);
            ++pieces;
            for (std::size_t r = 0; r < runs.size(); ++r) {
                ASSERT_LT(runs[r].s0, runs[r].s1);
                if (r > 0) {
                    EXPECT_EQ(runs[r].s0, runs[r - 1].s1);           // contiguous
                    EXPECT_NE(runs[r].visible, runs[r - 1].visible); // joined when equal
                }
            }
            for (int k = 0; k <= 400; ++k) {
                const double s = k / 400.0;
                const Vec2d p = a + s * (b - a);
                // Over the film's column centres, and not on their ends (a piece touching the
                // film in one point has no run).
                if (!(p.x > 0.5 + 1e-9 && p.x < 39.5 - 1e-9)) {
                    continue;
                }
                const HorizonRun* run = nullptr;
                bool nearBoundary = false;
                for (const HorizonRun& r : runs) {
                    if (s >= r.s0 && s <= r.s1) {
                        run = &r;
                    }
                    nearBoundary =
                        nearBoundary || std::abs(s - r.s0) < 1e-6 || std::abs(s - r.s1) < 1e-6;
                }
                if (nearBoundary) {
                    continue;
                }
                ASSERT_NE(run, nullptr)
                    << "s = " << s << " of a piece over the film has no run: " << a.x << "," << a.y
                    << " -> " << b.x << "," << b.y << " runs " << runs.size()
                    << (runs.empty() ? 0.0 : runs.back().s1);
                const bool hiddenHere = hiddenByArrays(h, p.x, p.y);
                EXPECT_EQ(run->visible, !hiddenHere) << "trial " << trial << " s " << s;
                ++checked;
                (hiddenHere ? hidden : visible) += 1;
            }
        }
    }
    EXPECT_EQ(pieces, 2000);
    EXPECT_GT(checked, 100000);
    EXPECT_GT(crossings, 500);
    EXPECT_GT(hidden, 20000);
    EXPECT_GT(visible, 20000);
}

TEST(HorizonArrays, IncludeRaisesAndLowersAtTheColumnCentres) {
    HorizonArrays h;
    h.reset(10);
    h.include({0.5, 2}, {4.5, 6});  // y = x + 1.5 at the centres 0.5 .. 4.5
    h.include({2.0, 10}, {3.0, 0}); // one centre, 2.5: y = 5
    for (int c = 0; c < 10; ++c) {
        ASSERT_EQ(h.defined(c), c <= 4) << c;
    }
    EXPECT_DOUBLE_EQ(h.upper(0), 2);
    EXPECT_DOUBLE_EQ(h.upper(4), 6);
    EXPECT_DOUBLE_EQ(h.upper(2), 5);
    EXPECT_DOUBLE_EQ(h.lower(2), 4);
    EXPECT_DOUBLE_EQ(h.lower(3), 5);
    h.include({7.5, 1}, {7.5, 8}); // vertical on a centre: both ends
    EXPECT_DOUBLE_EQ(h.lower(7), 1);
    EXPECT_DOUBLE_EQ(h.upper(7), 8);
    // A piece from far off the film on both sides (a point next to the near plane projects far
    // out): every column gets it, and it is decided over the whole film.
    HorizonArrays wide;
    wide.reset(10);
    wide.include({-1e15, 1}, {1e15, 1});
    for (int c = 0; c < 10; ++c) {
        ASSERT_TRUE(wide.defined(c)) << c;
        EXPECT_DOUBLE_EQ(wide.upper(c), 1);
    }
    std::vector<HorizonRun> runs;
    wide.split({-1e15, 0}, {1e15, 2}, runs);
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_TRUE(runs[0].visible);
}

// ---- The method against ray casting ----

struct Verdicts {
    int points = 0;
    int agree = 0;
    int uncovered = 0; // a point over the film no segment of the method holds
    int hiddenByOracle = 0;
    int calledVisible = 0;       // disagreements: the method says visible, the ray cast hidden
    std::uint64_t crossings = 0; // the method's counter
    double agreement() const { return points ? double(agree) / points : 0; }
};

// Möller–Trumbore in double: does the segment eye → p (open at p) hit the triangle?
bool blocks(const Vec3d& eye, const Vec3d& p, const Vec3d& v0, const Vec3d& v1, const Vec3d& v2) {
    const Vec3d d = p - eye;
    const Vec3d e1 = v1 - v0, e2 = v2 - v0;
    const Vec3d q = glm::cross(d, e2);
    const double det = glm::dot(e1, q);
    if (std::abs(det) < 1e-300) {
        return false;
    }
    const Vec3d s = eye - v0;
    const double u = glm::dot(s, q) / det;
    if (u < 0 || u > 1) {
        return false;
    }
    const Vec3d r = glm::cross(s, e1);
    const double v = glm::dot(d, r) / det;
    if (v < 0 || u + v > 1) {
        return false;
    }
    const double t = glm::dot(e2, r) / det;
    return t > 1e-9 && t < 1 - 1e-5; // the point's own triangles meet the ray at t = 1
}

// The method's verdict on points at 1/4, 1/2, 3/4 of every piece of every curve over the film,
// against the ray cast from the eye through the scene's triangles.
Verdicts compareWithRayCast(const Scene& scene) {
    FloatingHorizonRenderer method;
    method.setScene(scene, {});
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer image(scene.width, scene.height);
    FrameStats stats;
    method.renderFrame(camera, image, stats);
    const int nx = method.samplesPerCurve(), nz = method.curveCount();
    // Each Horizon segment to its piece by the object-space position of its midpoint.
    const auto& field = *std::get<HeightfieldShape>(scene.objects[0].shape).field;
    const Transform objectFromWorld = scene.objects[0].renderFromObject.inverse();
    struct Run {
        double u0, u1;
        bool visible;
    };
    std::vector<std::vector<Run>> runs(std::size_t(nx - 1) * std::size_t(nz));
    const double dxs = (field.xRange[1] - field.xRange[0]) / (nx - 1);
    const double dzs = (field.zRange[1] - field.zRange[0]) / (nz - 1);
    for (const LineSegment& s : method.vectors()->segments) {
        if (s.kind != LineKind::Horizon) {
            continue;
        }
        const Vec3d a = objectFromWorld.point(s.a), b = objectFromWorld.point(s.b);
        const double ua = (a.x - field.xRange[0]) / dxs, ub = (b.x - field.xRange[0]) / dxs;
        const int i = std::clamp(int(std::floor(0.5 * (ua + ub))), 0, nx - 2);
        const int j = int(std::lround((0.5 * (a.z + b.z) - field.zRange[0]) / dzs));
        EXPECT_NEAR(a.z, field.z(j), 1e-9);
        runs[std::size_t(j) * std::size_t(nx - 1) + std::size_t(i)].push_back(
            {std::min(ua, ub) - i, std::max(ua, ub) - i, s.visible});
    }
    std::vector<Vec3d> triangles;
    for (const ObjectPolygons& o : scenePolygons(scene, {})) {
        for (const auto& t : o.mesh.triangles) {
            for (int k = 0; k < 3; ++k) {
                triangles.push_back(Vec3d(o.mesh.positions[t[std::size_t(k)]]));
            }
        }
    }
    Verdicts v;
    v.crossings = stats.count("crossings");
    for (int j = 0; j < nz; ++j) {
        for (int i = 0; i + 1 < nx; ++i) {
            for (const double u : {0.25, 0.5, 0.75}) {
                const Vec3d p =
                    method.point(i, j) + u * (method.point(i + 1, j) - method.point(i, j));
                const Vec3d film = camera.toRaster(p);
                if (!(camera.depth(p) > 0) || film.x < 1 || film.x > scene.width - 1) {
                    continue;
                }
                ++v.points;
                const Run* run = nullptr;
                for (const Run& r : runs[std::size_t(j) * std::size_t(nx - 1) + std::size_t(i)]) {
                    if (u >= r.u0 - 1e-9 && u <= r.u1 + 1e-9) {
                        run = &r;
                    }
                }
                bool hidden = false;
                for (std::size_t t = 0; t < triangles.size() && !hidden; t += 3) {
                    hidden =
                        blocks(camera.eye(), p, triangles[t], triangles[t + 1], triangles[t + 2]);
                }
                v.hiddenByOracle += hidden ? 1 : 0;
                if (!run) {
                    ++v.uncovered;
                    continue;
                }
                v.agree += run->visible == !hidden ? 1 : 0;
                v.calledVisible += run->visible && hidden ? 1 : 0;
            }
        }
    }
    return v;
}

// The documented threshold (docs/hsr.md): on a smooth function at the scene's sampling, at least
// 95 % of the curves' points get the ray cast's verdict.
// `minHidden`: the share of points the ray cast must find hidden, so that the comparison can
// fail either way.
void expectAgreement(const Scene& scene, const char* what, double minHidden = 0.05) {
    const Verdicts v = compareWithRayCast(scene);
    EXPECT_GT(v.points, 3000) << what;
    EXPECT_EQ(v.uncovered, 0) << what;
    EXPECT_GT(v.crossings, 0u) << what;
    EXPECT_GT(v.hiddenByOracle, minHidden * v.points) << what;
    EXPECT_LT(v.hiddenByOracle, (1 - minHidden) * v.points) << what;
    EXPECT_GE(v.agreement(), 0.95) << what << ": " << v.agree << " of " << v.points;
    ::testing::Test::RecordProperty(std::string("agreement_") + what,
                                    std::to_string(v.agreement()));
    std::printf("[ floating-horizon ] %s: %d of %d points agree with the ray cast (%.2f%%), "
                "%d hidden; of the %d others the method calls %d visible\n",
                what, v.agree, v.points, 100 * v.agreement(), v.hiddenByOracle, v.points - v.agree,
                v.calledVisible);
}

Scene horizonScene() {
    return loadScene(sourceFile("tests/scenes/horizon.json"));
}

TEST(FloatingHorizon, CurvePointsAgreeWithRayCastingFromTheFront) {
    expectAgreement(horizonScene(), "front");
}

TEST(FloatingHorizon, CurvePointsAgreeWithRayCastingFromBehindAndLow) {
    // From the far side (the curves in the reverse order), lower, so more is hidden.
    Scene scene = horizonScene();
    scene.camera.eye = {-1.0, 1.6, 7.0};
    expectAgreement(scene, "behind");
}

TEST(FloatingHorizon, CurvePointsAgreeWithRayCastingFromAboveTheGrid) {
    // The eye over the grid: the curves go outward from the one under it.
    Scene scene = horizonScene();
    // A wide lens looking down, so that curves on both sides of the eye are in view.
    scene.camera.eye = {0.3, 1.2, 0.3};
    scene.camera.lookAt = {0, -0.6, 1.8};
    scene.camera.fovY = 110;
    expectAgreement(scene, "over", 0.02);
}

TEST(FloatingHorizon, OrderIsByTheEyesDistanceToTheCurvePlanes) {
    Scene scene = horizonScene();
    scene.objects[0].renderFromObject = Transform{}; // object space = world space
    FloatingHorizonRenderer method;
    method.setScene(scene, {});
    for (const double eyeZ : {-7.5, 7.5, 0.2}) {
        scene.camera.eye = {0.5, 3.2, eyeZ};
        const Camera camera(scene.camera, 80, 60);
        Framebuffer image(80, 60);
        FrameStats stats;
        method.renderFrame(camera, image, stats);
        const std::vector<int>& order = method.order();
        ASSERT_EQ(int(order.size()), method.curveCount());
        std::vector<bool> seen(order.size(), false);
        for (std::size_t k = 0; k < order.size(); ++k) {
            seen[std::size_t(order[k])] = true;
            if (k > 0) {
                EXPECT_LE(std::abs(method.point(0, order[k - 1]).z - eyeZ),
                          std::abs(method.point(0, order[k]).z - eyeZ) + 1e-12);
            }
        }
        EXPECT_EQ(std::count(seen.begin(), seen.end(), true), method.curveCount());
        EXPECT_EQ(stats.count("curves"), std::uint64_t(method.curveCount()));
        EXPECT_EQ(stats.count("curve samples"), std::uint64_t(61 * 41));
        EXPECT_EQ(stats.count("horizon columns"), 80u);
        EXPECT_EQ(stats.count("visible segments") + stats.count("hidden segments"),
                  method.vectors()->segments.size());
    }
}

TEST(FloatingHorizon, SameVectorsAndImageOnEveryRun) {
    const Scene scene = horizonScene();
    const Camera camera(scene.camera, scene.width, scene.height);
    auto run = [&](int threads) {
        FloatingHorizonRenderer method;
        RenderSettings settings;
        settings.threads = threads;
        method.setScene(scene, settings);
        Framebuffer image(scene.width, scene.height);
        FrameStats stats;
        method.renderFrame(camera, image, stats);
        method.renderFrame(camera, image, stats); // a second frame on the reused buffers
        return std::pair{method.vectors()->segments, image};
    };
    const auto [segments1, image1] = run(1);
    const auto [segments2, image2] = run(2);
    ASSERT_GT(segments1.size(), 1000u);
    ASSERT_EQ(segments1.size(), segments2.size());
    for (std::size_t k = 0; k < segments1.size(); ++k) {
        ASSERT_EQ(segments1[k].a, segments2[k].a) << k;
        ASSERT_EQ(segments1[k].b, segments2[k].b) << k;
        ASSERT_EQ(segments1[k].visible, segments2[k].visible) << k;
    }
    EXPECT_EQ(image1.objectIdPlane(), image2.objectIdPlane());
    EXPECT_EQ(image1.depthPlane(), image2.depthPlane());
    std::size_t lit = 0;
    for (const std::uint32_t id : image1.objectIdPlane()) {
        lit += id == 1 ? 1 : 0;
    }
    EXPECT_GT(lit, 2000u);
    for (const float z : image1.depthPlane()) {
        ASSERT_FALSE(std::isnan(z));
    }
}

// ---- Bad input ----

TEST(FloatingHorizon, OtherObjectTypesAreRefusedByName) {
    const Scene whitted = loadScene(sourceFile("scenes/whitted.json"));
    FloatingHorizonRenderer method;
    try {
        method.setScene(whitted, {});
        FAIL() << "no error for a scene of spheres";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("whitted.json: /objects/"), std::string::npos) << m;
        EXPECT_NE(m.find("floating-horizon"), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
    Scene two = horizonScene();
    two.objects.push_back(two.objects[0]);
    two.objects[1].pointer = "/objects/1";
    try {
        method.setScene(two, {});
        FAIL() << "no error for a second heightfield";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/objects/1: floating-horizon draws one"),
                  std::string::npos)
            << e.what();
    }
    Scene none = horizonScene();
    none.objects.clear();
    EXPECT_THROW(method.setScene(none, {}), InputError);
}

// ---- The CLI ----

class FloatingHorizonCli : public test::TempDirTest {};

TEST_F(FloatingHorizonCli, RenderWritesLinesSvgAndImage) {
    const std::string lines = (dir() / "x.json").string(), svg = (dir() / "x.svg").string(),
                      exr = (dir() / "x.exr").string();
    const test::CliResult r =
        test::runCli({"render", sourceFile("tests/scenes/horizon.json"), "--method",
                      "floating-horizon", "--lines", lines, "--svg", svg, "-o", exr, "--stats"},
                     dir());
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream in(lines);
    const nlohmann::json doc = nlohmann::json::parse(in);
    std::size_t horizon = 0, edge = 0, visible = 0;
    for (const auto& s : doc.at("segments")) {
        EXPECT_EQ(s.at("object"), 1);
        horizon += s.at("kind") == "horizon" ? 1 : 0;
        edge += s.at("kind") == "edge" ? 1 : 0;
        visible += s.at("visible") == true ? 1 : 0;
    }
    EXPECT_GT(horizon, 2000u);
    EXPECT_GT(edge, 40u); // the side edges
    EXPECT_GT(visible, 1000u);
    EXPECT_LT(visible, doc["segments"].size());
    const std::string text = test::readText(svg);
    EXPECT_NE(text.find("<line"), std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(exr));
}

TEST_F(FloatingHorizonCli, ASceneOfSpheresExitsTwoNamingTheObjectAndWritesNothing) {
    const std::string lines = (dir() / "x.json").string(), exr = (dir() / "x.exr").string();
    const test::CliResult r = test::runCli({"render", sourceFile("scenes/whitted.json"), "--method",
                                            "floating-horizon", "--lines", lines, "-o", exr},
                                           dir());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("/objects/0"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("floating-horizon"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not a plane"), std::string::npos) << r.err; // whitted's first object
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(lines));
    EXPECT_FALSE(std::filesystem::exists(exr));
}

// ---- The bench generator ----

TEST(FloatingHorizon, GeneratedHeightfieldIsAnNByNGrid) {
    const auto name = parseGeneratedSceneName("gen:heightfield:120");
    ASSERT_TRUE(name);
    EXPECT_EQ(name->generator, SweepGenerator::Heightfield);
    const Scene scene = generateNamedScene(*name, 640, 480);
    ASSERT_EQ(scene.objects.size(), 1u);
    const auto& field = *std::get<HeightfieldShape>(scene.objects[0].shape).field;
    EXPECT_EQ(field.nx, 120);
    EXPECT_EQ(field.nz, 120);
    EXPECT_THROW(parseGeneratedSceneName("gen:heightfield:1"), InputError);
    EXPECT_THROW(parseGeneratedSceneName("gen:heightfield:1001"), InputError);
    // Smooth and in view: the method draws most of it.
    const Verdicts v =
        compareWithRayCast(generateNamedScene({SweepGenerator::Heightfield, 40}, 160, 120));
    EXPECT_GT(v.points, 1000);
    EXPECT_GE(v.agreement(), 0.95) << v.agree << " of " << v.points;
    std::printf("[ floating-horizon ] gen:heightfield:40: %d of %d points agree (%.2f%%), %d "
                "hidden\n",
                v.agree, v.points, 100 * v.agreement(), v.hiddenByOracle);
}

} // namespace
} // namespace sightline

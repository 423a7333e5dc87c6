// The characterization harness of issue #14 (docs/bench-harness.md, "Sweeps", "Fits",
// "Crossovers", "--methods all"): the slope's standard error and 95% interval against a case
// worked by hand and Student's t table, and against the coverage they promise on seeded noise;
// the crossover arithmetic against lines whose crossing is known in closed form; the layer scene
// of the depth and coherence sweeps against a brute-force ray count through every pixel centre
// and the projected areas; the pixel sizes and the sweep parser; and `--methods all` with a fake
// method that refuses spheres, so the test does not depend on which methods are merged.
#include "bench/BenchReport.h"
#include "bench/BenchRunner.h"
#include "bench/Crossover.h"
#include "bench/LayerScene.h"
#include "bench/Sweep.h"
#include "core/math/Camera.h"
#include "core/scene/SceneError.h"
#include "core/scene/SceneLoader.h"
#include "tests/BenchSchema.h"
#include "tests/CliRunner.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <random>
#include <set>

namespace sightline {
namespace {

using nlohmann::json;

TEST(CharacterizationFit, ExactPowerLawHasAZeroWidthInterval) {
    int cases = 0;
    for (double k : {0.5, 1.0, 2.0}) {
        std::vector<double> n, t;
        for (double x : {10.0, 100.0, 1000.0, 10000.0}) {
            n.push_back(x);
            t.push_back(3 * std::pow(x, k));
        }
        const PowerFit fit = fitPowerLaw(n, t);
        EXPECT_NEAR(fit.k, k, 1e-12);
        EXPECT_NEAR(fit.r2, 1, 1e-12);
        EXPECT_LT(fit.kError, 1e-7);
        EXPECT_NEAR(fit.kLow, k, 1e-6);
        EXPECT_NEAR(fit.kHigh, k, 1e-6);
        EXPECT_TRUE(fit.trusted());
        ++cases;
    }
    EXPECT_EQ(cases, 3);
}

TEST(CharacterizationFit, IntervalWorkedByHand) {
    // log N = 0, 1, 2, 3 and log t = 0, 1.1, 1.9, 3.0. By hand: mean x 1.5, Σ(x−x̄)² = 5,
    // Σ(x−x̄)(y−ȳ) = 4.9, so k = 0.98; fitted y = 0.03, 1.01, 1.99, 2.97, residuals −0.03, 0.09,
    // −0.09, 0.03, Σ r² = 0.018, s² = 0.018 / 2 = 0.009, SE = sqrt(0.009 / 5) = 0.0424264;
    // t(0.975, 2) = 4.302653 (table), half width 0.182546.
    const std::vector<double> n{1, std::exp(1.0), std::exp(2.0), std::exp(3.0)};
    const std::vector<double> t{1, std::exp(1.1), std::exp(1.9), std::exp(3.0)};
    const PowerFit fit = fitPowerLaw(n, t);
    ASSERT_EQ(fit.points, 4);
    EXPECT_NEAR(fit.k, 0.98, 1e-12);
    EXPECT_NEAR(fit.kError, 0.0424264, 1e-7);
    EXPECT_NEAR(fit.kLow, 0.98 - 0.182546, 1e-5);
    EXPECT_NEAR(fit.kHigh, 0.98 + 0.182546, 1e-5);
    // r² = sxy² / (sxx·syy) with Σ(y−ȳ)² = 2.25 + 0.16 + 0.16 + 2.25 = 4.82: 24.01 / 24.1.
    EXPECT_NEAR(fit.r2, 24.01 / 24.1, 1e-12);
}

TEST(CharacterizationFit, StudentQuantilesMatchTheTable) {
    // Two-sided 95% critical values of Student's t (any statistics table).
    const std::vector<std::pair<int, double>> table{
        {1, 12.706}, {2, 4.303}, {3, 3.182}, {5, 2.571}, {10, 2.228}, {30, 2.042}, {120, 1.980}};
    for (const auto& [dof, t] : table) {
        EXPECT_NEAR(studentT975(dof), t, 1e-3) << dof;
    }
    EXPECT_EQ(table.size(), 7u);
    EXPECT_TRUE(std::isinf(studentT975(0)));
}

TEST(CharacterizationFit, IntervalCoversTheTrueExponentNineteenTimesInTwenty) {
    // Gaussian noise on log t: the interval is exact, so over 4000 trials it holds the true k in
    // 95% ± 4.3 binomial standard deviations (0.35%) of them.
    std::mt19937 rng(14);
    std::normal_distribution<double> noise(0, 0.2);
    const int trials = 4000;
    int covered = 0, narrowerThanHalf = 0;
    for (int trial = 0; trial < trials; ++trial) {
        const double k = 1.3;
        std::vector<double> n, t;
        for (int i = 0; i < 6; ++i) {
            const double x = 100 * std::pow(10.0, i / 2.0);
            n.push_back(x);
            t.push_back(0.01 * std::pow(x, k) * std::exp(noise(rng)));
        }
        const PowerFit fit = fitPowerLaw(n, t);
        covered += fit.kLow <= k && k <= fit.kHigh ? 1 : 0;
        narrowerThanHalf += fit.kHigh - fit.kLow < 0.5 ? 1 : 0;
    }
    EXPECT_GE(covered, int(0.935 * trials));
    EXPECT_LE(covered, int(0.965 * trials));
    EXPECT_GT(narrowerThanHalf, trials / 2); // not covered by being uselessly wide
}

TEST(CharacterizationFit, LowR2AndTwoPointFitsAreFlagged) {
    const PowerFit two = fitPowerLaw({10, 100}, {1, 10});
    EXPECT_EQ(two.points, 2);
    EXPECT_FALSE(two.trusted());
    EXPECT_TRUE(std::isinf(two.kHigh));
    // A zig-zag: r² well under 0.9.
    const PowerFit noisy = fitPowerLaw({10, 100, 1000, 10000}, {1, 10, 1.5, 12});
    EXPECT_LT(noisy.r2, kMinTrustedR2);
    EXPECT_FALSE(noisy.trusted());
    const PowerFit good = fitPowerLaw({10, 100, 1000, 10000}, {1, 9, 110, 1000});
    EXPECT_GE(good.r2, kMinTrustedR2);
    EXPECT_TRUE(good.trusted());
}

TEST(Crossover, FittedAndMeasuredCrossingOfTwoPowerLaws) {
    // t_a = x (k 1) and t_b = 100·√x (k ½) meet where √x = 100: x = 10⁴.
    const std::vector<double> x{10, 100, 1000, 1e5, 1e6};
    std::vector<double> ta, tb;
    for (double v : x) {
        ta.push_back(v);
        tb.push_back(100 * std::sqrt(v));
    }
    const auto fitted = fittedCrossover(fitPowerLaw(x, ta), fitPowerLaw(x, tb));
    ASSERT_TRUE(fitted);
    EXPECT_NEAR(*fitted, 1e4, 1e-6);
    // Both are straight on log-log axes, so the interpolation between 10³ and 10⁵ is exact too.
    const std::vector<double> measured = measuredCrossovers(x, ta, tb);
    ASSERT_EQ(measured.size(), 1u);
    EXPECT_NEAR(measured[0], 1e4, 1e-6);
    // Parallel lines never cross; an untrusted fit gives no fitted crossing.
    EXPECT_FALSE(fittedCrossover(fitPowerLaw(x, ta), fitPowerLaw(x, ta)));
    EXPECT_FALSE(fittedCrossover(fitPowerLaw({10, 100}, {1, 10}), fitPowerLaw(x, tb)));
}

TEST(Crossover, MeasuredCrossingsInterpolateInLogLog) {
    // x = 1, 100; t_a = 1, 3; t_b = 2, 2: log t_a = ln 3 · log₁₀₀ x... they meet at
    // ln x = ln 2 · ln 100 / ln 3, i.e. x = 100^(ln 2 / ln 3) ≈ 18.29.
    const std::vector<double> m = measuredCrossovers({1, 100}, {1, 3}, {2, 2});
    ASSERT_EQ(m.size(), 1u);
    EXPECT_NEAR(m[0], std::pow(100.0, std::log(2.0) / std::log(3.0)), 1e-9);
    // Two crossings; a tie at a measured x counts once; no crossing; a non-positive time.
    EXPECT_EQ(measuredCrossovers({1, 10, 100}, {1, 3, 1}, {2, 2, 2}).size(), 2u);
    EXPECT_EQ(measuredCrossovers({1, 10, 100}, {1, 2, 3}, {2, 2, 2}), std::vector<double>{10});
    EXPECT_TRUE(measuredCrossovers({1, 10}, {1, 1}, {2, 2}).empty());
    EXPECT_TRUE(measuredCrossovers({1, 10}, {0, 3}, {2, 2}).empty());
}

TEST(Crossover, ReportedForTheSweepsThatCross) {
    auto series = [](const std::string& method, double c, double k) {
        const std::vector<double> x{10, 100, 1000, 1e5, 1e6};
        std::vector<double> t;
        for (double v : x) {
            t.push_back(c * std::pow(v, k));
        }
        const PowerFit fit = fitPowerLaw(x, t);
        return json{{"generator", "triangles"},
                    {"method", method},
                    {"size", "64x48"},
                    {"variable", "objects"},
                    {"values", x},
                    {"median_ms", t},
                    {"exponent_k", fit.k},
                    {"coefficient_ms", fit.c},
                    {"fit_r2", fit.r2},
                    {"fit_points", fit.points}};
    };
    json sweeps = json::array({series("a", 1, 1), series("b", 100, 0.5), series("c", 1e6, 0)});
    sweeps.push_back(series("d", 1, 1));
    sweeps.back()["size"] = "32x24"; // another size: compared with nothing
    const double e = 100 * std::sqrt(5e6);
    sweeps.push_back(series("e", e, 0));
    const json out = reportCrossovers(sweeps);
    // a×b at 10⁴; a×c at 10⁶ (the last measured x: a tie); a×e at e (measured too); b×c at 10⁸,
    // two decades beyond the measured x: left out; b×e at 5·10⁶, within a decade: kept, out of
    // range; c×e parallel and never equal: left out.
    ASSERT_EQ(out.size(), 4u);
    EXPECT_EQ(out[0]["methods"], json::parse(R"(["a", "b"])"));
    EXPECT_NEAR(out[0]["fitted_x"].get<double>(), 1e4, 1e-6);
    EXPECT_TRUE(out[0]["fitted_in_range"].get<bool>());
    EXPECT_EQ(out[0]["fitted_faster_below"], "a");
    EXPECT_EQ(out[0]["faster_at_lowest_x"], "a");
    EXPECT_EQ(out[0]["faster_at_highest_x"], "b");
    EXPECT_EQ(out[1]["methods"], json::parse(R"(["a", "c"])"));
    EXPECT_NEAR(out[1]["fitted_x"].get<double>(), 1e6, 1e-3);
    EXPECT_EQ(out[1]["measured_x"], json::parse("[1e6]"));
    EXPECT_EQ(out[2]["methods"], json::parse(R"(["a", "e"])"));
    EXPECT_NEAR(out[2]["fitted_x"].get<double>(), e, 1e-6 * e);
    ASSERT_EQ(out[2]["measured_x"].size(), 1u);
    EXPECT_NEAR(out[2]["measured_x"][0].get<double>(), e, 1e-6 * e);
    EXPECT_EQ(out[3]["methods"], json::parse(R"(["b", "e"])"));
    EXPECT_NEAR(out[3]["fitted_x"].get<double>(), 5e6, 1e-3);
    EXPECT_FALSE(out[3]["fitted_in_range"].get<bool>());
    EXPECT_TRUE(out[3]["measured_x"].empty());
}

// Möller–Trumbore with closed edges, in double.
bool hits(const RayD& ray, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d e1 = b - a, e2 = c - a, p = glm::cross(ray.direction, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-300) {
        return false;
    }
    const Vec3d s = ray.origin - a;
    const double u = glm::dot(s, p) / det;
    const Vec3d q = glm::cross(s, e1);
    const double v = glm::dot(ray.direction, q) / det;
    const double t = glm::dot(e2, q) / det;
    return u >= 0 && v >= 0 && u + v <= 1 && t > 0;
}

TEST(LayerScene, ExactCountDepthComplexityAndPolygonSize) {
    struct Case {
        long long n;
        int depth, width, height;
    };
    int pixelsChecked = 0, cases = 0;
    for (const Case& k : {Case{2, 1, 37, 23}, Case{7, 3, 37, 23}, Case{200, 5, 41, 29},
                          Case{1001, 4, 33, 31}, Case{64, 1, 24, 40}}) {
        const Scene scene = generateLayerScene(k.n, k.depth, k.width, k.height);
        ASSERT_EQ(scene.objects.size(), 1u);
        const TriangleMesh& mesh = *std::get<MeshShape>(scene.objects[0].shape).mesh;
        ASSERT_EQ(mesh.triangleCount(), std::size_t(k.n));
        const Camera camera(scene.camera, k.width, k.height);
        // Every pixel centre lies in exactly `depth` triangles (brute-force ray count). A centre
        // on an edge shared by two triangles of a layer (the frame's centre on a diagonal) is
        // in both closed triangles, so the exact centre must be in at least `depth` of them and
        // a point a thousandth of a pixel away, off every edge, in exactly `depth`: the layers
        // tile the frame without gap or overlap, and the coverage rule counts such a centre once.
        auto count = [&](double x, double y) {
            const RayD ray = camera.generateRayD(x, y);
            int n = 0;
            for (const auto& t : mesh.triangles) {
                n += hits(ray, Vec3d(mesh.positions[t[0]]), Vec3d(mesh.positions[t[1]]),
                          Vec3d(mesh.positions[t[2]]))
                         ? 1
                         : 0;
            }
            return n;
        };
        for (int j = 0; j < k.height; ++j) {
            for (int i = 0; i < k.width; ++i) {
                ASSERT_EQ(count(i + 0.5013, j + 0.5007), k.depth)
                    << "pixel " << i << "," << j << " n " << k.n;
                ASSERT_GE(count(i + 0.5, j + 0.5), k.depth)
                    << "pixel " << i << "," << j << " n " << k.n;
                ++pixelsChecked;
            }
        }
        // The projected areas add up to depth × the frame: the mean triangle is W·H·D/N pixels.
        double area = 0;
        for (const auto& t : mesh.triangles) {
            const Vec3d a = camera.toRaster(Vec3d(mesh.positions[t[0]]));
            const Vec3d b = camera.toRaster(Vec3d(mesh.positions[t[1]]));
            const Vec3d c = camera.toRaster(Vec3d(mesh.positions[t[2]]));
            area += 0.5 * std::abs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
            // Facing the eye.
            const Vec3d normal = glm::cross(Vec3d(mesh.positions[t[1]] - mesh.positions[t[0]]),
                                            Vec3d(mesh.positions[t[2]] - mesh.positions[t[0]]));
            EXPECT_GT(glm::dot(normal, scene.camera.eye - Vec3d(mesh.positions[t[0]])), 0);
        }
        const double frame = double(k.width) * k.height;
        EXPECT_NEAR(area / frame, k.depth, 1e-5 * k.depth);
        EXPECT_NEAR(area / double(k.n), frame * k.depth / double(k.n), 1e-5 * frame);
        ++cases;
    }
    EXPECT_EQ(cases, 5);
    EXPECT_EQ(pixelsChecked, 37 * 23 * 2 + 41 * 29 + 33 * 31 + 24 * 40);
    EXPECT_THROW(generateLayerScene(5, 3, 8, 8), InputError);
    EXPECT_THROW(generateLayerScene(5, 0, 8, 8), InputError);
    EXPECT_EQ(layerTrianglesFor(100, 4, 40, 30), 48);
    EXPECT_EQ(layerTrianglesFor(1e9, 4, 40, 30), 8); // at least two per layer
}

TEST(SweepVariables, ParserAndPixelSizes) {
    EXPECT_EQ(parseSweepSpec("pixels=100..1000").variable, SweepVariable::Pixels);
    EXPECT_EQ(parseSweepSpec("depth=1..16").hi, 16);
    EXPECT_EQ(parseSweepSpec("coherence=4..4096").variable, SweepVariable::Coherence);
    EXPECT_EQ(parseSweepSpec("objects=1..2").variable, SweepVariable::Objects);
    for (const char* bad : {"depth=1..1001", "pixels=0..10", "coherence=5..4", "layers=1..2",
                            "depth=1", "pixels=1..268435457"}) {
        EXPECT_THROW(parseSweepSpec(bad), InputError) << bad;
    }
    const auto sizes = sweepPixelSizes({1000, 1000000}, 3, 640, 480);
    ASSERT_EQ(sizes.size(), 10u);
    for (std::size_t i = 0; i < sizes.size(); ++i) {
        const auto [w, h] = sizes[i];
        const double p = double(sweepCounts({1000, 1000000}, 3)[i]);
        // Within the rounding of h and of w = h·4/3.
        EXPECT_NEAR(double(w) / h, 4.0 / 3.0, 1.0 / h) << w << "x" << h;
        EXPECT_NEAR(double(w) * h, p, p * 3.0 / h) << w << "x" << h;
        if (i > 0) {
            EXPECT_GT(w * h, sizes[i - 1].first * sizes[i - 1].second);
        }
    }
    EXPECT_EQ(sizes.back(), std::make_pair(1155, 866));
}

// A method that refuses any scene with a sphere (as a line method refuses what is not a body).
class PickyMethod final : public Renderer {
public:
    const char* name() const override { return "picky"; }
    void setScene(const Scene& scene, const RenderSettings&) override {
        for (const SceneObject& o : scene.objects) {
            if (std::holds_alternative<SphereShape>(o.shape)) {
                throw InputError("picky: spheres are not bodies");
            }
        }
    }
    void renderFrame(const Camera&, Framebuffer&, FrameStats&) override {}
};

class PlainMethod final : public Renderer {
public:
    const char* name() const override { return "plain"; }
    void setScene(const Scene&, const RenderSettings&) override {}
    void renderFrame(const Camera&, Framebuffer&, FrameStats& stats) override {
        stats.addCount("frames", 1);
    }
};

const char* kSphereScene = R"({
    "format": "sightline-scene/1",
    "camera": { "eye": [0, 1, -5], "look_at": [0, 0, 0] },
    "lights": [ { "position": [5, 5, -5] } ],
    "objects": [ { "type": "sphere", "radius": 1 } ]
})";

const char* kBoxScene = R"({
    "format": "sightline-scene/1",
    "camera": { "eye": [0, 1, -5], "look_at": [0, 0, 0] },
    "lights": [ { "position": [5, 5, -5] } ],
    "objects": [ { "type": "box", "min": [-1, -1, -1], "max": [1, 1, 1] } ]
})";

class AllMethods : public test::TempDirTest {
protected:
    BenchMethods fakeMethods() {
        BenchMethods m;
        m.create = [](const std::string& name,
                      const BenchMethodOptions&) -> std::unique_ptr<Renderer> {
            if (name == "picky") {
                return std::make_unique<PickyMethod>();
            }
            if (name == "plain") {
                return std::make_unique<PlainMethod>();
            }
            return nullptr;
        };
        m.rtPaths = [](const std::string& name, const std::vector<std::string>&) {
            return name == "picky" || name == "plain" ? std::vector<std::string>{"-"}
                                                      : std::vector<std::string>{};
        };
        m.names = [] { return std::vector<std::string>{"plain", "picky"}; };
        return m;
    }
    BenchConfig config(std::vector<std::string> methods) {
        BenchConfig c;
        c.scenes = {"spheres.json", "box.json"};
        c.methods = std::move(methods);
        c.sizes = {{8, 6}, {4, 3}};
        c.frames = 2;
        c.warmup = 0;
        c.threads = 1;
        c.still = true;
        c.jsonPath = (dir() / "all.json").string();
        return c;
    }
    BenchScenes scenes() {
        return {[](const std::string& path) {
                    return loadSceneFromText(path == "box.json" ? kBoxScene : kSphereScene, path);
                },
                "x"};
    }
};

TEST_F(AllMethods, SkipsTheMethodsThatCannotTakeAScene) {
    ASSERT_EQ(runBench(config({"all"}), fakeMethods(), scenes()), 0);
    const json doc = json::parse(test::readText(dir() / "all.json"));
    // plain on both scenes, picky on the box only; two sizes each.
    ASSERT_EQ(doc["results"].size(), 6u);
    int picky = 0;
    for (const json& r : doc["results"]) {
        if (r["method"] == "picky") {
            EXPECT_EQ(r["scene"], "box.json");
            ++picky;
        }
    }
    EXPECT_EQ(picky, 2);
    ASSERT_EQ(doc["skipped"].size(), 1u);
    EXPECT_EQ(doc["skipped"][0]["method"], "picky");
    EXPECT_EQ(doc["skipped"][0]["scene"], "spheres.json");
    EXPECT_EQ(doc["skipped"][0]["reason"], "picky: spheres are not bodies");
}

TEST_F(AllMethods, ANamedMethodThatCannotTakeASceneIsAnInputError) {
    EXPECT_THROW(runBench(config({"plain", "picky"}), fakeMethods(), scenes()), InputError);
    EXPECT_FALSE(std::filesystem::exists(dir() / "all.json"));
    EXPECT_THROW(runBench(config({"all", "plain"}), fakeMethods(), scenes()), InputError);
    // Without `all` there is no "skipped" record.
    BenchConfig c = config({"plain"});
    ASSERT_EQ(runBench(c, fakeMethods(), scenes()), 0);
    EXPECT_FALSE(json::parse(test::readText(dir() / "all.json")).contains("skipped"));
}

// `sightline bench` through the real CLI, its JSON validated against the schema.
class CharacterizationCli : public test::TempDirTest {
protected:
    json runBench(std::vector<std::string> args) {
        args.insert(args.begin(), "bench");
        args.insert(args.end(), {"--threads", "1", "--json", (dir() / "out.json").string()});
        const test::CliResult r = test::runCli(args, dir());
        EXPECT_EQ(r.status, 0) << r.err;
        m_out = r.out;
        return json::parse(test::readText(dir() / "out.json"));
    }
    std::string m_out;
};

using test::schemaErrors;

TEST_F(CharacterizationCli, SweepsOverDepthPixelsAndCoherence) {
    // Depth complexity 1, 2, 4 of 16 triangles: the layer scene's depth is in every result.
    const json depth =
        runBench({"--sweep", "depth=1..4", "--sweep-objects", "16", "--methods", "zbuffer,raytrace",
                  "--sizes", "16x12", "--frames", "1", "--warmup", "0", "--static"});
    EXPECT_EQ(schemaErrors(depth), "");
    ASSERT_EQ(depth["results"].size(), 6u);
    for (const json& r : depth["results"]) {
        EXPECT_EQ(r["sweep"]["variable"], "depth");
        EXPECT_EQ(r["sweep"]["generator"], "layers");
        EXPECT_EQ(r["sweep"]["objects"], 16);
        EXPECT_EQ(r["sweep"]["depth_complexity"].get<double>(), r["sweep"]["value"].get<double>());
    }
    ASSERT_EQ(depth["sweeps"].size(), 2u);
    for (const json& s : depth["sweeps"]) {
        EXPECT_EQ(s["values"], json::parse("[1, 2, 4]"));
        EXPECT_EQ(s["objects"], json::parse("[16, 16, 16]"));
        EXPECT_EQ(s["fit_points"], 3);
        EXPECT_EQ(s.contains("exponent_ci95"), true);
        EXPECT_EQ(s["fit_trusted"].get<bool>(), s["fit_r2"].get<double>() >= 0.9);
    }
    EXPECT_TRUE(depth["crossovers"].is_array());
    EXPECT_NE(m_out.find("k [95% interval]"), std::string::npos) << m_out;

    // Pixels: about 100, 215, 464 and 1000 pixels at 4:3, one series across the sizes.
    const json pixels = runBench({"--sweep", "pixels=100..1000", "--sweep-scenes", "triangles",
                                  "--sweep-objects", "50", "--methods", "zbuffer", "--sizes",
                                  "16x12", "--frames", "1", "--warmup", "0", "--static"});
    EXPECT_EQ(schemaErrors(pixels), "");
    ASSERT_EQ(pixels["results"].size(), 4u);
    ASSERT_EQ(pixels["sweeps"].size(), 1u);
    const json& p = pixels["sweeps"][0];
    EXPECT_EQ(p["sizes"], json::parse(R"(["12x9", "17x13", "25x19", "36x27"])"));
    EXPECT_EQ(p["values"], json::parse("[108, 221, 475, 972]"));
    EXPECT_EQ(pixels["results"][3]["size"], "36x27");

    // Coherence at depth 2 on 16×12: N = round(384 / s) for s = 4, 9, 19, 40, 64.
    const json coherence =
        runBench({"--sweep", "coherence=4..64", "--sweep-depth", "2", "--methods", "zbuffer",
                  "--sizes", "16x12", "--frames", "1", "--warmup", "0", "--static"});
    EXPECT_EQ(schemaErrors(coherence), "");
    ASSERT_EQ(coherence["sweeps"].size(), 1u);
    const json& c = coherence["sweeps"][0];
    EXPECT_EQ(c["objects"], json::parse("[96, 43, 20, 10, 6]"));
    ASSERT_EQ(c["values"].size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_DOUBLE_EQ(c["values"][i].get<double>(), 384.0 / c["objects"][i].get<double>());
    }

    // Too few triangles for the layers: exit 2, one line naming the flag.
    const test::CliResult bad =
        test::runCli({"bench", "--sweep", "depth=1..10", "--sweep-objects", "5"}, dir());
    EXPECT_EQ(bad.status, 2) << bad.err;
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
    EXPECT_NE(bad.err.find("--sweep"), std::string::npos) << bad.err;
}

TEST_F(CharacterizationCli, MethodsAllRunsEveryMethodThatTakesTheScene) {
    const json doc = runBench({"gen:spheres:3", "--methods", "all", "--sizes", "16x12", "--frames",
                               "1", "--warmup", "0", "--static"});
    EXPECT_EQ(schemaErrors(doc), "");
    ASSERT_TRUE(doc.contains("skipped"));
    std::set<std::string> ran;
    for (const json& r : doc["results"]) {
        EXPECT_TRUE(ran.insert(r["method"].get<std::string>()).second) << r["method"];
    }
    for (const json& s : doc["skipped"]) {
        EXPECT_FALSE(ran.count(s["method"].get<std::string>())) << s["method"];
        EXPECT_FALSE(s["reason"].get<std::string>().empty());
    }
    // The methods on main take spheres (tessellated by the polygon methods).
    for (const char* method : {"raytrace", "raytrace-embree", "zbuffer", "scanline-zbuffer",
                               "span-scanline", "warnock", "bsp"}) {
        EXPECT_TRUE(ran.count(method)) << method;
    }
    EXPECT_GE(ran.size() + doc["skipped"].size(), 7u);
}

} // namespace
} // namespace sightline

// `sightline bench` output through the real CLI: the JSON validated against
// bench/results.schema.json (by the small JSON-Schema subset validator below: type, required,
// properties, additionalProperties, items, enum, minimum, maximum, pattern), the CSV against its
// documented header and rows, the statistics recomputed from the raw frame times, the animation
// modes, the sweep, (where povray is installed) --vs-povray, --vs-llvmpipe and gen:KIND:N scene
// arguments (the soup checked by a brute-force ray cast); and the runner as a library with a
// fake method whose per-frame stages, counters and peak bytes are known, so their medians and
// maximum are too. Tiny scenes and sizes: each run takes well under 1 s.
#include "bench/BenchRunner.h"
#include "bench/PovRayPeer.h"
#include "bench/Sweep.h"
#include "core/math/Camera.h"
#include "core/scene/SceneError.h"
#include "core/scene/SceneLoader.h"
#include "tests/BenchSchema.h"
#include "tests/CliRunner.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <sys/wait.h>

namespace sightline {
namespace {

using nlohmann::json;
using test::schemaErrors;

const char* kStillScene = R"({
    "format": "sightline-scene/1",
    "image": { "width": 16, "height": 12 },
    "camera": { "eye": [0, 1, -5], "look_at": [0, 0, 0] },
    "lights": [ { "position": [5, 5, -5] } ],
    "objects": [ { "type": "plane", "normal": [0, 1, 0], "offset": -1 },
                 { "type": "sphere", "radius": 1 } ]
})";

const char* kMovingScene = R"({
    "format": "sightline-scene/1",
    "camera": { "eye": [0, 1, -5], "look_at": [0, 0, 0] },
    "lights": [ { "position": [5, 5, -5] } ],
    "animation": { "frames": 4, "fps": 30 },
    "objects": [ { "type": "sphere", "radius": 1,
                   "motion": [ { "orbit": { "center": [0, 0, 1], "deg_per_s": 90 } } ] } ]
})";

class BenchOutput : public test::TempDirTest {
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

TEST(BenchSchemaValidator, RejectsBrokenDocuments) {
    // The validator must be able to fail: a document missing fields, with wrong types and
    // out-of-range values.
    const json broken = json::parse(R"({"machine": {"cpu": 3}, "results": [
        {"scene": "a", "method": "raytrace", "size": "640by480", "threads": 0,
         "over_budget_30hz": 1.5, "meets_30hz": "yes", "animation": "spin",
         "stages_ms": {"clip": "fast"}, "counters": {"spans": -1}, "peak_bytes": 1.5}]})");
    const std::string errors = schemaErrors(broken);
    for (const char* part :
         {"/machine/cpu: expected string", "/results/0: missing frame_ms", "/results/0/size",
          "/results/0/threads", "/results/0/over_budget_30hz",
          "/results/0/meets_30hz: expected boolean", "/results/0/animation",
          "/results/0/stages_ms/clip: expected number", "/results/0/counters/spans",
          "/results/0/peak_bytes: expected integer"}) {
        EXPECT_NE(errors.find(part), std::string::npos) << part << "\n" << errors;
    }
}

TEST_F(BenchOutput, JsonAndCsvFollowTheSchema) {
    test::writeText(dir() / "still.json", kStillScene);
    const auto csvPath = dir() / "out.csv";
    const json doc = runBench({(dir() / "still.json").string(), "--sizes", "16x12,8x6", "--frames",
                               "5", "--warmup", "1", "--csv", csvPath.string()});
    EXPECT_EQ(schemaErrors(doc), "");
    ASSERT_EQ(doc["results"].size(), 2u);
    for (const json& r : doc["results"]) {
        EXPECT_EQ(r["frames"], 5);
        EXPECT_EQ(r["frame_ms"].size(), 5u);
        EXPECT_EQ(r["animation"], "default-orbit");
        EXPECT_EQ(r["rebuild_per_frame"], false);
        EXPECT_EQ(r["rt_path"], "fast");
        // The median recomputed from the raw times: the middle of five sorted values.
        std::vector<double> t = r["frame_ms"].get<std::vector<double>>();
        std::sort(t.begin(), t.end());
        EXPECT_DOUBLE_EQ(r["median_ms"].get<double>(), t[2]);
        EXPECT_DOUBLE_EQ(r["max_ms"].get<double>(), t[4]);
        EXPECT_GT(r["rays_per_s"].get<double>(), 0);
    }
    EXPECT_EQ(doc["results"][0]["size"], "16x12");
    EXPECT_EQ(doc["results"][1]["size"], "8x6");

    // CSV: the header, then one row per timed frame per configuration, matching frame_ms.
    std::istringstream csv(test::readText(csvPath));
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, "scene,method,rt_path,size,threads,frame,ms");
    const std::regex row(R"(^([^,]+),raytrace,fast,(16x12|8x6),1,([0-9]+),([0-9.eE+-]+)$)");
    int rows = 0;
    while (std::getline(csv, line)) {
        std::smatch m;
        ASSERT_TRUE(std::regex_match(line, m, row)) << line;
        const int config = m[2] == "16x12" ? 0 : 1;
        const int frame = std::stoi(m[3]);
        ASSERT_LT(frame, 5);
        EXPECT_NEAR(std::stod(m[4]), doc["results"][config]["frame_ms"][frame].get<double>(),
                    1e-3 * doc["results"][config]["frame_ms"][frame].get<double>() + 1e-6);
        ++rows;
    }
    EXPECT_EQ(rows, 10);
}

TEST_F(BenchOutput, AnimationModes) {
    test::writeText(dir() / "still.json", kStillScene);
    test::writeText(dir() / "moving.json", kMovingScene);
    const json still = runBench({(dir() / "still.json").string(), "--sizes", "8x6", "--frames", "2",
                                 "--warmup", "0", "--static"});
    EXPECT_EQ(schemaErrors(still), "");
    EXPECT_EQ(still["results"][0]["animation"], "static");
    const json moving = runBench(
        {(dir() / "moving.json").string(), "--sizes", "8x6", "--frames", "6", "--warmup", "0"});
    EXPECT_EQ(schemaErrors(moving), "");
    EXPECT_EQ(moving["results"][0]["animation"], "scene");
    EXPECT_EQ(moving["results"][0]["rebuild_per_frame"], true);
    EXPECT_EQ(moving["results"][0]["frames"], 6); // the 4-frame animation loops
}

TEST_F(BenchOutput, SweepRecordsTheFitPerGeneratorAndMethod) {
    const json doc = runBench({"--sweep", "objects=10..100", "--sweep-steps", "2", "--sizes",
                               "16x12", "--frames", "2", "--warmup", "0", "--static"});
    EXPECT_EQ(schemaErrors(doc), "");
    // 10, 32, 100 objects × three generators.
    ASSERT_EQ(doc["results"].size(), 9u);
    EXPECT_EQ(doc["results"][0]["sweep"]["generator"], "spheres");
    EXPECT_EQ(doc["results"][1]["sweep"]["objects"], 32);
    EXPECT_EQ(doc["results"][0]["scene"], "sweep:spheres:10");
    ASSERT_EQ(doc["sweeps"].size(), 3u);
    for (const json& s : doc["sweeps"]) {
        EXPECT_EQ(s["objects"], json::parse("[10, 32, 100]"));
        EXPECT_EQ(s["fit_points"], 3);
        EXPECT_EQ(s["median_ms"].size(), 3u);
    }
    EXPECT_NE(m_out.find("largest_30Hz"), std::string::npos) << m_out;
    // Bad sweep input: exit 2, one line naming the flag.
    for (const std::vector<std::string>& bad :
         {std::vector<std::string>{"bench", "--sweep", "objects=100"},
          {"bench", "--sweep", "objects=1..10", "--sweep-scenes", "cubes"},
          {"bench", "--sweep", "objects=1..10", (dir() / "x.json").string()}}) {
        const test::CliResult r = test::runCli(bad, dir());
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_NE(r.err.find("--sweep"), std::string::npos) << r.err;
    }
}

TEST(PovRayPeer, ParsesTraceTime) {
    EXPECT_DOUBLE_EQ(
        parsePovTraceMs("Render Time:\n  Photon Time:      No photons\n"
                        "  Radiosity Time:   No radiosity\n"
                        "  Trace Time:       0 hours  0 minutes  1 seconds (1.234 seconds)\n"),
        1234);
    EXPECT_DOUBLE_EQ(parsePovTraceMs("  Trace Time: 0 hours 0 minutes 0 seconds (0 seconds)"), 0);
    EXPECT_LT(parsePovTraceMs("Parse Time: 0 hours 0 minutes 0 seconds (0.010 seconds)"), 0);
}

TEST_F(BenchOutput, VsPovrayRecordsTheRatio) {
    if (findPovRay().empty()) {
        GTEST_SKIP() << "povray is not installed";
    }
    test::writeText(dir() / "still.json", kStillScene);
    const json doc = runBench({(dir() / "still.json").string(), "--sizes", "16x12", "--frames", "3",
                               "--warmup", "0", "--vs-povray", "--povray-runs", "1"});
    EXPECT_EQ(schemaErrors(doc), "");
    const json& r = doc["results"][0];
    EXPECT_EQ(r["animation"], "static"); // --vs-povray compares the same still image
    ASSERT_TRUE(r.contains("povray_trace_ms"));
    ASSERT_TRUE(r.contains("povray_ratio"));
    EXPECT_NEAR(r["povray_ratio"].get<double>(),
                r["povray_trace_ms"].get<double>() / r["median_ms"].get<double>(), 1e-9);
    EXPECT_EQ(doc["povray"]["runs"], 1);
    EXPECT_NE(doc["povray"]["command"].get<std::string>().find("-A +WT1"), std::string::npos);
}

// The middle one of an odd number of values.
double middleOf(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
}

// --vs-llvmpipe: llvmpipe runs once per scene and size after our frames, with our frame count
// and thread count; every result carries its fields, and the ratio is the quotient of the two
// medians, each recomputed here from the raw frame times.
TEST_F(BenchOutput, VsLlvmpipeRecordsTheRatio) {
    test::writeText(dir() / "still.json", kStillScene);
    const json doc =
        runBench({(dir() / "still.json").string(), "--methods", "zbuffer,raytrace", "--sizes",
                  "16x12", "--frames", "3", "--warmup", "0", "--vs-llvmpipe"});
    EXPECT_EQ(schemaErrors(doc), "");
    ASSERT_EQ(doc["results"].size(), 2u);
    for (const json& r : doc["results"]) {
        EXPECT_EQ(r["animation"], "static"); // --vs-llvmpipe compares the same still view
        ASSERT_TRUE(r.contains("llvmpipe_frame_ms")) << r.dump();
        ASSERT_EQ(r["llvmpipe_frame_ms"].size(), 3u);
        const double lp = middleOf(r["llvmpipe_frame_ms"].get<std::vector<double>>());
        const double ours = middleOf(r["frame_ms"].get<std::vector<double>>());
        EXPECT_DOUBLE_EQ(r["llvmpipe_median_ms"].get<double>(), lp);
        EXPECT_GT(r["llvmpipe_median_cpu_ms"].get<double>(), 0);
        EXPECT_NEAR(r["vs_llvmpipe"].get<double>(), lp / ours, 1e-9 * lp / ours);
        EXPECT_GT(r["llvmpipe_triangles"].get<long long>(), 0);
    }
    // One llvmpipe run per scene and size: both methods' rows carry the same one.
    EXPECT_EQ(doc["results"][0]["llvmpipe_frame_ms"], doc["results"][1]["llvmpipe_frame_ms"]);
    EXPECT_EQ(doc["llvmpipe"]["threads"], 1);
    EXPECT_EQ(doc["llvmpipe"]["upload"], "vbo");
    EXPECT_EQ(doc["llvmpipe"]["renderer"].get<std::string>().rfind("llvmpipe", 0), 0u);
    // The table: one line per result ending in its ratio.
    std::ostringstream ratio;
    ratio.precision(2);
    ratio << std::fixed << doc["results"][1]["vs_llvmpipe"].get<double>();
    EXPECT_NE(m_out.find("ratio > 1: sightline is faster"), std::string::npos) << m_out;
    EXPECT_NE(m_out.find(ratio.str() + "\n"), std::string::npos) << m_out;
}

// llvmpipe draws as many triangles as the zbuffer takes in, under the default tessellation and
// under the same --chord-error (which reaches both: the coarse bound gives fewer).
TEST_F(BenchOutput, VsLlvmpipeDrawsThePolygonMethodsTriangles) {
    test::writeText(dir() / "still.json", kStillScene);
    std::vector<long long> counts;
    for (const std::vector<std::string>& extra :
         {std::vector<std::string>{}, std::vector<std::string>{"--chord-error", "0.05"}}) {
        std::vector<std::string> args{(dir() / "still.json").string(),
                                      "--methods",
                                      "zbuffer",
                                      "--sizes",
                                      "16x12",
                                      "--frames",
                                      "1",
                                      "--warmup",
                                      "0",
                                      "--vs-llvmpipe"};
        args.insert(args.end(), extra.begin(), extra.end());
        const json doc = runBench(args);
        const json& r = doc["results"][0];
        EXPECT_EQ(r["llvmpipe_triangles"], r["counters"]["polygons in"]);
        counts.push_back(r["llvmpipe_triangles"].get<long long>());
    }
    ASSERT_EQ(counts.size(), 2u);
    EXPECT_LT(counts[1], counts[0]);
}

// A scene argument gen:KIND:N is the generated scene: the zbuffer draws its N triangles and so
// does llvmpipe.
TEST_F(BenchOutput, GeneratedSceneArgument) {
    const json doc = runBench({"gen:triangles:300", "--methods", "zbuffer", "--sizes", "32x18",
                               "--frames", "1", "--warmup", "0", "--vs-llvmpipe"});
    EXPECT_EQ(schemaErrors(doc), "");
    ASSERT_EQ(doc["results"].size(), 1u);
    const json& r = doc["results"][0];
    EXPECT_EQ(r["scene"], "gen:triangles:300");
    EXPECT_EQ(r["counters"]["polygons in"], 300);
    EXPECT_EQ(r["llvmpipe_triangles"], 300);
}

TEST_F(BenchOutput, BadGeneratedSceneNamesAreInputErrors) {
    int checked = 0;
    for (const char* name :
         {"gen:cubes:10", "gen:triangles:0", "gen:triangles:abc", "gen:triangles", "gen:spheres:-5",
          "gen:spheres:10000001", "gen:polyhedra:12x", "gen:"}) {
        const test::CliResult r = test::runCli({"bench", name, "--frames", "1", "--warmup", "0",
                                                "--json", (dir() / "bad.json").string()},
                                               dir());
        EXPECT_EQ(r.status, 2) << name;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_NE(r.err.find(std::string("'") + name + "'"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("gen:KIND:N"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir() / "bad.json")) << name;
        ++checked;
    }
    EXPECT_EQ(checked, 8);
    EXPECT_FALSE(parseGeneratedSceneName("scenes/bunny.json").has_value());
    const auto soup = parseGeneratedSceneName("gen:triangles:1000000");
    ASSERT_TRUE(soup.has_value());
    EXPECT_EQ(soup->generator, SweepGenerator::Triangles);
    EXPECT_EQ(soup->objects, 1000000);
}

// Möller–Trumbore in double precision: whether the ray hits the triangle at t > 0.
bool rayHits(const RayD& ray, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d e1 = b - a, e2 = c - a;
    const Vec3d p = glm::cross(ray.direction, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-300) {
        return false;
    }
    const Vec3d s = ray.origin - a;
    const double u = glm::dot(s, p) / det;
    if (u < 0 || u > 1) {
        return false;
    }
    const Vec3d q = glm::cross(s, e1);
    const double v = glm::dot(ray.direction, q) / det;
    return v >= 0 && u + v <= 1 && glm::dot(e2, q) / det > 0;
}

// The length of the part of `ray` (unit direction) inside the cube [−1, 1]³ (slab method).
double lengthInUnitCube(const RayD& ray) {
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
        const double o = ray.origin[k], d = ray.direction[k];
        if (d == 0) {
            if (o < -1 || o > 1) {
                return 0;
            }
            continue;
        }
        const double a = (-1 - o) / d, b = (1 - o) / d;
        t0 = std::max(t0, std::min(a, b));
        t1 = std::min(t1, std::max(a, b));
    }
    return t1 > t0 ? (t1 - t0) * glm::length(ray.direction) : 0;
}

// The soup of gen:triangles:N is a random soup that fills the view: on a 9 × 9 grid of pixel
// centres over the whole 16:9 frame (corners and edges included) every ray crosses at least
// half of the cube of triangles (slab test), and a brute-force ray cast counting every triangle
// each ray crosses finds more than one per ray on average and few empty rays (the soup is
// random: a ray's count is about Poisson, so a pixel may see none).
TEST(GeneratedScene, TriangleSoupFillsTheViewWithDepthComplexityAboveOne) {
    constexpr int kW = 1280, kH = 720;
    const Scene scene =
        generateNamedScene(*parseGeneratedSceneName("gen:triangles:200000"), kW, kH);
    ASSERT_EQ(scene.objects.size(), 1u);
    const TriangleMesh& mesh = *std::get<MeshShape>(scene.objects[0].shape).mesh;
    ASSERT_EQ(mesh.triangles.size(), 200000u);
    const Camera camera(scene.camera, kW, kH);
    int rays = 0, empty = 0;
    long long crossings = 0;
    double shortest = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 9; ++j) {
        for (int i = 0; i < 9; ++i) {
            const RayD ray =
                camera.generateRayD(i * (kW - 1) / 8.0 + 0.5, j * (kH - 1) / 8.0 + 0.5);
            shortest = std::min(shortest, lengthInUnitCube(ray));
            int hits = 0;
            for (const auto& t : mesh.triangles) {
                hits += rayHits(ray, Vec3d(mesh.positions[t[0]]), Vec3d(mesh.positions[t[1]]),
                                Vec3d(mesh.positions[t[2]]))
                            ? 1
                            : 0;
            }
            empty += hits == 0 ? 1 : 0;
            crossings += hits;
            ++rays;
        }
    }
    ASSERT_EQ(rays, 81);
    EXPECT_GE(shortest, 1.0);
    EXPECT_GT(double(crossings) / rays, 1.0);
    EXPECT_LE(empty, rays / 4);
    std::printf("gen:triangles:200000 at %dx%d: %.2f triangles per ray, %d of %d rays empty, "
                "shortest path in the cube %.3f\n",
                kW, kH, double(crossings) / rays, empty, rays, shortest);
}

// bench/plot.py on a real results file with a sweep: every chart it promises is a PNG.
TEST_F(BenchOutput, PlotDrawsTheCharts) {
    if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0) {
        GTEST_SKIP() << "Debian's python3-matplotlib is not installed";
    }
    test::writeText(dir() / "still.json", kStillScene);
    runBench({(dir() / "still.json").string(), "--sizes", "8x6", "--frames", "3", "--warmup", "0"});
    std::filesystem::rename(dir() / "out.json", dir() / "still-results.json");
    runBench({"--sweep", "objects=10..30", "--sweep-scenes", "spheres", "--sizes", "8x6",
              "--frames", "2", "--warmup", "0"});
    const std::string command =
        "/usr/bin/python3 " + std::string(SIGHTLINE_SOURCE_DIR) + "/bench/plot.py " +
        (dir() / "still-results.json").string() + " " + (dir() / "out.json").string() + " --out " +
        (dir() / "plots").string() + " > " + (dir() / "plot.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << test::readText(dir() / "plot.txt");
    // The ray tracer reports a stage and its peak bytes: the stage and memory charts.
    for (const char* name :
         {"frame_times.png", "medians.png", "sweep.png", "stages.png", "memory.png"}) {
        const std::string png = test::readText(dir() / "plots" / name);
        ASSERT_GT(png.size(), 8u) << name;
        EXPECT_EQ(png.substr(1, 3), "PNG") << name;
    }
    EXPECT_FALSE(std::filesystem::exists(dir() / "plots" / "povray.png"));
    EXPECT_FALSE(std::filesystem::exists(dir() / "plots" / "crossovers.png"));
    // A depth sweep with a trusted and a flagged fit and their crossover (hand-written).
    test::writeText(dir() / "depth.json", R"({"results": [], "sweeps": [
        {"generator": "layers", "method": "a", "size": "8x6", "variable": "depth",
         "values": [1, 2, 4], "objects": [8, 8, 8], "median_ms": [1, 2, 4], "exponent_k": 1,
         "coefficient_ms": 1, "fit_r2": 1, "fit_points": 3, "fit_trusted": true,
         "exponent_ci95": [1, 1]},
        {"generator": "layers", "method": "b", "size": "8x6", "variable": "depth",
         "values": [1, 2, 4], "objects": [8, 8, 8], "median_ms": [3, 1, 3], "exponent_k": 0,
         "coefficient_ms": 2, "fit_r2": 0, "fit_points": 3, "fit_trusted": false,
         "fit_flag": "r2 0.000 < 0.9"}],
      "crossovers": [{"variable": "depth", "generator": "layers", "size": "8x6",
                      "methods": ["a", "b"], "measured_x": [1.6, 3]}]})");
    const std::string depth = "/usr/bin/python3 " + std::string(SIGHTLINE_SOURCE_DIR) +
                              "/bench/plot.py " + (dir() / "depth.json").string() + " --out " +
                              (dir() / "plots2").string() + " > " + (dir() / "plot2.txt").string() +
                              " 2>&1";
    ASSERT_EQ(std::system(depth.c_str()), 0) << test::readText(dir() / "plot2.txt");
    for (const char* name : {"sweep_depth.png", "crossovers.png"}) {
        const std::string png = test::readText(dir() / "plots2" / name);
        ASSERT_GT(png.size(), 8u) << name;
        EXPECT_EQ(png.substr(1, 3), "PNG") << name;
    }
    EXPECT_FALSE(std::filesystem::exists(dir() / "plots2" / "sweep.png"));
    // A file that is not a results file: exit status 2.
    test::writeText(dir() / "bad.json", "{\"results\": 3}");
    const std::string bad = "/usr/bin/python3 " + std::string(SIGHTLINE_SOURCE_DIR) +
                            "/bench/plot.py " + (dir() / "bad.json").string() + " --out " +
                            (dir() / "plots").string() + " > /dev/null 2>&1";
    const int status = std::system(bad.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
}

// p95_ms, p99_ms, fps and the budget shares recomputed from the result's own frame_ms: the
// percentile by linear interpolation between closest ranks (rank p/100·(n − 1), as
// bench/FrameStatistics.h documents), the shares as counts of frames over 1000/30 and 40 ms.
void expectStatisticsOfFrameTimes(const json& r) {
    std::vector<double> t = r["frame_ms"].get<std::vector<double>>();
    ASSERT_FALSE(t.empty());
    std::sort(t.begin(), t.end());
    const auto at = [&](double p) {
        const double rank = p / 100 * double(t.size() - 1);
        const std::size_t lo = std::size_t(rank);
        const std::size_t hi = std::min(lo + 1, t.size() - 1);
        return t[lo] + (rank - double(lo)) * (t[hi] - t[lo]);
    };
    const double median = at(50);
    EXPECT_DOUBLE_EQ(r["median_ms"].get<double>(), median);
    EXPECT_DOUBLE_EQ(r["p95_ms"].get<double>(), at(95));
    EXPECT_DOUBLE_EQ(r["p99_ms"].get<double>(), at(99));
    EXPECT_DOUBLE_EQ(r["max_ms"].get<double>(), t.back());
    EXPECT_DOUBLE_EQ(r["fps"].get<double>(), 1000 / median);
    int over30 = 0, over25 = 0;
    for (double ms : t) {
        over30 += ms > 1000.0 / 30 ? 1 : 0;
        over25 += ms > 40.0 ? 1 : 0;
    }
    EXPECT_DOUBLE_EQ(r["over_budget_30hz"].get<double>(), double(over30) / double(t.size()));
    EXPECT_DOUBLE_EQ(r["over_budget_25hz"].get<double>(), double(over25) / double(t.size()));
    EXPECT_EQ(r["meets_30hz"].get<bool>(), median <= 1000.0 / 30);
    EXPECT_EQ(r["meets_25hz"].get<bool>(), median <= 40.0);
}

TEST_F(BenchOutput, StatisticsAreThoseOfTheRawFrameTimes) {
    test::writeText(dir() / "still.json", kStillScene);
    const json doc = runBench({(dir() / "still.json").string(), "--sizes", "16x12,8x6", "--frames",
                               "7", "--warmup", "0", "--static"});
    ASSERT_EQ(doc["results"].size(), 2u);
    for (const json& r : doc["results"]) {
        ASSERT_EQ(r["frame_ms"].size(), 7u);
        expectStatisticsOfFrameTimes(r);
    }
}

// The Whitted tracer's own record: the "trace" stage, its rays by type (the primary rays are
// exactly the pixels; with a still camera every frame casts the same rays, so the counters'
// medians add up to rays_per_frame) and a non-zero peak of its buffers.
TEST_F(BenchOutput, TracerStagesCountersAndPeakBytes) {
    test::writeText(dir() / "still.json", kStillScene);
    const json doc = runBench({(dir() / "still.json").string(), "--sizes", "16x12", "--frames", "3",
                               "--warmup", "1", "--static"});
    EXPECT_EQ(schemaErrors(doc), "");
    ASSERT_EQ(doc["results"].size(), 1u);
    const json& r = doc["results"][0];
    ASSERT_TRUE(r["stages_ms"].contains("trace")) << r.dump();
    EXPECT_GT(r["stages_ms"]["trace"].get<double>(), 0);
    const json& c = r["counters"];
    EXPECT_EQ(c["primary_rays"].get<double>(), 16 * 12);
    EXPECT_GT(c["shadow_rays"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(c["primary_rays"].get<double>() + c["shadow_rays"].get<double>() +
                         c["reflection_rays"].get<double>() + c["refraction_rays"].get<double>(),
                     r["rays_per_frame"].get<double>());
    EXPECT_GT(r["peak_bytes"].get<long long>(), 0);
}

// The ray tracer's rows are labelled by the renderer that ran: raytrace once per --rt-path,
// raytrace-embree with the one path "embree", and raytrace on the Embree path is
// raytrace-embree; `render` names the same.
TEST_F(BenchOutput, RayTracerRowsCarryTheirPath) {
    test::writeText(dir() / "still.json", kStillScene);
    const json doc =
        runBench({(dir() / "still.json").string(), "--sizes", "8x6", "--frames", "1", "--warmup",
                  "0", "--methods", "raytrace,raytrace-embree", "--rt-path", "fast,seed"});
    EXPECT_EQ(schemaErrors(doc), "");
    ASSERT_EQ(doc["results"].size(), 3u);
    const std::vector<std::pair<std::string, std::string>> expected{
        {"raytrace", "fast"}, {"raytrace", "seed"}, {"raytrace-embree", "embree"}};
    for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(doc["results"][i]["method"], expected[i].first) << i;
        EXPECT_EQ(doc["results"][i]["rt_path"], expected[i].second) << i;
    }
    const json embree = runBench({(dir() / "still.json").string(), "--sizes", "8x6", "--frames",
                                  "1", "--warmup", "0", "--rt-path", "embree"});
    ASSERT_EQ(embree["results"].size(), 1u);
    EXPECT_EQ(embree["results"][0]["method"], "raytrace-embree");
    EXPECT_EQ(embree["results"][0]["rt_path"], "embree");

    int renders = 0;
    for (const auto& [path, method] : std::vector<std::pair<std::string, std::string>>{
             {"fast", "raytrace"}, {"seed", "raytrace"}, {"embree", "raytrace-embree"}}) {
        const test::CliResult r =
            test::runCli({"render", (dir() / "still.json").string(), "-o",
                          (dir() / "out.exr").string(), "--rt-path", path, "--threads", "1"},
                         dir());
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find(", method " + method + ", frame "), std::string::npos)
            << path << ": " << r.out;
        ++renders;
    }
    EXPECT_EQ(renders, 3);
}

// `render --stats`: after the rays line, one line of the method's stages, counters and peak
// bytes; the counters agree with the rays line (the primary rays are the pixels).
TEST_F(BenchOutput, RenderStatsPrintStagesCountersAndPeakBytes) {
    test::writeText(dir() / "still.json", kStillScene);
    const test::CliResult r =
        test::runCli({"render", (dir() / "still.json").string(), "-o", (dir() / "out.exr").string(),
                      "--stats", "--threads", "1"},
                     dir());
    ASSERT_EQ(r.status, 0) << r.err;
    const std::regex rays(R"(frame 0: [0-9.]+ ms; rays: primary ([0-9]+), shadow ([0-9]+), )"
                          R"(reflection ([0-9]+), refraction ([0-9]+); [0-9.]+ Mrays/s\n)");
    const std::regex method(R"(frame 0: stages: trace [0-9.]+ ms; counters: primary_rays )"
                            R"(([0-9]+), shadow_rays ([0-9]+), reflection_rays ([0-9]+), )"
                            R"(refraction_rays ([0-9]+); peak_bytes ([0-9]+)\n)");
    std::smatch a, b;
    ASSERT_TRUE(std::regex_search(r.out, a, rays)) << r.out;
    ASSERT_TRUE(std::regex_search(r.out, b, method)) << r.out;
    EXPECT_EQ(a[1], "192"); // 16 × 12 pixels
    for (int i = 1; i <= 4; ++i) {
        EXPECT_EQ(a[i], b[i]) << i;
    }
    EXPECT_GT(std::stoll(b[5]), 0);
    EXPECT_LT(a.position(0), b.position(0)); // the method's line follows the rays line
}

// A method whose every frame reports known stages, counters and peak bytes, and logs them; on
// a few frames it sleeps past the 40 ms budget, so the budget shares are not trivially zero.
struct FakeLog {
    std::vector<double> clipMs, shadeMs, polygons, spans, peakBytes;
};

class FakeMethod final : public Renderer {
public:
    FakeMethod(std::shared_ptr<FakeLog> log, int warmup)
        : m_log(std::move(log)), m_warmup(warmup) {}
    const char* name() const override { return "fake"; }
    void setScene(const Scene&, const RenderSettings&) override {}
    void renderFrame(const Camera&, Framebuffer&, FrameStats& stats) override {
        const int k = m_calls++;
        // Warm-up frames report more than any timed frame: counting them would show.
        const double warm = k < m_warmup ? 1000 : 0;
        const double clip = 0.25 * ((k * 5) % 7) + warm;
        stats.addStageMs("clip", clip);
        stats.addStageMs("clip", 0.5); // a stage reported twice in a frame adds up
        const double shade = k % 2 == 1 ? 1.0 + k : 0.0; // odd frames only: 0 in the others
        if (shade > 0) {
            stats.addStageMs("shade", shade);
        }
        const std::uint64_t polygons = 100 + std::uint64_t((k * 3) % 7) + std::uint64_t(warm);
        stats.addCount("polygons", polygons);
        stats.addCount("spans", std::uint64_t(10 * k));
        stats.peakBytes = 1000 + std::uint64_t((k * 37) % 11) * 100 + std::uint64_t(warm) * 1000;
        m_log->clipMs.push_back(clip + 0.5);
        m_log->shadeMs.push_back(shade);
        m_log->polygons.push_back(double(polygons));
        m_log->spans.push_back(double(10 * k));
        m_log->peakBytes.push_back(double(stats.peakBytes));
        if (k == m_warmup + 1 || k == m_warmup + 2) {
            std::this_thread::sleep_for(std::chrono::milliseconds(41));
        }
    }

private:
    std::shared_ptr<FakeLog> m_log;
    int m_warmup;
    int m_calls = 0;
};

// The middle value of the timed frames (the mean of the middle two for an even count).
double medianOfTimed(const std::vector<double>& log, int warmup) {
    std::vector<double> v(log.begin() + warmup, log.end());
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST_F(BenchOutput, RunnerReportsTheMediansOfAFakeMethodsFrames) {
    int checked = 0;
    for (const int frames : {5, 4}) {
        const int warmup = 2;
        std::vector<std::shared_ptr<FakeLog>> logs;
        BenchMethods methods;
        methods.create = [&](const std::string& name, const BenchMethodOptions&) {
            logs.push_back(std::make_shared<FakeLog>());
            return name == "fake" ? std::make_unique<FakeMethod>(logs.back(), warmup) : nullptr;
        };
        methods.rtPaths = [](const std::string& name, const std::vector<std::string>&) {
            return name == "fake" ? std::vector<std::string>{"-"} : std::vector<std::string>{};
        };
        const BenchScenes scenes{
            [](const std::string& path) { return loadSceneFromText(kStillScene, path); }, "x"};
        BenchConfig config;
        config.scenes = {"still.json"};
        config.methods = {"fake"};
        config.sizes = {{8, 6}, {4, 3}};
        config.frames = frames;
        config.warmup = warmup;
        config.threads = 1;
        config.still = true;
        config.jsonPath = (dir() / "fake.json").string();
        ASSERT_EQ(sightline::runBench(config, methods, scenes), 0);
        const json doc = json::parse(test::readText(dir() / "fake.json"));
        EXPECT_EQ(schemaErrors(doc), "");
        ASSERT_EQ(doc["results"].size(), 2u);
        ASSERT_EQ(logs.size(), 2u);
        for (std::size_t i = 0; i < 2; ++i) {
            const json& r = doc["results"][i];
            const FakeLog& log = *logs[i];
            ASSERT_EQ(log.clipMs.size(), std::size_t(warmup + frames));
            EXPECT_EQ(r["method"], "fake");
            EXPECT_EQ(r["scene"], "still.json");
            EXPECT_FALSE(r.contains("rt_path"));
            EXPECT_FALSE(r.contains("rays_per_s"));
            EXPECT_EQ(r["stages_ms"].size(), 2u);
            EXPECT_DOUBLE_EQ(r["stages_ms"]["clip"].get<double>(),
                             medianOfTimed(log.clipMs, warmup));
            EXPECT_DOUBLE_EQ(r["stages_ms"]["shade"].get<double>(),
                             medianOfTimed(log.shadeMs, warmup));
            EXPECT_EQ(r["counters"].size(), 2u);
            EXPECT_DOUBLE_EQ(r["counters"]["polygons"].get<double>(),
                             medianOfTimed(log.polygons, warmup));
            EXPECT_DOUBLE_EQ(r["counters"]["spans"].get<double>(),
                             medianOfTimed(log.spans, warmup));
            EXPECT_EQ(r["peak_bytes"].get<double>(),
                      *std::max_element(log.peakBytes.begin() + warmup, log.peakBytes.end()));
            // Two of the timed frames slept past 40 ms.
            EXPECT_GE(r["over_budget_25hz"].get<double>(), 2.0 / frames);
            expectStatisticsOfFrameTimes(r);
            ++checked;
        }
    }
    EXPECT_EQ(checked, 4);
}

TEST_F(BenchOutput, RunnerRejectsAnUnknownMethodBeforeAnyFrame) {
    int created = 0;
    BenchMethods methods;
    methods.create = [&](const std::string&, const BenchMethodOptions&) {
        ++created;
        return std::unique_ptr<Renderer>();
    };
    methods.rtPaths = [](const std::string&, const std::vector<std::string>&) {
        return std::vector<std::string>{};
    };
    BenchConfig config;
    config.methods = {"nope"};
    config.jsonPath = (dir() / "none.json").string();
    const BenchScenes scenes{
        [](const std::string& path) { return loadSceneFromText(kStillScene, path); }, "x"};
    EXPECT_THROW(sightline::runBench(config, methods, scenes), InputError);
    EXPECT_EQ(created, 0);
    EXPECT_FALSE(std::filesystem::exists(dir() / "none.json"));
}

} // namespace
} // namespace sightline

// `sightline bench` output through the real CLI: the JSON validated against
// bench/results.schema.json (by the small JSON-Schema subset validator below: type, required,
// properties, items, enum, minimum, maximum, pattern), the CSV against its documented header and
// rows, the statistics recomputed from the raw frame times, the animation modes, the sweep and
// (where povray is installed) --vs-povray. Tiny scenes and sizes: each run takes well under 1 s.
#include "bench/PovRayPeer.h"
#include "tests/CliRunner.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include <sys/wait.h>

namespace sightline {
namespace {

using nlohmann::json;

// Appends to `errors` every place where `value` breaks `schema` (a JSON Schema subset).
void validate(const json& schema, const json& value, const std::string& where,
              std::vector<std::string>& errors) {
    if (schema.contains("type")) {
        const std::string type = schema["type"];
        const bool ok =
            (type == "object" && value.is_object()) || (type == "array" && value.is_array()) ||
            (type == "string" && value.is_string()) || (type == "boolean" && value.is_boolean()) ||
            (type == "number" && value.is_number()) ||
            (type == "integer" && value.is_number_integer());
        if (!ok) {
            errors.push_back(where + ": expected " + type + ", got " + value.dump());
            return;
        }
    }
    if (schema.contains("enum") &&
        std::find(schema["enum"].begin(), schema["enum"].end(), value) == schema["enum"].end()) {
        errors.push_back(where + ": " + value.dump() + " is not in " + schema["enum"].dump());
    }
    if (value.is_number()) {
        const double v = value.get<double>();
        if (!std::isfinite(v)) {
            errors.push_back(where + ": not finite");
        }
        if (schema.contains("minimum") && v < schema["minimum"].get<double>()) {
            errors.push_back(where + ": " + value.dump() + " < minimum");
        }
        if (schema.contains("maximum") && v > schema["maximum"].get<double>()) {
            errors.push_back(where + ": " + value.dump() + " > maximum");
        }
    }
    if (value.is_string() && schema.contains("pattern") &&
        !std::regex_search(value.get<std::string>(),
                           std::regex(schema["pattern"].get<std::string>()))) {
        errors.push_back(where + ": " + value.dump() + " does not match " +
                         schema["pattern"].dump());
    }
    if (value.is_object()) {
        for (const auto& key : schema.value("required", json::array())) {
            if (!value.contains(key.get<std::string>())) {
                errors.push_back(where + ": missing " + key.get<std::string>());
            }
        }
        if (schema.contains("properties")) {
            for (const auto& [key, sub] : schema["properties"].items()) {
                if (value.contains(key)) {
                    validate(sub, value[key], where + "/" + key, errors);
                }
            }
        }
    }
    if (value.is_array() && schema.contains("items")) {
        for (std::size_t i = 0; i < value.size(); ++i) {
            validate(schema["items"], value[i], where + "/" + std::to_string(i), errors);
        }
    }
}

json loadSchema() {
    return json::parse(
        test::readText(std::string(SIGHTLINE_SOURCE_DIR) + "/bench/results.schema.json"));
}

std::string schemaErrors(const json& doc) {
    std::vector<std::string> errors;
    validate(loadSchema(), doc, "", errors);
    std::string all;
    for (const std::string& e : errors) {
        all += e + "\n";
    }
    return all;
}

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
         "over_budget_30hz": 1.5, "meets_30hz": "yes", "animation": "spin"}]})");
    const std::string errors = schemaErrors(broken);
    for (const char* part : {"/machine/cpu: expected string", "/results/0: missing frame_ms",
                             "/results/0/size", "/results/0/threads", "/results/0/over_budget_30hz",
                             "/results/0/meets_30hz: expected boolean", "/results/0/animation"}) {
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
    for (const char* name : {"frame_times.png", "medians.png", "sweep.png"}) {
        const std::string png = test::readText(dir() / "plots" / name);
        ASSERT_GT(png.size(), 8u) << name;
        EXPECT_EQ(png.substr(1, 3), "PNG") << name;
    }
    EXPECT_FALSE(std::filesystem::exists(dir() / "plots" / "povray.png"));
    // A file that is not a results file: exit status 2.
    test::writeText(dir() / "bad.json", "{\"results\": 3}");
    const std::string bad = "/usr/bin/python3 " + std::string(SIGHTLINE_SOURCE_DIR) +
                            "/bench/plot.py " + (dir() / "bad.json").string() + " --out " +
                            (dir() / "plots").string() + " > /dev/null 2>&1";
    const int status = std::system(bad.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
}

} // namespace
} // namespace sightline

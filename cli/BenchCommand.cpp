// `sightline bench`: per-frame wall times of scene × method × size, against 25–30 Hz budgets
// (INTERFACES.md "Benchmark output"). Configurations are interleaved frame by frame, so a slow
// drift of the machine (thermal, other load) spreads over all of them alike.
#include "bench/FrameStatistics.h"
#include "bench/PovRayPeer.h"
#include "bench/Sweep.h"
#include "cli/Commands.h"
#include "cli/Methods.h"
#include "cli/SceneInput.h"
#include "core/image/AtomicFile.h"
#include "core/scene/AnimationPlayer.h"
#include "core/scene/SceneError.h"
#include "core/scene/SceneLoader.h"

#include <OpenEXR/OpenEXRConfig.h>
#include <embree3/rtcore_config.h>
#include <glm/detail/setup.hpp>
#include <nlohmann/json.hpp>
#include <tbb/version.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>
#include <tuple>

namespace sightline {

namespace {

struct BenchOptions {
    std::vector<std::string> scenes;
    std::string methods = "raytrace";
    std::string rtPaths = "fast";
    std::string sizes = "640x480";
    int frames = 30;
    int warmup = 3;
    int threads = 0;
    int tile = 16;
    int maxDepth = -1;
    std::string json;
    std::string csv;
    bool still = false; // --static
    std::string sweep;  // "objects=LO..HI"
    std::string sweepScenes = "spheres,triangles,polyhedra";
    int sweepSteps = 3; // counts per decade
    bool vsPovray = false;
    int povrayRuns = 3;
    std::string section;    // polygon methods: "a,b,c,d"
    std::string chordError; // polygon methods: absolute tessellation bound
    std::string zbufferPath = "fast";
};

// One scene the bench runs: a file, or a generated scene of the sweep.
struct SceneEntry {
    std::string label;
    std::shared_ptr<Scene> scene;
    std::string generator; // sweep only
    long long objects = 0; // sweep only
};

struct Config {
    const SceneEntry* entry = nullptr;
    std::string scenePath;
    std::shared_ptr<Scene> scene;
    const MethodInfo* method;
    std::string rtPath;
    int width, height;
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<AnimationPlayer> player;
    RenderSettings settings;
    std::unique_ptr<Framebuffer> image;
    std::vector<double> frameMs;
    std::uint64_t rays = 0;
    double rayMs = 0;
    double povrayMs = -1; // --vs-povray: POV-Ray's median trace time
};

std::vector<std::string> splitList(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        if (!item.empty()) {
            out.push_back(item);
        }
    }
    return out;
}

std::pair<int, int> parseSize(const std::string& text) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 1 ||
        h < 1 || w > kMaxImageSide || h > kMaxImageSide) {
        throw InputError("--sizes: '" + text + "' is not a size WxH (1..16384 each)");
    }
    return {w, h};
}

std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0) {
            return line.substr(line.find(':') + 2);
        }
    }
    return "unknown";
}

nlohmann::json machineInfo(int threads) {
    return {{"cpu", cpuModel()},
            {"cores", std::thread::hardware_concurrency()},
            {"threads", threads},
            {"compiler", "g++ " __VERSION__},
            {"build_type", SIGHTLINE_BUILD_TYPE},
            {"sightline", SIGHTLINE_VERSION},
            {"libraries",
             {{"tbb", TBB_VERSION_STRING},
              {"embree", RTC_VERSION_STRING},
              {"openexr", OPENEXR_VERSION_STRING},
              {"glm", std::to_string(GLM_VERSION_MAJOR) + "." + std::to_string(GLM_VERSION_MINOR) +
                          "." + std::to_string(GLM_VERSION_PATCH)}}}};
}

// Per (generator, method, path, size): the medians against N, the largest N within the 30 and
// 25 Hz budgets, and the fitted exponent k of t ≈ c·N^k; printed as a table and returned for
// the JSON's "sweeps".
nlohmann::json summarizeSweeps(const std::vector<Config>& configs) {
    struct Series {
        std::vector<long long> counts;
        std::vector<double> medians;
    };
    std::map<std::tuple<std::string, std::string, std::string, std::string>, Series> series;
    std::vector<std::tuple<std::string, std::string, std::string, std::string>> order;
    for (const Config& c : configs) {
        const std::string size = std::to_string(c.width) + "x" + std::to_string(c.height);
        const auto key =
            std::make_tuple(c.entry->generator, std::string(c.method->name), c.rtPath, size);
        if (!series.count(key)) {
            order.push_back(key);
        }
        series[key].counts.push_back(c.entry->objects);
        series[key].medians.push_back(summarize(c.frameMs).medianMs);
    }
    nlohmann::json out = nlohmann::json::array();
    std::printf("\nsweep: median frame time against N objects; t = c*N^k fitted by least squares "
                "on log t against log N\n");
    std::printf("%-10s %-10s %-5s %-10s %7s %10s %6s %12s %12s %12s\n", "scene", "method", "path",
                "size", "k", "c_ms", "r2", "largest_30Hz", "largest_25Hz", "fit_N_30Hz");
    for (const auto& key : order) {
        const Series& s = series[key];
        const std::vector<double> counts(s.counts.begin(), s.counts.end());
        const PowerFit fit = fitPowerLaw(counts, s.medians);
        const long long n30 = largestWithin(s.counts, s.medians, kBudget30HzMs);
        const long long n25 = largestWithin(s.counts, s.medians, kBudget25HzMs);
        const double fitN30 = fit.countAt(kBudget30HzMs);
        const auto& [generator, method, path, size] = key;
        std::printf("%-10s %-10s %-5s %-10s %7.3f %10.4g %6.3f %12lld %12lld %12.4g\n",
                    generator.c_str(), method.c_str(), path.c_str(), size.c_str(), fit.k, fit.c,
                    fit.r2, n30, n25, fitN30);
        nlohmann::json j = {
            {"generator", generator},  {"method", method},       {"size", size},
            {"objects", s.counts},     {"median_ms", s.medians}, {"exponent_k", fit.k},
            {"coefficient_ms", fit.c}, {"fit_r2", fit.r2},       {"fit_points", fit.points},
            {"largest_n_30hz", n30},   {"largest_n_25hz", n25},  {"fit_n_30hz", fitN30}};
        if (path != "-") {
            j["rt_path"] = path;
        }
        out.push_back(j);
    }
    return out;
}

int runBench(const BenchOptions& o) {
    const int threads = o.threads > 0 ? o.threads : int(std::thread::hardware_concurrency());
    std::vector<std::string> scenePaths = o.scenes;
    if (scenePaths.empty()) {
        scenePaths.push_back("");
    }
    std::vector<std::pair<int, int>> sizes;
    for (const std::string& s : splitList(o.sizes)) {
        sizes.push_back(parseSize(s));
    }
    const std::vector<std::string> methodNames = splitList(o.methods);
    const std::vector<std::string> rtPaths = splitList(o.rtPaths);
    for (const std::string& p : rtPaths) {
        if (p != "fast" && p != "seed" && p != "embree") {
            throw InputError("--rt-path: unknown path '" + p + "' (expected fast, seed or embree)");
        }
    }
    MethodOptions polygonOptions;
    parsePolygonFlags(o.section, o.chordError, polygonOptions);
    polygonOptions.zbufferPath = parseZBufferPath(o.zbufferPath);
    if (sizes.empty() || methodNames.empty() || rtPaths.empty()) {
        throw InputError("--sizes, --methods and --rt-path need at least one entry each");
    }

    // The scenes: files, or the sweep's generated ones (all built before the first frame).
    std::vector<SceneEntry> entries;
    if (!o.sweep.empty()) {
        if (!o.scenes.empty()) {
            throw InputError("--sweep generates its scenes: give no scene files with it");
        }
        const SweepRange range = parseSweepSpec(o.sweep);
        std::vector<SweepGenerator> generators;
        for (const std::string& name : splitList(o.sweepScenes)) {
            const auto g = parseSweepGenerator(name);
            if (!g) {
                throw InputError("--sweep-scenes: unknown scene kind '" + name +
                                 "' (expected spheres, triangles or polyhedra)");
            }
            generators.push_back(*g);
        }
        if (generators.empty()) {
            throw InputError("--sweep-scenes needs at least one of spheres, triangles, polyhedra");
        }
        for (SweepGenerator g : generators) {
            for (long long n : sweepCounts(range, o.sweepSteps)) {
                entries.push_back(
                    {std::string("sweep:") + sweepGeneratorName(g) + ":" + std::to_string(n),
                     std::make_shared<Scene>(
                         generateSweepScene(g, n, sizes.front().first, sizes.front().second)),
                     sweepGeneratorName(g), n});
            }
        }
    } else {
        for (const std::string& path : scenePaths) {
            entries.push_back({path.empty() ? "scenes/whitted.json" : path,
                               std::make_shared<Scene>(loadSceneArgument(path)), "", 0});
        }
    }
    // POV-Ray renders one still image: the comparison is with the scene's own camera.
    const bool still = o.still || o.vsPovray;
    std::string povray;
    if (o.vsPovray) {
        povray = findPovRay();
        if (povray.empty()) {
            throw std::runtime_error("--vs-povray: povray is not on PATH (apt install povray)");
        }
    }

    // Build every renderer before the first timed frame.
    std::vector<Config> configs;
    for (const SceneEntry& entry : entries) {
        for (const std::string& name : methodNames) {
            const MethodInfo* method = findMethod(name);
            if (!method) {
                throw InputError("--methods: unknown method '" + name + "' (see --method list)");
            }
            // The ray tracer runs once per --rt-path; its Embree variant has one path, Embree.
            const bool tracer = name == "raytrace";
            const std::vector<std::string> paths = tracer ? rtPaths
                                                   : name == "raytrace-embree"
                                                       ? std::vector<std::string>{"embree"}
                                                       : std::vector<std::string>{"-"};
            for (const std::string& rtPath : paths) {
                for (const auto& [w, h] : sizes) {
                    Config c;
                    c.entry = &entry;
                    c.scenePath = entry.label;
                    c.scene = entry.scene;
                    c.method = method;
                    c.rtPath = rtPath;
                    c.width = w;
                    c.height = h;
                    MethodOptions methodOptions = polygonOptions;
                    methodOptions.rtPath = tracer ? rtPath : "fast";
                    c.renderer = method->create(methodOptions);
                    c.player = std::make_unique<AnimationPlayer>(
                        entry.scene, chooseAnimationMode(*entry.scene, still));
                    c.image = std::make_unique<Framebuffer>(w, h);
                    c.settings.threads = threads;
                    c.settings.tileSize = o.tile;
                    c.settings.maxDepth = o.maxDepth;
                    // Frame 0's scene, untimed: the per-scene set-up of a still scene or one
                    // where only the camera moves is not part of any frame.
                    c.player->prepare(0, *c.renderer, c.settings);
                    configs.push_back(std::move(c));
                }
            }
        }
    }

    // Once the input is known to be good (bad input gets its one line and nothing else).
    if (std::string(SIGHTLINE_BUILD_TYPE) != "Release") {
        std::fprintf(stderr,
                     "WARNING: this is a %s build; its timings say nothing about "
                     "Release performance\n",
                     SIGHTLINE_BUILD_TYPE);
    }

    const int total = o.warmup + o.frames;
    for (int frame = 0; frame < total; ++frame) {
        for (Config& c : configs) {
            FrameStats stats;
            // The frame's time includes everything that changes per frame: the scene update
            // and, when objects move, the renderer's rebuild (BVH, tessellation).
            const auto start = std::chrono::steady_clock::now();
            const Camera camera(c.player->prepare(frame, *c.renderer, c.settings), c.width,
                                c.height);
            c.renderer->renderFrame(camera, *c.image, stats);
            const double ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
            if (frame >= o.warmup) {
                c.frameMs.push_back(ms);
                c.rays += stats.totalRays();
                c.rayMs += ms;
            }
        }
        std::fprintf(stderr, "\rbench: frame %d/%d (%s)   ", frame + 1, total,
                     frame < o.warmup ? "warm-up" : "timed");
    }
    std::fprintf(stderr, "\n");

    // POV-Ray after sightline's frames, once per scene and size (not interleaved: it is a
    // separate process with its own start-up, and only its trace time is taken).
    nlohmann::json povrayInfo;
    if (o.vsPovray) {
        std::map<std::pair<const SceneEntry*, std::string>, double> done;
        std::string command;
        for (Config& c : configs) {
            const std::string size = std::to_string(c.width) + "x" + std::to_string(c.height);
            const auto key = std::make_pair(c.entry, size);
            if (!done.count(key)) {
                std::fprintf(stderr, "bench: POV-Ray on %s at %s\n", c.scenePath.c_str(),
                             size.c_str());
                const int depth = o.maxDepth >= 0 ? o.maxDepth : c.scene->maxDepth;
                const PovRayRun run =
                    runPovRay(povray, *c.scene, c.width, c.height, depth, threads, o.povrayRuns);
                done[key] = run.medianMs;
                command = run.command;
            }
            c.povrayMs = done[key];
        }
        povrayInfo = {{"executable", povray},
                      {"version", povRayVersion(povray)},
                      {"runs", o.povrayRuns},
                      {"command", command},
                      {"timing", "POV-Ray's Trace Time (median of runs)"}};
    }

    nlohmann::json results = nlohmann::json::array();
    std::ofstream* csv = nullptr;
    std::unique_ptr<AtomicFile> csvFile;
    std::ofstream csvStream;
    if (!o.csv.empty()) {
        csvFile = std::make_unique<AtomicFile>(o.csv);
        csvStream.open(csvFile->tempPath());
        csvStream << "scene,method,rt_path,size,threads,frame,ms\n";
        csv = &csvStream;
    }
    std::printf("%-28s %-10s %-5s %-10s %9s %9s %9s %9s %8s %7s %7s %5s %5s %9s\n", "scene",
                "method", "path", "size", "median", "p95", "p99", "max", "fps", ">33ms", ">40ms",
                "30Hz", "25Hz", "Mrays/s");
    for (const Config& c : configs) {
        const FrameSummary s = summarize(c.frameMs);
        const std::string size = std::to_string(c.width) + "x" + std::to_string(c.height);
        const double raysPerS = c.rayMs > 0 ? double(c.rays) / (c.rayMs * 1e-3) : 0;
        std::printf("%-28s %-10s %-5s %-10s %9.2f %9.2f %9.2f %9.2f %8.1f %6.0f%% %6.0f%% %5s "
                    "%5s %9.2f\n",
                    c.scenePath.c_str(), c.method->name, c.rtPath.c_str(), size.c_str(), s.medianMs,
                    s.p95Ms, s.p99Ms, s.maxMs, s.fps, 100 * s.overBudget30, 100 * s.overBudget25,
                    s.meets30 ? "yes" : "no", s.meets25 ? "yes" : "no", raysPerS * 1e-6);
        nlohmann::json r = {{"scene", c.scenePath},
                            {"method", c.method->name},
                            {"size", size},
                            {"threads", threads},
                            {"frames", s.frames},
                            {"frame_ms", c.frameMs},
                            {"median_ms", s.medianMs},
                            {"p95_ms", s.p95Ms},
                            {"p99_ms", s.p99Ms},
                            {"max_ms", s.maxMs},
                            {"fps", s.fps},
                            {"over_budget_30hz", s.overBudget30},
                            {"over_budget_25hz", s.overBudget25},
                            {"meets_30hz", s.meets30},
                            {"meets_25hz", s.meets25},
                            {"animation", animationModeName(c.player->mode())},
                            {"rebuild_per_frame", c.player->rebuildsPerFrame()}};
        if (c.rtPath != "-") {
            r["rt_path"] = c.rtPath;
            r["max_depth"] = o.maxDepth >= 0 ? o.maxDepth : c.scene->maxDepth;
        }
        if (c.rays > 0) {
            r["rays_per_s"] = raysPerS;
            r["rays_per_frame"] = double(c.rays) / double(s.frames);
        }
        if (!c.entry->generator.empty()) {
            r["sweep"] = {{"generator", c.entry->generator}, {"objects", c.entry->objects}};
        }
        if (c.povrayMs >= 0) {
            r["povray_trace_ms"] = c.povrayMs;
            r["povray_ratio"] = s.medianMs > 0 ? c.povrayMs / s.medianMs : 0.0;
        }
        results.push_back(r);
        if (csv) {
            for (std::size_t f = 0; f < c.frameMs.size(); ++f) {
                *csv << c.scenePath << ',' << c.method->name << ',' << c.rtPath << ',' << size
                     << ',' << threads << ',' << f << ',' << c.frameMs[f] << '\n';
            }
        }
    }
    if (o.vsPovray) {
        std::printf("\nPOV-Ray 3.7 (%s, +WT%d, -A; its Trace Time, median of %d) against the "
                    "median frame; ratio > 1: sightline is faster\n",
                    povrayInfo["version"].get<std::string>().c_str(), threads, o.povrayRuns);
        std::printf("%-28s %-10s %-5s %-10s %11s %11s %7s\n", "scene", "method", "path", "size",
                    "povray_ms", "median_ms", "ratio");
        for (std::size_t i = 0; i < configs.size(); ++i) {
            const Config& c = configs[i];
            const auto& r = results[i];
            std::printf("%-28s %-10s %-5s %-10s %11.2f %11.2f %7.2f\n", c.scenePath.c_str(),
                        c.method->name, c.rtPath.c_str(), r["size"].get<std::string>().c_str(),
                        c.povrayMs, r["median_ms"].get<double>(), r["povray_ratio"].get<double>());
        }
    }
    const nlohmann::json sweeps = o.sweep.empty() ? nlohmann::json() : summarizeSweeps(configs);
    if (csvFile) {
        csvStream.close();
        csvFile->commit();
    }
    if (!o.json.empty()) {
        AtomicFile file(o.json);
        {
            std::ofstream out(file.tempPath());
            nlohmann::json doc{{"machine", machineInfo(threads)}, {"results", results}};
            if (!sweeps.is_null()) {
                doc["sweeps"] = sweeps;
            }
            if (!povrayInfo.is_null()) {
                doc["povray"] = povrayInfo;
            }
            out << doc.dump(2) << '\n';
        }
        file.commit();
    }
    return 0;
}

} // namespace

void addBenchCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<BenchOptions>();
    CLI::App* cmd = app.add_subcommand("bench", "time frames of scenes x methods x sizes");
    cmd->add_option("scenes", o->scenes, "scene files (default: the built-in whitted scene)");
    cmd->add_option("--methods", o->methods, "comma-separated methods (default raytrace)");
    cmd->add_option("--rt-path", o->rtPaths, "ray tracer paths to run: fast, seed or fast,seed");
    cmd->add_option("--sizes", o->sizes, "comma-separated WxH (default 640x480)");
    cmd->add_option("--frames", o->frames, "timed frames per configuration")
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--warmup", o->warmup, "untimed frames first")->check(CLI::Range(0, 1000));
    cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")
        ->check(CLI::Range(0, 1024));
    cmd->add_option("--tile", o->tile, "tile edge in pixels")->check(CLI::Range(1, 4096));
    cmd->add_option("--max-depth", o->maxDepth, "bounces, overriding every scene's max_depth")
        ->check(CLI::Range(0, 64));
    cmd->add_flag("--static", o->still,
                  "render the scene's own camera every frame (default: the scene's animation, or "
                  "a camera orbit of 45 deg/s at 30 fps for a scene without one)");
    cmd->add_option("--sweep", o->sweep,
                    "complexity sweep objects=LO..HI on generated scenes: per method the largest "
                    "N within 30 Hz and the exponent k of t ~ N^k");
    cmd->add_option("--sweep-scenes", o->sweepScenes,
                    "generated scenes of the sweep: spheres,triangles,polyhedra (default all)");
    cmd->add_option("--sweep-steps", o->sweepSteps, "sweep counts per decade of N (default 3)")
        ->check(CLI::Range(1, 20));
    cmd->add_flag("--vs-povray", o->vsPovray,
                  "also render each scene and size with POV-Ray 3.7 (same size, depth, threads, "
                  "no antialiasing) and record the ratio of its trace time to the median frame; "
                  "implies --static");
    cmd->add_option("--povray-runs", o->povrayRuns, "POV-Ray renders per scene and size (median)")
        ->check(CLI::Range(1, 100));
    cmd->add_option("--section", o->section,
                    "zbuffer: keep only what lies on or behind the plane a*x+b*y+c*z+d = 0");
    cmd->add_option("--chord-error", o->chordError,
                    "polygon methods: absolute world-space tessellation error");
    cmd->add_option("--zbuffer-path", o->zbufferPath,
                    "zbuffer's implementation: fast (default) or notes (#32 as written)");
    cmd->add_option("--json", o->json, "write the results as JSON");
    cmd->add_option("--csv", o->csv, "write one row per frame as CSV");
    cmd->callback([o, &run] { run = [o] { return runBench(*o); }; });
}

} // namespace sightline

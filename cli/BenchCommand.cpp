// `sightline bench`: per-frame wall times of scene × method × size, against 25–30 Hz budgets
// (INTERFACES.md "Benchmark output"). Configurations are interleaved frame by frame, so a slow
// drift of the machine (thermal, other load) spreads over all of them alike.
#include "bench/FrameStatistics.h"
#include "cli/Commands.h"
#include "cli/Methods.h"
#include "cli/SceneInput.h"
#include "core/AtomicFile.h"
#include "core/SceneError.h"
#include "core/SceneLoader.h"

#include <nlohmann/json.hpp>
#include <tbb/version.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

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
};

struct Config {
    std::string scenePath;
    std::shared_ptr<Scene> scene;
    const MethodInfo* method;
    std::string rtPath;
    int width, height;
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<Framebuffer> image;
    std::vector<double> frameMs;
    std::uint64_t rays = 0;
    double rayMs = 0;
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
            {"libraries", {{"tbb", TBB_VERSION_STRING}}}};
}

int runBench(const BenchOptions& o) {
    if (std::string(SIGHTLINE_BUILD_TYPE) != "Release") {
        std::fprintf(stderr,
                     "WARNING: this is a %s build; its timings say nothing about "
                     "Release performance\n",
                     SIGHTLINE_BUILD_TYPE);
    }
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
    if (sizes.empty() || methodNames.empty() || rtPaths.empty()) {
        throw InputError("--sizes, --methods and --rt-path need at least one entry each");
    }

    // Load everything and build every renderer before the first timed frame.
    std::vector<Config> configs;
    for (const std::string& path : scenePaths) {
        auto scene = std::make_shared<Scene>(loadSceneArgument(path));
        for (const std::string& name : methodNames) {
            const MethodInfo* method = findMethod(name);
            if (!method) {
                throw InputError("--methods: unknown method '" + name + "' (see --method list)");
            }
            const bool tracer = name.rfind("raytrace", 0) == 0;
            for (const std::string& rtPath : tracer ? rtPaths : std::vector<std::string>{"-"}) {
                for (const auto& [w, h] : sizes) {
                    Config c{path.empty() ? "scenes/whitted.json" : path,
                             scene,
                             method,
                             rtPath,
                             w,
                             h,
                             method->create(),
                             std::make_unique<Framebuffer>(w, h),
                             {},
                             0,
                             0};
                    RenderSettings settings;
                    settings.threads = threads;
                    settings.tileSize = o.tile;
                    settings.rtPath = tracer ? rtPath : "fast";
                    settings.maxDepth = o.maxDepth;
                    c.renderer->setScene(*scene, settings);
                    configs.push_back(std::move(c));
                }
            }
        }
    }

    const int total = o.warmup + o.frames;
    for (int frame = 0; frame < total; ++frame) {
        for (Config& c : configs) {
            const Camera camera(c.scene->camera, c.width, c.height);
            FrameStats stats;
            const auto start = std::chrono::steady_clock::now();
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
                            {"meets_25hz", s.meets25}};
        if (c.rtPath != "-") {
            r["rt_path"] = c.rtPath;
            r["max_depth"] = o.maxDepth >= 0 ? o.maxDepth : c.scene->maxDepth;
        }
        if (c.rays > 0) {
            r["rays_per_s"] = raysPerS;
            r["rays_per_frame"] = double(c.rays) / double(s.frames);
        }
        results.push_back(r);
        if (csv) {
            for (std::size_t f = 0; f < c.frameMs.size(); ++f) {
                *csv << c.scenePath << ',' << c.method->name << ',' << c.rtPath << ',' << size
                     << ',' << threads << ',' << f << ',' << c.frameMs[f] << '\n';
            }
        }
    }
    if (csvFile) {
        csvStream.close();
        csvFile->commit();
    }
    if (!o.json.empty()) {
        AtomicFile file(o.json);
        {
            std::ofstream out(file.tempPath());
            out << nlohmann::json{{"machine", machineInfo(threads)}, {"results", results}}.dump(2)
                << '\n';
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
    cmd->add_option("--json", o->json, "write the results as JSON");
    cmd->add_option("--csv", o->csv, "write one row per frame as CSV");
    cmd->callback([o, &run] { run = [o] { return runBench(*o); }; });
}

} // namespace sightline

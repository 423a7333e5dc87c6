#include "bench/BenchReport.h"

#include "bench/FrameStatistics.h"
#include "core/image/AtomicFile.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <thread>
#include <tuple>

namespace sightline {

namespace {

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

std::uint64_t totalRays(const BenchRecord& r) {
    std::uint64_t rays = 0;
    for (const FrameStats& s : r.frameStats) {
        rays += s.totalRays();
    }
    return rays;
}

double totalMs(const BenchRecord& r) {
    double ms = 0;
    for (double t : r.frameMs) {
        ms += t;
    }
    return ms;
}

// name → value; a whole number of a count is written as an integer (768, not 768.0).
nlohmann::json namedValues(const std::vector<std::pair<std::string, double>>& values, bool counts) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [name, value] : values) {
        if (counts && value == std::floor(value) && value >= 0 && value < 0x1p63) {
            out[name] = std::uint64_t(value);
        } else {
            out[name] = value;
        }
    }
    return out;
}

} // namespace

nlohmann::json machineInfo(const BenchConfig& config, int threads) {
    nlohmann::json libraries = nlohmann::json::object();
    for (const auto& [name, version] : config.libraries) {
        libraries[name] = version;
    }
    return {{"cpu", cpuModel()},
            {"cores", std::thread::hardware_concurrency()},
            {"threads", threads},
            {"compiler", "g++ " __VERSION__},
            {"build_type", config.buildType},
            {"sightline", SIGHTLINE_VERSION},
            {"libraries", libraries}};
}

void writeFrameCsv(const std::string& path, const std::vector<BenchRecord>& records, int threads) {
    // Every stream state is checked before the rename: a full disk keeps the old file.
    writeFileAtomically(path, [&](std::ostream& csv) {
        csv << "scene,method,rt_path,size,threads,frame,ms\n";
        for (const BenchRecord& r : records) {
            const std::string size = r.size();
            for (std::size_t f = 0; f < r.frameMs.size(); ++f) {
                csv << r.scene << ',' << r.method << ',' << r.rtPath << ',' << size << ','
                    << threads << ',' << f << ',' << r.frameMs[f] << '\n';
            }
        }
    });
}

nlohmann::json reportResults(const std::vector<BenchRecord>& records, int threads,
                             const ReportPeers& peers) {
    nlohmann::json results = nlohmann::json::array();
    std::printf("%-28s %-10s %-5s %-10s %9s %9s %9s %9s %8s %7s %7s %5s %5s %9s\n", "scene",
                "method", "path", "size", "median", "p95", "p99", "max", "fps", ">33ms", ">40ms",
                "30Hz", "25Hz", "Mrays/s");
    for (const BenchRecord& c : records) {
        const FrameSummary s = summarize(c.frameMs);
        const MethodSummary m = summarizeMethod(c.frameStats);
        const std::string size = c.size();
        const std::uint64_t rays = totalRays(c);
        const double rayMs = totalMs(c);
        const double raysPerS = rayMs > 0 ? double(rays) / (rayMs * 1e-3) : 0;
        std::printf("%-28s %-10s %-5s %-10s %9.2f %9.2f %9.2f %9.2f %8.1f %6.0f%% %6.0f%% %5s "
                    "%5s %9.2f\n",
                    c.scene.c_str(), c.method.c_str(), c.rtPath.c_str(), size.c_str(), s.medianMs,
                    s.p95Ms, s.p99Ms, s.maxMs, s.fps, 100 * s.overBudget30, 100 * s.overBudget25,
                    s.meets30 ? "yes" : "no", s.meets25 ? "yes" : "no", raysPerS * 1e-6);
        nlohmann::json r = {{"scene", c.scene},
                            {"method", c.method},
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
                            {"animation", c.animation},
                            {"rebuild_per_frame", c.rebuildPerFrame},
                            {"stages_ms", namedValues(m.stageMs, false)},
                            {"counters", namedValues(m.counters, true)},
                            {"peak_bytes", m.peakBytes}};
        if (c.rtPath != "-") {
            r["rt_path"] = c.rtPath;
            r["max_depth"] = c.maxDepth;
        }
        if (rays > 0) {
            r["rays_per_s"] = raysPerS;
            r["rays_per_frame"] = double(rays) / double(s.frames);
        }
        if (!c.generator.empty()) {
            r["sweep"] = {{"generator", c.generator}, {"objects", c.objects}};
        }
        if (c.povrayMs >= 0) {
            r["povray_trace_ms"] = c.povrayMs;
            r["povray_ratio"] = s.medianMs > 0 ? c.povrayMs / s.medianMs : 0.0;
        }
        if (c.llvmpipeMs >= 0) {
            r["llvmpipe_median_ms"] = c.llvmpipeMs;
            r["llvmpipe_frame_ms"] = c.llvmpipeFrameMs;
            r["llvmpipe_median_cpu_ms"] = c.llvmpipeCpuMs;
            r["llvmpipe_triangles"] = c.llvmpipeTriangles;
            // The convention of povray_ratio: > 1 when sightline is faster.
            r["vs_llvmpipe"] = s.medianMs > 0 ? c.llvmpipeMs / s.medianMs : 0.0;
        }
        results.push_back(r);
    }
    if (peers.povray) {
        std::printf("\nPOV-Ray 3.7 (%s, +WT%d, -A; its Trace Time, median of %d) against the "
                    "median frame; ratio > 1: sightline is faster\n",
                    peers.povrayVersion.c_str(), threads, peers.povrayRuns);
        std::printf("%-28s %-10s %-5s %-10s %11s %11s %7s\n", "scene", "method", "path", "size",
                    "povray_ms", "median_ms", "ratio");
        for (std::size_t i = 0; i < records.size(); ++i) {
            const BenchRecord& c = records[i];
            const auto& r = results[i];
            std::printf("%-28s %-10s %-5s %-10s %11.2f %11.2f %7.2f\n", c.scene.c_str(),
                        c.method.c_str(), c.rtPath.c_str(), c.size().c_str(), c.povrayMs,
                        r["median_ms"].get<double>(), r["povray_ratio"].get<double>());
        }
    }
    if (peers.llvmpipe) {
        std::printf("\n%s (LP_NUM_THREADS=%d; median frame, glClear + draws + glFinish) against "
                    "the median frame; ratio > 1: sightline is faster\n",
                    peers.llvmpipeRenderer.c_str(), threads);
        std::printf("%-28s %-10s %-5s %-10s %11s %9s %11s %11s %7s\n", "scene", "method", "path",
                    "size", "triangles", "lp_ms", "lp_cpu_ms", "median_ms", "ratio");
        for (std::size_t i = 0; i < records.size(); ++i) {
            const BenchRecord& c = records[i];
            const auto& r = results[i];
            std::printf("%-28s %-10s %-5s %-10s %11lld %9.2f %11.2f %11.2f %7.2f\n",
                        c.scene.c_str(), c.method.c_str(), c.rtPath.c_str(), c.size().c_str(),
                        c.llvmpipeTriangles, c.llvmpipeMs, c.llvmpipeCpuMs,
                        r["median_ms"].get<double>(), r["vs_llvmpipe"].get<double>());
        }
    }
    return results;
}

nlohmann::json reportSweeps(const std::vector<BenchRecord>& records) {
    struct Series {
        std::vector<long long> counts;
        std::vector<double> medians;
    };
    using Key = std::tuple<std::string, std::string, std::string, std::string>;
    std::map<Key, Series> series;
    std::vector<Key> order;
    for (const BenchRecord& c : records) {
        const Key key = std::make_tuple(c.generator, c.method, c.rtPath, c.size());
        if (!series.count(key)) {
            order.push_back(key);
        }
        series[key].counts.push_back(c.objects);
        series[key].medians.push_back(summarize(c.frameMs).medianMs);
    }
    nlohmann::json out = nlohmann::json::array();
    std::printf("\nsweep: median frame time against N objects; t = c*N^k fitted by least squares "
                "on log t against log N\n");
    std::printf("%-10s %-10s %-5s %-10s %7s %10s %6s %12s %12s %12s\n", "scene", "method", "path",
                "size", "k", "c_ms", "r2", "largest_30Hz", "largest_25Hz", "fit_N_30Hz");
    for (const Key& key : order) {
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

} // namespace sightline

// Micro-benchmarks of the fast Z-buffer's front end (#10): PolygonPipeline's "transform",
// "clip" and "project" stages with the bins as their sink (the records and tile ranges
// written, as the fast path's frames write them; no binning), on one thread, so that a change
// of a few percent in one stage shows against the machine's noise. Each stage's counter is
// its fastest run over the iterations (ms of wall time on the benchmark's own thread: the
// least disturbed run). Items are scene triangles.
#include "bench/Sweep.h"
#include "bench/micro/BunnyScene.h"
#include "core/scene/SceneLoader.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/TileBins.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

namespace sightline {
namespace {

constexpr int kWidth = 1280, kHeight = 720;

void timeFrontEnd(benchmark::State& state, const Scene& scene) {
    PolygonPipeline pipeline;
    pipeline.setScene(scene, {});
    pipeline.setThreads(1);
    pipeline.setStoreTriangles(false);
    TileBins bins;
    bins.configure(kWidth, kHeight, 64, 2);
    const Camera camera(scene.camera, kWidth, kHeight);
    const char* const names[] = {"transform", "clip", "project"};
    double fastest[3] = {std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::infinity()};
    std::uint64_t triangles = 0;
    for (auto _ : state) {
        FrameStats stats;
        pipeline.run(camera, stats, &bins);
        for (const FrameStats::Stage& s : stats.stages()) {
            for (int i = 0; i < 3; ++i) {
                if (std::strcmp(s.name, names[i]) == 0) {
                    fastest[i] = std::min(fastest[i], s.ms);
                }
            }
        }
        triangles = stats.count("polygons in");
        benchmark::DoNotOptimize(bins.records());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(triangles));
    for (int i = 0; i < 3; ++i) {
        state.counters[std::string(names[i]) + "_min_ms"] = fastest[i];
    }
}

void HsrFront_Soup(benchmark::State& state) {
    // The bench command's gen:triangles:1000000 (its camera).
    static const Scene scene =
        generateNamedScene({SweepGenerator::Triangles, 1000000}, kWidth, kHeight);
    timeFrontEnd(state, scene);
}
void HsrFront_Bunny(benchmark::State& state) {
    Scene scene;
    if (loadBunnyScene(state, scene)) {
        timeFrontEnd(state, scene);
    }
}
BENCHMARK(HsrFront_Soup)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(HsrFront_Bunny)->Unit(benchmark::kMillisecond)->MinTime(2.0);

} // namespace
} // namespace sightline

// Micro-benchmarks of every hidden-surface method's whole frame at 640 × 480 on two threads, on
// the sweep's generated scenes at the sizes of their 30 Hz targets (docs/performance.md): the
// polygon methods on 2000 random triangles, roberts on 100 convex bodies, floating-horizon on a
// 200 × 200 heightfield. Items are polygons, bodies or grid samples.
#include "bench/Sweep.h"
#include "bench/micro/FrameTimer.h"
#include "hsr/BspRenderer.h"
#include "hsr/FloatingHorizonRenderer.h"
#include "hsr/PriorityListRenderer.h"
#include "hsr/RobertsRenderer.h"
#include "hsr/ScanlineZBufferRenderer.h"
#include "hsr/SpanScanlineRenderer.h"
#include "hsr/WarnockRenderer.h"
#include "hsr/WeilerAthertonRenderer.h"

#include <benchmark/benchmark.h>

namespace sightline {
namespace {

constexpr int kWidth = 640, kHeight = 480;

void frames(benchmark::State& state, Renderer&& renderer, SweepGenerator kind, long long n,
            std::int64_t items) {
    const Scene scene = generateSweepScene(kind, n, kWidth, kHeight);
    timeFrames(state, renderer, kWidth, kHeight, scene, items);
}

// The image methods on the random triangle soup.
void HsrMethod_ScanlineZBuffer(benchmark::State& state) {
    frames(state, ScanlineZBufferRenderer(), SweepGenerator::Triangles, state.range(0),
           state.range(0));
}
void HsrMethod_SpanScanline(benchmark::State& state) {
    frames(state, SpanScanlineRenderer(), SweepGenerator::Triangles, state.range(0),
           state.range(0));
}
void HsrMethod_Warnock(benchmark::State& state) {
    frames(state, WarnockRenderer(), SweepGenerator::Triangles, state.range(0), state.range(0));
}
void HsrMethod_WeilerAtherton(benchmark::State& state) {
    frames(state, WeilerAthertonRenderer(), SweepGenerator::Triangles, state.range(0),
           state.range(0));
}
void HsrMethod_PriorityList(benchmark::State& state) {
    frames(state, PriorityListRenderer(), SweepGenerator::Triangles, state.range(0),
           state.range(0));
}
void HsrMethod_Bsp(benchmark::State& state) {
    frames(state, BspRenderer(), SweepGenerator::Triangles, state.range(0), state.range(0));
}
BENCHMARK(HsrMethod_ScanlineZBuffer)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(HsrMethod_SpanScanline)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(HsrMethod_Warnock)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(HsrMethod_WeilerAtherton)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(HsrMethod_PriorityList)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(HsrMethod_Bsp)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

// The line methods on the scenes they take.
void HsrMethod_Roberts(benchmark::State& state) {
    frames(state, RobertsRenderer(), SweepGenerator::Polyhedra, state.range(0), state.range(0));
}
void HsrMethod_FloatingHorizon(benchmark::State& state) {
    frames(state, FloatingHorizonRenderer(), SweepGenerator::Heightfield, state.range(0),
           state.range(0) * state.range(0));
}
BENCHMARK(HsrMethod_Roberts)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(HsrMethod_FloatingHorizon)->Arg(200)->Unit(benchmark::kMillisecond);

} // namespace
} // namespace sightline

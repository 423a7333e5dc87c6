// Micro-benchmarks of the Z-buffer's rasterisation (#32): the fast path's per-tile kernels
// (hsr/ZBufferFastKernel.h: scalar, this build's SIMD row kernel, the AVX2 row kernel, and the
// fast path's choice) on screen triangles from about 2 px across to about 100 px in a 1280 × 720
// buffer, and whole frames of the fast and the notes paths on the sweep's random triangle soup.
// Items are triangles.
#include "bench/Sweep.h"
#include "bench/micro/FrameTimer.h"
#include "core/scene/SceneLoader.h"
#include "hsr/ZBufferFast.h"
#include "hsr/ZBufferFastKernel.h"
#include "hsr/ZBufferRenderer.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace sightline {
namespace {

constexpr int kWidth = 1280, kHeight = 720;

// 4096 random screen triangles of about `size` pixels across, each with a depth plane that
// gives every one a different depth; the same set for every benchmark of a size.
struct TriangleSet {
    std::vector<ProjectedTriangle> projected;
    std::vector<SnappedTriangle> snapped;
};

TriangleSet makeTriangles(double size) {
    std::mt19937 rng(32);
    std::uniform_real_distribution<double> x(0, kWidth), y(0, kHeight), d(-0.5, 0.5), depth(1, 100);
    TriangleSet set;
    while (set.projected.size() < 4096) {
        ProjectedTriangle p{};
        const double cx = x(rng), cy = y(rng);
        for (int k = 0; k < 3; ++k) {
            p.raster[k] = Vec3d(cx + size * d(rng), cy + size * d(rng), 1);
        }
        p.invZ = {1e-6, -1e-6, 1.0 / depth(rng)};
        SnappedTriangle s;
        if (snapTriangle(p, kWidth, kHeight, s)) {
            set.projected.push_back(p);
            set.snapped.push_back(s);
        }
    }
    return set;
}

enum class Which { Scalar, Row, Avx2Row, Fast };

bool draw(Which which, const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
          const TileTarget& tile, KernelCounts& counts) {
    switch (which) {
#if defined(SIGHTLINE_ZFAST_SIMD)
    case Which::Row:
        return drawTriangleSimd(s, invZ, t, tile, counts);
#endif
#if defined(SIGHTLINE_ZFAST_AVX2)
    case Which::Avx2Row:
        return avx2::drawTriangleRow(s, invZ, t, tile, counts);
#endif
    case Which::Fast:
        return drawTriangleFast(s, invZ, t, tile, counts, true);
    default:
        return drawTriangleScalar(s, invZ, t, tile, counts);
    }
}

void drawSet(benchmark::State& state, double size, Which which) {
    const TriangleSet set = makeTriangles(size);
    std::vector<std::uint32_t> ids(std::size_t(kWidth) * kHeight);
    std::vector<float> depths(ids.size());
    const TileTarget whole{ids.data(), depths.data(), std::size_t(kWidth), 0, 0, kWidth, kHeight};
    KernelCounts counts;
    for (auto _ : state) {
        std::fill(depths.begin(), depths.end(), std::numeric_limits<float>::infinity());
        for (std::uint32_t t = 0; t < set.snapped.size(); ++t) {
            draw(which, set.snapped[t], set.projected[t].invZ, t, whole, counts);
        }
        benchmark::DoNotOptimize(ids.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(set.snapped.size()));
    state.counters["pixels/s"] =
        benchmark::Counter(double(counts.tested), benchmark::Counter::kIsRate);
}

void HsrKernel_SmallSimd(benchmark::State& state) {
    drawSet(state, 2.5, Which::Row);
}
void HsrKernel_SmallScalar(benchmark::State& state) {
    drawSet(state, 2.5, Which::Scalar);
}
void HsrKernel_LargeSimd(benchmark::State& state) {
    drawSet(state, 100, Which::Row);
}
void HsrKernel_LargeScalar(benchmark::State& state) {
    drawSet(state, 100, Which::Scalar);
}
BENCHMARK(HsrKernel_SmallSimd);
BENCHMARK(HsrKernel_SmallScalar);
BENCHMARK(HsrKernel_LargeSimd);
BENCHMARK(HsrKernel_LargeScalar);

// Every kernel by triangle size (tenths of a pixel across; the bunny's triangles at 1280 × 720
// are about 5 px, boxes of about 14 pixels): kernel 0 scalar, 1 this build's row kernel, 2 the
// AVX2 row kernel, 3 the fast path's choice.
void HsrKernel_BySize(benchmark::State& state) {
    const auto which = Which(state.range(1));
#if !defined(SIGHTLINE_ZFAST_AVX2)
    if (which == Which::Avx2Row) {
        state.SkipWithError("no AVX2 kernel in this build");
        return;
    }
#endif
    if (!zfastSimdAvailable() && which == Which::Row) {
        state.SkipWithError("no SIMD kernel in this build");
        return;
    }
    drawSet(state, double(state.range(0)) / 10, which);
}
BENCHMARK(HsrKernel_BySize)
    ->ArgsProduct({{15, 25, 40, 50, 70, 100, 150, 250}, {0, 1, 2, 3}})
    ->ArgNames({"size10", "kernel"});

Scene soup(std::int64_t n) {
    return generateSweepScene(SweepGenerator::Triangles, n, kWidth, kHeight);
}

void HsrFrame_SoupFast(benchmark::State& state) {
    ZBufferFastRenderer renderer;
    timeFrames(state, renderer, kWidth, kHeight, soup(state.range(0)), state.range(0));
}
void HsrFrame_SoupNotes(benchmark::State& state) {
    ZBufferRenderer renderer;
    timeFrames(state, renderer, kWidth, kHeight, soup(state.range(0)), state.range(0));
}
BENCHMARK(HsrFrame_SoupFast)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(HsrFrame_SoupNotes)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// The bunny scene (needs glmark2-data), its own camera; items are scene triangles.
template <typename R>
void bunnyFrame(benchmark::State& state, R& renderer) {
    Scene scene;
    try {
        scene = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    timeFrames(state, renderer, kWidth, kHeight, scene, 69666);
}
void HsrFrame_BunnyFast(benchmark::State& state) {
    ZBufferFastRenderer renderer;
    bunnyFrame(state, renderer);
}
void HsrFrame_BunnyNotes(benchmark::State& state) {
    ZBufferRenderer renderer;
    bunnyFrame(state, renderer);
}
BENCHMARK(HsrFrame_BunnyFast)->Unit(benchmark::kMillisecond);
BENCHMARK(HsrFrame_BunnyNotes)->Unit(benchmark::kMillisecond);

} // namespace
} // namespace sightline

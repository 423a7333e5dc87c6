// Micro-benchmarks of the Z-buffer's rasterisation (#32): the fast path's per-tile kernels
// (hsr/ZBufferFastKernel.h: scalar, this build's SIMD row kernel, the AVX2 row kernel, and the
// fast path's choice) on screen triangles from about 2 px across to about 100 px in a 1280 × 720
// buffer (HsrKernel_*: a whole-frame buffer refilled per pass, so cache misses weigh heavily
// there), the same kernels on the bin records of real frames drawn tile by tile into one 64 × 64
// tile buffer as the fused tiles draw them (HsrTile_*: items are bin entries), and whole frames
// of the fast and the notes paths on the sweep's random triangle soup. Items are triangles.
#include "bench/Sweep.h"
#include "bench/micro/BunnyScene.h"
#include "bench/micro/FrameTimer.h"
#include "core/scene/SceneLoader.h"
#include "hsr/TileBins.h"
#include "hsr/ZBufferFast.h"
#include "hsr/ZBufferFastKernel.h"
#include "hsr/ZBufferRenderer.h"

#include <tbb/task_arena.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace sightline {
namespace {

constexpr int kWidth = 1280, kHeight = 720;
// The fast path's bin tile (ZBufferFastOptions::binTileSize) for the HsrTile_* benchmarks.
constexpr int kTileSize = 128;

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
    std::vector<std::uint64_t> keys(std::size_t(kWidth) * kHeight);
    const TileTarget whole{keys.data(), std::size_t(kWidth), 0, 0, kWidth, kHeight};
    KernelCounts counts;
    for (auto _ : state) {
        std::fill(keys.begin(), keys.end(), kEmptyKey);
        for (std::uint32_t t = 0; t < set.snapped.size(); ++t) {
            draw(which, set.snapped[t], set.projected[t].invZ, t, whole, counts);
        }
        benchmark::DoNotOptimize(keys.data());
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

// The bin records of one real frame (the bunny at its own camera, or the sweep's soup), as
// the fast path's "project" and "binning" stages make them: every tile's records in drawing
// order, copied out once at set-up.
struct FrameBins {
    int width = kWidth, height = kHeight;
    std::vector<TileTarget> tiles;            // each tile's pixels (no buffer yet)
    std::vector<std::vector<BinRecord>> bins; // each tile's records
    std::uint64_t entries = 0;
    std::string error;
};

FrameBins binFrame(const Scene& scene) {
    FrameBins frame;
    PolygonPipeline pipeline;
    pipeline.setScene(scene, {});
    pipeline.setThreads(2);
    pipeline.setStoreTriangles(false);
    TileBins bins;
    tbb::task_arena arena(2);
    const Camera camera(scene.camera, kWidth, kHeight);
    bins.configure(kWidth, kHeight, kTileSize, 4);
    FrameStats stats;
    pipeline.run(camera, stats, &bins);
    bins.bin(arena);
    for (int tile = 0; tile < bins.tileCount(); ++tile) {
        TileTarget t{nullptr, 0, 0, 0, 0, 0};
        t.x0 = (tile % bins.tilesX()) * bins.tileSize();
        t.y0 = (tile / bins.tilesX()) * bins.tileSize();
        t.x1 = std::min(kWidth, t.x0 + bins.tileSize());
        t.y1 = std::min(kHeight, t.y0 + bins.tileSize());
        t.stride = std::size_t(t.x1 - t.x0);
        t.originX = t.x0;
        t.originY = t.y0;
        const std::span<const BinRecord> records = bins.binned(tile);
        frame.tiles.push_back(t);
        frame.bins.emplace_back(records.begin(), records.end());
        frame.entries += records.size();
    }
    return frame;
}

const FrameBins& bunnyBins() {
    static const FrameBins frame = [] {
        try {
            return binFrame(loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json"));
        } catch (const std::exception& e) {
            FrameBins failed;
            failed.error = e.what();
            return failed;
        }
    }();
    return frame;
}

const FrameBins& soupBins() {
    // The bench command's gen:triangles:1000000 (its camera, not generateSweepScene's).
    static const FrameBins frame =
        binFrame(generateNamedScene({SweepGenerator::Triangles, 1000000}, kWidth, kHeight));
    return frame;
}

// Kernel 0 scalar, 1 this build's row kernel, 2 the AVX2 row kernel, 3 the fast path's choice,
// 4 the choice before the stamp kernels (scalar for boxes of at most 12 pixels, else the row
// kernel), 5 the AVX-512 stamp kernel, 6 this build's row kernel on the entries whose clipped
// box is wider than 16 or taller than 64 pixels (the others skipped: what the stamp kernel
// handed to it before session 13's strips), 7 the stamp kernel with those boxes by the row
// kernel (as before the strips; against 5 in one binary), 8 the fast path's drawing with
// AVX-512 (drawStampChunk: chunks of the bin grouped by stamp class; its "written" differs).
bool drawTileEntry(int kernel, const SnappedTriangle& s, const InverseDepthPlane& invZ,
                   std::uint32_t t, const TileTarget& tile, KernelCounts& counts) {
    switch (kernel) {
    case 1:
        return draw(Which::Row, s, invZ, t, tile, counts);
    case 2:
        return draw(Which::Avx2Row, s, invZ, t, tile, counts);
    case 3:
        return drawTriangleFast(s, invZ, t, tile, counts, true);
#if defined(SIGHTLINE_ZFAST_STAMP)
    case 5:
        return drawTriangleStamp(s, invZ, t, tile, counts);
    case 6:
        if (std::min(s.x1, tile.x1) - std::max(s.x0, tile.x0) > 16 ||
            std::min(s.y1, tile.y1) - std::max(s.y0, tile.y0) > 64) {
            return drawTriangleSimd(s, invZ, t, tile, counts);
        }
        return false;
    case 7:
        if (std::min(s.x1, tile.x1) - std::max(s.x0, tile.x0) > 16) {
            return drawTriangleSimd(s, invZ, t, tile, counts);
        }
        return drawTriangleStamp(s, invZ, t, tile, counts);
#endif
#if defined(SIGHTLINE_ZFAST_SIMD)
    case 4:
        if ((s.x1 - s.x0) * (s.y1 - s.y0) > 12) {
            return drawTriangleSimd(s, invZ, t, tile, counts);
        }
        return drawTriangleScalar(s, invZ, t, tile, counts);
#endif
    default:
        return drawTriangleScalar(s, invZ, t, tile, counts);
    }
}

// Every tile of the frame drawn as the fused tiles draw it (hsr/ZBufferFast.cpp,
// rasteriseAndShade: the tile's own key buffer, cleared, its bin drawn with the bin positions
// as ids, then the keys split into ids and depths and cleared), into one 64 × 64 buffer that stays
// in cache. Items are bin entries.
void drawTiles(benchmark::State& state, const FrameBins& frame) {
    if (!frame.error.empty()) {
        state.SkipWithError(frame.error.c_str());
        return;
    }
    const int kernel = int(state.range(0));
#if !defined(SIGHTLINE_ZFAST_AVX2)
    if (kernel == 2) {
        state.SkipWithError("no AVX2 kernel in this build");
        return;
    }
#endif
#if !defined(SIGHTLINE_ZFAST_STAMP)
    if (kernel >= 5) {
        state.SkipWithError("no stamp kernel in this build");
        return;
    }
#endif
    if (!zfastSimdAvailable() && (kernel == 1 || kernel == 4)) {
        state.SkipWithError("no SIMD kernel in this build");
        return;
    }
    std::vector<std::uint64_t> keys(std::size_t(kTileSize) * kTileSize, kEmptyKey);
    std::vector<std::uint32_t> ids(keys.size());
    std::vector<float> depths(keys.size());
    KernelCounts counts;
    std::uint64_t covered = 0;
    for (auto _ : state) {
        for (std::size_t tile = 0; tile < frame.tiles.size(); ++tile) {
            TileTarget target = frame.tiles[tile];
            target.key = keys.data();
            const std::size_t pixels = target.stride * std::size_t(target.y1 - target.y0);
            const std::vector<BinRecord>& bin = frame.bins[tile];
#if defined(SIGHTLINE_ZFAST_STAMP)
            if (kernel == 8) {
                std::uint8_t hit[kStampChunk];
                for (std::size_t base = 0; base < bin.size(); base += kStampChunk) {
                    const int n = int(std::min<std::size_t>(kStampChunk, bin.size() - base));
                    drawStampChunk(bin.data() + base, n, int(bin.size() - base) - n,
                                   std::uint32_t(base), nullptr, target, counts, hit);
                    for (int k = 0; k < n; ++k) {
                        covered += hit[k] != 0;
                    }
                }
            } else
#endif
            {
                for (std::uint32_t k = 0; k < bin.size(); ++k) {
                    covered +=
                        drawTileEntry(kernel, bin[k].snapped, bin[k].invZ, k, target, counts);
                }
            }
            // The split the fused tiles make for their shading (which clears the keys).
            splitAndClearKeys(keys.data(), pixels, ids.data(), depths.data());
            benchmark::DoNotOptimize(ids.data());
        }
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(frame.entries));
    const double passes = double(state.iterations());
    state.counters["tested/entry"] = double(counts.tested) / passes / double(frame.entries);
    state.counters["written/entry"] = double(counts.written) / passes / double(frame.entries);
    state.counters["covered/entry"] = double(covered) / passes / double(frame.entries);
}

void HsrTile_Bunny(benchmark::State& state) {
    drawTiles(state, bunnyBins());
}
void HsrTile_Soup(benchmark::State& state) {
    drawTiles(state, soupBins());
}
BENCHMARK(HsrTile_Bunny)->DenseRange(0, 8)->ArgName("kernel");
BENCHMARK(HsrTile_Soup)->DenseRange(0, 8)->ArgName("kernel")->Unit(benchmark::kMillisecond);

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
    if (loadBunnyScene(state, scene)) {
        timeFrames(state, renderer, kWidth, kHeight, scene, 69666);
    }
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

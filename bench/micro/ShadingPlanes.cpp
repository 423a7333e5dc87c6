// The floor under the shared shading pass (hsr/ShadingPass.h) at 1280 × 720: what it costs
// only to read the visibility buffer (triangle id and depth, 8 bytes a pixel) and write the
// Framebuffer's four planes (RGBA float, Z, N, objectId: 36 bytes a pixel), with no shading
// arithmetic, on the pass's own tile scheduler (64-pixel tiles). Arg: threads. Items are
// pixels; bytes are those read and written.
//
//     build/bench/sightline-micro --benchmark_filter=ShadingPlanes
#include "core/image/Framebuffer.h"
#include "core/render/TileScheduler.h"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace sightline {
namespace {

constexpr int kWidth = 1280, kHeight = 720;

void ShadingPlanes(benchmark::State& state) {
    const std::size_t pixels = std::size_t(kWidth) * kHeight;
    // Every pixel covered (ids 0, 1, 2, ...), depths all different: nothing is skipped.
    std::vector<std::uint32_t> ids(pixels);
    std::vector<float> depths(pixels);
    for (std::size_t i = 0; i < pixels; ++i) {
        ids[i] = std::uint32_t(i / 7);
        depths[i] = 1.0f + float(i % 1000) * 1e-3f;
    }
    Framebuffer target(kWidth, kHeight);
    TileScheduler tiles(int(state.range(0)), 64);
    const auto body = [&](const Tile& tile) {
        for (int y = tile.y0; y < tile.y1; ++y) {
            const std::size_t row = target.index(0, y);
            Vec4f* rgba = target.rgbaPlane().data() + row;
            float* z = target.depthPlane().data() + row;
            Vec3f* n = target.normalPlane().data() + row;
            std::uint32_t* id = target.objectIdPlane().data() + row;
            for (int x = tile.x0; x < tile.x1; ++x) {
                const float d = depths[row + std::size_t(x)];
                rgba[x] = Vec4f(d, d, d, 1.0f);
                z[x] = d;
                n[x] = Vec3f(0, 0, d);
                id[x] = ids[row + std::size_t(x)] + 1;
            }
        }
    };
    for (auto _ : state) {
        tiles.run(kWidth, kHeight, std::cref(body));
        benchmark::DoNotOptimize(target.depthPlane().data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(pixels));
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(pixels) * (8 + 36));
}
BENCHMARK(ShadingPlanes)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

} // namespace
} // namespace sightline

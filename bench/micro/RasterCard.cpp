// The raster test card (raster/TestCard.h): one whole card per iteration, all standard panels
// drawn, magnified and labelled. Counters: cards/s (items/s), panels/s and card pixels/s.
//
//     build/bench/sightline-micro --benchmark_filter=RasterTestCard --benchmark_min_time=0.05
#include "raster/TestCard.h"

#include <benchmark/benchmark.h>

using namespace sightline;

namespace {

void RasterTestCard(benchmark::State& state) {
    const std::vector<CardPanel> panels = standardCardPanels();
    std::size_t pixels = 0;
    for (auto _ : state) {
        const TestCard card = renderTestCard(panels);
        pixels = card.image.values().size();
        benchmark::DoNotOptimize(card.image.values().data());
    }
    const double iterations = double(state.iterations());
    state.SetItemsProcessed(state.iterations());
    state.counters["panels/s"] =
        benchmark::Counter(iterations * double(panels.size()), benchmark::Counter::kIsRate);
    state.counters["pixels/s"] =
        benchmark::Counter(iterations * double(pixels), benchmark::Counter::kIsRate);
}
BENCHMARK(RasterTestCard)->Unit(benchmark::kMillisecond);

} // namespace

// Whole frames of any method (pipeline, visibility, shading) on two threads, each stage's mean
// milliseconds reported as a counter, so the breakdown shows what dominates. The first frame
// sizes every per-frame array and is not timed.
#pragma once

#include "core/render/Renderer.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sightline {

inline void timeFrames(benchmark::State& state, Renderer& renderer, int width, int height,
                       const Scene& scene, std::int64_t items) {
    RenderSettings settings;
    settings.threads = 2;
    renderer.setScene(scene, settings);
    const Camera camera(scene.camera, width, height);
    Framebuffer image(width, height);
    std::vector<std::pair<const char*, double>> stages;
    {
        FrameStats warm;
        renderer.renderFrame(camera, image, warm);
    }
    for (auto _ : state) {
        FrameStats stats;
        renderer.renderFrame(camera, image, stats);
        benchmark::DoNotOptimize(image.objectIdPlane().data());
        for (const FrameStats::Stage& s : stats.stages()) {
            auto it = std::find_if(stages.begin(), stages.end(),
                                   [&](const auto& p) { return p.first == s.name; });
            if (it == stages.end()) {
                stages.emplace_back(s.name, s.ms);
            } else {
                it->second += s.ms;
            }
        }
    }
    for (const auto& [name, ms] : stages) {
        state.counters[std::string(name) + " ms"] = ms / double(state.iterations());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * items);
}

} // namespace sightline

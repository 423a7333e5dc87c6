// The bunny scene of the #10 micro-benchmarks (scenes/bunny.json, which needs glmark2-data's
// Stanford bunny): loaded for a benchmark, or the benchmark skipped with the loader's message.
#pragma once

#include "core/scene/SceneLoader.h"

#include <benchmark/benchmark.h>

#include <exception>
#include <string>

namespace sightline {

// true with the scene in `scene`; false (and the benchmark skipped) when it does not load.
inline bool loadBunnyScene(benchmark::State& state, Scene& scene) {
    try {
        scene = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
        return true;
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return false;
    }
}

} // namespace sightline

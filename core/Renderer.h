// The interface every visible-surface method implements, ray traced or rasterised, so the CLI
// and the benchmark harness drive them all the same way.
#pragma once

#include "core/Camera.h"
#include "core/Framebuffer.h"
#include "core/Scene.h"

#include <cstdint>
#include <memory>
#include <string>

namespace sightline {

struct RenderSettings {
    int threads = 0;   // 0: all hardware threads
    int tileSize = 16; // pixels per tile edge, for tiled methods
    int maxDepth = -1; // < 0: the scene's max_depth
    // Ray tracer only: "fast" (BVH) or "seed" (the notes' #36 method step by step).
    std::string rtPath = "fast";
};

// What one frame cost. Rays are counted by the ray tracers; zero for raster methods.
struct FrameStats {
    double wallMs = 0;
    std::uint64_t primaryRays = 0;
    std::uint64_t shadowRays = 0;
    std::uint64_t reflectionRays = 0;
    std::uint64_t refractionRays = 0;

    std::uint64_t totalRays() const {
        return primaryRays + shadowRays + reflectionRays + refractionRays;
    }
};

class Renderer {
public:
    virtual ~Renderer() = default;
    virtual const char* name() const = 0;
    // Per-scene work (acceleration structures, tessellation); the scene outlives the renderer's
    // use of it.
    virtual void setScene(const Scene& scene, const RenderSettings& settings) = 0;
    // One frame into `target` (already sized to the camera's image).
    virtual void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) = 0;
};

} // namespace sightline

// `zbuffer`, fast path: the same #32 Z-buffer as hsr/ZBufferRenderer.h (the notes path), the
// same polygons, coverage rule, depth and ties, so the same visibility buffer bit for bit;
// only the order of the work changes, for speed:
//  1. every projected triangle is snapped to the 1/256-pixel grid once, inside the pipeline's
//     "project" stage while it is in cache, into a 64-byte record; "binning" then lists it in
//     the bins of the screen tiles its candidate box meets (hsr/TileBins.h: a counting sort in
//     parallel over consecutive ranges of triangles);
//  2. "visibility": the tiles in parallel; each clears its part of the buffer (#32 steps 1–2)
//     and draws its bin's triangles in drawing order (step 3), eight pixels at a time with
//     AVX-512 or AVX2 (hsr/ZBufferFastKernel.h), so a pixel sees the triangles in the notes
//     path's order and keeps the first at the nearest depth, as there;
//  3. the shared ShadingPass.
// Each pixel is written by one tile only, so the image is the same for any thread count, bin
// tile size and render tile size. No section plane here: the CLI runs the notes path for
// `--section`.
//
// Counters: those of the notes path ("polygons in", "polygons after clip", "polygons drawn",
// "pixels tested", "pixels written", all equal to the notes path's), and "bin entries"
// (triangle–tile pairs drawn).
#pragma once

#include "core/render/Renderer.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingPass.h"
#include "hsr/TileBins.h"
#include "hsr/VisibilityBuffer.h"

#include <tbb/task_arena.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace sightline {

struct ZBufferFastOptions {
    TessellationPolicy tessellation;
    ShadingOptions shading; // the shared pass's (--shading, --shadows, transparency)
    int binTileSize = 64;   // pixels per bin tile edge (≥ 8)
    bool simd = true;       // false: the scalar kernel (the same result; for tests and timing)
};

class ZBufferFastRenderer : public Renderer {
public:
    explicit ZBufferFastRenderer(ZBufferFastOptions options = {});

    const char* name() const override { return "zbuffer"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;

    // The last frame's intermediate results, as ZBufferRenderer's.
    const PolygonPipeline& pipeline() const { return m_pipeline; }
    const VisibilityBuffer& visibility() const { return m_visible; }

private:
    void rasterise(int width, int height, FrameStats& stats);

    ZBufferFastOptions m_options;
    PolygonPipeline m_pipeline;
    VisibilityBuffer m_visible;
    ShadingPass m_shading;
    TileBins m_bins;
    std::unique_ptr<tbb::task_arena> m_arena;
    int m_threads = 1;
    std::vector<std::uint8_t> m_drawn;       // per projected triangle: covered a centre
    std::vector<std::uint64_t> m_tileCounts; // per tile: tested, written
};

} // namespace sightline

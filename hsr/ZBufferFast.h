// `zbuffer`, fast path: the same #32 Z-buffer as hsr/ZBufferRenderer.h (the notes path), the
// same polygons, coverage rule, depth and ties, so the same visibility buffer bit for bit;
// only the order of the work changes, for speed:
//  1. every projected triangle is snapped to the 1/256-pixel grid once, inside the pipeline's
//     "project" stage while it is in cache, into a 64-byte record; "binning" then lists it in
//     the bins of the screen tiles its candidate box meets (hsr/TileBins.h: a counting sort in
//     parallel over consecutive ranges of triangles);
//  2. "visibility": the tiles in parallel; each clears a key buffer of its own (per thread, in
//     cache; #32 steps 1–2) and draws its bin's triangles into it (step 3), small boxes 16
//     pixels at a time with AVX-512 (in chunks of the bin grouped by stamp class and number of
//     steps, not in bin order), others eight pixels of a row at a time with AVX-512 or AVX2
//     (hsr/ZBufferFastKernel.h). The depth test is order-free: a pixel keeps the smallest
//     (z, id) pair, the ids growing with the drawing order, so the nearest and of equal depths
//     the first drawn, as the notes path; the tile's keys are then split into the visibility
//     buffer's ids and depths;
//  3. the shared ShadingPass.
// Fused (the benchmark's case: Gouraud without shadows or transparency, ShadingPass::
// shadesTiles), steps 2 and 3 run per tile in one task: the tile's keys (ids: bin positions)
// are split into a visibility buffer of its own (per thread, in cache; each pixel holding the
// bin position of its triangle), whose pixels it shades at once (ShadingPass::shadeTile): no
// full-frame buffer, no pass over the frame between the steps. The same image and counters. The
// stages stay "visibility" and "shading": the fused loop's wall time split in the ratio of the CPU
// time the tiles spent in each step (each tile times both), the shading's per-frame set-up and
// counters added to "shading". Each pixel is written by one tile only, so the image is the same for
// any thread count, bin tile size and render tile size ("pixels written" for any thread count
// and render tile size; the bin tile size sets the drawing order within a tile). No section
// plane here: the CLI runs the notes path for `--section`.
//
// Counters: those of the notes path ("polygons in", "polygons after clip", "polygons drawn",
// "pixels tested", all equal to the notes path's; "pixels written": the fragments the fast
// path's depth test accepted in ITS drawing order, grouped by stamp class with AVX-512, so
// not the notes path's count, but between the pixels shown and "pixels tested"), and "bin
// entries" (triangle–tile pairs drawn).
#pragma once

#include "core/render/Renderer.h"
#include "hsr/GouraudTile.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingPass.h"
#include "hsr/TileBins.h"
#include "hsr/VisibilityBuffer.h"
#include "hsr/ZBufferFastKernel.h"

#include <tbb/task_arena.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace sightline {

struct ZBufferFastOptions {
    TessellationPolicy tessellation;
    ShadingOptions shading; // the shared pass's (--shading, --shadows, transparency)
    // Pixels per bin tile edge (≥ 8). 128: a tile's visibility buffer (128 KB) stays in the
    // core's L2 and fewer triangles cross tile edges (the 1M soup's bin entries 578,266 → 539,640):
    // 3–6 % off the soup's frame and 1.5–4 % off the bunny's against 64, while 256 leaves two
    // threads only 15 tiles to share (docs/performance.md, "#10: the bin tile size and bins
    // written in "project"").
    int binTileSize = 128;
    bool simd = true; // false: the scalar kernel (the same result; for tests and timing)
    // Where the shading pass can take tiles (ShadingPass::shadesTiles: Gouraud, no shadows, no
    // transparency), visibility and shading fused per tile; false: always the two phases (the
    // same image and counters; for tests and timing).
    bool fuse = true;
};

class ZBufferFastRenderer : public Renderer {
public:
    explicit ZBufferFastRenderer(ZBufferFastOptions options = {});

    const char* name() const override { return "zbuffer"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;

    // The last frame's intermediate results, as ZBufferRenderer's. After a fused frame the
    // visibility buffer is empty (0 × 0): the tiles kept theirs to themselves.
    const PolygonPipeline& pipeline() const { return m_pipeline; }
    const VisibilityBuffer& visibility() const { return m_visible; }

private:
    // A thread's scratch for the tiles: the tile's key buffer, and for the fused tiles its
    // visibility buffer and its shading's.
    struct TileScratch {
        std::vector<std::uint64_t> keys; // ZBufferFastKernel.h
        std::vector<std::uint32_t> ids;  // bin positions
        std::vector<float> depths;
        GouraudTileScratch shading;
        double visibilityMs = 0, shadingMs = 0; // this frame's CPU time of the two steps
    };
    void rasterise(int width, int height, FrameStats& stats);
    void rasteriseAndShade(int width, int height, Framebuffer& target, FrameStats& stats);
    // Draws the bin of `tile` into `target` (ids: the bin positions, or the triangles with
    // `globalIds`), #32 step 3; tallies its counters.
    void drawBin(int tile, const TileTarget& target, bool simd, bool globalIds);
    TileTarget tileTarget(int tile, int width, int height) const;
    TileTarget localTarget(int tile, int width, int height) const; // a buffer of the tile alone

    ZBufferFastOptions m_options;
    PolygonPipeline m_pipeline;
    VisibilityBuffer m_visible;
    ShadingPass m_shading;
    TileBins m_bins;
    std::unique_ptr<tbb::task_arena> m_arena;
    int m_threads = 1;
    std::vector<std::uint8_t> m_drawn;       // per projected triangle: covered a centre
    std::vector<std::uint64_t> m_tileCounts; // per tile: tested, written
    std::vector<TileScratch> m_scratch;      // per thread of the arena
};

} // namespace sightline

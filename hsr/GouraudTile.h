// One tile of the fast Z-buffer's fused path (hsr/ZBufferFast.h): what the tile's visibility
// step leaves for its Gouraud shading (ShadingPass::shadeTile), and the per-thread scratch the
// shading reuses from tile to tile and frame to frame.
//
// The tile's visibility buffer holds, per pixel, the BIN POSITION k of the triangle shown there
// (an index into the tile's bin list, TileBins::list) instead of the projected triangle's
// index: small and dense, so the tile's shown triangles are flagged in an array as long as its
// list, and numbered (a record slot each, in increasing k) without any per-scene array.
#pragma once

#include "core/math/Math.h"
#include "hsr/GouraudPixels.h"

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace sightline {

struct GouraudTile {
    int x0, y0, x1, y1; // pixels [x0, x1) × [y0, y1)
    // Pixel (i, j) is element (j − y0)·(x1 − x0) + (i − x0): bin position or
    // VisibilityBuffer::kNone, and its depth.
    const std::uint32_t* ids;
    const float* depths;
    std::span<const std::uint32_t> list; // bin position → projected triangle
};

// Grows to the largest tile and list seen, then allocates nothing.
struct GouraudTileScratch {
    std::vector<std::uint32_t> slot;       // per bin position: shown (≠ 0), then its record slot
    std::vector<std::uint32_t> scene;      // per slot: its scene triangle
    std::vector<GouraudTriangle> records;  // per slot
    std::unique_ptr<Vec3f[][3]> colors;    // per slot: the vertex colours (kExact pixels read them)
    std::vector<std::uint8_t> laneCorners; // per slot: corners lit in lanes
    std::size_t slots = 0;                 // capacity of the per-slot arrays

    // The per-slot arrays for at least n slots, the per-position one for `positions`.
    void reserve(std::size_t n, std::size_t positions) {
        if (slot.size() < positions) {
            slot.resize(positions);
        }
        if (slots < n) {
            scene.resize(n);
            records.resize(n);
            colors = std::make_unique<Vec3f[][3]>(n);
            laneCorners.resize(n);
            slots = n;
        }
    }
    std::uint64_t bytes() const {
        return slot.capacity() * sizeof(std::uint32_t) + scene.capacity() * sizeof(std::uint32_t) +
               records.capacity() * sizeof(GouraudTriangle) + slots * sizeof(Vec3f[3]) +
               laneCorners.capacity();
    }
};

} // namespace sightline

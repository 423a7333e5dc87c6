// Binning for the fast Z-buffer (hsr/ZBufferFast.h): the frame's projected triangles sorted
// into square screen tiles, so each tile can be rasterised on its own, in parallel, with its
// part of the Z-buffer in cache (the #32 algorithm, only reordered: for one pixel the triangles
// still arrive in drawing order, so ties go the same way as in the notes path).
//
// Per triangle (once per frame) the vertices are snapped to the 1/256-pixel grid of
// hsr/Coverage.h and the candidate pixel box is computed exactly as setupCoverage does; a
// triangle is put in the bin of every tile its box meets. The triangles are split into
// `chunks` consecutive ranges binned in parallel, each into its own bins; a tile reads its
// chunks' bins in chunk order, so every bin list, and so the order seen at a pixel, is the
// scene's drawing order whatever the chunk count.
//
// All storage is kept between frames: after warm-up a frame allocates nothing unless it has
// more triangles (or more in one bin) than any frame before.
#pragma once

#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingPass.h"

#include <tbb/task_arena.h>

#include <cstdint>
#include <vector>

namespace sightline {

// A projected triangle on the 1/256-pixel grid, with its candidate pixel box
// [x0, x1) × [y0, y1) inside the image (the pixels whose centre can be covered).
struct SnappedTriangle {
    std::int32_t x[3], y[3];
    std::int32_t x0, y0, x1, y1;
};

// snapToGrid (hsr/Coverage.h) of a raster coordinate, inline: the same value for every finite
// coordinate within the guard band.
std::int64_t roundToGrid(double raster);

// Snaps `t` like hsr/Coverage.h's setupCoverage; false when it has no area or no candidate
// pixel (it draws nothing). Needs |coordinates| < 2^22 pixels (the guard band keeps them
// within the image ± 1).
bool snapTriangle(const ProjectedTriangle& t, int width, int height, SnappedTriangle& out);

// What a tile needs of one triangle, copied into its bin so the tile reads its bin in one
// sequential sweep (an index into the frame's triangles would cost a cache miss per triangle).
struct BinnedTriangle {
    SnappedTriangle snapped;
    InverseDepthPlane invZ;
    std::uint32_t index; // into PolygonPipeline::triangles()
};

class TileBins {
public:
    // tileSize ≥ 8; chunks ≥ 1.
    void configure(int width, int height, int tileSize, int chunks);
    // Snaps and bins every triangle, the chunks in parallel on `arena`.
    // Polygons the shading pass composites itself (transparent ones, #42) are left out.
    void bin(const std::vector<ProjectedTriangle>& triangles, tbb::task_arena& arena,
             const ShadingPass* shading = nullptr);

    int tileSize() const { return m_tileSize; }
    int tilesX() const { return m_tilesX; }
    int tilesY() const { return m_tilesY; }
    int tileCount() const { return m_tilesX * m_tilesY; }
    // Calls f(b) for every triangle b binned in `tile`, in increasing b.index.
    template <typename F>
    void forEach(int tile, F&& f) const {
        for (int c = 0; c < m_chunks; ++c) {
            for (const BinnedTriangle& b :
                 m_bins[std::size_t(c) * std::size_t(tileCount()) + tile]) {
                f(b);
            }
        }
    }
    bool empty(int tile) const {
        for (int c = 0; c < m_chunks; ++c) {
            if (!m_bins[std::size_t(c) * std::size_t(tileCount()) + tile].empty()) {
                return false;
            }
        }
        return true;
    }

    std::uint64_t entries() const;   // bin entries of the last frame (≥ the triangles binned)
    std::uint64_t triangles() const; // triangles binned (with area and a candidate pixel)
    std::uint64_t bytes() const;

private:
    int m_width = 0, m_height = 0;
    int m_tileSize = 64;
    int m_tilesX = 0, m_tilesY = 0;
    int m_chunks = 1;
    std::vector<std::vector<BinnedTriangle>> m_bins; // [chunk][tile]
    std::vector<std::uint64_t> m_chunkTriangles;     // binned triangles per chunk
};

} // namespace sightline

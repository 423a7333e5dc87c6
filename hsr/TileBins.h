// Binning for the fast Z-buffer (hsr/ZBufferFast.h): the frame's projected triangles sorted
// into square screen tiles, so each tile can be rasterised on its own, in parallel, with its
// part of the Z-buffer in cache (the #32 algorithm, only reordered). Each list is in drawing
// order, so a triangle's bin position grows with it: the ids of the kernels' order-free depth
// test (hsr/ZBufferFastKernel.h), which make ties go as in the notes path whatever order a tile
// then draws its list in.
//
// Two steps per frame:
//  1. per triangle, as a ProjectedSink inside the pipeline's "project" stage (the triangle is
//     still in cache there): the vertices snapped to the 1/256-pixel grid of hsr/Coverage.h and
//     the candidate pixel box computed exactly as setupCoverage does, into one 64-byte record
//     per triangle (a cache line: what the kernels read), and the range of tiles the box meets
//     (eight at a time from the pipeline's SIMD rows: lanes(), laneRows());
//  2. bin(): the lists, a counting sort of triangle indices by tile. The triangles are split
//     into consecutive groups; each group counts its entries per tile (in parallel), a prefix
//     sum over (tile, group) gives each group its place in each tile's list, and each group
//     writes its indices and a copy of their records there (in parallel; copies too large
//     for the caches with streaming stores: setStreamBytes). Every list is so in
//     increasing index, the scene's drawing order, whatever the group count, thread count or
//     timing; two flat arrays hold all lists (no per-bin vector to grow).
//
// All storage is kept between frames: after warm-up a frame allocates nothing unless it has
// more triangles or entries than any frame before.
#pragma once

#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingPass.h"

#include <tbb/task_arena.h>

#include <cstdint>
#include <span>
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

// What a tile's kernel needs of one triangle: one cache line, read once per tile it meets.
struct alignas(64) BinRecord {
    SnappedTriangle snapped;
    InverseDepthPlane invZ;
};
static_assert(sizeof(BinRecord) == 64);

class TileBins final : public ProjectedSink {
public:
    // tileSize ≥ 8 (raised where an image side would need more than 65535 tiles); groups ≥ 1
    // (the parallel grain of bin(); the lists do not depend on it). Polygons the shading pass
    // composites itself (transparent ones, #42) are left out.
    void configure(int width, int height, int tileSize, int groups,
                   const ShadingPass* shading = nullptr);

    // false: snap one triangle at a time even where the AVX-512 loop is compiled in (the
    // same records; for tests and timing).
    void setSimd(bool simd) { m_simd = simd; }
    // bin() writes the record copies with streaming (non-temporal) stores where they take at
    // least `bytes` (and the build has AVX-512): the same copies. A copy to a line not in
    // cache costs a read of that line first; the 1M soup's 37 MB of copies, scattered over the
    // tiles, do not stay in cache until the tiles read them anyway, so streaming them saves
    // that read (docs/performance.md, "#10: the soup's front end and visibility"). The
    // bunny's 4.8 MB and a 30,000-triangle soup's 1.6 MB are streamed too: their scatter is
    // about a quarter cheaper and the tiles read them back no slower (docs/performance.md,
    // "#10: the front end and binning (… session 13)"); copies that fit one core's 1 MiB L2
    // keep plain stores, so they stay in cache for the tiles. 0: always; ~0: never (for tests).
    static constexpr std::uint64_t kStreamBytes = std::uint64_t(1) << 20;
    void setStreamBytes(std::uint64_t bytes) { m_streamBytes = bytes; }

    // Step 1 (ProjectedSink): sizes the records for `total` triangles; records triangles
    // [first, first + count).
    void begin(std::size_t total) override;
    void chunk(const ProjectedTriangle* triangles, std::size_t first, std::size_t count) override;
    // The same records from the pipeline's SIMD lanes (no gathers; false with setSimd(false)
    // or without AVX-512).
    bool lanes(const ProjectedTriangle* triangles, std::size_t first, int count,
               const double (*raster)[8]) override;
    // The same records from the rows alone, where the pipeline does not store its triangles:
    // they are then not written out (false with setSimd(false) or without AVX-512).
    bool laneRows(std::size_t first, int count, const double (*rows)[8],
                  const std::uint32_t* sources, const int* materials) override;
    // Step 2: the lists of every tile, the groups in parallel on `arena`.
    void bin(tbb::task_arena& arena);
    // Both steps on a whole array (without a pipeline run).
    void bin(const std::vector<ProjectedTriangle>& triangles, tbb::task_arena& arena);

    int tileSize() const { return m_tileSize; }
    int tilesX() const { return m_tilesX; }
    int tilesY() const { return m_tilesY; }
    int tileCount() const { return m_tilesX * m_tilesY; }
    // The triangles binned in `tile`, as indices into the frame's triangles, increasing.
    std::span<const std::uint32_t> list(int tile) const {
        const std::uint64_t first = m_tileStart[std::size_t(tile)];
        return {m_lists.data() + first, m_lists.data() + m_tileStart[std::size_t(tile) + 1]};
    }
    // The records of list(tile), in the same order: copied there, so a tile reads its
    // triangles in one sequential sweep (an index into the frame's records would cost a cache
    // miss per triangle: a soup's neighbours on screen are far apart in the frame's order).
    std::span<const BinRecord> binned(int tile) const {
        const std::uint64_t first = m_tileStart[std::size_t(tile)];
        return {m_binned.data() + first, m_binned.data() + m_tileStart[std::size_t(tile) + 1]};
    }
    // Valid for a triangle in some list.
    const BinRecord* records() const { return m_records.data(); }

    std::uint64_t entries() const;   // bin entries of the last frame (≥ the triangles binned)
    std::uint64_t triangles() const; // triangles binned (with area and a candidate pixel)
    std::uint64_t bytes() const;

private:
    // Tiles [tx0, tx1] × [ty0, ty1] of one triangle; tx0 > tx1 when it is not binned.
    struct TileRange {
        std::uint16_t tx0, ty0, tx1, ty1;
    };
    // Triangles [first, last) of group g.
    std::size_t groupBegin(int g) const;
    // entry(t, tile) for every bin entry of triangles [begin, end), in order (t increasing, a
    // triangle's tiles row by row); returns how many of them are binned. bin()'s count pass;
    // the scatter keeps its own loop (docs/performance.md, "#10: the soup's front end and
    // binning (… session 12)": buffered entries bunched its streamed copies: no faster).
    template <class Entry>
    std::uint64_t forEachEntry(std::size_t begin, std::size_t end, std::size_t tilesX,
                               const Entry& entry) const;
    // bin()'s second pass for group g: its indices and record copies into the lists, the
    // copies streamed with kStream.
    template <bool kStream>
    void scatter(int g, std::size_t tiles, std::size_t tilesX);
    // Step 1 for one triangle, the frame's triangle `at`: its record and tile range, or "not
    // binned" where `snapped` is null (no area or no candidate pixel) or it is transparent.
    void record(const ProjectedTriangle& t, std::size_t at, const SnappedTriangle* snapped);
    // record() for the `count` triangles [first, first + count) of the pipeline's lane rows
    // (ProjectedSink::lanes' layout) and their materials: snapped and ranged eight at a time,
    // the same records and ranges.
    void recordLanes(std::size_t first, int count, const double (*rows)[8], const int* materials);

    int m_width = 0, m_height = 0;
    int m_tileSize = 64;
    int m_tileShift = 6; // log2(m_tileSize), or −1 where it is not a power of two
    int m_tilesX = 0, m_tilesY = 0;
    int m_groups = 1;
    const ShadingPass* m_shading = nullptr;
    bool m_simd = true;
    std::uint64_t m_streamBytes = kStreamBytes;
    std::size_t m_total = 0;
    std::vector<BinRecord> m_records;            // per triangle
    std::vector<TileRange> m_ranges;             // per triangle
    std::vector<std::uint64_t> m_cursor;         // [group][tile]: counts, then write positions
    std::vector<std::uint64_t> m_tileStart;      // per tile and one past: where its list starts
    std::vector<std::uint64_t> m_groupTriangles; // binned triangles per group
    std::vector<std::uint32_t> m_lists;          // every tile's list, tile after tile
    std::vector<BinRecord> m_binned;             // their records, in the same order
};

} // namespace sightline

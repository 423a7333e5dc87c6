// The notes' active polygon list (САМ) and active edge list (САР) of #34, steps 2.2 and
// 2.6–2.7, shared by `scanline-zbuffer` and `span-scanline`. Every active polygon (a convex
// triangle) holds exactly one pair of edges at a time, its left and right bound on the current
// row, so the two lists are kept index for index: polygon k's pair is pair k.
//
// A pair holds what the notes' САР holds (#34, 2.3): the two crossings (ScanlineEdge: x_л, x_п
// and their increments Δx exact on the pixel grid, and the rows left on each edge, Δy), and the
// depth at the left end with its increments. Our depth is perspective, so the quantity that is
// linear on the screen and stepped is w = 1/z = a·x + b·y + c (PolygonPipeline.h): Δw_x = a
// from pixel to pixel along the row, and from row to row w_left += a·Δx_left + b, the notes'
// z_л = z_л + Δz_x·Δx + Δz_y.
#pragma once

#include "hsr/ScanlineTables.h"

#include <cstdint>
#include <vector>

namespace sightline {

// The notes' САМ entry: a polygon with the rows it has left (ΔY) and where it is on its chains.
struct ActivePolygon {
    std::uint32_t polygon;  // index into ScanlineTables::polygons()
    std::uint32_t triangle; // index into PolygonPipeline::triangles()
    int rowsLeft;           // ΔY: rows still to draw, this one included
    std::uint8_t chain[2];  // the edge of the left and right chain now in the pair
};

// The notes' САР entry: the polygon's two edges on the current row and its depth there.
struct ActiveEdgePair {
    ScanlineEdge edge[2]; // left, right
    int xStart = 0;       // first covered column on this row, clamped to [0, width]
    int xEnd = 0;         // first column past the covered ones, clamped, ≥ xStart
    double w = 0;         // 1/z at the centre of (xStart, row)
    double dwdx = 0;      // a: the step of w along the row
    double dwdy = 0;      // b: the step of w between rows
    std::uint32_t triangle = 0;
    // w at raster x on this row (w is affine along the row).
    double wAt(double x) const { return w + dwdx * (x - (xStart + 0.5)); }
};

class ScanlineActiveLists {
public:
    static constexpr std::uint32_t kGone = 0xFFFFFFFFu;

    // Empties both lists for a new frame over `tables` .
    void begin(const ScanlineTables& tables, int width);
    // 2.2 (1–2): the polygons of `row`'s y-group join САМ and their first edges САР. Returns
    // how many joined; the new ones are at the end of both lists.
    std::size_t activate(int row);
    // 2.6–2.7, from `row` to row + 1: each pair's crossings and w stepped; an edge whose rows
    // are done is replaced by the next of its chain (2.2 (3): "дополнить пару"); a polygon whose
    // ΔY runs out leaves both lists. The lists keep their order; `remap` (when not null)
    // receives, for each old index, the new one or kGone.
    void advance(int row, std::vector<std::uint32_t>* remap = nullptr);

    std::size_t size() const { return m_pairs.size(); }
    bool empty() const { return m_pairs.empty(); }
    const ActiveEdgePair& pair(std::size_t k) const { return m_pairs[k]; }
    const std::vector<ActiveEdgePair>& pairs() const { return m_pairs; }
    // The largest number of polygons active on one row this frame (twice that many edges).
    std::size_t maxActive() const { return m_maxActive; }
    std::uint64_t bytes() const {
        return m_polygons.capacity() * sizeof(ActivePolygon) +
               m_pairs.capacity() * sizeof(ActiveEdgePair);
    }

private:
    void clampSpan(ActiveEdgePair& pair) const;

    const ScanlineTables* m_tables = nullptr;
    int m_width = 0;
    std::size_t m_maxActive = 0;
    std::vector<ActivePolygon> m_polygons; // САМ
    std::vector<ActiveEdgePair> m_pairs;   // САР, pair k belongs to polygon k
};

} // namespace sightline

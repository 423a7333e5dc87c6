// Step 1 of the notes' scanline algorithms (#34, "Подготовка информации"), shared by
// `scanline-zbuffer` and `span-scanline`: for every projected triangle, the topmost scanline it
// crosses, the number of scanlines ΔY it crosses, its edges (a left and a right chain) and,
// through its ProjectedTriangle, the plane of 1/z and its attributes; the triangles are then
// put into y-groups, one group per scanline holding the triangles whose top scanline it is.
//
// Rows and crossings follow hsr/Coverage.h exactly, so both methods cover the very pixel
// centres the zbuffer covers: vertices are snapped to the same 1/256-pixel grid, scanline j is
// the line of pixel centres y = j + 0.5, an edge from y0 to y1 (y0 < y1) is crossed by the rows
// whose centre lies in [y0, y1) (horizontal edges by none), and a row covers the pixels whose
// centre lies in [left crossing, right crossing): on a left edge the centre is covered, on a
// right one not — the top-left rule. Every crossing is held as an exact rational on that grid
// and advanced from row to row by integer steps (ScanlineEdge), so no rounding can move a
// pixel from one triangle to its neighbour.
#pragma once

#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingPass.h"

#include <cstdint>
#include <vector>

namespace sightline {

// The grid coordinate of the centre of pixel row or column i (256 per pixel, as Coverage.h).
inline std::int64_t scanlineCentre(std::int64_t i) {
    return i * 256 + 128;
}
// The first row (or column) whose centre is at or beyond grid coordinate v.
inline std::int64_t firstCentreAtOrAfter(std::int64_t v) {
    const std::int64_t q = v - 128;
    return q >= 0 ? (q + 255) / 256 : -((-q) / 256);
}

// One non-horizontal edge, top end (x0, y0), bottom end (x0 + dx, y0 + dy), dy > 0, on the
// grid; it is crossed by rows [firstRow, endRow). While active it holds its crossing with the
// current row as the first pixel column whose centre lies at or to the right of the crossing:
// `pixel`. That column is ceil(M / D) with M = (x at the row's centre − 128)·dy and D = 256·dy,
// kept as pixel·D − remainder = M, 0 ≤ remainder < D; the next row adds 256·dx to M, i.e. the
// notes' Δx, split once into whole columns (pixelStep) and a remainder (remainderStep).
struct ScanlineEdge {
    std::int64_t x0 = 0, y0 = 0, dx = 0, dy = 1;
    int firstRow = 0, endRow = 0;

    std::int64_t pixel = 0;
    std::int64_t remainder = 0, pixelStep = 0, remainderStep = 0, denominator = 256;

    // Sets the crossing at `row` directly (one division), when the edge becomes active.
    void start(int row) {
        denominator = 256 * dy;
        const std::int64_t m = x0 * dy + (scanlineCentre(row) - y0) * dx - 128 * dy;
        pixel = m / denominator; // truncation: the ceiling for m ≤ 0
        if (m % denominator > 0) {
            ++pixel;
        }
        remainder = pixel * denominator - m;
        const std::int64_t step = 256 * dx;
        pixelStep = step / denominator; // floor division
        if (step % denominator < 0) {
            --pixelStep;
        }
        remainderStep = step - pixelStep * denominator;
    }
    // The crossing with the next row: M += 256·dx, integers only.
    void advance() {
        pixel += pixelStep;
        remainder -= remainderStep;
        if (remainder < 0) {
            remainder += denominator;
            ++pixel;
        }
    }
};

// One triangle as the scanline methods see it: its snapped vertices sorted by y, which side the
// long edge (top to bottom vertex) is on, and the rows [top, bottom) it crosses inside the image.
struct ScanlinePolygon {
    std::int32_t x[3], y[3]; // grid coordinates, y[0] ≤ y[1] ≤ y[2]
    std::uint32_t triangle;  // index into PolygonPipeline::triangles()
    InverseDepthPlane invZ;  // the triangle's 1/z plane, copied so activation reads one array
    int top, bottom;         // rows, clamped to the image: ΔY = bottom − top
    bool longEdgeLeft;       // the edge from vertex 0 to vertex 2 bounds the row on the left

    // The k-th edge of the left (side 0) or right (side 1) chain, top to bottom: the long edge
    // alone on its side, the two short ones (0→1, 1→2) on the other. False past the chain's end.
    bool chainEdge(int side, int k, ScanlineEdge& out) const;
};

class ScanlineTables {
public:
    // Step 1 for one frame on a width × height image; arrays are reused between frames.
    void build(const std::vector<ProjectedTriangle>& triangles, int width, int height,
               const ShadingPass* shading = nullptr);

    // The polygons in y-group order: group `row` (the polygons whose top row it is; those
    // starting above the image are in row 0's) is [groupBegin(row), groupBegin(row + 1)),
    // each group in triangle order. Stored in that order so activation reads them in turn.
    const std::vector<ScanlinePolygon>& polygons() const { return m_polygons; }
    std::uint32_t groupBegin(int row) const { return m_groupStart[std::size_t(row)]; }
    std::uint64_t bytes() const {
        return (m_polygons.capacity() + m_unsorted.capacity()) * sizeof(ScanlinePolygon) +
               m_groupStart.capacity() * sizeof(std::uint32_t);
    }

private:
    std::vector<ScanlinePolygon> m_unsorted; // in triangle order, before the counting sort
    std::vector<ScanlinePolygon> m_polygons; // grouped by top row
    std::vector<std::uint32_t> m_groupStart; // height + 1 offsets into m_polygons
};

} // namespace sightline

// The edge description every polygon fill shares (#6): for each non-horizontal edge, the first
// scanline it crosses, the notes' x_A (crossing on that scanline), dx (change of the crossing per
// scanline, (x_B - x_A) / dy) and dy (number of scanlines the edge crosses).
//
// The notes keep x and dx as floating-point numbers. Accumulating x += dx in floating point
// drifts, and the drift decides ties (a crossing exactly on a pixel centre) differently from one
// algorithm to another, which breaks the top-left rule. So x is kept here as an exact rational in
// fixed point: vertices are snapped to 1/kFillSubpixels pixel, and on every scanline the crossing
// is held as `px` (the first pixel whose centre is at or right of the crossing) plus an integer
// remainder `e` (a Bresenham-style error term). dx is the integer quotient `stepPx` and the
// remainder `stepRem` of the same division. The step is then exact: x += dx becomes
// px += stepPx, e -= stepRem, and one carry when e goes negative.
#pragma once

#include "raster/FillAlgorithms.h"

#include <cstdint>
#include <vector>

namespace sightline::fill {

// A fixed-point vertex: coordinates times kFillSubpixels.
struct FixedPoint {
    std::int64_t x = 0;
    std::int64_t y = 0;
};

// The crossing of one edge with one scanline, in exact form.
struct EdgeCursor {
    std::int64_t px = 0; // first pixel whose centre x + 0.5 >= crossing
    std::int64_t e = 0;  // px * den - numerator, in [0, den): the exact fractional position
};

struct EdgeRecord {
    int id = 0;        // index in the concatenated edge list (including horizontal edges)
    int yStart = 0;    // first scanline y with y_top <= y + 0.5
    int dy = 0;        // the notes' dy: number of scanlines crossed (y_top <= y + 0.5 < y_bottom)
    FixedPoint top;    // upper vertex (smaller y)
    FixedPoint bottom; // lower vertex
    std::int64_t den = 0;     // kFillSubpixels * (bottom.y - top.y)
    std::int64_t stepPx = 0;  // floor(inc / den), inc = kFillSubpixels * (bottom.x - top.x)
    std::int64_t stepRem = 0; // inc - stepPx * den, in [0, den)

    int yEnd() const { return yStart + dy; } // one past the last scanline

    // The crossing on scanline y, computed directly (no accumulation): for any y.
    EdgeCursor cursorAt(int y) const;
    // The notes' step x += dx to the next scanline, exactly.
    void step(EdgeCursor& c) const {
        c.px += stepPx;
        c.e -= stepRem;
        if (c.e < 0) {
            c.e += den;
            c.px += 1;
        }
    }
    // The crossing abscissa in pixels (for traces; the decisions use px and e).
    double crossingX(int y) const;
    // dx in pixels per scanline (for traces).
    double dxPerScanline() const;
};

// Validates the contours (>= 3 vertices each, finite, |v| <= kFillCoordinateLimit; throws
// std::invalid_argument) and builds the records of every edge that crosses at least one
// scanline centre, in input order (contour by contour). Horizontal edges and edges between two
// scanline centres cross none and are left out (their ids are skipped).
std::vector<EdgeRecord> buildEdgeRecords(const std::vector<Polygon2d>& contours);

// Throws std::invalid_argument unless 1 <= width, height <= 16384.
void checkFillSize(int width, int height);

// Clamps a crossing pixel to the image columns [0, width].
inline int clampColumn(std::int64_t px, int width) {
    return px < 0 ? 0 : px > width ? width : static_cast<int>(px);
}

// Appends the pixels of [x0, x1) on row y, clipped to [0, width), to `out`; records the span.
void emitSpan(std::vector<Pixel>& out, int y, std::int64_t x0, std::int64_t x1, int width,
              FillTrace* trace);

// The part of the image a fill can touch: columns [x0, x1) and rows [y0, y1), clipped. Every
// crossing pixel px of a visible scanline lies in [x0, x1] (px <= ceil(x_max - 1/2) <= x1), and
// no pixel outside the box is covered, so the XOR fills work in a box-sized frame. Pixels right
// of the box would be complemented an even number of times (all crossings are left of them).
struct FillBox {
    int x0 = 0;
    int x1 = 0;
    int y0 = 0;
    int y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    std::size_t area() const { return empty() ? 0 : std::size_t(width()) * std::size_t(height()); }
};
FillBox fillBox(const std::vector<EdgeRecord>& edges, int width, int height);

// The covered pixels of a box-sized row-major 0/1 mask, in scan order, in image coordinates.
std::vector<Pixel> maskPixels(const std::vector<std::uint8_t>& mask, const FillBox& box);

} // namespace sightline::fill

// #9: the edge-flag fill (the notes' text breaks off after step 1; the steps are Rogers'):
//  1. outline the contour: on every scanline each edge crossing marks (flags) the boundary pixel,
//     the first pixel whose centre is at or right of the crossing. Two crossings in one pixel
//     cancel (the flag is complemented, not set), which keeps spikes and vertices exact;
//  2. fill: along every scanline from left to right keep an "inside" flag, complement it at each
//     flagged pixel, and give each pixel the fill colour while inside, the background otherwise.
// Every pixel of the bounding rows is written once in step 2, whatever the complexity of the
// polygon: the notes' reason for the method. Crossings left of the image flag column 0;
// crossings right of it need no flag.
#include "raster/PolygonEdges.h"

#include <algorithm>

namespace sightline {

std::vector<Pixel> fillEdgeFlag(const std::vector<Polygon2d>& contours, int width, int height,
                                FillTrace* trace) {
    fill::checkFillSize(width, height);
    const std::vector<fill::EdgeRecord> edges = fill::buildEdgeRecords(contours);
    // Step 1: the flags, one column wider so that a crossing past the right edge needs no test.
    const std::size_t stride = std::size_t(width) + 1;
    std::vector<std::uint8_t> flags(stride * std::size_t(height), 0);
    int yMin = height;
    int yMax = 0;
    for (const fill::EdgeRecord& e : edges) {
        const int y0 = std::max(e.yStart, 0);
        const int y1 = std::min(e.yEnd(), height);
        if (y0 >= y1) {
            continue;
        }
        yMin = std::min(yMin, y0);
        yMax = std::max(yMax, y1);
        fill::EdgeCursor c = e.cursorAt(y0);
        for (int y = y0; y < y1; ++y, e.step(c)) {
            const int px = fill::clampColumn(c.px, width);
            flags[std::size_t(y) * stride + std::size_t(px)] ^= 1;
            if (trace != nullptr) {
                trace->crossings.push_back({y, e.id, e.crossingX(y), c.px});
            }
        }
    }
    // Step 2: one left-to-right pass per scanline.
    std::vector<Pixel> out;
    out.reserve(fill::boundingArea(edges, width, height));
    for (int y = yMin; y < yMax; ++y) {
        const std::uint8_t* row = flags.data() + std::size_t(y) * stride;
        bool inside = false;
        int spanStart = 0;
        for (int x = 0; x < width; ++x) {
            if (row[x] != 0) {
                inside = !inside;
                if (inside) {
                    spanStart = x;
                } else if (trace != nullptr) {
                    trace->spans.push_back({y, spanStart, x});
                }
            }
            if (inside) {
                out.push_back({x, y});
            }
        }
        if (inside && trace != nullptr) {
            trace->spans.push_back({y, spanStart, width});
        }
    }
    return out;
}

} // namespace sightline

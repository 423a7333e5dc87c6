// #9: the edge-flag fill (the notes' text breaks off after step 1; the steps are Rogers'):
//  1. outline the contour: on every scanline each edge crossing marks (flags) the boundary pixel,
//     the first pixel whose centre is at or right of the crossing. Two crossings in one pixel
//     cancel (the flag is complemented, not set), which keeps spikes and vertices exact;
//  2. fill: along every scanline from left to right keep an "inside" flag, complement it at each
//     flagged pixel, and give each pixel the fill colour while inside, the background otherwise.
// Every pixel of the bounding rows is written once in step 2, whatever the complexity of the
// polygon: the notes' reason for the method. The pass covers the polygon's bounding box
// (clipped to the image): crossings left of the image flag column 0, and a crossing right of
// the box's last column flags the extra column that no pixel reads.
#include "raster/PolygonEdges.h"

#include <algorithm>

namespace sightline {

std::vector<Pixel> fillEdgeFlag(const std::vector<Polygon2d>& contours, int width, int height,
                                FillTrace* trace) {
    fill::checkFillSize(width, height);
    const std::vector<fill::EdgeRecord> edges = fill::buildEdgeRecords(contours);
    // Step 1: the flags, over the bounding box (FillBox) and one column wider, so that a
    // crossing at the box's right side needs no test.
    const fill::FillBox box = fill::fillBox(edges, width, height);
    const std::size_t stride = std::size_t(box.width()) + 1;
    std::vector<std::uint8_t> flags(box.empty() ? 0 : stride * std::size_t(box.height()), 0);
    for (const fill::EdgeRecord& e : edges) {
        const int y0 = std::max(e.yStart, box.y0);
        const int y1 = std::min(e.yEnd(), box.y1);
        if (y0 >= y1 || box.empty()) {
            continue;
        }
        fill::EdgeCursor c = e.cursorAt(y0);
        for (int y = y0; y < y1; ++y, e.step(c)) {
            const int px = fill::clampColumn(c.px, width);
            flags[std::size_t(y - box.y0) * stride + std::size_t(px - box.x0)] ^= 1;
            if (trace != nullptr) {
                trace->crossings.push_back({y, e.id, e.crossingX(y), c.px});
            }
        }
    }
    // Step 2: one left-to-right pass per scanline of the box.
    std::vector<Pixel> out;
    out.reserve(box.area());
    for (int y = box.y0; y < box.y1 && !box.empty(); ++y) {
        const std::uint8_t* row = flags.data() + std::size_t(y - box.y0) * stride;
        bool inside = false;
        int spanStart = 0;
        for (int x = box.x0; x < box.x1; ++x) {
            if (row[x - box.x0] != 0) {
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
            trace->spans.push_back({y, spanStart, box.x1});
        }
    }
    return out;
}

} // namespace sightline

// #9: the edge fill. The frame starts as background; for every scanline crossing of every edge,
// complement (background <-> fill colour) all pixels right of the crossing. A pixel ends up
// filled when an odd number of crossings lies at or left of its centre: exactly the even-odd
// rule, with "at or left" giving the top-left rule (raster/FillAlgorithms.h). The edges are
// taken in input order, one after another, each walked down its scanlines with x += dx.
// The notes' drawback shows in the trace: a pixel may be complemented many times.
// "Right of the crossing" stops at the image's right border (clipping).
#include "raster/PolygonEdges.h"

#include <algorithm>

namespace sightline {

std::vector<Pixel> fillEdge(const std::vector<Polygon2d>& contours, int width, int height,
                            FillTrace* trace) {
    fill::checkFillSize(width, height);
    const std::vector<fill::EdgeRecord> edges = fill::buildEdgeRecords(contours);
    std::vector<std::uint8_t> frame(std::size_t(width) * std::size_t(height), 0);
    for (const fill::EdgeRecord& e : edges) {
        const int y0 = std::max(e.yStart, 0);
        const int y1 = std::min(e.yEnd(), height);
        if (y0 >= y1) {
            continue;
        }
        fill::EdgeCursor c = e.cursorAt(y0);
        for (int y = y0; y < y1; ++y, e.step(c)) {
            const int x0 = fill::clampColumn(c.px, width);
            if (trace != nullptr && x0 < width) {
                trace->complements.push_back({y, e.id, x0, width});
            }
            std::uint8_t* row = frame.data() + std::size_t(y) * std::size_t(width);
            for (int x = x0; x < width; ++x) {
                row[x] ^= 1;
            }
        }
    }
    return fill::maskPixels(frame, width, height);
}

} // namespace sightline

// #9: the edge fill. The frame starts as background; for every scanline crossing of every edge,
// complement (background <-> fill colour) all pixels right of the crossing. A pixel ends up
// filled when an odd number of crossings lies at or left of its centre: exactly the even-odd
// rule, with "at or left" giving the top-left rule (raster/FillAlgorithms.h). The edges are
// taken in input order, one after another, each walked down its scanlines with x += dx.
// The notes' drawback shows in the trace: a pixel may be complemented many times.
// "Right of the crossing" stops at the right side of the polygon's bounding box, clipped to the
// image (raster/PolygonEdges.h, FillBox): pixels beyond it would be complemented an even number
// of times, so leaving them alone changes nothing but the cost.
#include "raster/PolygonEdges.h"

#include <algorithm>

namespace sightline {

std::vector<Pixel> fillEdge(const std::vector<Polygon2d>& contours, int width, int height,
                            FillTrace* trace) {
    fill::checkFillSize(width, height);
    const std::vector<fill::EdgeRecord> edges = fill::buildEdgeRecords(contours);
    const fill::FillBox box = fill::fillBox(edges, width, height);
    std::vector<std::uint8_t> frame(box.area(), 0);
    for (const fill::EdgeRecord& e : edges) {
        const int y0 = std::max(e.yStart, box.y0);
        const int y1 = std::min(e.yEnd(), box.y1);
        if (y0 >= y1) {
            continue;
        }
        fill::EdgeCursor c = e.cursorAt(y0);
        for (int y = y0; y < y1; ++y, e.step(c)) {
            const int x0 = fill::clampColumn(c.px, width);
            if (x0 >= box.x1) {
                continue;
            }
            if (trace != nullptr) {
                trace->complements.push_back({y, e.id, x0, box.x1});
            }
            std::uint8_t* row = frame.data() + std::size_t(y - box.y0) * std::size_t(box.width());
            for (int x = x0 - box.x0; x < box.width(); ++x) {
                row[x] ^= 1;
            }
        }
    }
    return fill::maskPixels(frame, box);
}

} // namespace sightline

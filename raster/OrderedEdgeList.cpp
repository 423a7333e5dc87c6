// #8: the algorithm with the ordered edge list.
//  1. find the crossings of every scanline with every edge (a scanline is the row of pixel
//     centres y + 0.5; an edge counts when y_top <= y + 0.5 < y_bottom, the top-left rule);
//  2. put all of them in one list;
//  3-4. sort it by scanline, and along one scanline by increasing x. The notes (y up) sort by
//     decreasing y; with our y down the same top-to-bottom order is increasing y;
//  5. take the crossings of a scanline in pairs and set the pixels between each pair: the
//     centres with x_1 <= x + 0.5 < x_2 (left crossing inside, right crossing outside).
// Each crossing is computed directly from the edge's end points (no x += dx accumulation: that
// is the active edge list's way, #6), in exact integer arithmetic.
#include "raster/PolygonEdges.h"

#include <algorithm>

namespace sightline {

std::vector<Pixel> fillOrderedEdgeList(const std::vector<Polygon2d>& contours, int width,
                                       int height, FillTrace* trace) {
    fill::checkFillSize(width, height);
    const std::vector<fill::EdgeRecord> edges = fill::buildEdgeRecords(contours);

    // Steps 1-2: every crossing inside the image rows. (y, px, edge) is all the fill needs.
    struct Item {
        int y;
        std::int64_t px;
        int edge; // index into `edges`
    };
    std::size_t total = 0;
    for (const fill::EdgeRecord& e : edges) {
        const int y0 = std::max(e.yStart, 0);
        const int y1 = std::min(e.yEnd(), height);
        total += y1 > y0 ? std::size_t(y1 - y0) : 0;
    }
    std::vector<Item> list;
    list.reserve(total);
    for (std::size_t i = 0; i < edges.size(); ++i) {
        const fill::EdgeRecord& e = edges[i];
        const int y1 = std::min(e.yEnd(), height);
        for (int y = std::max(e.yStart, 0); y < y1; ++y) {
            list.push_back({y, e.cursorAt(y).px, int(i)});
        }
    }

    // Steps 3-4: (y_k, x_k) precedes (y_l, x_l) when y_k < y_l, or y_k = y_l and x_k <= x_l.
    // Ties in px (two crossings in the same pixel) need no order: they cancel in the pairing.
    std::sort(list.begin(), list.end(), [](const Item& a, const Item& b) {
        return a.y != b.y ? a.y < b.y : a.px != b.px ? a.px < b.px : a.edge < b.edge;
    });
    if (trace != nullptr) {
        for (const Item& it : list) {
            const fill::EdgeRecord& e = edges[std::size_t(it.edge)];
            trace->crossings.push_back({it.y, e.id, e.crossingX(it.y), it.px});
        }
    }

    // Step 5: pairs. Every closed contour crosses a scanline an even number of times (the
    // half-open rule counts a vertex once, or twice at a spike), so the pairs close.
    std::vector<Pixel> out;
    out.reserve(fill::fillBox(edges, width, height).area());
    for (std::size_t i = 0; i + 1 < list.size(); i += 2) {
        fill::emitSpan(out, list[i].y, list[i].px, list[i + 1].px, width, trace);
    }
    return out;
}

} // namespace sightline

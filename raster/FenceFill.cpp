// #9: the fence fill (fill by edges with a partition). A vertical fence is placed between x_min
// and x_max of the polygon; for each scanline crossing left of the fence, complement the pixels
// right of the crossing up to the fence; for a crossing right of the fence, complement the
// pixels left of the crossing down to the fence. It touches fewer pixels than the edge fill.
//
// Exactness: for a pixel left of the fence the complements come from the crossings at or left
// of its centre (as in the edge fill). For a pixel right of the fence they come from the
// crossings strictly right of its centre; every scanline meets an even number of crossings, so
// that count has the same parity as the count at or left of it. Both sides therefore give the
// even-odd rule with the top-left tie rule, identical to the other fills.
//
// The fence is the pixel boundary x = f nearest to the middle of the vertices' x range, clamped
// to the image [0, width].
#include "raster/PolygonEdges.h"

#include <algorithm>
#include <cmath>

namespace sightline {

std::vector<Pixel> fillFence(const std::vector<Polygon2d>& contours, int width, int height,
                             FillTrace* trace) {
    fill::checkFillSize(width, height);
    const std::vector<fill::EdgeRecord> edges = fill::buildEdgeRecords(contours);
    double xMin = 0;
    double xMax = 0;
    bool first = true;
    for (const Polygon2d& p : contours) {
        for (const Vec2d& v : p) {
            xMin = first ? v.x : std::min(xMin, v.x);
            xMax = first ? v.x : std::max(xMax, v.x);
            first = false;
        }
    }
    const fill::FillBox box = fill::fillBox(edges, width, height);
    // Any fence gives the same image (each row has an even number of crossings, so moving the
    // fence complements the span between old and new place an even number of times): keep it
    // inside the box of the crossings, where the frame has storage, even for a polygon whose
    // vertices lie far outside the image.
    const int fence =
        std::clamp(fill::clampColumn(std::llround(0.5 * (xMin + xMax)), width), box.x0, box.x1);
    if (trace != nullptr) {
        trace->fence = fence;
    }
    std::vector<std::uint8_t> frame(box.area(), 0);
    for (const fill::EdgeRecord& e : edges) {
        const int y0 = std::max(e.yStart, box.y0);
        const int y1 = std::min(e.yEnd(), box.y1);
        if (y0 >= y1) {
            continue;
        }
        fill::EdgeCursor c = e.cursorAt(y0);
        for (int y = y0; y < y1; ++y, e.step(c)) {
            const int px = fill::clampColumn(c.px, width);
            const int x0 = std::min(px, fence);
            const int x1 = std::max(px, fence);
            if (x0 == x1) {
                continue;
            }
            if (trace != nullptr) {
                trace->complements.push_back({y, e.id, x0, x1});
            }
            // The fence and every crossing lie in [box.x0, box.x1] (FillBox).
            std::uint8_t* row = frame.data() + std::size_t(y - box.y0) * std::size_t(box.width());
            for (int x = x0 - box.x0; x < x1 - box.x0; ++x) {
                row[x] ^= 1;
            }
        }
    }
    return fill::maskPixels(frame, box);
}

} // namespace sightline

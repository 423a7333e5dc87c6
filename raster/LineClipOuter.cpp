// #17: outer clipping of a segment: the parts outside the window, from the visible part that
// any of the inner clippers found (the window is convex, so the visible part is one interval
// and the outside is at most two pieces, one at each end).
#include "raster/ClipTypes.h"

namespace sightline {

std::vector<Segment2d> outerParts(const Segment2d& input, const LineClipResult& inner) {
    std::vector<Segment2d> parts;
    if (!inner.visible) {
        if (input.p1 != input.p2) {
            parts.push_back(input);
        }
        return parts;
    }
    if (input.p1 != inner.segment.p1) {
        parts.push_back({input.p1, inner.segment.p1});
    }
    if (inner.segment.p2 != input.p2) {
        parts.push_back({inner.segment.p2, input.p2});
    }
    return parts;
}

} // namespace sightline

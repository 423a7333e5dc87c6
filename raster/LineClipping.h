// The four line clippers of #13-#16, each its own named implementation. All keep the input's
// direction in the visible part and treat the window as closed (edge points are visible).
#pragma once

#include "raster/ClipTypes.h"
#include "raster/ConvexWindow.h"

namespace sightline {

// #13: the simple algorithm. End codes, their sums S1, S2 and product P decide the trivial
// cases; otherwise each invisible end is replaced by the intersection with the first window edge
// (of those its code names) that the line crosses within the window's extent.
LineClipResult clipLineSimple(const ClipRect& window, const Segment2d& line,
                              ClipTrace* trace = nullptr);

// #14: Cohen-Sutherland. The line is cut by one window edge per step (the lowest set bit of an
// invisible end's code); the invisible part is discarded, until the codes accept or reject.
LineClipResult clipLineCohenSutherland(const ClipRect& window, const Segment2d& line,
                                       ClipTrace* trace = nullptr);

// #15: midpoint subdivision. Halves that are trivially visible or invisible by their end codes
// are accepted or dropped; the rest are halved again until shorter than `epsilon`. The visible
// ends are within `epsilon` of the exact ones.
LineClipResult clipLineMidpoint(const ClipRect& window, const Segment2d& line, double epsilon,
                                ClipTrace* trace = nullptr);

// #16: Cyrus-Beck against any convex window: t = -W/D per edge with inner normals, t in the
// lower group (D > 0) raise t_lower, in the upper group (D < 0) lower t_upper.
LineClipResult clipLineCyrusBeck(const ConvexWindow& window, const Segment2d& line,
                                 ClipTrace* trace = nullptr);

} // namespace sightline

// Polygon clipping (#17-#19): Sutherland-Hodgman against a convex window, Weiler-Atherton with
// non-convex subject and clip polygons, holes, inner (intersection) and outer (difference)
// results.
#pragma once

#include "raster/ClipTypes.h"
#include "raster/ConvexWindow.h"

#include <vector>

namespace sightline {

// A region: one outer boundary and its holes. Input rings may have either orientation. Output
// rings follow the notes (#19): outer boundaries clockwise, holes counter-clockwise (y up).
struct PolygonWithHoles {
    Polygon2d outer;
    std::vector<Polygon2d> holes;
};

using PolygonSet = std::vector<PolygonWithHoles>;

// #18: the subject ring clipped against each edge line of the convex window in turn. The one
// result ring may hold zero-width bridges along the window boundary where a non-convex subject
// falls apart (the notes' "shortcoming"); empty when nothing is visible.
Polygon2d sutherlandHodgman(const Polygon2d& subject, const ConvexWindow& window,
                            ClipTrace* trace = nullptr);

// #17 with #18: the part of the subject outside the convex window, as disjoint pieces
// P & H1 & ... & H(i-1) & not Hi (Hi the inner half-plane of window edge i), each clipped by
// the same edge-by-edge procedure. Pieces are split along window edge lines.
PolygonSet sutherlandHodgmanOuter(const Polygon2d& subject, const ConvexWindow& window,
                                  ClipTrace* trace = nullptr);

// #19: Weiler-Atherton. `outer` false: subject & clip (inner clipping); true: subject - clip
// (outer clipping). Exact rational arithmetic on the given coordinates decides every
// intersection and classification, so vertices on edges and coincident edges are handled
// exactly. Throws std::invalid_argument for a ring with fewer than 3 distinct vertices or zero
// area, std::runtime_error if the traversal cannot close (never loops forever).
PolygonSet weilerAtherton(const PolygonWithHoles& subject, const PolygonWithHoles& clip, bool outer,
                          ClipTrace* trace = nullptr);

} // namespace sightline

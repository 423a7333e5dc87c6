// #23: Cyrus-Beck clipping of a segment against any convex body given by its planes.
#pragma once

#include "hsr/Clip3dTypes.h"

#include <span>

namespace sightline {

// The body is the set where n·p + d ≤ 0 for every plane (a `polyhedron`'s planes; the inner
// normal of #23 is −n). For P(t) = a + t(b − a): W = −(n·a + d), D = −n·(b − a); D > 0 gives
// the lower group (t_lower = max(t_lower, −W/D)), D < 0 the upper group (t_upper = min), and
// D = 0 with W < 0 rejects (parallel and outside). Visible when t_lower ≤ t_upper. Planes with
// a zero normal, and non-finite input, give an invisible result.
Clip3dResult clipCyrusBeck3d(std::span<const Plane3d> planes, const Segment3d& segment);

} // namespace sightline

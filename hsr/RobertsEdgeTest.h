// `roberts`, step 3 (#28): the part of a segment P(t) = P1 + (P2 − P1)·t, 0 ≤ t ≤ 1, that a
// convex body hides. A point of the segment is hidden when some point of its way to the eye
// lies inside the body. The notes' orthographic observer sits at the point at infinity
// g = [0 0 1 0]; for our perspective eye E, g = [E 1]: the homogeneous point
// [P(t) 1] + α·g, α ≥ 0, is P(t) moved toward E (α = 0: the point itself, α → ∞: the eye),
// and it stays linear in t and α. With the body matrix V (hsr/RobertsBody.h),
//     h_j(t, α) = p_j + t·q_j + α·w_j,  p = [P1 1]·V,  q = [P2 − P1 0]·V,  w = g·V,
// and the segment is hidden for the t where some α ≥ 0 makes every h_j > 0. The set of such
// (t, α) is a convex polygon; the hidden interval is its extent in t, found as in the notes:
// the pairwise intersections of the constraint lines h_j = 0, t = 0, t = 1, α = 0 (and a
// far bound α = A where no face bounds α: the eye on a face plane or inside the body), each
// kept when it satisfies all the other constraints; t_min and t_max over those points.
//
// "Inside" means deeper than `margin` (h_j > margin·(1 + α), still linear): bodies that touch
// along a face, and a segment lying on a body's face, do not hide each other.
#pragma once

#include "core/math/Math.h"

#include <cstdint>
#include <span>

namespace sightline {

struct HiddenInterval {
    double t0 = 0, t1 = 0; // hidden for t0 < t < t1 (empty when t1 ≤ t0)
    bool hidden() const { return t1 > t0; }
};

struct EdgeTestCounts {
    std::uint64_t trivial = 0; // decided by the notes' total-visibility test, no LP
    std::uint64_t solved = 0;  // LPs solved
};

// The body with columns `matrix` hides the part `result` of the segment p1 → p2 seen from
// `eye`. `w` holds g·V for this frame (one per column, see above).
HiddenInterval hiddenBySegment(std::span<const Vec4d> matrix, std::span<const double> w,
                               const Vec3d& p1, const Vec3d& p2, double margin,
                               EdgeTestCounts& counts);

} // namespace sightline

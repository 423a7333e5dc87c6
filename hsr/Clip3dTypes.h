// The 3D clippers' common types (#22, #23): segments, the two clipping volumes of #22 with
// their 6-bit end codes, and the result every 3D clipper returns.
#pragma once

#include "core/math/Math.h"
#include "hsr/ObjectModels.h"

#include <array>

namespace sightline {

struct Segment3d {
    Vec3d a{0};
    Vec3d b{0};
};

// The visible part a + t·(b − a), t ∈ [t0, t1], in the input's direction. Clippers treat the
// volume as closed: a segment touching it in one point is visible with t0 == t1.
struct Clip3dResult {
    bool visible = false;
    Segment3d part;
    double t0 = 0;
    double t1 = 0;
};

// The end-code bits, in the notes' order: left, right, bottom, top, near, far.
enum ClipCode3d : unsigned {
    kCodeLeft = 1u,
    kCodeRight = 2u,
    kCodeBottom = 4u,
    kCodeTop = 8u,
    kCodeNear = 16u,
    kCodeFar = 32u,
};

// #22 (1): the rectangular box. As in the notes the viewer looks down −z: "near" is z > zMax
// (T14: Z > Z_B), "far" is z < zMin (T15: Z < Z_D).
struct ClipBox3d {
    Vec3d lo{-1};
    Vec3d hi{1};

    bool valid() const {
        return isFinite(lo) && isFinite(hi) && lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z;
    }
    unsigned code(const Vec3d& p) const {
        return (p.x < lo.x ? kCodeLeft : 0u) | (p.x > hi.x ? kCodeRight : 0u) |
               (p.y < lo.y ? kCodeBottom : 0u) | (p.y > hi.y ? kCodeTop : 0u) |
               (p.z > hi.z ? kCodeNear : 0u) | (p.z < lo.z ? kCodeFar : 0u);
    }
    // The six faces as planes n·p + d ≤ 0 (outward n), in code-bit order.
    std::array<Plane3d, 6> planes() const {
        return {{{{-1, 0, 0}, lo.x},
                 {{1, 0, 0}, -hi.x},
                 {{0, -1, 0}, lo.y},
                 {{0, 1, 0}, -hi.y},
                 {{0, 0, 1}, -hi.z},
                 {{0, 0, -1}, lo.z}}};
    }
};

// #22 (2): the truncated pyramid of vision. The centre of projection is on the z axis at
// z = zCentre, the viewer looks down −z, the near plane is z = zNear and the far plane z = zFar
// (zFar < zNear < zCentre); the side planes pass through the centre and the far window's edges
// x = xLeft, x = xRight, y = yBottom, y = yTop at z = zFar. The notes' functions:
//   f_R = x − z·α1 − α2, α1 = xRight / (zFar − zCentre), α2 = −α1·zCentre  (> 0: outside)
//   f_L = x − z·β1 − β2 with xLeft (< 0: outside), f_T, f_B likewise with y,
//   f_N = z − zNear (> 0: outside, nearer than the near plane), f_F = z − zFar (< 0: outside).
// (The OCR names near and top both "B"; the signs are those marked with * in #22.)
struct ViewPyramid3d {
    double zCentre = 1;
    double zNear = 0;
    double zFar = -1;
    double xLeft = -1;
    double xRight = 1;
    double yBottom = -1;
    double yTop = 1;

    bool valid() const {
        return std::isfinite(zCentre + zNear + zFar + xLeft + xRight + yBottom + yTop) &&
               zFar < zNear && zNear < zCentre && xLeft < xRight && yBottom < yTop;
    }
    // The notes' slopes: a side plane is x = z·k1 + k2 with k2 = −k1·zCentre.
    double slope(double edge) const { return edge / (zFar - zCentre); }
    unsigned code(const Vec3d& p) const {
        const double dz = p.z - zCentre; // the pyramid's x at depth z is dz·slope(edge)
        const double fL = p.x - dz * slope(xLeft), fR = p.x - dz * slope(xRight);
        const double fB = p.y - dz * slope(yBottom), fT = p.y - dz * slope(yTop);
        return (fL < 0 ? kCodeLeft : 0u) | (fR > 0 ? kCodeRight : 0u) |
               (fB < 0 ? kCodeBottom : 0u) | (fT > 0 ? kCodeTop : 0u) |
               (p.z - zNear > 0 ? kCodeNear : 0u) | (p.z - zFar < 0 ? kCodeFar : 0u);
    }
    // The six faces as planes n·p + d ≤ 0 (outward n), in code-bit order.
    std::array<Plane3d, 6> planes() const {
        const double l = slope(xLeft), r = slope(xRight), b = slope(yBottom), t = slope(yTop);
        return {{{{-1, 0, l}, -l * zCentre},
                 {{1, 0, -r}, r * zCentre},
                 {{0, -1, b}, -b * zCentre},
                 {{0, 1, -t}, t * zCentre},
                 {{0, 0, 1}, -zNear},
                 {{0, 0, -1}, zFar}}};
    }
};

} // namespace sightline

// #23: the 3D Cyrus-Beck algorithm is the 2D one (#16) with three-component vectors: for each
// face, W = n_in·(P1 − f) and D = n_in·(P2 − P1) with the inner normal n_in and a point f of
// the face; here n_in·(P − f) is −(n·P + d) for the outward plane n·P + d = 0.
#include "hsr/CyrusBeck3d.h"

#include <algorithm>

namespace sightline {

Clip3dResult clipCyrusBeck3d(std::span<const Plane3d> planes, const Segment3d& segment) {
    Clip3dResult result;
    if (!isFinite(segment.a) || !isFinite(segment.b)) {
        return result;
    }
    const Vec3d dir = segment.b - segment.a;
    double tLower = 0, tUpper = 1;
    for (const Plane3d& p : planes) {
        if (!isFinite(p.n) || !std::isfinite(p.d) || p.n == Vec3d(0.0)) {
            return result;
        }
        const double w = -p.eval(segment.a);
        const double d = -glm::dot(p.n, dir);
        if (d == 0) {
            if (w < 0) {
                return result; // parallel to the face and outside it
            }
            continue;
        }
        const double t = -w / d;
        if (d > 0) {
            tLower = std::max(tLower, t); // entering through this face
        } else {
            tUpper = std::min(tUpper, t); // leaving through it
        }
        if (tLower > tUpper) {
            return result;
        }
    }
    result.visible = true;
    result.t0 = tLower;
    result.t1 = tUpper;
    result.part = {segment.a + tLower * dir, segment.a + tUpper * dir};
    if (tLower == 0) {
        result.part.a = segment.a; // ends that are inside stay bit for bit
    }
    if (tUpper == 1) {
        result.part.b = segment.b;
    }
    return result;
}

} // namespace sightline

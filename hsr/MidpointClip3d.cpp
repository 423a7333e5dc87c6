// #22: the 3D midpoint algorithm is the 2D one (#15) with a third coordinate and 6-bit codes.
// Pieces are kept on a fixed stack, nearest-a first: a piece is accepted or dropped by its end
// codes, else halved (a one-bit shift in the hardware the notes have in mind) until it is
// shorter than epsilon. The volume is convex, so the accepted pieces form one interval.
#include "hsr/MidpointClip3d.h"

#include <array>
#include <limits>
#include <stdexcept>

namespace sightline {

namespace {

// Below this many halvings a piece is 2^-kMaxLevel of the segment: shorter than any epsilon
// worth asking for, so it is decided as "small" (the bound keeps the stack fixed-size).
constexpr int kMaxLevel = 160;

template <typename Volume>
Clip3dResult clipMidpoint(const Volume& volume, const Segment3d& s, double epsilon) {
    if (!(epsilon > 0)) {
        throw std::invalid_argument("midpoint clipping: epsilon must be positive");
    }
    Clip3dResult result;
    if (!volume.valid() || !isFinite(s.a) || !isFinite(s.b)) {
        return result;
    }
    struct Piece {
        Vec3d a;
        Vec3d b;
        double ta;
        double tb;
        unsigned ca;
        unsigned cb;
        int level;
    };
    // Depth first, the half nearer a on top: at most one pending sibling per level.
    std::array<Piece, kMaxLevel + 2> stack;
    std::size_t top = 0;
    stack[top++] = {s.a, s.b, 0.0, 1.0, volume.code(s.a), volume.code(s.b), 0};
    double tLow = std::numeric_limits<double>::infinity();
    double tHigh = -std::numeric_limits<double>::infinity();
    const double eps2 = epsilon * epsilon;
    while (top > 0) {
        const Piece p = stack[--top];
        if ((p.ca & p.cb) != 0) {
            continue; // trivially invisible: both ends beyond one plane
        }
        bool accept = (p.ca | p.cb) == 0; // trivially visible
        if (!accept) {
            const Vec3d d = p.b - p.a;
            const Vec3d mid = (p.a + p.b) * 0.5;
            // Adjacent doubles cannot be split, whatever epsilon asks for.
            const bool small =
                glm::dot(d, d) <= eps2 || mid == p.a || mid == p.b || p.level >= kMaxLevel;
            if (small) {
                // A visible end is within epsilon of the exact boundary point; with both ends
                // outside, less than epsilon of the piece can be visible.
                accept = p.ca == 0 || p.cb == 0;
                if (!accept) {
                    continue;
                }
            } else {
                const double tm = 0.5 * (p.ta + p.tb);
                const unsigned cm = volume.code(mid);
                stack[top++] = {mid, p.b, tm, p.tb, cm, p.cb, p.level + 1};
                stack[top++] = {p.a, mid, p.ta, tm, p.ca, cm, p.level + 1};
                continue;
            }
        }
        if (p.ta < tLow) {
            tLow = p.ta;
            result.part.a = p.a;
        }
        if (p.tb > tHigh) {
            tHigh = p.tb;
            result.part.b = p.b;
        }
    }
    if (tLow <= tHigh) {
        result.visible = true;
        result.t0 = tLow;
        result.t1 = tHigh;
    }
    return result;
}

} // namespace

Clip3dResult clipMidpoint3d(const ClipBox3d& box, const Segment3d& segment, double epsilon) {
    return clipMidpoint(box, segment, epsilon);
}

Clip3dResult clipMidpoint3d(const ViewPyramid3d& pyramid, const Segment3d& segment,
                            double epsilon) {
    return clipMidpoint(pyramid, segment, epsilon);
}

} // namespace sightline

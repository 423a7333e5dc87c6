// Exact integer predicates on a grid (for #19 Weiler-Atherton): coordinates are int64 below
// 2^40 in magnitude, so every difference fits in 41 bits and every cross or dot product of two
// differences in 83 bits of an __int128, exactly. Orientation, "strictly between" on a line,
// and angular order of directions around a point are decided without rounding.
#pragma once

#include <boost/multiprecision/cpp_int.hpp>

#include <compare>
#include <cstdint>

namespace sightline::grid {

using i64 = std::int64_t;
__extension__ typedef __int128 i128;

struct GridPoint {
    i64 x = 0;
    i64 y = 0;
    friend auto operator<=>(const GridPoint&, const GridPoint&) = default;
};

inline i128 cross(i64 ax, i64 ay, i64 bx, i64 by) {
    return i128(ax) * by - i128(ay) * bx;
}
inline i128 dot(i64 ax, i64 ay, i64 bx, i64 by) {
    return i128(ax) * bx + i128(ay) * by;
}
inline int sign(i128 v) {
    return v > 0 ? 1 : v < 0 ? -1 : 0;
}
inline int orient(const GridPoint& a, const GridPoint& b, const GridPoint& c) {
    return sign(cross(b.x - a.x, b.y - a.y, c.x - a.x, c.y - a.y));
}
// p strictly between a and b on the (known) line through them.
inline bool strictlyBetween(const GridPoint& a, const GridPoint& b, const GridPoint& p) {
    return dot(p.x - a.x, p.y - a.y, b.x - a.x, b.y - a.y) > 0 &&
           dot(p.x - b.x, p.y - b.y, a.x - b.x, a.y - b.y) > 0;
}
using i256 = boost::multiprecision::int256_t;

// n1 / d1 < n2 / d2 for d1, d2 > 0 (the products need up to 166 bits).
inline bool fractionLess(i128 n1, i128 d1, i128 n2, i128 d2) {
    return i256(n1) * i256(d2) < i256(n2) * i256(d1);
}

// Angle class of w relative to the reference r: 1 for (0, pi), 0 for 0, -1 for (-pi, 0),
// -2 for straight back (treated as the smallest angle, -pi).
inline int angleClass(i64 rx, i64 ry, i64 wx, i64 wy) {
    const i128 c = cross(rx, ry, wx, wy);
    if (c > 0) {
        return 1;
    }
    if (c < 0) {
        return -1;
    }
    return dot(rx, ry, wx, wy) > 0 ? 0 : -2;
}

// Whether the counter-clockwise angle from r to w1 is smaller than from r to w2, angles taken
// in [-pi, pi) with straight back as -pi.
inline bool angleLess(i64 rx, i64 ry, i64 w1x, i64 w1y, i64 w2x, i64 w2y) {
    const int c1 = angleClass(rx, ry, w1x, w1y);
    const int c2 = angleClass(rx, ry, w2x, w2y);
    if (c1 != c2) {
        return c1 < c2;
    }
    if (c1 == 0 || c1 == -2) {
        return false;
    }
    return cross(w1x, w1y, w2x, w2y) > 0;
}

// Whether w1 comes before w2 turning clockwise from r (angles in (0, 2 pi) clockwise).
inline bool cwLess(i64 rx, i64 ry, i64 w1x, i64 w1y, i64 w2x, i64 w2y) {
    // Clockwise angle from r to w equals the counter-clockwise angle from w to r; rank by
    // the counter-clockwise angle from r (in [0, 2 pi)), reversed.
    const auto ccwRank = [&](i64 wx, i64 wy) {
        const i128 c = cross(rx, ry, wx, wy);
        const i128 d = dot(rx, ry, wx, wy);
        if (c == 0 && d > 0) {
            return 0; // angle 0 (not used: shared)
        }
        if (c > 0) {
            return 1; // (0, pi)
        }
        if (c == 0) {
            return 2; // pi
        }
        return 3; // (pi, 2 pi)
    };
    const int k1 = ccwRank(w1x, w1y);
    const int k2 = ccwRank(w2x, w2y);
    if (k1 != k2) {
        return k1 > k2; // larger ccw angle = smaller cw angle
    }
    if (k1 == 2 || k1 == 0) {
        return false;
    }
    return cross(w1x, w1y, w2x, w2y) < 0; // w1 ccw-after w2 within the same half
}

} // namespace sightline::grid

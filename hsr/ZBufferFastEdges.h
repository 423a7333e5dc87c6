// What every kernel of the fast Z-buffer (hsr/ZBufferFastKernel.h) shares: the exact edge
// functions of a snapped triangle and its candidate box clipped to a tile. Internal to the
// kernel files.
#pragma once

#include "hsr/Coverage.h"
#include "hsr/ZBufferFastKernel.h"

#include <algorithm>
#include <cstdint>

namespace sightline::zfast {

// The edge functions of hsr/Coverage.h from the snapped vertices, with the top-left bias
// folded into c: a centre p is covered when a·p.x + b·p.y + c ≥ 0 for all three edges.
struct Edges {
    std::int64_t a[3], b[3], c[3];
};

inline Edges edgesOf(const SnappedTriangle& s) {
    const std::int64_t x[3] = {s.x[0], s.x[1], s.x[2]};
    const std::int64_t y[3] = {s.y[0], s.y[1], s.y[2]};
    const std::int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    const std::int64_t sign = area > 0 ? 1 : -1; // E > 0 inside for either winding
    Edges e{};
    for (int k = 0; k < 3; ++k) {
        const int n = (k + 1) % 3;
        const std::int64_t dx = x[n] - x[k], dy = y[n] - y[k];
        e.a[k] = -sign * dy;
        e.b[k] = sign * dx;
        // Top-left rule: a centre on a left edge (a > 0) or top edge (a = 0, b > 0) is
        // covered, on any other edge not: E ≥ 0 there, E ≥ 1 elsewhere.
        const std::int64_t bias = (e.a[k] > 0 || (e.a[k] == 0 && e.b[k] > 0)) ? 0 : 1;
        e.c[k] = sign * (dy * x[k] - dx * y[k]) - bias;
    }
    return e;
}

// The candidate box clipped to the tile; false when they do not meet.
inline bool clipToTile(const SnappedTriangle& s, const TileTarget& tile, int& x0, int& y0, int& x1,
                       int& y1) {
    x0 = std::max(s.x0, tile.x0);
    y0 = std::max(s.y0, tile.y0);
    x1 = std::min(s.x1, tile.x1);
    y1 = std::min(s.y1, tile.y1);
    return x0 < x1 && y0 < y1;
}

} // namespace sightline::zfast

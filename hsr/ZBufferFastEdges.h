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

// Out of line (hsr/ZBufferFastKernel.cpp): inlined into the scalar kernel it made the bunny's
// visibility about 10 % slower (docs/performance.md, "#10: the visibility kernels").
Edges edgesOf(const SnappedTriangle& s);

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

// What every kernel of the fast Z-buffer (hsr/ZBufferFastKernel.h) shares: the exact edge
// functions of a snapped triangle and its candidate box clipped to a tile. Internal to the
// kernel files.
#pragma once

#include "hsr/Coverage.h"
#include "hsr/ZBufferFastKernel.h"

#include <algorithm>
#include <cmath>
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

// One row's edge set-up for the SIMD row kernels: the three edge functions at the row's centre
// height without the x term (`row`, exact: integers below 2^53), and the pixels [from, to) the
// row's span can cover, widened by a pixel: the edge functions decide the pixels exactly, this
// only skips whole groups of eight that cannot be covered. A narrow box (one group of eight
// covers its row anyway) keeps [x0, x1). `inverseA`: 1/a of each edge with a ≠ 0 (unused when
// narrow). False when nothing of the row can be covered.
struct RowSpan {
    double row[3];
    int from, to;
};

inline bool rowSpan(const Edges& e, const double (&inverseA)[3], bool narrow, int j, int x0, int x1,
                    RowSpan& span) {
    constexpr double kGrid = double(kCoverageSubpixels);
    const double py = double(TriangleCoverage::centre(j));
    span.from = x0;
    span.to = x1;
    for (int k = 0; k < 3; ++k) {
        span.row[k] = double(e.b[k]) * py + double(e.c[k]);
        if (narrow) {
            continue;
        }
        if (e.a[k] == 0) {
            if (span.row[k] < 0) {
                span.to = span.from;
            }
            continue;
        }
        // E = a·px + row = 0 at px*, pixel i* = (px* − 128) / 256.
        const double at = std::clamp((-span.row[k] * inverseA[k] - 0.5 * kGrid) / kGrid, -1e9, 1e9);
        const int edgePixel = int(std::floor(at));
        if (e.a[k] > 0) {
            span.from = std::max(span.from, edgePixel);
        } else {
            span.to = std::min(span.to, edgePixel + 2);
        }
    }
    return span.from < span.to;
}

} // namespace sightline::zfast

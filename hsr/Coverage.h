// Which pixels a projected triangle covers, decided exactly, for every image-space method
// (docs/hsr.md "Coverage"): pixel (i, j) is covered when its centre (i + 0.5, j + 0.5) lies
// inside the triangle; a centre exactly on an edge follows the top-left rule of raster/'s
// fills: it belongs to a left edge (interior towards +x) or a top edge (horizontal, interior
// towards +y, y growing downwards), not to a right or bottom one. So triangles sharing an edge
// cover each pixel centre on it exactly once, and no pixel twice.
//
// Exactness: vertices are snapped to the same 1/256-pixel grid as raster/ (kFillSubpixels)
// and the edge functions are evaluated in 64-bit integers at the centres, so the decision
// does not depend on the order triangles are drawn in or on the method. Raster coordinates
// are bounded by the pipeline's guard band (|x|, |y| <= 16386), so every product fits.
#pragma once

#include "hsr/PolygonPipeline.h"

#include <cmath>
#include <cstdint>

namespace sightline {

inline constexpr std::int64_t kCoverageSubpixels = 256;

// E(p) = a·p.x + b·p.y + c at a point p on the subpixel grid: > 0 inside, 0 on the edge.
struct EdgeFunction {
    std::int64_t a = 0, b = 0, c = 0;
    std::int64_t bias = 0; // 0 for a top or left edge (a centre on it is covered), else 1
    std::int64_t at(std::int64_t px, std::int64_t py) const { return a * px + b * py + c; }
};

struct TriangleCoverage {
    EdgeFunction edge[3];
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0; // candidate pixels [x0, x1) × [y0, y1), inside the image

    // The grid coordinate of pixel i's centre.
    static std::int64_t centre(int i) {
        return std::int64_t(i) * kCoverageSubpixels + kCoverageSubpixels / 2;
    }
    bool covers(int i, int j) const {
        const std::int64_t px = centre(i), py = centre(j);
        return edge[0].at(px, py) >= edge[0].bias && edge[1].at(px, py) >= edge[1].bias &&
               edge[2].at(px, py) >= edge[2].bias;
    }
};

inline std::int64_t snapToGrid(double v) {
    return std::llround(v * double(kCoverageSubpixels));
}

// Sets up the edge functions of `t` on a width × height image. False when the snapped
// triangle has no area or no candidate pixel (nothing to draw).
inline bool setupCoverage(const ProjectedTriangle& t, int width, int height,
                          TriangleCoverage& out) {
    std::int64_t x[3], y[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = snapToGrid(t.raster[k].x);
        y[k] = snapToGrid(t.raster[k].y);
    }
    const std::int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    if (area == 0) {
        return false;
    }
    const std::int64_t s = area > 0 ? 1 : -1; // so that E > 0 inside for either winding
    for (int k = 0; k < 3; ++k) {
        const int n = (k + 1) % 3;
        const std::int64_t dx = x[n] - x[k], dy = y[n] - y[k];
        EdgeFunction& e = out.edge[k];
        e.a = -s * dy;
        e.b = s * dx;
        e.c = s * (dy * x[k] - dx * y[k]);
        // (a, b) points into the triangle: left edges have a > 0, top edges a = 0 and b > 0.
        e.bias = (e.a > 0 || (e.a == 0 && e.b > 0)) ? 0 : 1;
    }
    // Pixels whose centre can lie in the box of the snapped vertices.
    auto firstCentreAtOrAbove = [](std::int64_t v) { // smallest i with centre(i) >= v
        const std::int64_t q = v - kCoverageSubpixels / 2;
        return q >= 0 ? (q + kCoverageSubpixels - 1) / kCoverageSubpixels
                      : -((-q) / kCoverageSubpixels);
    };
    const std::int64_t minX = std::min({x[0], x[1], x[2]}), maxX = std::max({x[0], x[1], x[2]});
    const std::int64_t minY = std::min({y[0], y[1], y[2]}), maxY = std::max({y[0], y[1], y[2]});
    out.x0 = int(std::max<std::int64_t>(0, firstCentreAtOrAbove(minX)));
    out.y0 = int(std::max<std::int64_t>(0, firstCentreAtOrAbove(minY)));
    out.x1 = int(std::min<std::int64_t>(width, firstCentreAtOrAbove(maxX + 1)));
    out.y1 = int(std::min<std::int64_t>(height, firstCentreAtOrAbove(maxY + 1)));
    return out.x0 < out.x1 && out.y0 < out.y1;
}

} // namespace sightline

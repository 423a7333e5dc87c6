// The fast Z-buffer's per-tile kernels: see ZBufferFastKernel.h.
#include "hsr/ZBufferFastKernel.h"

#include "hsr/ZBufferFastEdges.h"

namespace sightline {

namespace zfast {

[[gnu::noinline]] Edges edgesOf(const SnappedTriangle& s) {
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

} // namespace zfast

#if SIGHTLINE_ZFAST_SIMD == 256
bool drawTriangleSimd(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                      const TileTarget& tile, KernelCounts& counts) {
    return avx2::drawTriangleRow(s, invZ, t, tile, counts);
}
#endif

bool drawTriangleScalar(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                        const TileTarget& tile, KernelCounts& counts) {
    int x0, y0, x1, y1;
    if (!zfast::clipToTile(s, tile, x0, y0, x1, y1)) {
        return false;
    }
    const zfast::Edges e = zfast::edgesOf(s);
    bool any = false;
    for (int j = y0; j < y1; ++j) {
        const std::int64_t py = TriangleCoverage::centre(j);
        const double y = j + 0.5;
        std::uint32_t* id = tile.id + tile.rowStart(j);
        float* depth = tile.depth + tile.rowStart(j);
        for (int i = x0; i < x1; ++i) {
            const std::int64_t px = TriangleCoverage::centre(i);
            bool inside = true;
            for (int k = 0; k < 3; ++k) {
                inside = inside && e.a[k] * px + e.b[k] * py + e.c[k] >= 0;
            }
            if (!inside) {
                continue;
            }
            any = true;
            ++counts.tested;
            const double w = invZ.at(i + 0.5, y);
            if (!(w > 0)) {
                continue; // inside only through the snapping, at the eye
            }
            const float z = float(1.0 / w);
            const std::size_t at = std::size_t(i - tile.originX);
            if (!(z < depth[at])) {
                continue;
            }
            depth[at] = z;
            id[at] = t;
            ++counts.written;
        }
    }
    return any;
}

} // namespace sightline

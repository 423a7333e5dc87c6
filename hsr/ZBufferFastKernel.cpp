// The fast Z-buffer's per-tile kernels: see ZBufferFastKernel.h.
#include "hsr/ZBufferFastKernel.h"

#include "hsr/ZBufferFastEdges.h"

namespace sightline {
namespace {

// Candidate boxes of at most this many pixels are drawn by the scalar kernel, cheaper there
// than the SIMD set-up (HsrKernel_* micro-benchmarks; a 16-lane stamp kernel for small boxes
// and a lower cut-over measured no faster on the bunny: docs/performance.md).
constexpr int kScalarBoxPixels = 12;

} // namespace

bool drawTriangleFast(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                      const TileTarget& tile, KernelCounts& counts, bool simd) {
#if defined(SIGHTLINE_ZFAST_SIMD)
    if (simd && (s.x1 - s.x0) * (s.y1 - s.y0) > kScalarBoxPixels) {
        return drawTriangleSimd(s, invZ, t, tile, counts);
    }
#endif
    (void)simd;
    return drawTriangleScalar(s, invZ, t, tile, counts);
}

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
        std::uint32_t* id = tile.id + std::size_t(j) * tile.stride;
        float* depth = tile.depth + std::size_t(j) * tile.stride;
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
            if (!(z < depth[i])) {
                continue;
            }
            depth[i] = z;
            id[i] = t;
            ++counts.written;
        }
    }
    return any;
}

} // namespace sightline

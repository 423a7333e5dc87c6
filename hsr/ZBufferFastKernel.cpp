// The fast Z-buffer's per-tile kernels: see ZBufferFastKernel.h.
#include "hsr/ZBufferFastKernel.h"

#include "hsr/Coverage.h"

#include <algorithm>
#include <bit>
#include <cmath>

#if defined(SIGHTLINE_ZFAST_SIMD)
#include <immintrin.h>
#endif

namespace sightline {
namespace {

// The edge functions of hsr/Coverage.h from the snapped vertices, with the top-left bias
// folded into c: a centre p is covered when a·p.x + b·p.y + c ≥ 0 for all three edges.
struct Edges {
    std::int64_t a[3], b[3], c[3];
};

Edges edgesOf(const SnappedTriangle& s) {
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
bool clipToTile(const SnappedTriangle& s, const TileTarget& tile, int& x0, int& y0, int& x1,
                int& y1) {
    x0 = std::max(s.x0, tile.x0);
    y0 = std::max(s.y0, tile.y0);
    x1 = std::min(s.x1, tile.x1);
    y1 = std::min(s.y1, tile.y1);
    return x0 < x1 && y0 < y1;
}

} // namespace

bool drawTriangleScalar(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                        const TileTarget& tile, KernelCounts& counts) {
    int x0, y0, x1, y1;
    if (!clipToTile(s, tile, x0, y0, x1, y1)) {
        return false;
    }
    const Edges e = edgesOf(s);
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

#if defined(SIGHTLINE_ZFAST_SIMD)

bool drawTriangleSimd(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                      const TileTarget& tile, KernelCounts& counts) {
    int x0, y0, x1, y1;
    if (!clipToTile(s, tile, x0, y0, x1, y1)) {
        return false;
    }
    const Edges e = edgesOf(s);
    constexpr double kGrid = double(kCoverageSubpixels);
    const __m512d lane = _mm512_set_pd(7, 6, 5, 4, 3, 2, 1, 0);
    const __m512d laneGrid = _mm512_mul_pd(lane, _mm512_set1_pd(kGrid));
    const __m512d zero = _mm512_setzero_pd();
    const __m512d one = _mm512_set1_pd(1.0);
    __m512d ea[3];
    double inverseA[3] = {0, 0, 0};
    const bool narrow = x1 - x0 <= 8;
    for (int k = 0; k < 3; ++k) {
        ea[k] = _mm512_set1_pd(double(e.a[k]));
        if (!narrow && e.a[k] != 0) {
            inverseA[k] = 1.0 / double(e.a[k]);
        }
    }
    const __m512d planeA = _mm512_set1_pd(invZ.a);
    const __m512d planeC = _mm512_set1_pd(invZ.c);
    const __m256i ids = _mm256_set1_epi32(int(t));
    std::uint64_t tested = 0, written = 0;
    for (int j = y0; j < y1; ++j) {
        const double py = double(TriangleCoverage::centre(j));
        double row[3];
        // The row's span, widened by a pixel: the edge functions decide the pixels exactly
        // below, this only skips whole groups of eight that cannot be covered.
        int from = x0, to = x1;
        for (int k = 0; k < 3; ++k) {
            row[k] = double(e.b[k]) * py + double(e.c[k]); // exact: an integer below 2^53
            if (narrow) {
                continue; // one group of eight covers the box's row anyway
            }
            if (e.a[k] == 0) {
                if (row[k] < 0) {
                    to = from;
                }
                continue;
            }
            // E = a·px + row = 0 at px*, pixel i* = (px* − 128) / 256.
            const double at = std::clamp((-row[k] * inverseA[k] - 0.5 * kGrid) / kGrid, -1e9, 1e9);
            const int edgePixel = int(std::floor(at));
            if (e.a[k] > 0) {
                from = std::max(from, edgePixel);
            } else {
                to = std::min(to, edgePixel + 2);
            }
        }
        if (from >= to) {
            continue;
        }
        const __m512d row0 = _mm512_set1_pd(row[0]), row1 = _mm512_set1_pd(row[1]),
                      row2 = _mm512_set1_pd(row[2]);
        const __m512d by = _mm512_set1_pd(invZ.b * (j + 0.5));
        std::uint32_t* id = tile.id + std::size_t(j) * tile.stride;
        float* depth = tile.depth + std::size_t(j) * tile.stride;
        for (int i = from; i < to; i += 8) {
            const __mmask8 inRange =
                to - i >= 8 ? __mmask8(0xFF) : __mmask8((1u << unsigned(to - i)) - 1u);
            const __m512d px =
                _mm512_add_pd(_mm512_set1_pd(double(TriangleCoverage::centre(i))), laneGrid);
            __mmask8 m = _mm512_mask_cmp_pd_mask(inRange, _mm512_fmadd_pd(ea[0], px, row0), zero,
                                                 _CMP_GE_OQ);
            m = _mm512_mask_cmp_pd_mask(m, _mm512_fmadd_pd(ea[1], px, row1), zero, _CMP_GE_OQ);
            m = _mm512_mask_cmp_pd_mask(m, _mm512_fmadd_pd(ea[2], px, row2), zero, _CMP_GE_OQ);
            if (m == 0) {
                continue;
            }
            tested += unsigned(std::popcount(unsigned(m)));
            // 1/z = a·x + b·y + c at the centres, as the notes path evaluates it.
            const __m512d x = _mm512_add_pd(_mm512_set1_pd(i + 0.5), lane);
            const __m512d w = _mm512_add_pd(_mm512_fmadd_pd(planeA, x, by), planeC);
            const __mmask8 front = _mm512_mask_cmp_pd_mask(m, w, zero, _CMP_GT_OQ);
            const __m256 z = _mm512_maskz_cvtpd_ps(front, _mm512_div_pd(one, w));
            const __m256 held = _mm256_maskz_loadu_ps(front, depth + i);
            const __mmask8 nearer = _mm256_mask_cmp_ps_mask(front, z, held, _CMP_LT_OQ);
            _mm256_mask_storeu_ps(depth + i, nearer, z);
            _mm256_mask_storeu_epi32(id + i, nearer, ids);
            written += unsigned(std::popcount(unsigned(nearer)));
        }
    }
    counts.tested += tested;
    counts.written += written;
    return tested > 0;
}

#endif

} // namespace sightline

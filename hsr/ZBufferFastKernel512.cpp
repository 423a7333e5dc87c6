// The fast Z-buffer's AVX-512 row kernel (hsr/ZBufferFastKernel.h): eight pixel centres of a
// row per instruction, in double. The same #32 step 3 as the scalar kernel, bit for bit.
#include "hsr/ZBufferFastKernel.h"

#if SIGHTLINE_ZFAST_SIMD == 512

#include "hsr/ZBufferFastEdges.h"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>

namespace sightline {

bool drawTriangleSimd(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                      const TileTarget& tile, KernelCounts& counts) {
    int x0, y0, x1, y1;
    if (!zfast::clipToTile(s, tile, x0, y0, x1, y1)) {
        return false;
    }
    const zfast::Edges e = zfast::edgesOf(s);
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
        zfast::RowSpan span;
        if (!zfast::rowSpan(e, inverseA, narrow, j, x0, x1, span)) {
            continue;
        }
        const int from = span.from, to = span.to;
        const double* row = span.row;
        const __m512d row0 = _mm512_set1_pd(row[0]), row1 = _mm512_set1_pd(row[1]),
                      row2 = _mm512_set1_pd(row[2]);
        const __m512d by = _mm512_set1_pd(invZ.b * (j + 0.5));
        std::uint32_t* id = tile.id + tile.rowStart(j);
        float* depth = tile.depth + tile.rowStart(j);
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
            // (The masked lanes past the tile are not accessed: no fault, and inside the array.)
            const std::size_t at = std::size_t(i - tile.originX);
            const __m256 held = _mm256_maskz_loadu_ps(front, depth + at);
            const __mmask8 nearer = _mm256_mask_cmp_ps_mask(front, z, held, _CMP_LT_OQ);
            _mm256_mask_storeu_ps(depth + at, nearer, z);
            _mm256_mask_storeu_epi32(id + at, nearer, ids);
            written += unsigned(std::popcount(unsigned(nearer)));
        }
    }
    counts.tested += tested;
    counts.written += written;
    return tested > 0;
}

} // namespace sightline

#endif

// The fast Z-buffer's AVX-512 row kernel (hsr/ZBufferFastKernel.h): eight pixel centres of a
// row per step, in double. The same #32 step 3 as the scalar kernel, bit for bit.
//
// Per step (session 11, as the stamp kernel's cut: few instructions, nothing from memory or
// scalar registers): the three edge functions advance by 8·256·a from the row's first centre
// (exact: every value is an edge function at a centre of the tile, an integer below 2^53, as
// the fma of ZBufferFastKernel.h gives it); covered is "no sign bit set" in their OR (the
// values are never −0: a sum of integers in double is −0 only from two −0, and c, a·px
// are not), the row's end a compare of x, the counters masked adds in vector lanes. The row's
// span (which groups of eight can hold a covered centre, widened by a pixel as
// zfast::rowSpan) from the three edges in one vector; it only skips groups, the edge functions
// decide each centre. A box covered whole (session 13: the bunny's floor tiles) is drawn
// without spans or edge tests (docs/performance.md, "#10: the visibility kernels, part 6").
#include "hsr/ZBufferFastKernel.h"

#if SIGHTLINE_ZFAST_SIMD == 512

#include "hsr/ZBufferFastEdges.h"

#include <immintrin.h>

#include <cstdint>

namespace sightline {

// GCC 12's AVX-512 headers fill the unused source of the unmasked intrinsics with a
// self-initialised "undefined" vector, which -Wmaybe-uninitialized reports (as in
// hsr/ZBufferFastStamp512.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace {

// #32 steps 3a–3b for the centres x (lanes `m`) of one group of eight in a row: 1/z = a·x +
// b·y + c (`by` = b·y) as the notes path evaluates it, z = 1/(1/z) rounded to float, its key
// (z bits, id: one two-source permute of `ids`, the id in every 32-bit lane, and z's bits,
// `interleave` choosing them) kept where smaller than the held
// key at `k` (the order-free test of ZBufferFastKernel.h, which also rejects w ≤ 0); the
// lanes' tested and written tallies. (Masked-off lanes are not accessed.)
[[gnu::always_inline]] inline void depthStep(__m512d planeA, __m512d x, __m512d by, __m512d planeC,
                                             __mmask8 m, std::uint64_t* k, __m512i ids,
                                             __m512i interleave, __m512i& tested,
                                             __m512i& written) {
    const __m512i minusOne = _mm512_set1_epi64(-1);
    tested = _mm512_mask_sub_epi64(tested, m, tested, minusOne);
    const __m512d w = _mm512_add_pd(_mm512_fmadd_pd(planeA, x, by), planeC);
    const __m512i held = _mm512_maskz_loadu_epi64(m, k);
    const __m256 z = _mm512_cvtpd_ps(_mm512_div_pd(_mm512_set1_pd(1.0), w));
    const __m512i key =
        _mm512_permutex2var_epi32(ids, interleave, _mm512_castsi256_si512(_mm256_castps_si256(z)));
    const __mmask8 smaller = _mm512_mask_cmplt_epu64_mask(m, key, held);
    _mm512_mask_storeu_epi64(k, smaller, key);
    written = _mm512_mask_sub_epi64(written, smaller, written, minusOne);
}

} // namespace

bool drawTriangleSimd(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                      const TileTarget& tile, KernelCounts& counts) {
    int x0, y0, x1, y1;
    if (!zfast::clipToTile(s, tile, x0, y0, x1, y1)) {
        return false;
    }
    const zfast::Edges e = zfast::edgesOf(s);
    constexpr double kGrid = double(kCoverageSubpixels);
    // The three edges in lanes 0–2 of four (lane 3: a = b = c = 0, never empty, never a
    // bound): row = b·py + c at the row's centres, `ahead` the pixel where E = 0.
    const __m256d a = _mm256_set_pd(0, double(e.a[2]), double(e.a[1]), double(e.a[0]));
    const __m256d b = _mm256_set_pd(0, double(e.b[2]), double(e.b[1]), double(e.b[0]));
    const __m256d c = _mm256_set_pd(0, double(e.c[2]), double(e.c[1]), double(e.c[0]));
    const __m256d zero4 = _mm256_setzero_pd();
    const __mmask8 left = _mm256_cmp_pd_mask(a, zero4, _CMP_GT_OQ);  // E grows with x
    const __mmask8 right = _mm256_cmp_pd_mask(a, zero4, _CMP_LT_OQ); // E falls with x
    const __mmask8 flat = __mmask8(~(left | right) & 0x7);           // a = 0
    // E = a·px + row = 0 at px* = −row/a, pixel (px* − 128)/256 = −row·(1/(256·a)) − 0.5
    // (rounded; the floor below and the pixel of widening keep the span conservative).
    const __m256d perPixel = _mm256_maskz_div_pd(__mmask8(left | right), _mm256_set1_pd(1.0),
                                                 _mm256_mul_pd(a, _mm256_set1_pd(kGrid)));
    __m256d row = _mm256_fmadd_pd(b, _mm256_set1_pd(double(TriangleCoverage::centre(y0))), c);
    const __m256d rowStep = _mm256_mul_pd(b, _mm256_set1_pd(kGrid)); // exact
    const __m256d half = _mm256_set1_pd(0.5);
    const __m256d lowest = _mm256_set1_pd(double(x0)), highest = _mm256_set1_pd(double(x1));

    const __m512d lane = _mm512_set_pd(7, 6, 5, 4, 3, 2, 1, 0);
    const __m512d laneGrid = _mm512_mul_pd(lane, _mm512_set1_pd(kGrid));
    const __m512d eight = _mm512_set1_pd(8.0);
    const __m512d a0 = _mm512_set1_pd(double(e.a[0])), a1 = _mm512_set1_pd(double(e.a[1])),
                  a2 = _mm512_set1_pd(double(e.a[2]));
    const __m512d groupGrid = _mm512_set1_pd(8 * kGrid);
    const __m512d step0 = _mm512_mul_pd(a0, groupGrid), step1 = _mm512_mul_pd(a1, groupGrid),
                  step2 = _mm512_mul_pd(a2, groupGrid); // exact: below 2^35
    const __m512d planeA = _mm512_set1_pd(invZ.a), planeC = _mm512_set1_pd(invZ.c);
    const __m512i ids = _mm512_set1_epi32(int(t));
    const __m512i interleave =
        _mm512_set_epi32(23, 0, 22, 0, 21, 0, 20, 0, 19, 0, 18, 0, 17, 0, 16, 0);
    __m512i tested = _mm512_setzero_si512(), written = _mm512_setzero_si512();
    std::uint64_t* const key = tile.key;
    const std::size_t stride = tile.stride;
    const int originX = tile.originX;
    std::size_t rowAt = tile.rowStart(y0);
    // A box whose four corner centres are inside every edge is covered whole (E is linear:
    // its least value over the box's centres is at a corner; exact, as the row values): every
    // row then draws [x0, x1) without spans or edge tests (large triangles' inner tiles, as
    // the bunny's floor).
    const __m256d top = row;
    const __m256d bottom =
        _mm256_fmadd_pd(b, _mm256_set1_pd(double(TriangleCoverage::centre(y1 - 1))), c);
    const __m256d leftX = _mm256_set1_pd(double(TriangleCoverage::centre(x0)));
    const __m256d rightX = _mm256_set1_pd(double(TriangleCoverage::centre(x1 - 1)));
    const __m256d corners = _mm256_min_pd(
        _mm256_min_pd(_mm256_fmadd_pd(a, leftX, top), _mm256_fmadd_pd(a, rightX, top)),
        _mm256_min_pd(_mm256_fmadd_pd(a, leftX, bottom), _mm256_fmadd_pd(a, rightX, bottom)));
    if (_mm256_cmp_pd_mask(corners, zero4, _CMP_LT_OQ) == 0) {
        const __m512d limit = _mm512_set1_pd(double(x1));
        for (int j = y0; j < y1; ++j, rowAt += stride) {
            __m512d x = _mm512_add_pd(_mm512_set1_pd(x0 + 0.5), lane);
            const __m512d by = _mm512_set1_pd(invZ.b * (j + 0.5));
            std::uint64_t* const k = key + rowAt + std::size_t(x0 - originX);
            for (int i = 0; i < x1 - x0; i += 8) {
                const __mmask8 m = _mm512_cmp_pd_mask(x, limit, _CMP_LT_OQ);
                depthStep(planeA, x, by, planeC, m, k + i, ids, interleave, tested, written);
                x = _mm512_add_pd(x, eight);
            }
        }
        const auto testedCount = std::uint64_t(_mm512_reduce_add_epi64(tested));
        counts.tested += testedCount;
        counts.written += std::uint64_t(_mm512_reduce_add_epi64(written));
        return testedCount > 0;
    }
    for (int j = y0; j < y1; ++j, rowAt += stride, row = _mm256_add_pd(row, rowStep)) {
        // The span: the largest left-edge pixel, the smallest right-edge pixel + 2, within
        // [x0, x1); a flat edge negative on the row covers nothing of it.
        if (_mm256_mask_cmp_pd_mask(flat, row, zero4, _CMP_LT_OQ) != 0) {
            continue;
        }
        const __m256d edgePixel = _mm256_floor_pd(_mm256_fnmsub_pd(row, perPixel, half));
        __m256d from = _mm256_mask_max_pd(lowest, left, lowest, edgePixel);
        __m256d to = _mm256_mask_min_pd(highest, right, highest,
                                        _mm256_add_pd(edgePixel, _mm256_set1_pd(2.0)));
        from = _mm256_max_pd(from, _mm256_permute_pd(from, 0x5));
        to = _mm256_min_pd(to, _mm256_permute_pd(to, 0x5));
        from = _mm256_max_pd(from, _mm256_permute4x64_pd(from, _MM_SHUFFLE(1, 0, 3, 2)));
        to = _mm256_min_pd(to, _mm256_permute4x64_pd(to, _MM_SHUFFLE(1, 0, 3, 2)));
        const int first = int(_mm256_cvtsd_f64(from)), end = int(_mm256_cvtsd_f64(to));
        if (first >= end) {
            continue;
        }
        // The row's first group: its centres' edge functions, x and the depth plane's b·y.
        const __m512d px =
            _mm512_add_pd(_mm512_set1_pd(double(TriangleCoverage::centre(first))), laneGrid);
        __m512d e0 = _mm512_fmadd_pd(a0, px, _mm512_broadcastsd_pd(_mm256_castpd256_pd128(row)));
        __m512d e1 = _mm512_fmadd_pd(
            a1, px, _mm512_broadcastsd_pd(_mm256_castpd256_pd128(_mm256_permute_pd(row, 0x1))));
        __m512d e2 = _mm512_fmadd_pd(a2, px, _mm512_broadcastsd_pd(_mm256_extractf128_pd(row, 1)));
        __m512d x = _mm512_add_pd(_mm512_set1_pd(first + 0.5), lane);
        const __m512d limit = _mm512_set1_pd(double(end));
        const __m512d by = _mm512_set1_pd(invZ.b * (j + 0.5));
        std::uint64_t* const k = key + rowAt + std::size_t(first - originX);
        for (int i = 0; i < end - first; i += 8) {
            const __mmask8 inRange = _mm512_cmp_pd_mask(x, limit, _CMP_LT_OQ);
            const __m512i signs = _mm512_ternarylogic_epi64(
                _mm512_castpd_si512(e0), _mm512_castpd_si512(e1), _mm512_castpd_si512(e2), 0xFE);
            const __mmask8 m = _mm512_mask_cmpge_epi64_mask(inRange, signs, _mm512_setzero_si512());
            e0 = _mm512_add_pd(e0, step0);
            e1 = _mm512_add_pd(e1, step1);
            e2 = _mm512_add_pd(e2, step2);
            const __m512d xHere = x;
            x = _mm512_add_pd(x, eight);
            if (m == 0) {
                continue;
            }
            // (The masked lanes past the span are not accessed: no fault, and inside the array.)
            depthStep(planeA, xHere, by, planeC, m, k + i, ids, interleave, tested, written);
        }
    }
    const auto testedCount = std::uint64_t(_mm512_reduce_add_epi64(tested));
    counts.tested += testedCount;
    counts.written += std::uint64_t(_mm512_reduce_add_epi64(written));
    return testedCount > 0;
}

#pragma GCC diagnostic pop

} // namespace sightline

#endif

// The fast Z-buffer's AVX-512 stamp kernel (hsr/ZBufferFastKernel.h): a candidate box of at
// most 16 pixels across drawn whole, 16 pixel centres per step in 32-bit integer lanes, with
// no branch inside a step that depends on which pixels are covered. The same #32 step 3 as the
// scalar kernel, bit for bit; triangles it cannot take exactly go to the row kernel.
//
// The stamps: a box up to 4 wide is drawn 4 × 4 pixels a step, up to 8 wide 8 × 2, up to 16
// wide 16 × 1 (lane l is column l mod w, row l div w of the stamp; lanes past the box masked
// off). Exactness: the edge function E = a·px + b·py + c (hsr/ZBufferFastEdges.h) at the box's
// first centre is computed in 64-bit integers; at another centre of the box it is that value
// plus 256·(a·col + b·row), which the lanes add in 32-bit integers. Wrapping arithmetic gives
// the true value wherever that value fits 32 bits, and it does in the box when |E| < 2^30 at
// the first centre and |a|, |b| < 2^14 (the triangle spans less than 64 pixels each way): the
// box adds at most 2^8 · 2^14 · (15 + 63) < 2^29 for boxes up to 16 × 64. Lanes outside the
// box may wrap; they are masked off. Depth as in the row kernel: 1/z = a·x + b·y + c in double
// (one fused multiply-add), two halves of eight lanes, one division each, z rounded to float,
// accepted when strictly nearer; the held depths are read and written row by row of the stamp
// with masked loads and stores (masked-off lanes are not accessed).
#include "hsr/ZBufferFastKernel.h"

#if SIGHTLINE_ZFAST_SIMD == 512

#include "hsr/ZBufferFastEdges.h"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cstdint>

namespace sightline {

namespace {

// GCC 12's AVX-512 headers fill the unused source of the unmasked intrinsics with a
// self-initialised "undefined" vector, which -Wmaybe-uninitialized reports (as in
// hsr/TileBins.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

constexpr std::int64_t kMaxCoefficient = std::int64_t(1) << 14;
constexpr std::int64_t kMaxFirstValue = std::int64_t(1) << 30;
constexpr int kMaxStampWidth = 16, kMaxStampHeight = 64;

// The three edge functions at the box's first centre (x0, y0) and their per-pixel steps.
struct StampEdges {
    std::int32_t first[4]; // E at (x0, y0); lane 3 unused
    std::int32_t a[4], b[4];
};

// edgesOf's functions, relative to the box's first centre, the three edges in lanes 0–2;
// false when a value in the box might not fit 32 bits (see the file comment) or a coordinate
// is 2^30 or more from 0 (32-bit differences would not be exact; snapTriangle's never are).
bool stampEdges(const SnappedTriangle& s, int x0, int y0, StampEdges& out) {
    constexpr __mmask8 kEdges = 0x7;
    // Lanes x0 x1 x2 (y0) and y0 y1 y2 (box x0): SnappedTriangle's fields in order.
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.x));
    const __m128i y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.y));
    const __m128i half = _mm_set1_epi32(1 << 30);
    const __mmask8 inRange =
        _mm_mask_cmplt_epu32_mask(kEdges, _mm_add_epi32(x, half), _mm_set1_epi32(INT32_MIN)) &
        _mm_mask_cmplt_epu32_mask(kEdges, _mm_add_epi32(y, half), _mm_set1_epi32(INT32_MIN));
    // Edge k runs from vertex k to vertex k + 1 (mod 3).
    const __m128i dx = _mm_sub_epi32(_mm_shuffle_epi32(x, _MM_SHUFFLE(3, 0, 2, 1)), x);
    const __m128i dy = _mm_sub_epi32(_mm_shuffle_epi32(y, _MM_SHUFFLE(3, 0, 2, 1)), y);
    const std::int64_t area = (std::int64_t(s.x[1]) - s.x[0]) * (std::int64_t(s.y[2]) - s.y[0]) -
                              (std::int64_t(s.y[1]) - s.y[0]) * (std::int64_t(s.x[2]) - s.x[0]);
    // a = −sign·dy, b = sign·dx with sign = 1 for area > 0, else −1 (E > 0 inside for either
    // winding), as edgesOf: negated by (v ^ m) − m with m all ones.
    // (Arithmetic, not a choice of constants: g++ made that a branch, which a soup's random
    // windings mispredict half the time.)
    const std::int32_t negate = -std::int32_t(area > 0);
    const __m128i m = _mm_set1_epi32(negate), notM = _mm_set1_epi32(~negate);
    const __m128i a = _mm_sub_epi32(_mm_xor_si128(dy, m), m);
    const __m128i b = _mm_sub_epi32(_mm_xor_si128(dx, notM), notM);
    const __m128i zero = _mm_setzero_si128();
    const __mmask8 small =
        _mm_mask_cmplt_epu32_mask(kEdges, _mm_or_si128(_mm_abs_epi32(a), _mm_abs_epi32(b)),
                                  _mm_set1_epi32(std::int32_t(kMaxCoefficient)));
    // The top-left rule as in edgesOf: E ≥ 0 on a left or top edge (a > 0, or a = 0 and
    // b > 0), E ≥ 1 elsewhere.
    const __mmask8 topLeft = _mm_cmpgt_epi32_mask(a, zero) |
                             (_mm_cmpeq_epi32_mask(a, zero) & _mm_cmpgt_epi32_mask(b, zero));
    const __m256i bias = _mm256_maskz_set1_epi64(__mmask8(~topLeft), 1);
    // E(p) = a·(px − xk) + b·(py − yk) − bias (edgesOf's a·px + b·py + c) in 64 bits.
    const __m128i toX =
        _mm_sub_epi32(_mm_set1_epi32(std::int32_t(TriangleCoverage::centre(x0))), x);
    const __m128i toY =
        _mm_sub_epi32(_mm_set1_epi32(std::int32_t(TriangleCoverage::centre(y0))), y);
    const __m256i first = _mm256_sub_epi64(
        _mm256_add_epi64(_mm256_mul_epi32(_mm256_cvtepi32_epi64(a), _mm256_cvtepi32_epi64(toX)),
                         _mm256_mul_epi32(_mm256_cvtepi32_epi64(b), _mm256_cvtepi32_epi64(toY))),
        bias);
    const __mmask8 firstFits = _mm256_mask_cmplt_epu64_mask(kEdges, _mm256_abs_epi64(first),
                                                            _mm256_set1_epi64x(kMaxFirstValue));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out.first), _mm256_cvtepi64_epi32(first));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out.a), a);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out.b), b);
    return (inRange & small & firstFits) == kEdges;
}

// The held values of the stamp's lanes in `mask` (others 0), row r of the stamp at
// rows[r] + x.
template <int kCols>
__m512 loadStamp(float* const* rows, __mmask16 mask) {
    if constexpr (kCols == 16) {
        return _mm512_maskz_loadu_ps(mask, rows[0]);
    } else if constexpr (kCols == 8) {
        const __m256 r0 = _mm256_maskz_loadu_ps(__mmask8(mask), rows[0]);
        const __m256 r1 = _mm256_maskz_loadu_ps(__mmask8(mask >> 8), rows[1]);
        return _mm512_insertf32x8(_mm512_zextps256_ps512(r0), r1, 1);
    } else {
        const __m128 r0 = _mm_maskz_loadu_ps(__mmask8(mask & 0xF), rows[0]);
        const __m128 r1 = _mm_maskz_loadu_ps(__mmask8((mask >> 4) & 0xF), rows[1]);
        const __m128 r2 = _mm_maskz_loadu_ps(__mmask8((mask >> 8) & 0xF), rows[2]);
        const __m128 r3 = _mm_maskz_loadu_ps(__mmask8((mask >> 12) & 0xF), rows[3]);
        const __m256 lo = _mm256_insertf128_ps(_mm256_zextps128_ps256(r0), r1, 1);
        const __m256 hi = _mm256_insertf128_ps(_mm256_zextps128_ps256(r2), r3, 1);
        return _mm512_insertf32x8(_mm512_zextps256_ps512(lo), hi, 1);
    }
}

// Stores the lanes of `v` in `mask` to the stamp's rows (float or 32-bit id alike).
template <int kCols, typename T>
void storeStamp(T* const* rows, __mmask16 mask, __m512i v) {
    if constexpr (kCols == 16) {
        _mm512_mask_storeu_epi32(rows[0], mask, v);
    } else if constexpr (kCols == 8) {
        _mm256_mask_storeu_epi32(rows[0], __mmask8(mask), _mm512_castsi512_si256(v));
        _mm256_mask_storeu_epi32(rows[1], __mmask8(mask >> 8), _mm512_extracti32x8_epi32(v, 1));
    } else {
        _mm_mask_storeu_epi32(rows[0], __mmask8(mask & 0xF), _mm512_castsi512_si128(v));
        _mm_mask_storeu_epi32(rows[1], __mmask8((mask >> 4) & 0xF),
                              _mm512_extracti32x4_epi32(v, 1));
        _mm_mask_storeu_epi32(rows[2], __mmask8((mask >> 8) & 0xF),
                              _mm512_extracti32x4_epi32(v, 2));
        _mm_mask_storeu_epi32(rows[3], __mmask8((mask >> 12) & 0xF),
                              _mm512_extracti32x4_epi32(v, 3));
    }
}

// The box [x0, x1) × [y0, y1) (x1 − x0 ≤ kCols) in stamps of kCols × 16 / kCols pixels.
template <int kCols>
bool drawStamps(const StampEdges& e, const InverseDepthPlane& invZ, std::uint32_t t,
                const TileTarget& tile, int x0, int y0, int x1, int y1, KernelCounts& counts) {
    constexpr int kRows = 16 / kCols;
    constexpr int kShift = std::countr_zero(unsigned(kCols));
    const __m512i lane = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
    const __m512i col = _mm512_and_si512(lane, _mm512_set1_epi32(kCols - 1));
    const __m512i row = _mm512_srli_epi32(lane, kShift);
    constexpr std::int32_t kGrid = std::int32_t(kCoverageSubpixels);
    __m512i edge[3], step[3];
    for (int k = 0; k < 3; ++k) {
        // Products wrap where they do not fit; the box's lanes come out exact (file comment).
        const __m512i across = _mm512_mullo_epi32(_mm512_set1_epi32(e.a[k] * kGrid), col);
        const __m512i down = _mm512_mullo_epi32(_mm512_set1_epi32(e.b[k] * kGrid), row);
        edge[k] = _mm512_add_epi32(_mm512_set1_epi32(e.first[k]), _mm512_add_epi32(across, down));
        step[k] = _mm512_set1_epi32(e.b[k] * kGrid * kRows);
    }
    const __mmask16 inColumns = _mm512_cmplt_epi32_mask(col, _mm512_set1_epi32(x1 - x0));
    // The lanes' centres in double, two halves of eight (lane l: column l mod kCols, row
    // l div kCols).
    auto colOf = [](int l) { return double(l % kCols); };
    auto rowOf = [](int l) { return double(l / kCols); };
    const __m512d left = _mm512_set1_pd(x0 + 0.5);
    const __m512d xLo = _mm512_add_pd(left, _mm512_set_pd(colOf(7), colOf(6), colOf(5), colOf(4),
                                                          colOf(3), colOf(2), colOf(1), colOf(0)));
    const __m512d xHi =
        _mm512_add_pd(left, _mm512_set_pd(colOf(15), colOf(14), colOf(13), colOf(12), colOf(11),
                                          colOf(10), colOf(9), colOf(8)));
    const __m512d rowLo = _mm512_set_pd(rowOf(7), rowOf(6), rowOf(5), rowOf(4), rowOf(3), rowOf(2),
                                        rowOf(1), rowOf(0));
    const __m512d rowHi = _mm512_set_pd(rowOf(15), rowOf(14), rowOf(13), rowOf(12), rowOf(11),
                                        rowOf(10), rowOf(9), rowOf(8));
    const __m512d planeA = _mm512_set1_pd(invZ.a), planeB = _mm512_set1_pd(invZ.b),
                  planeC = _mm512_set1_pd(invZ.c);
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
    const __m512i ids = _mm512_set1_epi32(int(t));
    const std::size_t at = std::size_t(x0 - tile.originX);
    std::uint64_t tested = 0, written = 0;
    for (int j = y0; j < y1; j += kRows) {
        const __mmask16 inRows = _mm512_cmplt_epi32_mask(row, _mm512_set1_epi32(y1 - j));
        const __m512i any = _mm512_or_si512(_mm512_or_si512(edge[0], edge[1]), edge[2]);
        const __mmask16 covered =
            _mm512_mask_cmpge_epi32_mask(inColumns & inRows, any, _mm512_setzero_si512());
        for (int k = 0; k < 3; ++k) {
            edge[k] = _mm512_add_epi32(edge[k], step[k]);
        }
        tested += unsigned(std::popcount(unsigned(covered)));
        // 1/z = a·x + b·y + c at the centres, as the notes path evaluates it.
        const __m512d y = _mm512_set1_pd(j + 0.5);
        const __m512d wLo = _mm512_add_pd(
            _mm512_fmadd_pd(planeA, xLo, _mm512_mul_pd(planeB, _mm512_add_pd(y, rowLo))), planeC);
        const __m512d wHi = _mm512_add_pd(
            _mm512_fmadd_pd(planeA, xHi, _mm512_mul_pd(planeB, _mm512_add_pd(y, rowHi))), planeC);
        const __mmask16 front =
            covered & __mmask16(unsigned(_mm512_cmp_pd_mask(wLo, zero, _CMP_GT_OQ)) |
                                unsigned(_mm512_cmp_pd_mask(wHi, zero, _CMP_GT_OQ)) << 8);
        const __m256 zLo = _mm512_cvtpd_ps(_mm512_div_pd(one, wLo));
        const __m256 zHi = _mm512_cvtpd_ps(_mm512_div_pd(one, wHi));
        const __m512 z = _mm512_insertf32x8(_mm512_zextps256_ps512(zLo), zHi, 1);
        // Rows of the stamp past the box are masked off; their pointers stay in the array.
        float* depthRows[kRows];
        std::uint32_t* idRows[kRows];
        for (int r = 0; r < kRows; ++r) {
            const std::size_t start = tile.rowStart(std::min(j + r, y1 - 1)) + at;
            depthRows[r] = tile.depth + start;
            idRows[r] = tile.id + start;
        }
        const __m512 held = loadStamp<kCols>(depthRows, front);
        const __mmask16 nearer = _mm512_mask_cmp_ps_mask(front, z, held, _CMP_LT_OQ);
        storeStamp<kCols>(depthRows, nearer, _mm512_castps_si512(z));
        storeStamp<kCols>(idRows, nearer, ids);
        written += unsigned(std::popcount(unsigned(nearer)));
    }
    counts.tested += tested;
    counts.written += written;
    return tested > 0;
}

} // namespace

bool drawTriangleStamp(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                       const TileTarget& tile, KernelCounts& counts) {
    int x0, y0, x1, y1;
    if (!zfast::clipToTile(s, tile, x0, y0, x1, y1)) {
        return false;
    }
    StampEdges e;
    if (x1 - x0 > kMaxStampWidth || y1 - y0 > kMaxStampHeight || !stampEdges(s, x0, y0, e)) {
        return drawTriangleSimd(s, invZ, t, tile, counts);
    }
    if (x1 - x0 <= 4) {
        return drawStamps<4>(e, invZ, t, tile, x0, y0, x1, y1, counts);
    }
    if (x1 - x0 <= 8) {
        return drawStamps<8>(e, invZ, t, tile, x0, y0, x1, y1, counts);
    }
    return drawStamps<16>(e, invZ, t, tile, x0, y0, x1, y1, counts);
}

#pragma GCC diagnostic pop

} // namespace sightline

#endif

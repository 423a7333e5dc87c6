// The fast Z-buffer's AVX-512 stamp kernel (hsr/ZBufferFastKernel.h): a candidate box of at
// most 16 pixels across drawn whole, 16 pixel centres per step in 32-bit integer lanes, with
// no branch inside a step that depends on which pixels are covered; a box 17–64 wide as
// strips of 16 columns side by side, each such a box with its own first centre (so exact by
// the argument below; the soup's kernel 7 % faster than handing them to the row kernel,
// docs/performance.md "#10: the visibility kernels, part 6"). The same #32 step 3 as the
// scalar kernel, bit for bit; triangles it cannot take exactly go to the row kernel.
//
// The stamps: a box up to 4 wide is drawn 4 × 4 pixels a step, up to 8 wide 8 × 2, up to 16
// wide 16 × 1 (lane l is column l mod w, row l div w of the stamp; lanes past the box masked
// off). Exactness: the edge function E = a·px + b·py + c (hsr/ZBufferFastEdges.h) at the box's
// first centre is a·(px − xk) + b·(py − yk) − bias, and at another centre of the box that value
// plus 256·(a·col + b·row), all in 32-bit integer lanes. Wrapping arithmetic gives the true
// value wherever that value fits 32 bits, and it does in the box when the first centre is less
// than 2^15 grid units (128 pixels) from every vertex each way and |a|, |b| < 2^14 (the
// triangle spans less than 64 pixels each way): then |E| < 2^30 at the first centre, and the
// box adds at most 2^8 · 2^14 · (15 + 63) < 2^29 for boxes up to 16 × 64. (snapTriangle's boxes
// lie within the triangle's bounds, so every triangle spanning less than 64 pixels passes.)
// Lanes outside the box may wrap; they are masked off. Depth as in the row kernel: 1/z = a·x +
// b·y + c in double (one fused multiply-add), two halves of eight lanes, one division each, z
// rounded to float and made a key with the id (one two-source permute), kept where the key is
// smaller (the order-free test of ZBufferFastKernel.h); the held keys are read and written row
// by row of the stamp with masked loads and stores (masked-off lanes are not accessed).
//
// drawStampChunk draws a run of a bin's entries grouped by stamp class and number of steps
// (session 15): in bin order the class branches and the step loop's exit mispredict on a
// random mix of box sizes (the soup's: about a fifth of its kernel, docs/performance.md
// "#10: the visibility kernels, part 5"); grouped, each class's loop runs on its own entries
// with the step counts sorted. The order-free test makes the keys the same either way (the
// soup's visibility 16–21 % cheaper: docs/performance.md "#10: an order-free depth test and
// grouped drawing"). The grouping pass, which loads 16 entries' boxes into vector lanes
// anyway, also computes their clipped boxes and stampEdges' values there, 16 at a time (the
// same 32-bit operations), so the drawing loop of a stamp class only broadcasts them (session
// 16: the soup's visibility 13 % and the bunny's 10 % cheaper, docs/performance.md "#10: the
// stamps' set-up in the grouping pass").
#include "hsr/ZBufferFastKernel.h"

#if SIGHTLINE_ZFAST_SIMD == 512

#include "hsr/ZBufferFastEdges.h"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace sightline {

namespace {

// GCC 12's AVX-512 headers fill the unused source of the unmasked intrinsics with a
// self-initialised "undefined" vector, which -Wmaybe-uninitialized reports (as in
// hsr/TileBins.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

// |a|, |b| below 2^14 and the box's first centre below 2^15 grid units from each vertex each
// way (the file comment).
constexpr std::int64_t kMaxCoefficient = std::int64_t(1) << 14;
constexpr std::int64_t kMaxOffset = 2 * kMaxCoefficient;
constexpr int kMaxStampWidth = 16, kMaxStampHeight = 64;
// Boxes up to this many 16-wide strips are stamped strip by strip.
constexpr int kMaxStripsWide = 4;

// The three edge functions at the box's first centre (x0, y0) and their per-pixel steps,
// edges in lanes 0–2 (lane 3 unused); kept in registers.
struct StampEdges {
    __m128i first; // E at (x0, y0)
    __m128i a, b;
};

// edgesOf's functions, relative to the box's first centre, the three edges in lanes 0–2, all
// in 32-bit lanes; false when a value in the box might not fit 32 bits (see the file comment).
inline bool stampEdges(const SnappedTriangle& s, int x0, int y0, StampEdges& out) {
    constexpr __mmask8 kEdges = 0x7;
    // Lanes x0 x1 x2 (y0) and y0 y1 y2 (box x0): SnappedTriangle's fields in order.
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.x));
    const __m128i y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.y));
    // Edge k runs from vertex k to vertex k + 1 (mod 3); from the box's first centre to
    // vertex k (the centre is below 2^24).
    const __m128i dx = _mm_sub_epi32(_mm_shuffle_epi32(x, _MM_SHUFFLE(3, 0, 2, 1)), x);
    const __m128i dy = _mm_sub_epi32(_mm_shuffle_epi32(y, _MM_SHUFFLE(3, 0, 2, 1)), y);
    const __m128i toX =
        _mm_sub_epi32(_mm_set1_epi32(std::int32_t(TriangleCoverage::centre(x0))), x);
    const __m128i toY =
        _mm_sub_epi32(_mm_set1_epi32(std::int32_t(TriangleCoverage::centre(y0))), y);
    // The bounds of the file comment in one test: |toX|, |toY| < 2^15 and |a|, |b| (|dy|,
    // |dx|) < 2^14 for every edge. These differences wrap in 32 bits where the coordinates are
    // far apart, but a wrapped toX or toY is at least 2^31 − 2^24 in magnitude, so where the
    // test passes they are the true values, and so are dx and dy (differences of two of them).
    const __m128i spans =
        _mm_or_si128(_mm_slli_epi32(_mm_or_si128(_mm_abs_epi32(dx), _mm_abs_epi32(dy)), 1),
                     _mm_or_si128(_mm_abs_epi32(toX), _mm_abs_epi32(toY)));
    const __mmask8 fits =
        _mm_mask_cmplt_epu32_mask(kEdges, spans, _mm_set1_epi32(std::int32_t(kMaxOffset)));
    // Twice the signed area, (x1 − x0)(y2 − y0) − (y1 − y0)(x2 − x0) = dy0·dx2 − dx0·dy2 in
    // lane 0 (exact where `fits`; otherwise unused).
    const __m128i area =
        _mm_sub_epi32(_mm_mullo_epi32(dy, _mm_shuffle_epi32(dx, _MM_SHUFFLE(3, 1, 0, 2))),
                      _mm_mullo_epi32(dx, _mm_shuffle_epi32(dy, _MM_SHUFFLE(3, 1, 0, 2))));
    // a = −sign·dy, b = sign·dx with sign = 1 for area > 0, else −1 (E > 0 inside for either
    // winding), as edgesOf: negated by (v ^ m) − m with m all ones (m: area > 0 in every
    // lane). Arithmetic, not a choice of constants: g++ made that a branch, which a soup's
    // random windings mispredict half the time.
    const __m128i zero = _mm_setzero_si128();
    const __m128i m = _mm_shuffle_epi32(_mm_cmpgt_epi32(area, zero), _MM_SHUFFLE(0, 0, 0, 0));
    const __m128i notM = _mm_xor_si128(m, _mm_set1_epi32(-1));
    const __m128i a = _mm_sub_epi32(_mm_xor_si128(dy, m), m);
    const __m128i b = _mm_sub_epi32(_mm_xor_si128(dx, notM), notM);
    // The top-left rule as in edgesOf: E ≥ 0 on a left or top edge (a > 0, or a = 0 and
    // b > 0), E ≥ 1 elsewhere.
    const __mmask8 topLeft = _mm_cmpgt_epi32_mask(a, zero) |
                             (_mm_cmpeq_epi32_mask(a, zero) & _mm_cmpgt_epi32_mask(b, zero));
    const __m128i bias = _mm_maskz_set1_epi32(__mmask8(~topLeft), 1);
    // E(p) = a·(px − xk) + b·(py − yk) − bias (edgesOf's a·px + b·py + c): below 2^30 where
    // `fits`, the products and sums exact.
    out.first =
        _mm_sub_epi32(_mm_add_epi32(_mm_mullo_epi32(a, toX), _mm_mullo_epi32(b, toY)), bias);
    out.a = a;
    out.b = b;
    return fits == kEdges;
}

// Eight keys of a stamp (half of it) at the tile buffer's elements `at` + the offsets of the
// stamp's rows: 4 × 4 stamps hold two rows of four in a half (offsets of rows 0 and 1, or 2
// and 3), 8 × 2 stamps one row of eight, 16 × 1 stamps eight columns of their row.
template <int kCols>
__m512i loadHalf(const std::uint64_t* at, std::size_t row0, std::size_t row1, __mmask8 mask) {
    if constexpr (kCols == 4) {
        const __m256i r0 = _mm256_maskz_loadu_epi64(mask, at + row0);
        const __m256i r1 = _mm256_maskz_loadu_epi64(__mmask8(mask >> 4), at + row1);
        return _mm512_inserti64x4(_mm512_castsi256_si512(r0), r1, 1);
    } else {
        (void)row1;
        return _mm512_maskz_loadu_epi64(mask, at + row0);
    }
}

// Stores the lanes of `v` in `mask` as loadHalf reads them. The 256-bit stores use the
// mask's low four bits only.
template <int kCols>
void storeHalf(std::uint64_t* at, std::size_t row0, std::size_t row1, __mmask8 mask, __m512i v) {
    if constexpr (kCols == 4) {
        _mm256_mask_storeu_epi64(at + row0, mask, _mm512_castsi512_si256(v));
        _mm256_mask_storeu_epi64(at + row1, __mmask8(mask >> 4), _mm512_extracti64x4_epi64(v, 1));
    } else {
        (void)row1;
        _mm512_mask_storeu_epi64(at + row0, mask, v);
    }
}

// The edge functions of StampEdges, each edge's value in every lane: E at the box's first
// centre and its per-pixel steps a and b.
struct StampBroadcasts {
    __m512i first[3], a[3], b[3];
};

inline StampBroadcasts broadcastsOf(const StampEdges& e) {
    StampBroadcasts out;
    for (int k = 0; k < 3; ++k) {
        // Lane k of each.
        const __m512i pick = _mm512_set1_epi32(k);
        out.first[k] = _mm512_permutexvar_epi32(pick, _mm512_castsi128_si512(e.first));
        out.a[k] = _mm512_permutexvar_epi32(pick, _mm512_castsi128_si512(e.a));
        out.b[k] = _mm512_permutexvar_epi32(pick, _mm512_castsi128_si512(e.b));
    }
    return out;
}

// The box [x0, x1) × [y0, y1) (x1 − x0 ≤ kCols) in stamps of kCols × 16 / kCols pixels.
// Each step's two halves of eight lanes are divided, compared and stored apart (no merge of
// the halves' keys); the held keys are loaded with the box's lanes (masked-off lanes are not
// accessed), independent of the coverage and depth chains.
// Forced inline: with a second call site g++ stops inlining it, and the edges then pass
// through memory (docs/performance.md, "#10: the visibility kernels, part 5").
template <int kCols>
[[gnu::always_inline]] inline bool
drawStamps(const StampBroadcasts& e, const InverseDepthPlane& invZ, std::uint32_t t,
           const TileTarget& tile, int x0, int y0, int x1, int y1, KernelCounts& counts) {
    constexpr int kRows = 16 / kCols;
    constexpr int kShift = std::countr_zero(unsigned(kCols));
    constexpr int kGridShift = std::countr_zero(unsigned(kCoverageSubpixels));
    const __m512i lane = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
    const __m512i col = _mm512_and_si512(lane, _mm512_set1_epi32(kCols - 1));
    const __m512i row = _mm512_srli_epi32(lane, kShift);
    const __m512i colGrid = _mm512_slli_epi32(col, kGridShift);
    const __m512i rowGrid = _mm512_slli_epi32(row, kGridShift);
    __m512i edge[3], step[3];
    for (int k = 0; k < 3; ++k) {
        // Products wrap where they do not fit; the box's lanes come out exact (file comment).
        const __m512i across = _mm512_mullo_epi32(e.a[k], colGrid);
        const __m512i down = _mm512_mullo_epi32(e.b[k], rowGrid);
        edge[k] = _mm512_add_epi32(e.first[k], _mm512_add_epi32(across, down));
        step[k] = _mm512_slli_epi32(e.b[k], kGridShift + std::countr_zero(unsigned(kRows)));
    }
    const __mmask16 inColumns = _mm512_cmplt_epi32_mask(col, _mm512_set1_epi32(x1 - x0));
    // The lanes' centres in double, two halves of eight (lane l: column l mod kCols, row
    // l div kCols); y moves by kRows a step (exact: integers and halves below 2^53).
    auto colOf = [](int l) { return double(l % kCols); };
    auto rowOf = [](int l) { return double(l / kCols); };
    const __m512d left = _mm512_set1_pd(x0 + 0.5);
    const __m512d xLo = _mm512_add_pd(left, _mm512_set_pd(colOf(7), colOf(6), colOf(5), colOf(4),
                                                          colOf(3), colOf(2), colOf(1), colOf(0)));
    const __m512d xHi =
        _mm512_add_pd(left, _mm512_set_pd(colOf(15), colOf(14), colOf(13), colOf(12), colOf(11),
                                          colOf(10), colOf(9), colOf(8)));
    const __m512d top = _mm512_set1_pd(y0 + 0.5);
    __m512d yLo = _mm512_add_pd(top, _mm512_set_pd(rowOf(7), rowOf(6), rowOf(5), rowOf(4), rowOf(3),
                                                   rowOf(2), rowOf(1), rowOf(0)));
    __m512d yHi = _mm512_add_pd(top, _mm512_set_pd(rowOf(15), rowOf(14), rowOf(13), rowOf(12),
                                                   rowOf(11), rowOf(10), rowOf(9), rowOf(8)));
    const __m512d rowStep = _mm512_set1_pd(double(kRows));
    const __m512d planeA = _mm512_set1_pd(invZ.a), planeB = _mm512_set1_pd(invZ.b),
                  planeC = _mm512_set1_pd(invZ.c);
    const __m512d one = _mm512_set1_pd(1.0);
    // A half's keys: lane 2l the id, lane 2l + 1 the bits of z_l (32-bit lanes).
    const __m512i ids = _mm512_set1_epi32(int(t));
    const __m512i interleave =
        _mm512_set_epi32(23, 0, 22, 0, 21, 0, 20, 0, 19, 0, 18, 0, 17, 0, 16, 0);
    // The step's first element; the tile's pointer and stride in locals (a key store might
    // alias the tile's fields otherwise).
    std::uint64_t* const key = tile.key;
    const std::size_t stride = tile.stride;
    std::size_t at = tile.rowStart(y0) + std::size_t(x0 - tile.originX);
    std::uint64_t tested = 0, written = 0;
    for (int j = y0; j < y1; j += kRows, at += kRows * stride) {
        const int rowsLeft = y1 - j;
        // (16 × 1 stamps: every step's row is in the box.)
        const __mmask16 inBox =
            kRows == 1 ? inColumns
                       : inColumns & _mm512_cmplt_epi32_mask(row, _mm512_set1_epi32(rowsLeft));
        const __m512i any = _mm512_or_si512(_mm512_or_si512(edge[0], edge[1]), edge[2]);
        const __mmask16 covered = _mm512_mask_cmpge_epi32_mask(inBox, any, _mm512_setzero_si512());
        for (int k = 0; k < 3; ++k) {
            edge[k] = _mm512_add_epi32(edge[k], step[k]);
        }
        tested += unsigned(std::popcount(unsigned(covered)));
        // 1/z = a·x + b·y + c at the centres, as the notes path evaluates it.
        const __m512d wLo =
            _mm512_add_pd(_mm512_fmadd_pd(planeA, xLo, _mm512_mul_pd(planeB, yLo)), planeC);
        const __m512d wHi =
            _mm512_add_pd(_mm512_fmadd_pd(planeA, xHi, _mm512_mul_pd(planeB, yHi)), planeC);
        yLo = _mm512_add_pd(yLo, rowStep);
        yHi = _mm512_add_pd(yHi, rowStep);
        const __m256 zLo = _mm512_cvtpd_ps(_mm512_div_pd(one, wLo));
        const __m256 zHi = _mm512_cvtpd_ps(_mm512_div_pd(one, wHi));
        const __m512i keyLo = _mm512_permutex2var_epi32(
            ids, interleave, _mm512_castsi256_si512(_mm256_castps_si256(zLo)));
        const __m512i keyHi = _mm512_permutex2var_epi32(
            ids, interleave, _mm512_castsi256_si512(_mm256_castps_si256(zHi)));
        // Element offsets of the stamp's rows from `at`; rows past the box (masked off) at the
        // step's first row, so no address leaves the buffer. (Masks, not choices: g++ made
        // those branches on the box height.)
        auto rowOffset = [&](int r) {
            return (std::size_t(r) * stride) & (std::size_t(0) - std::size_t(r < rowsLeft));
        };
        std::size_t lo0 = 0, lo1 = 0, hi0 = 0, hi1 = 0;
        if constexpr (kCols == 4) {
            lo1 = rowOffset(1);
            hi0 = rowOffset(2);
            hi1 = rowOffset(3);
        } else if constexpr (kCols == 8) {
            hi0 = rowOffset(1);
        } else {
            hi0 = 8;
        }
        const __m512i heldLo = loadHalf<kCols>(key + at, lo0, lo1, __mmask8(inBox));
        const __m512i heldHi = loadHalf<kCols>(key + at, hi0, hi1, __mmask8(inBox >> 8));
        const __mmask8 nearerLo = _mm512_mask_cmplt_epu64_mask(__mmask8(covered), keyLo, heldLo);
        const __mmask8 nearerHi =
            _mm512_mask_cmplt_epu64_mask(__mmask8(covered >> 8), keyHi, heldHi);
        storeHalf<kCols>(key + at, lo0, lo1, nearerLo, keyLo);
        storeHalf<kCols>(key + at, hi0, hi1, nearerHi, keyHi);
        written += unsigned(std::popcount(unsigned(nearerLo) | unsigned(nearerHi) << 8));
    }
    counts.tested += tested;
    counts.written += written;
    return tested > 0;
}

// A box 17–64 wide (and at most 64 tall) as strips of 16 columns side by side, each a box of
// 16 × 1 stamps (exact as one: the file comment), or all by the row kernel. Each pixel is
// drawn once either way.
bool drawStrips(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                const TileTarget& tile, int x0, int y0, int x1, int y1, KernelCounts& counts) {
    StampEdges strips[kMaxStripsWide];
    const int n = (x1 - x0 + kMaxStampWidth - 1) / kMaxStampWidth;
    for (int i = 0; i < n; ++i) {
        if (!stampEdges(s, x0 + i * kMaxStampWidth, y0, strips[i])) {
            return drawTriangleSimd(s, invZ, t, tile, counts);
        }
    }
    bool hit = false;
    for (int i = 0; i < n; ++i) {
        const int from = x0 + i * kMaxStampWidth;
        hit |= drawStamps<16>(broadcastsOf(strips[i]), invZ, t, tile, from, y0,
                              std::min(from + kMaxStampWidth, x1), y1, counts);
    }
    return hit;
}

// drawStampChunk's groups: the stamp classes (boxes up to 4, 8 and 16 wide, strips) by number
// of steps 1, 2, 3, 4 and more, then everything for the row kernel (wider or taller than 64,
// or not meeting the tile).
constexpr int kStepGroups = 5;
constexpr int kGroups = 4 * kStepGroups + 1;

// What drawStampChunk's grouping pass leaves for each entry of a chunk (kStampChunk of them,
// and slack for the last full stores): the box clipped to the tile, and for the stamp
// classes up to 16 wide stampEdges' values at its first centre, computed 16 entries at a time
// in vector lanes (the same 32-bit integer operations, so the same values) in place of one
// entry at a time in the drawing loop; bit k of fits[k / 16]: they fit (stampEdges' test),
// of leaves[k / 16]: the clipped box is not the candidate box (the triangle leaves the tile).
struct ChunkSetUp {
    static constexpr int kSize = kStampChunk + 16;
    alignas(64) std::int32_t first[3][kSize], a[3][kSize], b[3][kSize];
    alignas(64) std::int32_t x0[kSize], y0[kSize], x1[kSize], y1[kSize];
    std::uint16_t fits[kSize / 16], leaves[kSize / 16];
};

// Four consecutive int fields of 16 records (at `field` ints into each; records 16 ints apart),
// one field per register, lane i record i's: 128-bit loads and a transpose (cheaper than
// gathers) for a full 16, gathers of the live lanes (no read past them) otherwise.
[[gnu::always_inline]] inline void fourFields(const BinRecord* first, int field, __mmask16 live,
                                              __m512i (&out)[4]) {
    const int* base = reinterpret_cast<const int*>(first) + field;
    static_assert(sizeof(BinRecord) == 16 * sizeof(int));
    if (live == 0xFFFF) {
        auto four = [&](int k) {
            const auto* p = reinterpret_cast<const __m128i*>(base + 16 * k);
            __m512i v = _mm512_castsi128_si512(_mm_loadu_si128(p));
            v = _mm512_inserti32x4(v, _mm_loadu_si128(p + 4), 1);
            v = _mm512_inserti32x4(v, _mm_loadu_si128(p + 8), 2);
            return _mm512_inserti32x4(v, _mm_loadu_si128(p + 12), 3);
        };
        const __m512i qa = four(0), qb = four(4), qc = four(8), qd = four(12);
        // Lanes 0–7 field 0 (or 2) of eight records, lanes 8–15 field 1 (or 3).
        const __m512i pickLow =
            _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13, 17, 21, 25, 29);
        const __m512i pickHigh = _mm512_add_epi32(pickLow, _mm512_set1_epi32(2));
        const __m512i low0 = _mm512_permutex2var_epi32(qa, pickLow, qb);
        const __m512i low1 = _mm512_permutex2var_epi32(qc, pickLow, qd);
        const __m512i high0 = _mm512_permutex2var_epi32(qa, pickHigh, qb);
        const __m512i high1 = _mm512_permutex2var_epi32(qc, pickHigh, qd);
        out[0] = _mm512_shuffle_i64x2(low0, low1, 0x44);
        out[1] = _mm512_shuffle_i64x2(low0, low1, 0xEE);
        out[2] = _mm512_shuffle_i64x2(high0, high1, 0x44);
        out[3] = _mm512_shuffle_i64x2(high0, high1, 0xEE);
        return;
    }
    const __m512i at =
        _mm512_mullo_epi32(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
                           _mm512_set1_epi32(int(sizeof(BinRecord) / sizeof(int))));
    for (int f = 0; f < 4; ++f) {
        out[f] = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), live, at, base + f, 4);
    }
}

// The groups of 16 entries from `first` (lanes `live`; the chunk's entries `at` on), their
// boxes clipped to the tile and their stamp set-up into `setUp`, branch-free.
__m512i groupsOf(const BinRecord* first, __mmask16 live, const TileTarget& tile, ChunkSetUp& setUp,
                 int at) {
    const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi32(1);
    // SnappedTriangle: x[3], y[3], then the box; fields 0–3 (x0 x1 x2 y0), 2–5 (x2 y0 y1 y2)
    // and 6–9 (the box).
    __m512i low[4], high[4], box[4];
    fourFields(first, 0, live, low);
    fourFields(first, 2, live, high);
    fourFields(first, 6, live, box);
    const __m512i vx[3] = {low[0], low[1], low[2]};
    const __m512i vy[3] = {low[3], high[2], high[3]};
    // clipToTile's box.
    const __m512i x0 = _mm512_max_epi32(box[0], _mm512_set1_epi32(tile.x0));
    const __m512i y0 = _mm512_max_epi32(box[1], _mm512_set1_epi32(tile.y0));
    const __m512i x1 = _mm512_min_epi32(box[2], _mm512_set1_epi32(tile.x1));
    const __m512i y1 = _mm512_min_epi32(box[3], _mm512_set1_epi32(tile.y1));
    _mm512_store_si512(setUp.x0 + at, x0);
    _mm512_store_si512(setUp.y0 + at, y0);
    _mm512_store_si512(setUp.x1 + at, x1);
    _mm512_store_si512(setUp.y1 + at, y1);
    setUp.leaves[at / 16] =
        std::uint16_t(_mm512_cmpneq_epi32_mask(x0, box[0]) | _mm512_cmpneq_epi32_mask(y0, box[1]) |
                      _mm512_cmpneq_epi32_mask(x1, box[2]) | _mm512_cmpneq_epi32_mask(y1, box[3]));
    // stampEdges in lanes: the edges from vertex k to k + 1 (mod 3), from the box's first
    // centre to vertex k; the bounds test, the winding, the top-left bias and E at the centre,
    // each as stampEdges computes it (32-bit lanes, the products wrapping where it fails).
    constexpr int kGridShift = std::countr_zero(unsigned(kCoverageSubpixels));
    const __m512i half = _mm512_set1_epi32(kCoverageSubpixels / 2);
    const __m512i cx = _mm512_add_epi32(_mm512_slli_epi32(x0, kGridShift), half);
    const __m512i cy = _mm512_add_epi32(_mm512_slli_epi32(y0, kGridShift), half);
    __m512i dx[3], dy[3], toX[3], toY[3];
    __mmask16 fits = 0xFFFF;
    for (int k = 0; k < 3; ++k) {
        const int next = k == 2 ? 0 : k + 1;
        dx[k] = _mm512_sub_epi32(vx[next], vx[k]);
        dy[k] = _mm512_sub_epi32(vy[next], vy[k]);
        toX[k] = _mm512_sub_epi32(cx, vx[k]);
        toY[k] = _mm512_sub_epi32(cy, vy[k]);
        const __m512i spans = _mm512_or_si512(
            _mm512_slli_epi32(_mm512_or_si512(_mm512_abs_epi32(dx[k]), _mm512_abs_epi32(dy[k])), 1),
            _mm512_or_si512(_mm512_abs_epi32(toX[k]), _mm512_abs_epi32(toY[k])));
        fits &= _mm512_cmplt_epu32_mask(spans, _mm512_set1_epi32(std::int32_t(kMaxOffset)));
    }
    setUp.fits[at / 16] = std::uint16_t(fits);
    const __m512i area =
        _mm512_sub_epi32(_mm512_mullo_epi32(dy[0], dx[2]), _mm512_mullo_epi32(dx[0], dy[2]));
    const __m512i m = _mm512_movm_epi32(_mm512_cmpgt_epi32_mask(area, zero));
    const __m512i notM = _mm512_xor_si512(m, _mm512_set1_epi32(-1));
    for (int k = 0; k < 3; ++k) {
        const __m512i a = _mm512_sub_epi32(_mm512_xor_si512(dy[k], m), m);
        const __m512i b = _mm512_sub_epi32(_mm512_xor_si512(dx[k], notM), notM);
        const __mmask16 topLeft =
            _mm512_cmpgt_epi32_mask(a, zero) |
            (_mm512_cmpeq_epi32_mask(a, zero) & _mm512_cmpgt_epi32_mask(b, zero));
        const __m512i bias = _mm512_maskz_mov_epi32(__mmask16(~topLeft), one);
        _mm512_store_si512(setUp.a[k] + at, a);
        _mm512_store_si512(setUp.b[k] + at, b);
        _mm512_store_si512(setUp.first[k] + at,
                           _mm512_sub_epi32(_mm512_add_epi32(_mm512_mullo_epi32(a, toX[k]),
                                                             _mm512_mullo_epi32(b, toY[k])),
                                            bias));
    }
    // The group.
    const __m512i w = _mm512_sub_epi32(x1, x0), h = _mm512_sub_epi32(y1, y0);
    const __m512i most = _mm512_set1_epi32(kMaxStampHeight);
    const __mmask16 row = _mm512_cmpgt_epi32_mask(w, most) | _mm512_cmpgt_epi32_mask(h, most) |
                          _mm512_cmple_epi32_mask(w, zero) | _mm512_cmple_epi32_mask(h, zero);
    // Class 0–3: wider than 4, 8, 16; a stamp of class c < 3 covers 4 >> c rows per step.
    __m512i c = _mm512_maskz_mov_epi32(_mm512_cmpgt_epi32_mask(w, _mm512_set1_epi32(4)), one);
    c = _mm512_mask_add_epi32(c, _mm512_cmpgt_epi32_mask(w, _mm512_set1_epi32(8)), c, one);
    c = _mm512_mask_add_epi32(c, _mm512_cmpgt_epi32_mask(w, _mm512_set1_epi32(16)), c, one);
    const __m512i shift = _mm512_max_epi32(_mm512_sub_epi32(_mm512_set1_epi32(2), c), zero);
    const __m512i steps = _mm512_min_epi32(_mm512_srlv_epi32(_mm512_sub_epi32(h, one), shift),
                                           _mm512_set1_epi32(kStepGroups - 1));
    const __m512i group =
        _mm512_add_epi32(_mm512_mullo_epi32(c, _mm512_set1_epi32(kStepGroups)), steps);
    return _mm512_mask_mov_epi32(group, row, _mm512_set1_epi32(kGroups - 1));
}

} // namespace

bool drawTriangleStamp(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                       const TileTarget& tile, KernelCounts& counts) {
    int x0, y0, x1, y1;
    if (!zfast::clipToTile(s, tile, x0, y0, x1, y1)) {
        return false;
    }
    const int w = x1 - x0;
    if (w > kMaxStripsWide * kMaxStampWidth || y1 - y0 > kMaxStampHeight) {
        return drawTriangleSimd(s, invZ, t, tile, counts);
    }
    if (w > kMaxStampWidth) {
        return drawStrips(s, invZ, t, tile, x0, y0, x1, y1, counts);
    }
    StampEdges e;
    if (!stampEdges(s, x0, y0, e)) {
        return drawTriangleSimd(s, invZ, t, tile, counts);
    }
    const StampBroadcasts lanes = broadcastsOf(e);
    if (x1 - x0 <= 4) {
        return drawStamps<4>(lanes, invZ, t, tile, x0, y0, x1, y1, counts);
    }
    if (x1 - x0 <= 8) {
        return drawStamps<8>(lanes, invZ, t, tile, x0, y0, x1, y1, counts);
    }
    return drawStamps<16>(lanes, invZ, t, tile, x0, y0, x1, y1, counts);
}

void drawStampChunk(const BinRecord* records, int n, int following, std::uint32_t firstId,
                    const std::uint32_t* ids, const TileTarget& tile, KernelCounts& counts,
                    std::uint8_t* covered) {
    // Each group's entries (chunk positions), 16 lanes compressed at a time (in a register:
    // the compressing store is slow on AMD's cores), only the groups present among the 16
    // (the bunny's are mostly one); slack for the last full store.
    alignas(64) std::uint16_t lists[kGroups][kStampChunk + 16];
    int size[kGroups] = {};
    ChunkSetUp setUp;
    const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    for (int i = 0; i < n; i += 16) {
        const __mmask16 live = n - i >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (n - i)) - 1u);
        const __m512i group = groupsOf(records + i, live, tile, setUp, i);
        const __m512i bits =
            _mm512_mask_sllv_epi32(_mm512_setzero_si512(), live, _mm512_set1_epi32(1), group);
        const __m512i index = _mm512_add_epi32(lane, _mm512_set1_epi32(i));
        for (unsigned present = unsigned(_mm512_reduce_or_epi32(bits)); present != 0;
             present &= present - 1) {
            const int g = std::countr_zero(present);
            const __mmask16 in = _mm512_mask_cmpeq_epi32_mask(live, group, _mm512_set1_epi32(g));
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(lists[g] + size[g]),
                                _mm512_cvtepi32_epi16(_mm512_maskz_compress_epi32(in, index)));
            size[g] += std::popcount(unsigned(in));
        }
    }
    // Each group by its class's loop, no dispatch per entry; a record of the next chunk
    // prefetched per entry drawn (its grouping pass would otherwise wait on memory with nothing
    // to overlap, while in bin order the hardware streams the records in during the drawing).
    const int ahead = std::min(following, kStampChunk);
    int prefetched = 0;
    auto draw = [&](auto cols, int g) {
        constexpr int kCols = decltype(cols)::value;
        for (int i = 0; i < size[g]; ++i) {
            if (prefetched < ahead) {
                _mm_prefetch(reinterpret_cast<const char*>(records + n + prefetched), _MM_HINT_T0);
                ++prefetched;
            }
            const int k = lists[g][i];
            const SnappedTriangle& s = records[k].snapped;
            const InverseDepthPlane& invZ = records[k].invZ;
            const std::uint32_t t = ids != nullptr ? ids[k] : firstId + std::uint32_t(k);
            const int x0 = setUp.x0[k], y0 = setUp.y0[k], x1 = setUp.x1[k], y1 = setUp.y1[k];
            const int bit = k % 16;
            bool hit;
            if constexpr (kCols == 0) {
                hit = drawTriangleSimd(s, invZ, t, tile, counts);
            } else if constexpr (kCols == kMaxStripsWide * kMaxStampWidth) {
                hit = drawStrips(s, invZ, t, tile, x0, y0, x1, y1, counts);
            } else if (((setUp.fits[k / 16] >> bit) & 1) != 0) {
                // The grouping pass's set-up, each value broadcast from memory.
                StampBroadcasts e;
                for (int j = 0; j < 3; ++j) {
                    e.first[j] = _mm512_set1_epi32(setUp.first[j][k]);
                    e.a[j] = _mm512_set1_epi32(setUp.a[j][k]);
                    e.b[j] = _mm512_set1_epi32(setUp.b[j][k]);
                }
                hit = drawStamps<kCols>(e, invZ, t, tile, x0, y0, x1, y1, counts);
            } else {
                hit = drawTriangleSimd(s, invZ, t, tile, counts);
            }
            // 1: inside the tile; 2: the candidate box leaves it (arithmetic, not a branch).
            const int leaves = (setUp.leaves[k / 16] >> bit) & 1;
            covered[k] = std::uint8_t(int(hit) << leaves);
        }
    };
    for (int q = 0; q < kStepGroups; ++q) {
        draw(std::integral_constant<int, 4>(), q);
    }
    for (int q = 0; q < kStepGroups; ++q) {
        draw(std::integral_constant<int, 8>(), kStepGroups + q);
    }
    for (int q = 0; q < kStepGroups; ++q) {
        draw(std::integral_constant<int, 16>(), 2 * kStepGroups + q);
    }
    for (int q = 0; q < kStepGroups; ++q) {
        draw(std::integral_constant<int, kMaxStripsWide * kMaxStampWidth>(), 3 * kStepGroups + q);
    }
    draw(std::integral_constant<int, 0>(), kGroups - 1);
}

#pragma GCC diagnostic pop

} // namespace sightline

#endif

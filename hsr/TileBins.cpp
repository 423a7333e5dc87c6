// Binning of the fast Z-buffer: see TileBins.h.
#include "hsr/TileBins.h"

#include "hsr/Coverage.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sightline {

// std::llround (what snapToGrid uses: nearest, halves away from zero) without the library
// call: v − trunc(v) is exact, so comparing it with ±0.5 decides the rounding exactly.
std::int64_t roundToGrid(double raster) {
    const double v = raster * double(kCoverageSubpixels);
    double r = std::trunc(v);
    const double f = v - r;
    r += f >= 0.5 ? 1.0 : (f <= -0.5 ? -1.0 : 0.0);
    return std::int64_t(r);
}

bool snapTriangle(const ProjectedTriangle& t, int width, int height, SnappedTriangle& out) {
    std::int64_t x[3], y[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = roundToGrid(t.raster[k].x);
        y[k] = roundToGrid(t.raster[k].y);
        out.x[k] = std::int32_t(x[k]);
        out.y[k] = std::int32_t(y[k]);
    }
    const std::int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    if (area == 0) {
        return false;
    }
    // The candidate box of setupCoverage: pixels whose centre can lie in the vertices' box.
    auto firstCentreAtOrAbove = [](std::int64_t v) {
        const std::int64_t q = v - kCoverageSubpixels / 2;
        return q >= 0 ? (q + kCoverageSubpixels - 1) / kCoverageSubpixels
                      : -((-q) / kCoverageSubpixels);
    };
    const std::int64_t minX = std::min({x[0], x[1], x[2]}), maxX = std::max({x[0], x[1], x[2]});
    const std::int64_t minY = std::min({y[0], y[1], y[2]}), maxY = std::max({y[0], y[1], y[2]});
    out.x0 = std::int32_t(std::max<std::int64_t>(0, firstCentreAtOrAbove(minX)));
    out.y0 = std::int32_t(std::max<std::int64_t>(0, firstCentreAtOrAbove(minY)));
    out.x1 = std::int32_t(std::min<std::int64_t>(width, firstCentreAtOrAbove(maxX + 1)));
    out.y1 = std::int32_t(std::min<std::int64_t>(height, firstCentreAtOrAbove(maxY + 1)));
    return out.x0 < out.x1 && out.y0 < out.y1;
}

void TileBins::configure(int width, int height, int tileSize, int groups,
                         const ShadingPass* shading) {
    m_width = width;
    m_height = height;
    m_tileSize = std::max({8, tileSize, (std::max(width, height) + 65534) / 65535});
    m_tilesX = (width + m_tileSize - 1) / m_tileSize;
    m_tilesY = (height + m_tileSize - 1) / m_tileSize;
    m_groups = std::max(1, groups);
    m_shading = shading;
    m_tileShift =
        std::has_single_bit(unsigned(m_tileSize)) ? std::countr_zero(unsigned(m_tileSize)) : -1;
    m_cursor.resize(std::size_t(m_groups) * std::size_t(tileCount()));
    m_tileStart.resize(std::size_t(tileCount()) + 1);
    m_groupTriangles.resize(std::size_t(m_groups));
}

void TileBins::begin(std::size_t total) {
    m_total = total;
    // resize only grows the capacity: after warm-up no frame allocates.
    m_records.resize(total);
    m_ranges.resize(total);
}

namespace {

#if defined(__AVX512F__) && defined(__AVX512DQ__)
// GCC 12's AVX-512 headers fill the unused source of the unmasked intrinsics with a
// self-initialised "undefined" vector, which -Wmaybe-uninitialized (or -Wuninitialized, as
// inlined into TileBins::lanes) reports.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
// The snapped triangles of eight lanes, lane by lane: rows 0–2 x[k], 3–5 y[k], then x0, y0,
// x1, y1 (SnappedTriangle's fields in its order).
struct SnappedRows {
    alignas(32) std::int32_t v[10][8];
};

// snapTriangle for triangles t[0..8) with AVX-512, the same integers: `rows` and whether the
// lane has area and a candidate pixel (bit lane of the result). The raster coordinates are
// gathered from t (lanes from `count` on repeat triangle count − 1: the array may end there),
// or, where `lanes` is given, loaded from it (ProjectedSink::lanes' layout).
unsigned snapEight(const ProjectedTriangle* t, const double (*lanes)[8], int width, int height,
                   SnappedRows& rows, int count = 8) {
    static_assert(sizeof(ProjectedTriangle) % sizeof(double) == 0);
    constexpr long long kStride = sizeof(ProjectedTriangle) / sizeof(double);
    const __m512i lane = _mm512_mullo_epi64(
        _mm512_min_epi64(_mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7), _mm512_set1_epi64(count - 1)),
        _mm512_set1_epi64(kStride));
    const auto* base = reinterpret_cast<const double*>(t);
    const __m512d grid = _mm512_set1_pd(double(kCoverageSubpixels));
    const __m512d zero = _mm512_setzero_pd();
    // roundToGrid (nearest, halves away from zero) as trunc(v + copysign(h, v)) with h the
    // double just below 0.5: four instructions where trunc, the remainder, two compares and
    // two masked steps took seven. The sum rounds up past the next integer exactly when v's
    // fraction is at least a half: with h = 0.5 itself, v = h would round to 1 (the sum
    // 1 − 2⁻⁵⁴ rounds to 1.0); with h, a fraction of exactly a half gives 1 − 2⁻⁵⁴ + n, which
    // rounds to n + 1 (for n = 0 a tie, to the even 1.0), and any smaller fraction stays below
    // n + 1 (it is at least one unit of v short of a half). NaN and out-of-range values give
    // the same "integer indefinite" as before. The bits of h with v's sign: one ternary logic.
    constexpr double kBelowHalf = 0.49999999999999994; // 0.5 − 2⁻⁵⁴
    static_assert(kBelowHalf < 0.5 && kBelowHalf + 0x1p-54 == 0.5);
    const __m512i belowHalf = _mm512_set1_epi64(std::bit_cast<std::int64_t>(kBelowHalf));
    const __m512i signBit = _mm512_set1_epi64(std::numeric_limits<std::int64_t>::min());
    const auto snap = [&](int offset) {
        const __m512d coordinate =
            lanes != nullptr
                ? _mm512_loadu_pd(lanes[offset])
                : _mm512_mask_i64gather_pd(
                      zero, 0xFF, _mm512_add_epi64(lane, _mm512_set1_epi64(offset)), base, 8);
        const __m512d v = _mm512_mul_pd(coordinate, grid);
        // (v & sign) | h
        const __m512d h = _mm512_castsi512_pd(
            _mm512_ternarylogic_epi64(_mm512_castpd_si512(v), signBit, belowHalf, 0xEA));
        return _mm512_cvttpd_epi64(_mm512_add_pd(v, h));
    };
    static_assert(offsetof(ProjectedTriangle, raster) == 0 && sizeof(Vec3d) == 3 * sizeof(double));
    __m512i x[3], y[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = snap(3 * k);
        y[k] = snap(3 * k + 1);
    }
    const __m512i area = _mm512_sub_epi64(
        _mm512_mullo_epi64(_mm512_sub_epi64(x[1], x[0]), _mm512_sub_epi64(y[2], y[0])),
        _mm512_mullo_epi64(_mm512_sub_epi64(y[1], y[0]), _mm512_sub_epi64(x[2], x[0])));
    // The smallest i with centre(i) ≥ v is ⌈(v − 128) / 256⌉ = ⌊(v + 127) / 256⌋.
    const auto firstCentreAtOrAbove = [](__m512i v) {
        return _mm512_srai_epi64(_mm512_add_epi64(v, _mm512_set1_epi64(kCoverageSubpixels / 2 - 1)),
                                 8);
    };
    static_assert(kCoverageSubpixels == 256);
    const __m512i zeroI = _mm512_setzero_si512();
    const __m512i x0 = _mm512_max_epi64(
        zeroI, firstCentreAtOrAbove(_mm512_min_epi64(x[0], _mm512_min_epi64(x[1], x[2]))));
    const __m512i y0 = _mm512_max_epi64(
        zeroI, firstCentreAtOrAbove(_mm512_min_epi64(y[0], _mm512_min_epi64(y[1], y[2]))));
    const __m512i x1 = _mm512_min_epi64(
        _mm512_set1_epi64(width),
        firstCentreAtOrAbove(_mm512_add_epi64(_mm512_max_epi64(x[0], _mm512_max_epi64(x[1], x[2])),
                                              _mm512_set1_epi64(1))));
    const __m512i y1 = _mm512_min_epi64(
        _mm512_set1_epi64(height),
        firstCentreAtOrAbove(_mm512_add_epi64(_mm512_max_epi64(y[0], _mm512_max_epi64(y[1], y[2])),
                                              _mm512_set1_epi64(1))));
    const __mmask8 ok = _mm512_cmpneq_epi64_mask(area, zeroI) & _mm512_cmplt_epi64_mask(x0, x1) &
                        _mm512_cmplt_epi64_mask(y0, y1);
    std::int32_t(*const v)[8] = rows.v;
    for (int k = 0; k < 3; ++k) {
        _mm256_store_si256(reinterpret_cast<__m256i*>(v[k]), _mm512_cvtepi64_epi32(x[k]));
        _mm256_store_si256(reinterpret_cast<__m256i*>(v[3 + k]), _mm512_cvtepi64_epi32(y[k]));
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(v[6]), _mm512_cvtepi64_epi32(x0));
    _mm256_store_si256(reinterpret_cast<__m256i*>(v[7]), _mm512_cvtepi64_epi32(y0));
    _mm256_store_si256(reinterpret_cast<__m256i*>(v[8]), _mm512_cvtepi64_epi32(x1));
    _mm256_store_si256(reinterpret_cast<__m256i*>(v[9]), _mm512_cvtepi64_epi32(y1));
    return unsigned(ok);
}

// Lane l of `rows` as a SnappedTriangle.
void snappedLane(const SnappedRows& rows, int l, SnappedTriangle& s) {
    for (int k = 0; k < 3; ++k) {
        s.x[k] = rows.v[k][l];
        s.y[k] = rows.v[3 + k][l];
    }
    s.x0 = rows.v[6][l];
    s.y0 = rows.v[7][l];
    s.x1 = rows.v[8][l];
    s.y1 = rows.v[9][l];
}
#pragma GCC diagnostic pop
#endif

} // namespace

void TileBins::record(const ProjectedTriangle& t, std::size_t at, const SnappedTriangle* snapped) {
    TileRange& range = m_ranges[at];
    if (snapped == nullptr || (m_shading && m_shading->transparent(t.material))) {
        range = {1, 0, 0, 0}; // not binned
        return;
    }
    BinRecord& r = m_records[at];
    r.snapped = *snapped;
    r.invZ = t.invZ;
    // The tile of a pixel coordinate (≥ 0): a shift where the tile size is a power of two (the
    // default), since an integer division per box side would cost more than the snapping.
    const auto tileOf = [&](std::int32_t v) {
        return std::uint16_t(m_tileShift >= 0 ? v >> m_tileShift : v / m_tileSize);
    };
    const SnappedTriangle& s = r.snapped;
    range = {tileOf(s.x0), tileOf(s.y0), tileOf(s.x1 - 1), tileOf(s.y1 - 1)};
}

void TileBins::chunk(const ProjectedTriangle* triangles, std::size_t first, std::size_t count) {
    std::size_t i = 0;
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    // Eight at a time, and a tail of two to seven too (a clipped triangle's fan, the few
    // triangles before a SIMD batch: most of what comes here in a soup's frame), the lanes
    // beyond it repeating its last triangle.
    for (int n = 8; m_simd && i + 2 <= count; i += std::size_t(n)) {
        n = int(std::min<std::size_t>(8, count - i));
        SnappedRows rows;
        const unsigned ok = snapEight(triangles + i, nullptr, m_width, m_height, rows, n);
        for (int l = 0; l < n; ++l) {
            SnappedTriangle snapped;
            snappedLane(rows, l, snapped);
            record(triangles[i + std::size_t(l)], first + i + std::size_t(l),
                   (ok >> l) & 1 ? &snapped : nullptr);
        }
    }
#endif
    for (; i < count; ++i) {
        SnappedTriangle snapped;
        record(triangles[i], first + i,
               snapTriangle(triangles[i], m_width, m_height, snapped) ? &snapped : nullptr);
    }
}

bool TileBins::lanes(const ProjectedTriangle* triangles, std::size_t first, int count,
                     const double (*raster)[8]) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    if (!m_simd) {
        return false;
    }
    int materials[8];
    for (int l = 0; l < count; ++l) {
        materials[l] = triangles[l].material;
    }
    recordLanes(first, count, raster, materials);
    return true;
#else
    (void)triangles;
    (void)first;
    (void)count;
    (void)raster;
    return false;
#endif
}

bool TileBins::laneRows(std::size_t first, int count, const double (*rows)[8],
                        const std::uint32_t* sources, const int* materials) {
    (void)sources;
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    if (!m_simd) {
        return false;
    }
    recordLanes(first, count, rows, materials);
    return true;
#else
    (void)first;
    (void)count;
    (void)rows;
    (void)materials;
    return false;
#endif
}

void TileBins::recordLanes(std::size_t first, int count, const double (*rows)[8],
                           const int* materials) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    SnappedRows snapped;
    unsigned ok = snapEight(nullptr, rows, m_width, m_height, snapped);
    for (int l = 0; m_shading && l < count; ++l) {
        ok &= m_shading->transparent(materials[l]) ? ~(1u << l) : ~0u;
    }
    // record()'s tile ranges, eight at a time: the box's corner pixels' tiles (a shift for
    // power-of-two tiles, the division otherwise), {1, 0, 0, 0} (not binned) where a lane
    // has no pixel or is transparent; TileRange's four 16-bit fields in one 64-bit lane.
    static_assert(sizeof(TileRange) == sizeof(std::uint64_t));
    const auto row = [&](int i) {
        return _mm256_load_si256(reinterpret_cast<const __m256i*>(snapped.v[i]));
    };
    const __m256i one = _mm256_set1_epi32(1);
    __m256i tile[4] = {row(6), row(7), _mm256_sub_epi32(row(8), one),
                       _mm256_sub_epi32(row(9), one)};
    for (__m256i& t : tile) {
        if (m_tileShift >= 0) {
            t = _mm256_srli_epi32(t, m_tileShift);
        } else {
            alignas(32) std::int32_t v[8];
            _mm256_store_si256(reinterpret_cast<__m256i*>(v), t);
            for (std::int32_t& x : v) {
                x /= m_tileSize;
            }
            t = _mm256_load_si256(reinterpret_cast<const __m256i*>(v));
        }
    }
    // (The masked forms: GCC 12's unmasked ones warn, as in snapEight.)
    const auto wide = [](__m256i v, unsigned shift) {
        return _mm512_maskz_slli_epi64(
            0xFF, _mm512_maskz_cvtepu16_epi64(0xFF, _mm256_maskz_cvtepi32_epi16(0xFF, v)), shift);
    };
    __m512i ranges = _mm512_or_si512(_mm512_or_si512(wide(tile[0], 0), wide(tile[1], 16)),
                                     _mm512_or_si512(wide(tile[2], 32), wide(tile[3], 48)));
    ranges = _mm512_mask_mov_epi64(_mm512_set1_epi64(1), __mmask8(ok), ranges);
    _mm512_mask_storeu_epi64(m_ranges.data() + first, __mmask8((1u << count) - 1), ranges);
    // The records, the plane from rows 9–11, built in registers and stored as whole lines for
    // every lane below `count` (an unbinned lane's record is never read): a record is eight
    // 64-bit words, (x0, x1), (x2, y0), (y1, y2), (box x0, y0), (box x1, y1), a, b, c, so the
    // snapped rows are paired into five rows of words, and the eight rows of eight lanes
    // transposed into eight records (in place of ten scalar copies and three doubles a lane).
    static_assert(offsetof(BinRecord, invZ) == 40 && sizeof(SnappedTriangle) == 40);
    alignas(64) static constexpr std::int32_t kPair[16] = {0, 16, 1, 17, 2, 18, 3, 19,
                                                           4, 20, 5, 21, 6, 22, 7, 23};
    const __m512i pair = _mm512_load_si512(kPair);
    __m512i word[8];
    for (int m = 0; m < 5; ++m) {
        // (Masked broadcasts: GCC 12's zero-extension warns, as in snapEight; the upper
        // halves are not read.)
        word[m] = _mm512_permutex2var_epi32(_mm512_maskz_broadcast_i32x8(0x00FF, row(2 * m)), pair,
                                            _mm512_maskz_broadcast_i32x8(0x00FF, row(2 * m + 1)));
    }
    for (int m = 0; m < 3; ++m) {
        word[5 + m] = _mm512_castpd_si512(_mm512_loadu_pd(rows[9 + m]));
    }
    // Words of lanes (2i, 2i + 1) side by side, then 128-bit blocks regrouped twice (the
    // masked forms throughout: GCC 12's unmasked ones warn).
    __m512i pairs[8], quads[8];
    for (int m = 0; m < 4; ++m) {
        pairs[2 * m] = _mm512_maskz_unpacklo_epi64(0xFF, word[2 * m], word[2 * m + 1]);
        pairs[2 * m + 1] = _mm512_maskz_unpackhi_epi64(0xFF, word[2 * m], word[2 * m + 1]);
    }
    for (int h = 0; h < 2; ++h) {     // words 0–3, 4–7
        for (int e = 0; e < 2; ++e) { // even, odd lanes of each pair
            const __m512i a = pairs[4 * h + e], b = pairs[4 * h + 2 + e];
            quads[4 * h + 2 * e] = _mm512_maskz_shuffle_i64x2(0xFF, a, b, 0x88);
            quads[4 * h + 2 * e + 1] = _mm512_maskz_shuffle_i64x2(0xFF, a, b, 0xDD);
        }
    }
    // quads[2e + s] (words 0–3) and quads[4 + 2e + s] (words 4–7) hold lanes e + 2s and
    // e + 2s + 4.
    BinRecord* out = m_records.data() + first;
    for (int e = 0; e < 2; ++e) {
        for (int s = 0; s < 2; ++s) {
            const __m512i a = quads[2 * e + s], b = quads[4 + 2 * e + s];
            const int l = e + 2 * s;
            if (l < count) {
                _mm512_store_si512(out + l, _mm512_maskz_shuffle_i64x2(0xFF, a, b, 0x88));
            }
            if (l + 4 < count) {
                _mm512_store_si512(out + l + 4, _mm512_maskz_shuffle_i64x2(0xFF, a, b, 0xDD));
            }
        }
    }
#else
    (void)first;
    (void)count;
    (void)rows;
    (void)materials;
#endif
}

#if defined(__AVX512F__) && defined(__AVX512DQ__)
// GCC 12's unmasked AVX-512 intrinsics warn (see snapEight).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
template <class Entry>
std::uint64_t TileBins::forEachEntry(std::size_t begin, std::size_t end, std::size_t tilesX,
                                     const Entry& entry) const {
    std::uint64_t binned = 0;
    const auto rectangle = [&](std::size_t t) {
        const TileRange r = m_ranges[t];
        if (r.tx0 > r.tx1) {
            return;
        }
        ++binned;
        for (std::size_t ty = r.ty0; ty <= r.ty1; ++ty) {
            for (std::size_t tx = r.tx0; tx <= r.tx1; ++tx) {
                entry(t, ty * tilesX + tx);
            }
        }
    };
    std::size_t t = begin;
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    // Eight triangles at a time, without a branch per triangle: a soup's triangles are binned
    // or not (about 10 %), in one tile or in two to four (about 20 %), at random, so the
    // branches of the rectangle loop above (binned? one tile? the loops' ends) mispredict
    // often. A triangle over at most 2 × 2 tiles has four candidate tiles (its first column and
    // row, the next column, the next row, both); each lane's are interleaved in order, the
    // absent ones dropped by one compression, and the entries of up to kBatches batches
    // buffered, then handed to `entry` in one loop. A batch with a larger triangle goes through
    // the rectangle loop after the buffered entries, so the order stays.
    constexpr int kBatches = 8;
    alignas(64) std::uint32_t triangles[kBatches * 32 + 16], tiles[kBatches * 32 + 16];
    const __m512i field = _mm512_set1_epi64(0xFFFF), one = _mm512_set1_epi64(1);
    const __m512i absent = _mm512_set1_epi64(0xFFFFFFFF);
    const __m512i columns = _mm512_set1_epi64(std::int64_t(tilesX));
    // Lanes 4i + s of the two halves: candidate s of triangle i (0–3) and i + 4 (4–7), from the
    // four candidates' rows [s0 | s1] and [s2 | s3] (eight 32-bit lanes each).
    alignas(64) static constexpr std::int32_t kInterleave[2][16] = {
        {0, 8, 16, 24, 1, 9, 17, 25, 2, 10, 18, 26, 3, 11, 19, 27},
        {4, 12, 20, 28, 5, 13, 21, 29, 6, 14, 22, 30, 7, 15, 23, 31}};
    const __m512i interleave[2] = {_mm512_load_si512(kInterleave[0]),
                                   _mm512_load_si512(kInterleave[1])};
    const __m512i laneOf[2] = {_mm512_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3),
                               _mm512_setr_epi32(4, 4, 4, 4, 5, 5, 5, 5, 6, 6, 6, 6, 7, 7, 7, 7)};
    while (t + 8 <= end) {
        int n = 0;
        bool large = false;
        for (int b = 0; b < kBatches && t + 8 <= end; ++b) {
            static_assert(sizeof(TileRange) == sizeof(std::uint64_t));
            const __m512i r = _mm512_loadu_si512(m_ranges.data() + t);
            const __m512i tx0 = _mm512_and_si512(r, field);
            const __m512i ty0 = _mm512_and_si512(_mm512_srli_epi64(r, 16), field);
            // Width and height less one: −1 for "not binned" ({1, 0, 0, 0}).
            const __m512i w =
                _mm512_sub_epi64(_mm512_and_si512(_mm512_srli_epi64(r, 32), field), tx0);
            const __m512i h = _mm512_sub_epi64(_mm512_srli_epi64(r, 48), ty0);
            if ((_mm512_cmpgt_epi64_mask(w, one) | _mm512_cmpgt_epi64_mask(h, one)) != 0) {
                large = true;
                break;
            }
            const __mmask8 in = _mm512_cmpge_epi64_mask(w, _mm512_setzero_si512());
            const __mmask8 right = _mm512_cmpeq_epi64_mask(w, one);
            const __mmask8 below = _mm512_mask_cmpeq_epi64_mask(in, h, one);
            const __m512i first = _mm512_add_epi64(_mm512_mullo_epi64(ty0, columns), tx0);
            const auto candidate = [&](__mmask8 present, __m512i offset) {
                return _mm512_cvtepi64_epi32(_mm512_mask_add_epi64(absent, present, first, offset));
            };
            const __m256i c0 = candidate(in, _mm512_setzero_si512());
            const __m256i c1 = candidate(right, one);
            const __m256i c2 = candidate(below, columns);
            const __m256i c3 = candidate(right & below, _mm512_add_epi64(columns, one));
            const __m512i c01 = _mm512_inserti64x4(_mm512_castsi256_si512(c0), c1, 1);
            const __m512i c23 = _mm512_inserti64x4(_mm512_castsi256_si512(c2), c3, 1);
            const __m512i base = _mm512_set1_epi32(int(t));
            for (int half = 0; half < 2; ++half) {
                const __m512i tile = _mm512_permutex2var_epi32(c01, interleave[half], c23);
                const __mmask16 present = _mm512_cmpneq_epi32_mask(tile, _mm512_set1_epi32(-1));
                _mm512_storeu_si512(tiles + n, _mm512_maskz_compress_epi32(present, tile));
                _mm512_storeu_si512(
                    triangles + n,
                    _mm512_maskz_compress_epi32(present, _mm512_add_epi32(base, laneOf[half])));
                n += std::popcount(unsigned(present));
            }
            binned += unsigned(std::popcount(unsigned(in)));
            t += 8;
        }
        for (int i = 0; i < n; ++i) {
            entry(std::size_t(triangles[i]), std::size_t(tiles[i]));
        }
        if (large) {
            for (std::size_t last = t + 8; t < last; ++t) {
                rectangle(t);
            }
        }
    }
#endif
    for (; t < end; ++t) {
        rectangle(t);
    }
    return binned;
}
#if defined(__AVX512F__) && defined(__AVX512DQ__)
#pragma GCC diagnostic pop
#endif

std::size_t TileBins::groupBegin(int g) const {
    return std::size_t(std::uint64_t(m_total) * std::uint64_t(g) / std::uint64_t(m_groups));
}

namespace {
#if defined(__AVX512F__)
constexpr bool kStreamCompiled = true;
#else
constexpr bool kStreamCompiled = false;
#endif
} // namespace

template <bool kStream>
void TileBins::scatter(int g, std::size_t tiles, std::size_t tilesX) {
    std::uint64_t* cursor = &m_cursor[std::size_t(g) * tiles];
    const auto copy = [&](std::uint64_t at, std::size_t t) {
        m_lists[at] = std::uint32_t(t);
#if defined(__AVX512F__)
        if constexpr (kStream) {
            // One aligned 64-byte line, written without reading it first (BinRecord is
            // alignas(64), and so are the vectors' elements).
            _mm512_stream_si512(reinterpret_cast<__m512i*>(&m_binned[at]),
                                _mm512_load_si512(&m_records[t]));
            return;
        }
#endif
        m_binned[at] = m_records[t];
    };
    for (std::size_t t = groupBegin(g), end = groupBegin(g + 1); t < end; ++t) {
        const TileRange r = m_ranges[t];
        if (r.tx0 == r.tx1 && r.ty0 == r.ty1) {
            copy(cursor[r.ty0 * tilesX + r.tx0]++, t);
            continue;
        }
        for (std::size_t ty = r.ty0; ty <= r.ty1 && r.tx0 <= r.tx1; ++ty) {
            for (std::size_t tx = r.tx0; tx <= r.tx1; ++tx) {
                copy(cursor[ty * tilesX + tx]++, t);
            }
        }
    }
#if defined(__AVX512F__)
    if constexpr (kStream) {
        // The streamed lines visible to the threads that draw the tiles: ordered before the
        // parallel loop's completion, which the tiles' loop waits for.
        _mm_sfence();
    }
#endif
}

void TileBins::bin(tbb::task_arena& arena) {
    const auto tiles = std::size_t(tileCount());
    const auto tilesX = std::size_t(m_tilesX);
    // Counts per group and tile.
    arena.execute([&] {
        tbb::parallel_for(0, m_groups, [&](int g) {
            std::uint64_t* count = &m_cursor[std::size_t(g) * tiles];
            std::fill(count, count + tiles, 0);
            const std::uint64_t binned =
                forEachEntry(groupBegin(g), groupBegin(g + 1), tilesX,
                             [&](std::size_t, std::size_t tile) { ++count[tile]; });
            m_groupTriangles[std::size_t(g)] = binned;
        });
    });
    // Each (tile, group)'s place: tile after tile, the groups in order within a tile.
    std::uint64_t total = 0;
    for (std::size_t tile = 0; tile < tiles; ++tile) {
        m_tileStart[tile] = total;
        for (std::size_t g = 0; g < std::size_t(m_groups); ++g) {
            const std::uint64_t n = m_cursor[g * tiles + tile];
            m_cursor[g * tiles + tile] = total;
            total += n;
        }
    }
    m_tileStart[tiles] = total;
    m_lists.resize(total);
    m_binned.resize(total);
    // Copies larger than the caches go past them (TileBins.h, setStreamBytes).
    const bool stream = kStreamCompiled && total * sizeof(BinRecord) >= m_streamBytes;
    arena.execute([&] {
        tbb::parallel_for(0, m_groups, [&](int g) {
            if (stream) {
                scatter<true>(g, tiles, tilesX);
            } else {
                scatter<false>(g, tiles, tilesX);
            }
        });
    });
}

void TileBins::bin(const std::vector<ProjectedTriangle>& triangles, tbb::task_arena& arena) {
    begin(triangles.size());
    chunk(triangles.data(), 0, triangles.size());
    bin(arena);
}

std::uint64_t TileBins::entries() const {
    return m_tileStart.empty() ? 0 : m_tileStart.back();
}

std::uint64_t TileBins::triangles() const {
    std::uint64_t n = 0;
    for (std::uint64_t c : m_groupTriangles) {
        n += c;
    }
    return n;
}

std::uint64_t TileBins::bytes() const {
    return m_records.capacity() * sizeof(BinRecord) + m_ranges.capacity() * sizeof(TileRange) +
           (m_cursor.capacity() + m_tileStart.capacity() + m_groupTriangles.capacity()) *
               sizeof(std::uint64_t) +
           m_lists.capacity() * sizeof(std::uint32_t) + m_binned.capacity() * sizeof(BinRecord);
}

} // namespace sightline

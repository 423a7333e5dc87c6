// The fast Z-buffer's AVX2 row kernel (hsr/ZBufferFastKernel.h), for machines without
// AVX-512: eight pixel centres of a row at a time in two halves of four doubles, the same
// decisions and arithmetic as the AVX-512 row kernel (hsr/ZBufferFastKernel512.cpp), with lane
// masks held in vectors instead of mask registers: #32 step 3 as the scalar kernel, bit for bit.
// This file is always compiled without AVX-512 (hsr/CMakeLists.txt), so an AVX-512 build holds
// the AVX2 kernel to the scalar one too (tests/test_hsr_zbuffer_kernels.cpp).
#include "hsr/ZBufferFastKernel.h"

#if defined(SIGHTLINE_ZFAST_AVX2)

#include "hsr/ZBufferFastEdges.h"

#include <immintrin.h>

#include <bit>
#include <cmath>

namespace sightline::avx2 {
namespace {

// All ones in the 32-bit lanes whose bit is set in `bits` (8 lanes).
__m256i laneMask(unsigned bits) {
    const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    return _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(int(bits)), bit), bit);
}

// The sign bits of two halves of four doubles as eight bits.
unsigned maskBits(__m256d low, __m256d high) {
    return unsigned(_mm256_movemask_pd(low)) | unsigned(_mm256_movemask_pd(high)) << 4;
}

// Depth test and write of up to eight pixels at `at` whose lanes are set in `bits` (in front
// of the eye: AVX2's 64-bit compare is signed, and a key with z < 0 would be negative): kept
// where the key (z bits, id `t`) is smaller than the held one, the order-free test of
// ZBufferFastKernel.h (keys in front are below 2^63). Returns the pixels written.
unsigned writeNearer(const TileTarget& tile, std::size_t at, unsigned bits, __m256 z,
                     std::uint32_t t) {
    const __m256i lanes = laneMask(bits);
    // The eight lanes' masks and keys in two halves of four 64-bit lanes.
    const __m256i maskLow = _mm256_cvtepi32_epi64(_mm256_castsi256_si128(lanes));
    const __m256i maskHigh = _mm256_cvtepi32_epi64(_mm256_extracti128_si256(lanes, 1));
    const __m256i zBits = _mm256_castps_si256(z);
    const __m256i id = _mm256_set1_epi64x(std::int64_t(t));
    const __m256i keyLow = _mm256_or_si256(
        id, _mm256_slli_epi64(_mm256_cvtepu32_epi64(_mm256_castsi256_si128(zBits)), 32));
    const __m256i keyHigh = _mm256_or_si256(
        id, _mm256_slli_epi64(_mm256_cvtepu32_epi64(_mm256_extracti128_si256(zBits, 1)), 32));
    auto* key = reinterpret_cast<long long*>(tile.key + at);
    const __m256i heldLow = _mm256_maskload_epi64(key, maskLow);
    const __m256i heldHigh = _mm256_maskload_epi64(key + 4, maskHigh);
    const __m256i smallerLow = _mm256_and_si256(maskLow, _mm256_cmpgt_epi64(heldLow, keyLow));
    const __m256i smallerHigh = _mm256_and_si256(maskHigh, _mm256_cmpgt_epi64(heldHigh, keyHigh));
    _mm256_maskstore_epi64(key, smallerLow, keyLow);
    _mm256_maskstore_epi64(key + 4, smallerHigh, keyHigh);
    return unsigned(
        std::popcount(unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(smallerLow))) |
                      unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(smallerHigh))) << 4));
}

} // namespace

bool drawTriangleRow(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                     const TileTarget& tile, KernelCounts& counts) {
    int x0, y0, x1, y1;
    if (!zfast::clipToTile(s, tile, x0, y0, x1, y1)) {
        return false;
    }
    const zfast::Edges e = zfast::edgesOf(s);
    constexpr double kGrid = double(kCoverageSubpixels);
    const __m256d lane = _mm256_setr_pd(0, 1, 2, 3);
    const __m256d laneGrid = _mm256_mul_pd(lane, _mm256_set1_pd(kGrid));
    const __m256d halfGrid = _mm256_set1_pd(4 * kGrid), half = _mm256_set1_pd(4);
    const __m256d zero = _mm256_setzero_pd();
    const __m256d one = _mm256_set1_pd(1.0);
    __m256d ea[3];
    double inverseA[3] = {0, 0, 0};
    const bool narrow = x1 - x0 <= 8;
    for (int k = 0; k < 3; ++k) {
        ea[k] = _mm256_set1_pd(double(e.a[k]));
        if (!narrow && e.a[k] != 0) {
            inverseA[k] = 1.0 / double(e.a[k]);
        }
    }
    const __m256d planeA = _mm256_set1_pd(invZ.a);
    const __m256d planeC = _mm256_set1_pd(invZ.c);
    std::uint64_t tested = 0, written = 0;
    for (int j = y0; j < y1; ++j) {
        zfast::RowSpan span;
        if (!zfast::rowSpan(e, inverseA, narrow, j, x0, x1, span)) {
            continue;
        }
        const int from = span.from, to = span.to;
        const double* row = span.row;
        const __m256d by = _mm256_set1_pd(invZ.b * (j + 0.5));
        const std::size_t rowStart = tile.rowStart(j);
        for (int i = from; i < to; i += 8) {
            const unsigned inRange = to - i >= 8 ? 0xFFu : (1u << unsigned(to - i)) - 1u;
            const __m256d pxLow =
                _mm256_add_pd(_mm256_set1_pd(double(TriangleCoverage::centre(i))), laneGrid);
            const __m256d pxHigh = _mm256_add_pd(pxLow, halfGrid);
            __m256d inLow = _mm256_castsi256_pd(_mm256_set1_epi32(-1)), inHigh = inLow;
            for (int k = 0; k < 3; ++k) {
                const __m256d r = _mm256_set1_pd(row[k]);
                inLow = _mm256_and_pd(
                    inLow, _mm256_cmp_pd(_mm256_fmadd_pd(ea[k], pxLow, r), zero, _CMP_GE_OQ));
                inHigh = _mm256_and_pd(
                    inHigh, _mm256_cmp_pd(_mm256_fmadd_pd(ea[k], pxHigh, r), zero, _CMP_GE_OQ));
            }
            const unsigned m = maskBits(inLow, inHigh) & inRange;
            if (m == 0) {
                continue;
            }
            tested += unsigned(std::popcount(m));
            // 1/z = a·x + b·y + c at the centres, as the notes path evaluates it.
            const __m256d xLow = _mm256_add_pd(_mm256_set1_pd(i + 0.5), lane);
            const __m256d xHigh = _mm256_add_pd(xLow, half);
            const __m256d wLow = _mm256_add_pd(_mm256_fmadd_pd(planeA, xLow, by), planeC);
            const __m256d wHigh = _mm256_add_pd(_mm256_fmadd_pd(planeA, xHigh, by), planeC);
            const unsigned front = m & maskBits(_mm256_cmp_pd(wLow, zero, _CMP_GT_OQ),
                                                _mm256_cmp_pd(wHigh, zero, _CMP_GT_OQ));
            if (front == 0) {
                continue;
            }
            const __m256 z = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_div_pd(one, wHigh)),
                                             _mm256_cvtpd_ps(_mm256_div_pd(one, wLow)));
            written += writeNearer(tile, rowStart + std::size_t(i - tile.originX), front, z, t);
        }
    }
    counts.tested += tested;
    counts.written += written;
    return tested > 0;
}

} // namespace sightline::avx2

#endif

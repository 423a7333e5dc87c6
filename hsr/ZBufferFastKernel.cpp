// The fast Z-buffer's per-tile kernels: see ZBufferFastKernel.h.
#include "hsr/ZBufferFastKernel.h"

#include "hsr/VisibilityBuffer.h"
#include "hsr/ZBufferFastEdges.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <bit>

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

// GCC 12's AVX-512 headers fill the unused source of the unmasked intrinsics with a
// self-initialised "undefined" vector, which -Wmaybe-uninitialized reports (as in
// hsr/ZBufferFastStamp512.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

void splitAndClearKeys(std::uint64_t* keys, std::size_t n, std::uint32_t* ids, float* depths) {
    std::size_t i = 0;
#if defined(__AVX512F__)
    // Sixteen at a time: the low halves are the ids, the high halves the depths, and the id
    // kNone where the depth is +inf (only the empty key has it: no fragment at +inf is kept).
    const __m512i low =
        _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
    const __m512i high = _mm512_add_epi32(low, _mm512_set1_epi32(1));
    const __m512i infinity = _mm512_set1_epi32(std::int32_t(kEmptyKey >> 32));
    for (; i + 16 <= n; i += 16) {
        const __m512i k0 = _mm512_loadu_si512(keys + i), k1 = _mm512_loadu_si512(keys + i + 8);
        const __m512i depth = _mm512_permutex2var_epi32(k0, high, k1);
        const __m512i id =
            _mm512_mask_mov_epi32(_mm512_permutex2var_epi32(k0, low, k1),
                                  _mm512_cmpeq_epi32_mask(depth, infinity), _mm512_set1_epi32(-1));
        _mm512_storeu_si512(ids + i, id);
        _mm512_storeu_si512(depths + i, depth);
        _mm512_storeu_si512(keys + i, _mm512_set1_epi64(std::int64_t(kEmptyKey)));
        _mm512_storeu_si512(keys + i + 8, _mm512_set1_epi64(std::int64_t(kEmptyKey)));
    }
#endif
    for (; i < n; ++i) {
        ids[i] = keys[i] == kEmptyKey ? VisibilityBuffer::kNone : std::uint32_t(keys[i]);
        depths[i] = std::bit_cast<float>(std::uint32_t(keys[i] >> 32));
        keys[i] = kEmptyKey;
    }
}

#pragma GCC diagnostic pop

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
        std::uint64_t* key = tile.key + tile.rowStart(j);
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
            // The order-free test (ZBufferFastKernel.h): the smaller (z, t) pair is kept.
            const std::uint64_t fragment = depthKey(float(1.0 / w), t);
            const std::size_t at = std::size_t(i - tile.originX);
            if (!(fragment < key[at])) {
                continue;
            }
            key[at] = fragment;
            ++counts.written;
        }
    }
    return any;
}

} // namespace sightline

// The inner loop of the fast Z-buffer (hsr/ZBufferFast.h): one triangle drawn into one tile of
// the visibility buffer, #32 step 3 restricted to the tile. Every kernel gives the same result
// bit for bit: a scalar one (64-bit integer edge functions, as hsr/Coverage.h), where the
// build targets AVX-512 (or else AVX2 with FMA) a SIMD row kernel, eight pixels of a row at a
// time, and with AVX-512 a stamp kernel drawing boxes up to 16 pixels wide whole (up to 64 in
// strips of 16), 16 pixels a step in 32-bit integer lanes (hsr/ZBufferFastStamp512.cpp, which
// says why that is exact).
//
// Why the row kernel is exact: the edge functions a·px + b·py + c have integer coefficients on
// the 1/256-pixel grid with |a|, |b| < 2^24 and |px|, |py|, |c| < 2^47 for images up to 2^16
// pixels a side, so every product and sum is an integer below 2^53 and double arithmetic
// (fused or not) gives it exactly; the coverage decision is the integer one. Depth is computed
// as the notes path does, 1/z = a·x + b·y + c in double at the centre, z = 1/(1/z) rounded to
// float; the SIMD kernels evaluate that expression with one fused multiply-add, as the
// compiler contracts the scalar code when FMA is available (the test of the fast path against
// the notes path checks both agree bit for bit).
//
// The depth test is ORDER-FREE (session 15): a pixel holds one 64-bit key, (float bits of z) <<
// 32 | id, and a fragment is kept when its key is smaller. z > 0 (w > 0), so the bits order as
// the values, and the pixel ends with the smallest (z, id) pair whatever the order its
// fragments come in. The ids a tile draws with grow with the notes path's drawing order (bin
// positions, or the projected triangles' indices), so that is the notes path's pixel: the
// nearest, and of equal depths the first drawn. The fast path may so draw a tile's entries in
// any order (ZBufferFast.cpp draws them grouped by stamp class); only its "pixels written"
// count, fragments accepted in its own order, depends on the order. The empty pixel's key is
// (bits of +inf) << 32 | 0: a fragment at z = +inf is never kept, as with the float test. A
// fragment behind the eye (w ≤ 0, or NaN) has a negative, infinite or NaN z, whose key is
// above every held key, so the AVX-512 kernels need no separate w > 0 test.
#pragma once

#include "hsr/PolygonPipeline.h"
#include "hsr/TileBins.h"

#include <bit>
#include <cstddef>
#include <cstdint>

namespace sightline {

// The fast path's SIMD row kernel. 512: AVX-512 (F, VL, DQ); 256: AVX2 with FMA, where AVX-512
// is absent or the build asks for it (CMake option SIGHTLINE_HSR_AVX2).
#if defined(SIGHTLINE_HSR_AVX2) && defined(__AVX2__) && defined(__FMA__)
#define SIGHTLINE_ZFAST_SIMD 256
#elif defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
#define SIGHTLINE_ZFAST_SIMD 512
#elif defined(__AVX2__) && defined(__FMA__)
#define SIGHTLINE_ZFAST_SIMD 256
#endif
// The AVX2 row kernel exists wherever the build has AVX2 and FMA, AVX-512 or not (its file is
// compiled without AVX-512): an AVX-512 build does not use it but tests it.
#if defined(__AVX2__) && defined(__FMA__)
#define SIGHTLINE_ZFAST_AVX2 1
#endif

// Whether the SIMD kernel was compiled in.
constexpr bool zfastSimdAvailable() {
#if defined(SIGHTLINE_ZFAST_SIMD)
    return true;
#else
    return false;
#endif
}

// The depth key of a fragment (the file comment): smaller is kept.
inline std::uint64_t depthKey(float z, std::uint32_t id) {
    return std::uint64_t(std::bit_cast<std::uint32_t>(z)) << 32 | id;
}
// An empty pixel: depth +inf, id 0 (so no fragment at +inf is kept).
inline constexpr std::uint64_t kEmptyKey = std::uint64_t(0x7F800000u) << 32;

// Keys split into the visibility buffer's ids (VisibilityBuffer::kNone where empty) and
// depths, n of them (AVX-512: 16 at a time), and reset to kEmptyKey on the way: the next tile
// finds its buffer cleared without a pass of its own.
void splitAndClearKeys(std::uint64_t* keys, std::size_t n, std::uint32_t* ids, float* depths);

// The part of a key buffer one tile owns: pixels [x0, x1) × [y0, y1). `key` addresses pixel
// (originX, originY), rows `stride` apart: pixel (i, j) is element (j − originY)·stride +
// (i − originX). Origin (0, 0): a whole image's buffer; origin (x0, y0): a buffer of the tile
// alone (hsr/ZBufferFast.h). Never an address before the array's start.
struct TileTarget {
    std::uint64_t* key;
    std::size_t stride;
    int x0, y0, x1, y1;
    int originX = 0, originY = 0;

    std::size_t rowStart(int j) const { return std::size_t(j - originY) * stride; }
};

struct KernelCounts {
    std::uint64_t tested = 0;  // covered pixel centres
    std::uint64_t written = 0; // accepted fragments (smaller key), in the order drawn
};

// Draws triangle `t` (snapped `s`, depth plane `invZ`) into `tile`; true when it covers at
// least one pixel centre there. Each kernel takes any triangle and gives the same result.
bool drawTriangleScalar(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                        const TileTarget& tile, KernelCounts& counts);
#if defined(SIGHTLINE_ZFAST_SIMD)
// The row kernel of this build (images up to 2^16 pixels a side).
bool drawTriangleSimd(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                      const TileTarget& tile, KernelCounts& counts);
#endif
// Entries per drawStampChunk call (its grouped order is within such chunks of a bin).
inline constexpr int kStampChunk = 256;

#if SIGHTLINE_ZFAST_SIMD == 512
#define SIGHTLINE_ZFAST_STAMP 1
// The AVX-512 stamp kernel (hsr/ZBufferFastStamp512.cpp): a clipped box of at most 16 × 64
// pixels drawn whole, 16 centres a step in 32-bit integer lanes, one up to 64 × 64 in strips
// of 16 columns; anything else by the row kernel (images up to 2^16 pixels a side).
bool drawTriangleStamp(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                       const TileTarget& tile, KernelCounts& counts);

// Up to kStampChunk consecutive entries of a tile's bin (`records`; entry k's id `ids[k]`, or
// `firstId` + k where `ids` is null) drawn as drawTriangleStamp draws each, but grouped by
// stamp class and number of steps (hsr/ZBufferFastStamp512.cpp): the same keys in the end
// (the order-free test); covered[k]: 0 where entry k covered no centre, else 1 where its
// candidate box lies inside the tile and 2 where it leaves it. `following`: how many records
// after these exist (read ahead into the cache).
void drawStampChunk(const BinRecord* records, int n, int following, std::uint32_t firstId,
                    const std::uint32_t* ids, const TileTarget& tile, KernelCounts& counts,
                    std::uint8_t* covered);
#endif
// Whether the stamp kernels (and drawStampChunk's grouped order) were compiled in.
constexpr bool zfastStampAvailable() {
#if defined(SIGHTLINE_ZFAST_STAMP)
    return true;
#else
    return false;
#endif
}

#if defined(SIGHTLINE_ZFAST_AVX2)
namespace avx2 {
// The AVX2 row kernel (drawTriangleSimd where SIGHTLINE_ZFAST_SIMD is 256).
bool drawTriangleRow(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                     const TileTarget& tile, KernelCounts& counts);
} // namespace avx2
#endif

// With the AVX2 row kernel, candidate boxes of at most this many pixels are drawn by the
// scalar kernel (HsrKernel_* micro-benchmarks, whose whole-frame buffer misses the cache;
// docs/performance.md).
inline constexpr int kZfastScalarBoxPixels = 12;

// The kernel the fast path uses for `s` (all give the same result): with `simd` false, or
// without SIMD, the scalar one; with AVX-512 the stamp kernel for every triangle (it hands wide
// boxes to the row kernel; on the bin records of real frames drawn into a tile buffer it is
// the fastest for small and large boxes alike: HsrTile_* micro-benchmarks, docs/
// performance.md); with AVX2 the row kernel for boxes of more than kZfastScalarBoxPixels.
// Inline, so the tile loop calls the kernel itself.
inline bool drawTriangleFast(const SnappedTriangle& s, const InverseDepthPlane& invZ,
                             std::uint32_t t, const TileTarget& tile, KernelCounts& counts,
                             bool simd) {
#if defined(SIGHTLINE_ZFAST_STAMP)
    if (simd) {
        return drawTriangleStamp(s, invZ, t, tile, counts);
    }
#elif defined(SIGHTLINE_ZFAST_SIMD)
    if (simd && (s.x1 - s.x0) * (s.y1 - s.y0) > kZfastScalarBoxPixels) {
        return drawTriangleSimd(s, invZ, t, tile, counts);
    }
#endif
    (void)simd;
    return drawTriangleScalar(s, invZ, t, tile, counts);
}

} // namespace sightline

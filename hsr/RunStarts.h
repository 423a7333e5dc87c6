// The first pixel of each run of equal ids along a row of a visibility buffer: how the shading
// pass finds the triangles some pixel shows without visiting each pixel's triangle (a run shows
// one triangle, so its first pixel stands for all of it). Used for the two-phase pass's marks
// (hsr/ShadingPass.cpp) and the fused tiles' flags (hsr/ShadingPassTiles.cpp).
#pragma once

#include "hsr/VisibilityBuffer.h"

#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sightline {

// Calls visit(id) for every pixel of ids[x0, x1) whose id is not VisibilityBuffer::kNone and
// differs from its left neighbour's (pixel x0 counts as a start): each run once, in order.
template <typename Visit>
void forEachRunStart(const std::uint32_t* ids, std::size_t x0, std::size_t x1, Visit&& visit) {
    std::size_t x = x0;
    std::uint32_t last = VisibilityBuffer::kNone;
#if defined(__AVX512F__)
    // 16 pixels at a time: a lane starts a run where its id differs from the previous pixel's
    // (lane 0's previous pixel is `last`).
    const __m512i none = _mm512_set1_epi32(int(VisibilityBuffer::kNone));
    for (; x + 16 <= x1; x += 16) {
        const __m512i v = _mm512_loadu_si512(ids + x);
        // (The masked form: the unmasked one trips g++ 12's -Wmaybe-uninitialized.)
        const __m512i previous =
            _mm512_mask_alignr_epi32(v, __mmask16(0xFFFF), v, _mm512_set1_epi32(int(last)), 15);
        __mmask16 starts =
            _mm512_cmpneq_epu32_mask(v, previous) & _mm512_cmpneq_epu32_mask(v, none);
        while (starts != 0) {
            visit(ids[x + std::size_t(__builtin_ctz(starts))]);
            starts &= __mmask16(starts - 1);
        }
        last = ids[x + 15];
    }
#endif
    for (; x < x1; ++x) {
        const std::uint32_t t = ids[x];
        if (t != VisibilityBuffer::kNone && t != last) {
            visit(t);
        }
        last = t;
    }
}

} // namespace sightline

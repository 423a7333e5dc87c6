// One tile of the fast Z-buffer's fused path (hsr/ZBufferFast.h): what the tile's visibility
// step leaves for its Gouraud shading (ShadingPass::shadeTile), and the per-thread scratch the
// shading reuses from tile to tile and frame to frame.
//
// The tile's visibility buffer holds, per pixel, the BIN POSITION k of the triangle shown there
// (an index into the tile's bin list, TileBins::list) instead of the projected triangle's
// index: small and dense, so the tile's shown triangles are flagged in an array as long as its
// list, and numbered (a record slot each, in increasing k) without any per-scene array.
#pragma once

#include "core/math/Math.h"
#include "hsr/GouraudPixels.h"

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sightline {

// ShadingPass::shadeTile's step 2, one entry at a time: each flagged (≠ 0) slot[k] of the
// `entries` bin positions becomes its record slot (0, 1, … in increasing k) and that slot's
// scene triangle scene[slot] = sources[list[k]]; the unflagged stay 0. Returns the number of
// slots. The reference numberShown must equal.
inline int numberShownScalar(std::uint32_t* slot, std::size_t entries, const std::uint32_t* list,
                             const std::uint32_t* sources, std::uint32_t* scene) {
    int count = 0;
    for (std::size_t k = 0; k < entries; ++k) {
        if (slot[k] != 0) {
            slot[k] = std::uint32_t(count);
            scene[std::size_t(count)] = sources[list[k]];
            ++count;
        }
    }
    return count;
}

// The same, 16 entries at a time with AVX-512: the flags as a mask, the slot numbers expanded
// into the flagged lanes, the flagged list entries compressed (in a register: the compressing
// store to memory is microcoded and slow on AMD's cores) and stored to their slots with a
// masked store; then, in a second loop, each slot's projected triangle replaced by its scene
// triangle. The look-ups sources[·] are scattered cache misses: in a loop of their own they
// are independent of each other and of any branch (which entries a tile shows is data: a
// branch on it, or on their count per 16 entries, mispredicts), so they overlap.
inline int numberShown(std::uint32_t* slot, std::size_t entries, const std::uint32_t* list,
                       const std::uint32_t* sources, std::uint32_t* scene) {
#if defined(__AVX512F__)
    const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    int count = 0;
    for (std::size_t k = 0; k < entries; k += 16) {
        const std::size_t left = entries - k;
        const __mmask16 live = left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1u);
        const __m512i flags = _mm512_maskz_loadu_epi32(live, slot + k);
        const __mmask16 flagged = _mm512_mask_test_epi32_mask(live, flags, flags);
        const __m512i numbers =
            _mm512_maskz_expand_epi32(flagged, _mm512_add_epi32(_mm512_set1_epi32(count), lanes));
        _mm512_mask_storeu_epi32(slot + k, live, numbers);
        const int n = __builtin_popcount(flagged);
        _mm512_mask_storeu_epi32(
            scene + count, __mmask16((1u << n) - 1u),
            _mm512_maskz_compress_epi32(flagged, _mm512_maskz_loadu_epi32(live, list + k)));
        count += n;
    }
    for (int i = 0; i < count; ++i) {
        scene[i] = sources[scene[i]];
    }
    return count;
#else
    return numberShownScalar(slot, entries, list, sources, scene);
#endif
}

struct GouraudTile {
    int x0, y0, x1, y1; // pixels [x0, x1) × [y0, y1)
    // Pixel (i, j) is element (j − y0)·(x1 − x0) + (i − x0): bin position or
    // VisibilityBuffer::kNone, and its depth.
    const std::uint32_t* ids;
    const float* depths;
    std::span<const std::uint32_t> list; // bin position → projected triangle
};

// Grows to the largest tile and list seen, then allocates nothing.
struct GouraudTileScratch {
    std::vector<std::uint32_t> slot;       // per bin position: shown (≠ 0), then its record slot
    std::vector<std::uint32_t> scene;      // per slot: its scene triangle
    std::vector<GouraudTriangle> records;  // per slot
    std::unique_ptr<Vec3f[][3]> colors;    // per slot: the vertex colours (kExact pixels read them)
    std::vector<std::uint8_t> laneCorners; // per slot: corners lit in lanes
    std::size_t slots = 0;                 // capacity of the per-slot arrays

    // The per-slot arrays for at least n slots, the per-position one for `positions`.
    void reserve(std::size_t n, std::size_t positions) {
        if (slot.size() < positions) {
            slot.resize(positions);
        }
        if (slots < n) {
            scene.resize(n);
            records.resize(n);
            colors = std::make_unique<Vec3f[][3]>(n);
            laneCorners.resize(n);
            slots = n;
        }
    }
    std::uint64_t bytes() const {
        return slot.capacity() * sizeof(std::uint32_t) + scene.capacity() * sizeof(std::uint32_t) +
               records.capacity() * sizeof(GouraudTriangle) + slots * sizeof(Vec3f[3]) +
               laneCorners.capacity();
    }
};

} // namespace sightline

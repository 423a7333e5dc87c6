// The Gouraud pixel loop: see GouraudPixels.h.
#include "hsr/GouraudPixels.h"

#include "core/shading/Shading.h"
#include "hsr/VisibilityBuffer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sightline {

// The records (gouraudTriangle, gouraudTriangles, barycentricGradients): hsr/GouraudRecords.cpp.

// Inside the row loops x is the element of the row's arrays (ids, depths and the Framebuffer
// planes, whose row pointers start at pixel `base`) and x + base the pixel: the public
// functions pass [x0 − base, x1 − base) and return pixels. (Indexing ids[x − base] instead, per
// access, made the AVX-512 loop with the normal plane about a fifth slower: docs/performance.md.)

namespace {

// One pixel of the row loop. Returns false (writing nothing) where the record is kExact.
template <bool kNormals, bool kObjects>
inline bool shadePixel(int x, int base, float fy, std::uint32_t t, const float* depths,
                       const std::uint32_t* sources, const GouraudTriangle* records,
                       const Vec4f& miss, Vec4f* rgba, float* zs, Vec3f* normals,
                       std::uint32_t* objects) {
    const GouraudTriangle* g = t == VisibilityBuffer::kNone ? nullptr : &records[sources[t]];
    if (g == nullptr || g->objectId == 0) {
        rgba[x] = miss;
        zs[x] = kInfinity;
        if constexpr (kNormals) {
            normals[x] = Vec3f(0);
        }
        if constexpr (kObjects) {
            objects[x] = 0;
        }
        return true;
    }
    if (g->flags & GouraudTriangle::kExact) {
        return false;
    }
    const float z = depths[x];
    const float u = float(x + base) - g->refX, v = fy - g->refY;
    rgba[x] = Vec4f(z * gouraudMix(g->colorA.x, g->colorB.x, g->colorC.x, u, v),
                    z * gouraudMix(g->colorA.y, g->colorB.y, g->colorC.y, u, v),
                    z * gouraudMix(g->colorA.z, g->colorB.z, g->colorC.z, u, v), 1.0f);
    zs[x] = z;
    if constexpr (kNormals) {
        normals[x] = gouraudNormal(*g, u, v);
    }
    if constexpr (kObjects) {
        objects[x] = g->objectId;
    }
    return true;
}

// The scalar row loop for one choice of optional planes, so the choice costs nothing per pixel:
// without the normal plane the interpolated normal (a normalisation per pixel on smooth
// surfaces) is not computed at all.
template <bool kNormals, bool kObjects>
int shadeRowScalar(int y, int x0, int x1, const std::uint32_t* ids, const float* depths,
                   const std::uint32_t* sources, const GouraudTriangle* records,
                   const Vec3f& background, Framebuffer& target, int base) {
    const std::size_t row = target.index(0, y) + std::size_t(base);
    Vec4f* rgba = target.rgbaPlane().data() + row;
    float* zs = target.depthPlane().data() + row;
    Vec3f* normals = kNormals ? target.normalPlane().data() + row : nullptr;
    std::uint32_t* objects = kObjects ? target.objectIdPlane().data() + row : nullptr;
    const Vec4f miss(background, 0.0f);
    const float fy = float(y);
    // The records are looked up at random (by triangle): fetch the one kAhead pixels on while
    // this one is shaded, so the look-up latency overlaps the arithmetic.
    constexpr int kAhead = 16;
    for (int x = x0; x < x1; ++x) {
        if (x + kAhead < x1) {
            const std::uint32_t ahead = ids[x + kAhead];
            if (ahead != VisibilityBuffer::kNone) {
                const GouraudTriangle* r = &records[sources[ahead]];
                __builtin_prefetch(r);
                if constexpr (kNormals) {
                    __builtin_prefetch(reinterpret_cast<const char*>(r) + 64);
                }
            }
        }
        if (!shadePixel<kNormals, kObjects>(x, base, fy, ids[x], depths, sources, records, miss,
                                            rgba, zs, normals, objects)) {
            return x;
        }
    }
    return x1;
}

#if defined(__AVX512F__)

inline __m512 mix16(__m512 a, __m512 b, __m512 c, __m512 u, __m512 v) {
    return _mm512_fmadd_ps(v, c, _mm512_fmadd_ps(u, b, a));
}

inline __m512 dot16(__m512 ax, __m512 ay, __m512 az, __m512 bx, __m512 by, __m512 bz) {
    return _mm512_fmadd_ps(az, bz, _mm512_fmadd_ps(ay, by, _mm512_mul_ps(ax, bx)));
}

// Writes 16 pixels' (r, g, b, a) planes as 16 consecutive Vec4f: pairs (r, g) and (b, a)
// interleaved, then the pairs of four pixels at a time.
inline void storeRgba(float* out, __m512 r, __m512 g, __m512 b, __m512 a) {
    const __m512i lo = _mm512_setr_epi32(0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
    const __m512i hi = _mm512_add_epi32(lo, _mm512_set1_epi32(8));
    const __m512i quad0 = _mm512_setr_epi32(0, 1, 16, 17, 2, 3, 18, 19, 4, 5, 20, 21, 6, 7, 22, 23);
    const __m512i quad1 = _mm512_add_epi32(quad0, _mm512_set1_epi32(8));
    const __m512 rgLo = _mm512_permutex2var_ps(r, lo, g), rgHi = _mm512_permutex2var_ps(r, hi, g);
    const __m512 baLo = _mm512_permutex2var_ps(b, lo, a), baHi = _mm512_permutex2var_ps(b, hi, a);
    _mm512_storeu_ps(out, _mm512_permutex2var_ps(rgLo, quad0, baLo));
    _mm512_storeu_ps(out + 16, _mm512_permutex2var_ps(rgLo, quad1, baLo));
    _mm512_storeu_ps(out + 32, _mm512_permutex2var_ps(rgHi, quad0, baHi));
    _mm512_storeu_ps(out + 48, _mm512_permutex2var_ps(rgHi, quad1, baHi));
}

// Writes 16 pixels' (x, y, z) planes as 16 consecutive Vec3f: float k of the 48 is channel
// k mod 3 of pixel k / 3.
inline void storeVec3(float* out, __m512 x, __m512 y, __m512 z) {
    alignas(64) static constexpr std::int32_t kIndex[3][16] = {
        {0, 16, 0, 1, 17, 1, 2, 18, 2, 3, 19, 3, 4, 20, 4, 5},
        {21, 5, 6, 22, 6, 7, 23, 7, 8, 24, 8, 9, 25, 9, 10, 26},
        {10, 11, 27, 11, 12, 28, 12, 13, 29, 13, 14, 30, 14, 15, 31, 15}};
    // The lanes that take z (channel 2): k mod 3 == 2 for k = 16·part + lane.
    constexpr __mmask16 kZ[3] = {0x4924, 0x2492, 0x9249};
    for (int part = 0; part < 3; ++part) {
        const __m512i index = _mm512_load_si512(kIndex[part]);
        const __m512 xy = _mm512_permutex2var_ps(x, index, y);
        _mm512_storeu_ps(out + 16 * part, _mm512_mask_permutexvar_ps(xy, kZ[part], index, z));
    }
}

// A record with objectId 0: what a pixel showing no triangle reads in the transposed blocks
// below, so its lane takes the background as the scalar loop's null record does.
alignas(64) const GouraudTriangle kMissRecord{};

// Record floats [4·chunk, 4·chunk + 4) of 16 pixels' records, one field per register, lane i
// pixel i's: out[c] lane i = float 4·chunk + c of *rec[i]. Four records' four floats go into the
// four 128-bit lanes of each register (a load and three inserts) so that an in-lane 4 × 4
// transpose leaves pixel 4k + j in lane 4k + j: register j takes records j, 4 + j, 8 + j,
// 12 + j.
inline void transposeChunk(const GouraudTriangle* const rec[16], int chunk, __m512 out[4]) {
    // (The masked forms: the unmasked ones trip g++ 12's -Wmaybe-uninitialized.)
    constexpr __mmask16 kAll = 0xFFFF;
    __m512 a[4];
    for (int j = 0; j < 4; ++j) {
        const auto at = [&](int i) { return reinterpret_cast<const float*>(rec[i]) + 4 * chunk; };
        __m512 r = _mm512_maskz_broadcast_f32x4(kAll, _mm_loadu_ps(at(j)));
        r = _mm512_insertf32x4(r, _mm_loadu_ps(at(4 + j)), 1);
        r = _mm512_insertf32x4(r, _mm_loadu_ps(at(8 + j)), 2);
        a[j] = _mm512_insertf32x4(r, _mm_loadu_ps(at(12 + j)), 3);
    }
    // Per 128-bit lane: (x0 y0 z0 w0) … (x3 y3 z3 w3) → (x0 x1 x2 x3) … (w0 w1 w2 w3).
    const __m512 t0 = _mm512_mask_unpacklo_ps(a[0], kAll, a[0], a[1]);
    const __m512 t1 = _mm512_mask_unpackhi_ps(a[0], kAll, a[0], a[1]);
    const __m512 t2 = _mm512_mask_unpacklo_ps(a[2], kAll, a[2], a[3]);
    const __m512 t3 = _mm512_mask_unpackhi_ps(a[2], kAll, a[2], a[3]);
    const auto lo = [](__m512 p, __m512 q) {
        const __m512d pd = _mm512_castps_pd(p);
        return _mm512_castpd_ps(_mm512_mask_unpacklo_pd(pd, 0xFF, pd, _mm512_castps_pd(q)));
    };
    const auto hi = [](__m512 p, __m512 q) {
        const __m512d pd = _mm512_castps_pd(p);
        return _mm512_castpd_ps(_mm512_mask_unpackhi_pd(pd, 0xFF, pd, _mm512_castps_pd(q)));
    };
    out[0] = lo(t0, t2);
    out[1] = hi(t0, t2);
    out[2] = lo(t1, t3);
    out[3] = hi(t1, t3);
}

// The row loop, 16 pixels at a time: see shadeGouraudRow. (Masked forms of some intrinsics
// with an all-ones or the live mask: the unmasked ones trip g++ 12's -Wmaybe-uninitialized.)
template <bool kNormals, bool kObjects>
int shadeRow(int y, int x0, int x1, const std::uint32_t* ids, const float* depths,
             const std::uint32_t* sources, const GouraudTriangle* records, const Vec3f& background,
             Framebuffer& target, int base) {
    const std::size_t row = target.index(0, y) + std::size_t(base);
    float* rgba = &target.rgbaPlane()[row].x;
    float* zs = target.depthPlane().data() + row;
    float* normals = kNormals ? &target.normalPlane()[row].x : nullptr;
    std::uint32_t* objects = kObjects ? target.objectIdPlane().data() + row : nullptr;
    const __m512i constantNormal = _mm512_set1_epi32(int(GouraudTriangle::kConstantNormal));
    const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    // The record's floats the loop reads: up to colorC, or up to normalC.
    constexpr int kFields =
        int((kNormals ? offsetof(GouraudTriangle, normalC) : offsetof(GouraudTriangle, colorC)) /
            sizeof(float)) +
        3;
    // Up to this many runs in a block, each run broadcasts its record's fields into its lanes;
    // above it, the block reads its 16 pixels' records whole and transposes them, at a cost
    // that does not grow with the runs. With the N plane (25 fields a run) every block is
    // transposed: measured cheaper at any run count (docs/performance.md, "#10: the fused
    // tiles' pixel loop").
    constexpr int kMaxRuns = kNormals ? 0 : 8;
    // The fields in whole chunks of four floats, as the transposed blocks fill them.
    constexpr int kSlots = (kFields + 3) / 4 * 4;
    const __m512 missR = _mm512_set1_ps(background.x), missG = _mm512_set1_ps(background.y),
                 missB = _mm512_set1_ps(background.z);
    const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f);
    const __m512 infinity = _mm512_set1_ps(kInfinity);
    const __m512 fy = _mm512_set1_ps(float(y));
    const __m512i exact = _mm512_set1_epi32(int(GouraudTriangle::kExact));
    int x = x0;
    for (; x + 16 <= x1; x += 16) {
        const __m512i id = _mm512_loadu_si512(ids + x);
        // A run of equal ids starts where a pixel's id differs from its left neighbour's.
        const __m512i previous =
            _mm512_mask_alignr_epi32(id, __mmask16(0xFFFF), id, _mm512_set1_epi32(int(ids[x])), 15);
        std::uint32_t starts = std::uint32_t(_mm512_cmpneq_epu32_mask(id, previous)) | 1u;
        __m512 f[kSlots];
        __mmask16 hit = 0;
        bool exactRecord = false;
        if (std::popcount(starts) > kMaxRuns) {
            // Many short runs (triangles of a pixel or two): every pixel's record, a miss
            // reading kMissRecord, four floats at a time into the lanes.
            const GouraudTriangle* rec[16];
            for (int i = 0; i < 16; ++i) {
                const std::uint32_t t = ids[x + i];
                rec[i] = t == VisibilityBuffer::kNone ? &kMissRecord : &records[sources[t]];
            }
            transposeChunk(rec, 0, f);
            const __m512i objectId = _mm512_castps_si512(f[2]);
            hit = _mm512_mask_test_epi32_mask(__mmask16(0xFFFF), objectId, objectId);
            exactRecord = _mm512_mask_test_epi32_mask(hit, _mm512_castps_si512(f[3]), exact) != 0;
            // The normals' chunks past normalA only where a lane's normal is interpolated.
            constexpr int kFlat = kNormals ? 5 : kSlots / 4;
            if (!exactRecord) {
                for (int chunk = 1; chunk < kFlat; ++chunk) {
                    transposeChunk(rec, chunk, f + 4 * chunk);
                }
                if (kNormals && _mm512_mask_testn_epi32_mask(hit, _mm512_castps_si512(f[3]),
                                                             constantNormal) != 0) {
                    for (int chunk = kFlat; chunk < kSlots / 4; ++chunk) {
                        transposeChunk(rec, chunk, f + 4 * chunk);
                    }
                } else {
                    for (int k = 4 * kFlat; k < kSlots; ++k) {
                        f[k] = zero; // not read: no lane interpolates its normal
                    }
                }
            }
        } else {
            // A few runs: broadcast loads into each run's lanes, far cheaper than gathers.
            for (int k = 0; k < kFields; ++k) {
                f[k] = zero;
            }
            while (starts != 0) {
                const int first = __builtin_ctz(starts);
                starts &= starts - 1;
                const int end = starts != 0 ? __builtin_ctz(starts) : 16;
                const std::uint32_t t = ids[x + first];
                if (t == VisibilityBuffer::kNone) {
                    continue;
                }
                const GouraudTriangle& g = records[sources[t]];
                if (g.objectId == 0) {
                    continue;
                }
                if (g.flags & GouraudTriangle::kExact) {
                    exactRecord = true;
                    break;
                }
                const __mmask16 run = __mmask16(((1u << end) - 1u) & ~((1u << first) - 1u));
                hit |= run;
                const float* r = reinterpret_cast<const float*>(&g);
                for (int k = 0; k < kFields; ++k) {
                    f[k] = _mm512_mask_mov_ps(f[k], run, _mm512_set1_ps(r[k]));
                }
            }
        }
        if (exactRecord) {
            // The scalar loop up to the kExact pixel, which it hands back.
            const int end = shadeRowScalar<kNormals, kObjects>(y, x, x + 16, ids, depths, sources,
                                                               records, background, target, base);
            if (end < x + 16) {
                return end;
            }
            continue;
        }
        const auto field = [&](std::size_t offset) { return f[offset / sizeof(float)]; };
        const __m512i objectId = _mm512_castps_si512(field(offsetof(GouraudTriangle, objectId)));
        const __m512i flags = _mm512_castps_si512(field(offsetof(GouraudTriangle, flags)));
        const __m512 z = _mm512_loadu_ps(depths + x);
        const __m512 fx = _mm512_maskz_cvtepi32_ps(
            __mmask16(0xFFFF), _mm512_add_epi32(_mm512_set1_epi32(x + base), lane));
        const __m512 u = _mm512_sub_ps(fx, field(offsetof(GouraudTriangle, refX)));
        const __m512 v = _mm512_sub_ps(fy, field(offsetof(GouraudTriangle, refY)));
        __m512 channel[3];
        for (int c = 0; c < 3; ++c) {
            const std::size_t at = sizeof(float) * std::size_t(c);
            const __m512 a = field(offsetof(GouraudTriangle, colorA) + at);
            const __m512 b = field(offsetof(GouraudTriangle, colorB) + at);
            const __m512 cc = field(offsetof(GouraudTriangle, colorC) + at);
            channel[c] = _mm512_mul_ps(z, mix16(a, b, cc, u, v));
        }
        storeRgba(rgba + 4 * x, _mm512_mask_blend_ps(hit, missR, channel[0]),
                  _mm512_mask_blend_ps(hit, missG, channel[1]),
                  _mm512_mask_blend_ps(hit, missB, channel[2]),
                  _mm512_mask_blend_ps(hit, zero, one));
        _mm512_storeu_ps(zs + x, _mm512_mask_blend_ps(hit, infinity, z));
        if constexpr (kObjects) {
            _mm512_storeu_si512(objects + x, _mm512_maskz_mov_epi32(hit, objectId));
        }
        if constexpr (kNormals) {
            // gouraudNormal per lane: normalA where it is constant; else the mix, normalised
            // and faced, or the geometric normal where its length is 0 or not finite.
            const __mmask16 constant = _mm512_mask_test_epi32_mask(hit, flags, constantNormal);
            const __mmask16 smooth = hit & ~constant;
            __m512 n[3], g[3] = {zero, zero, zero};
            for (int c = 0; c < 3; ++c) {
                const std::size_t at = sizeof(float) * std::size_t(c);
                // (Masked: a transposed block's missed lanes hold other records' fields.)
                n[c] = _mm512_maskz_mov_ps(hit, field(offsetof(GouraudTriangle, normalA) + at));
                if (smooth != 0) {
                    const __m512 b = field(offsetof(GouraudTriangle, normalB) + at);
                    const __m512 cc = field(offsetof(GouraudTriangle, normalC) + at);
                    g[c] = field(offsetof(GouraudTriangle, geometric) + at);
                    n[c] = _mm512_mask_mov_ps(n[c], smooth, mix16(n[c], b, cc, u, v));
                }
            }
            if (smooth != 0) {
                const __m512 len2 = dot16(n[0], n[1], n[2], n[0], n[1], n[2]);
                const __mmask16 valid = _mm512_mask_cmp_ps_mask(smooth, len2, zero, _CMP_GT_OQ) &
                                        _mm512_cmp_ps_mask(len2, infinity, _CMP_LT_OQ);
                const __m512 inverse = _mm512_div_ps(one, _mm512_maskz_sqrt_ps(smooth, len2));
                __m512 unit[3];
                for (int c = 0; c < 3; ++c) {
                    unit[c] = _mm512_mul_ps(n[c], inverse);
                }
                const __mmask16 flip =
                    valid & _mm512_cmp_ps_mask(dot16(unit[0], unit[1], unit[2], g[0], g[1], g[2]),
                                               zero, _CMP_LT_OQ);
                // −unit by its sign bit, as the scalar negation (0 − unit would turn −0 into +0).
                const __m512i sign = _mm512_set1_epi32(std::int32_t(0x80000000u));
                for (int c = 0; c < 3; ++c) {
                    const __m512 faced = _mm512_castsi512_ps(_mm512_mask_xor_epi32(
                        _mm512_castps_si512(unit[c]), flip, _mm512_castps_si512(unit[c]), sign));
                    n[c] = _mm512_mask_mov_ps(n[c], smooth, g[c]);
                    n[c] = _mm512_mask_mov_ps(n[c], valid, faced);
                }
            }
            storeVec3(normals + 3 * x, n[0], n[1], n[2]);
        }
    }
    return shadeRowScalar<kNormals, kObjects>(y, x, x1, ids, depths, sources, records, background,
                                              target, base);
}

#else

template <bool kNormals, bool kObjects>
int shadeRow(int y, int x0, int x1, const std::uint32_t* ids, const float* depths,
             const std::uint32_t* sources, const GouraudTriangle* records, const Vec3f& background,
             Framebuffer& target, int base) {
    return shadeRowScalar<kNormals, kObjects>(y, x0, x1, ids, depths, sources, records, background,
                                              target, base);
}

#endif

} // namespace

int shadeGouraudRow(int y, int x0, int x1, const std::uint32_t* ids, const float* depths,
                    const std::uint32_t* sources, const GouraudTriangle* records,
                    const Vec3f& background, Framebuffer& target, int base) {
    const FramebufferPlanes& planes = target.planes();
    if (planes.normal && planes.objectId) {
        return base + shadeRow<true, true>(y, x0 - base, x1 - base, ids, depths, sources, records,
                                           background, target, base);
    }
    if (planes.normal) {
        return base + shadeRow<true, false>(y, x0 - base, x1 - base, ids, depths, sources, records,
                                            background, target, base);
    }
    if (planes.objectId) {
        return base + shadeRow<false, true>(y, x0 - base, x1 - base, ids, depths, sources, records,
                                            background, target, base);
    }
    return base + shadeRow<false, false>(y, x0 - base, x1 - base, ids, depths, sources, records,
                                         background, target, base);
}

int shadeGouraudRowScalar(int y, int x0, int x1, const std::uint32_t* ids, const float* depths,
                          const std::uint32_t* sources, const GouraudTriangle* records,
                          const Vec3f& background, Framebuffer& target, int base) {
    const FramebufferPlanes& planes = target.planes();
    if (planes.normal && planes.objectId) {
        return base + shadeRowScalar<true, true>(y, x0 - base, x1 - base, ids, depths, sources,
                                                 records, background, target, base);
    }
    if (planes.normal) {
        return base + shadeRowScalar<true, false>(y, x0 - base, x1 - base, ids, depths, sources,
                                                  records, background, target, base);
    }
    if (planes.objectId) {
        return base + shadeRowScalar<false, true>(y, x0 - base, x1 - base, ids, depths, sources,
                                                  records, background, target, base);
    }
    return base + shadeRowScalar<false, false>(y, x0 - base, x1 - base, ids, depths, sources,
                                               records, background, target, base);
}

} // namespace sightline

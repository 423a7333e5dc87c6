// The shared vertices lit 16 at a time (SharedVertexColors::light; see SharedVertexColors.h):
// each lane does SharedVertexColors::lightVertex's operations in its order (hsr/LaneMath.h),
// with libm's powf bits per lane (hsr/LanePow.h), so the records get the same bits. A lane
// where a normalisation would take its fallback (the vertex at the eye or at a light) goes to
// lightVertex.
#include "hsr/SharedVertexColors.h"

#include "hsr/LaneMath.h"

#include <cmath>
#include <cstddef>
#include <cstring>

namespace sightline {

#if defined(__AVX512F__)

// g++ 12's unmasked AVX-512 intrinsics (unpacks, shuffles) start from an "undefined" vector,
// which its -Wmaybe-uninitialized (-Wuninitialized where it is sure) reports once they are
// inlined here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace {

// The 16 × 16 floats r[field][lane] → r[lane][field]: pairs interleaved, then quadruples (a
// 4 × 4 transpose inside each 128-bit lane), then the 128-bit lanes exchanged twice.
[[gnu::always_inline]] inline void transpose16(__m512 (&r)[16]) {
    __m512 t[16], u[16];
    for (int k = 0; k < 8; ++k) {
        t[2 * k] = _mm512_unpacklo_ps(r[2 * k], r[2 * k + 1]);
        t[2 * k + 1] = _mm512_unpackhi_ps(r[2 * k], r[2 * k + 1]);
    }
    // u[4g + m], 128-bit lane L: element 4L + m of rows 4g .. 4g + 3.
    for (int g = 0; g < 4; ++g) {
        const auto pd = [](__m512 v) { return _mm512_castps_pd(v); };
        u[4 * g + 0] = _mm512_castpd_ps(_mm512_unpacklo_pd(pd(t[4 * g]), pd(t[4 * g + 2])));
        u[4 * g + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(pd(t[4 * g]), pd(t[4 * g + 2])));
        u[4 * g + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(pd(t[4 * g + 1]), pd(t[4 * g + 3])));
        u[4 * g + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(pd(t[4 * g + 1]), pd(t[4 * g + 3])));
    }
    for (int m = 0; m < 4; ++m) {
        const __m512 even01 = _mm512_shuffle_f32x4(u[m], u[4 + m], 0x88);
        const __m512 odd01 = _mm512_shuffle_f32x4(u[m], u[4 + m], 0xDD);
        const __m512 even23 = _mm512_shuffle_f32x4(u[8 + m], u[12 + m], 0x88);
        const __m512 odd23 = _mm512_shuffle_f32x4(u[8 + m], u[12 + m], 0xDD);
        r[m] = _mm512_shuffle_f32x4(even01, even23, 0x88);
        r[4 + m] = _mm512_shuffle_f32x4(odd01, odd23, 0x88);
        r[8 + m] = _mm512_shuffle_f32x4(even01, even23, 0xDD);
        r[12 + m] = _mm512_shuffle_f32x4(odd01, odd23, 0xDD);
    }
}

// Lanes [0, count) of the columns column[0 .. fields) as `count` rows of `fields` floats from
// `out` on (columns up to the next multiple of 16 are read, not stored).
[[gnu::always_inline]] inline void storeRows(const float (*column)[16], std::size_t fields,
                                             int count, float* out) {
    for (std::size_t block = 0; block < fields; block += 16) {
        __m512 r[16];
        for (int f = 0; f < 16; ++f) {
            r[f] = _mm512_load_ps(column[block + std::size_t(f)]);
        }
        transpose16(r);
        const std::size_t n = std::min<std::size_t>(16, fields - block);
        const __mmask16 mask = __mmask16((1u << n) - 1u);
        for (int lane = 0; lane < count; ++lane) {
            _mm512_mask_storeu_ps(out + std::size_t(lane) * fields + block, mask, r[lane]);
        }
    }
}

// Lanes [0, count) of x, y, z as `count` consecutive Vec3f at `out`: float k of the 48 is
// channel k mod 3 of lane k / 3 (three stores instead of three per lane).
[[gnu::always_inline]] inline void storeVec3s(__m512 x, __m512 y, __m512 z, int count, float* out) {
    alignas(64) static constexpr std::int32_t kIndex[3][16] = {
        {0, 16, 0, 1, 17, 1, 2, 18, 2, 3, 19, 3, 4, 20, 4, 5},
        {21, 5, 6, 22, 6, 7, 23, 7, 8, 24, 8, 9, 25, 9, 10, 26},
        {10, 11, 27, 11, 12, 28, 12, 13, 29, 13, 14, 30, 14, 15, 31, 15}};
    // The lanes that take z (channel 2): k mod 3 == 2 for k = 16·part + lane.
    constexpr __mmask16 kZ[3] = {0x4924, 0x2492, 0x9249};
    const int floats = 3 * count;
    for (int part = 0; part < 3 && 16 * part < floats; ++part) {
        const __m512i index = _mm512_load_si512(kIndex[part]);
        const __m512 xy = _mm512_permutex2var_ps(x, index, y);
        const int n = std::min(16, floats - 16 * part);
        _mm512_mask_storeu_ps(out + 16 * part, __mmask16((1u << n) - 1u),
                              _mm512_mask_permutexvar_ps(xy, kZ[part], index, z));
    }
}

// What chunkColors' lanes without a shared vertex load in place of a record.
alignas(64) constexpr float kZeroLine[16] = {};

} // namespace

bool SharedVertexColors::lightLanes(std::uint32_t begin, std::uint32_t end, const Vec3d& eye,
                                    const SceneShading& shading) {
    using namespace lanes;
    constexpr int kLanes = 16;
    const std::vector<ShadingLight>& lights = shading.lights();
    const ShadingMaterial& m = shading.materials()[std::size_t(m_material[begin])];
    const Vec3f ambient = ambientTerm(shading.ambient(), m, m.color);
    const __m512 zero = _mm512_setzero_ps();
    const __mmask16 all = 0xFFFF;
    // The lanes' results, per lane column, before they go into the records.
    alignas(64) float dirOut[3][kLanes], sumOut[3][kLanes];
    alignas(64) float toLightOut[kMaxLights][3][kLanes], localOut[kMaxLights][3][kLanes];
    alignas(64) std::uint32_t keptOut[kLanes];
    for (std::uint32_t first = begin; first < end; first += kLanes) {
        const int count = int(std::min<std::uint32_t>(kLanes, end - first));
        const __mmask16 live = __mmask16((1u << count) - 1u);
        __m512 p[3], unit[3], away[3], dir[3], view[3];
        for (int c = 0; c < 3; ++c) {
            // (The arrays are padded: lanes past `count` read zeros or the next vertices.)
            const float* pc = m_position.data() + std::size_t(c) * m_padded + first;
            p[c] = _mm512_loadu_ps(pc);
            dir[c] = minusInDouble(pc, eye[c]);
            unit[c] = _mm512_loadu_ps(m_normal.data() + std::size_t(c) * m_padded + first);
            away[c] = negate16(unit[c], all);
        }
        __mmask16 valid = live;
        normalize16(dir, valid);
        for (int c = 0; c < 3; ++c) {
            view[c] = negate16(dir[c], all);
        }
        __m512 sum[2][3];
        for (int c = 0; c < 3; ++c) {
            sum[0][c] = sum[1][c] = _mm512_set1_ps(ambient[c]);
        }
        __m512i kept = _mm512_setzero_si512();
        __mmask16 both = 0;
        for (std::size_t l = 0; l < m_lights; ++l) {
            __m512 toLight[3];
            for (int c = 0; c < 3; ++c) {
                toLight[c] = _mm512_sub_ps(_mm512_set1_ps(lights[l].position[c]), p[c]);
            }
            normalize16(toLight, valid);
            for (int c = 0; c < 3; ++c) {
                _mm512_store_ps(toLightOut[l][c], toLight[c]);
            }
            // localTerm with n = ±unit on both sides, the geometric normal n as well: a side
            // keeps the light where n·L > 0 (negated as written: cos ≤ 0 skips). The negated
            // normal's dot is the negated dot, so at most one side keeps it (a lane where both
            // did would go to lightVertex).
            const __m512 cosUp = dot16(unit, toLight), cosDown = dot16(away, toLight);
            const __mmask16 up = _mm512_cmp_ps_mask(cosUp, zero, _CMP_NLE_UQ);
            const __mmask16 down = _mm512_cmp_ps_mask(cosDown, zero, _CMP_NLE_UQ);
            both |= up & down;
            const __mmask16 any = up | down;
            if ((any & valid) == 0) {
                continue;
            }
            // The keeping side's normal and cosine.
            __m512 normal[3];
            for (int c = 0; c < 3; ++c) {
                normal[c] = _mm512_mask_mov_ps(away[c], up, unit[c]);
            }
            const __m512 cosTheta = _mm512_mask_mov_ps(cosDown, up, cosUp);
            __m512 local[3];
            localTerm16(m, cosTheta, normal, toLight, view, any & valid, local);
            for (int c = 0; c < 3; ++c) {
                _mm512_store_ps(localOut[l][c], local[c]);
                const __m512 il = _mm512_set1_ps(lights[l].color[c]);
                sum[0][c] =
                    _mm512_mask_mov_ps(sum[0][c], up, _mm512_fmadd_ps(il, local[c], sum[0][c]));
                sum[1][c] =
                    _mm512_mask_mov_ps(sum[1][c], down, _mm512_fmadd_ps(il, local[c], sum[1][c]));
            }
            kept = _mm512_mask_or_epi32(kept, up, kept, _mm512_set1_epi32(std::int32_t(1u << l)));
            kept = _mm512_mask_or_epi32(kept, down, kept,
                                        _mm512_set1_epi32(std::int32_t(1u << (16 + l))));
        }
        for (int c = 0; c < 3; ++c) {
            _mm512_store_ps(dirOut[c], dir[c]);
            _mm512_store_ps(sumOut[c], sum[0][c]);
        }
        _mm512_store_si512(keptOut, kept);
        const std::uint32_t lit = valid & ~both;
        // Side −n's sums of every lane (the lanes left to lightVertex are written over below).
        storeVec3s(sum[1][0], sum[1][1], sum[1][2], count, &m_backSum[first].x);
        for (int lane = 0; lane < count; ++lane) {
            const std::uint32_t v = first + std::uint32_t(lane);
            if ((lit >> lane & 1) == 0) {
                lightVertex(v, eye, shading);
                continue;
            }
            float* r = record(v);
            for (int c = 0; c < 3; ++c) {
                r[kDir + std::size_t(c)] = dirOut[c][lane];
                r[kSum + std::size_t(c)] = sumOut[c][lane];
            }
            std::memcpy(r + kKept, &keptOut[lane], sizeof(std::uint32_t));
            float* toLight = r + kToLight;
            for (std::size_t l = 0; l < m_lights; ++l) {
                for (int c = 0; c < 3; ++c) {
                    toLight[3 * l + std::size_t(c)] = toLightOut[l][c][lane];
                }
            }
            Vec3f* terms = local(v);
            for (std::uint32_t left = keptOut[lane]; left != 0; left &= left - 1) {
                const std::size_t l = std::size_t(__builtin_ctz(left)) % 16;
                terms[l] = Vec3f(localOut[l][0][lane], localOut[l][1][lane], localOut[l][2][lane]);
            }
        }
    }
    return true;
}

void SharedVertexColors::chunkColors(const std::uint32_t* t, int n, const SceneTriangle* triangles,
                                     const SceneShading& shading, Vec3f (*color)[3],
                                     std::uint16_t (&done)[3]) const {
    // triangleColors (colorOf) with triangle i of the chunk in lane i, one corner index at a
    // time, the records (scattered lines the caller prefetched) loaded whole and transposed
    // where each is one line, else their fields gathered: the same operations lane by lane,
    // its branches as masks. The corners whose side keeps a light the face's own test drops
    // (about 3 % of the bunny's) go to partialColor one at a time.
    using namespace lanes;
    if (!m_gathers) {
        chunkColorsScalar(t, n, triangles, shading, color, done);
        return;
    }
    const __m512 zero = _mm512_setzero_ps();
    const __mmask16 all = 0xFFFF, live = __mmask16((1u << n) - 1u);
    const __m512i scene = _mm512_maskz_loadu_epi32(live, t);
    const auto plus = [](__m512i a, std::size_t b) {
        return _mm512_add_epi32(a, _mm512_set1_epi32(std::int32_t(b)));
    };
    // faceNormals' normalisation of the face normal, once for the three corners (never its
    // fallback: prepare() shares no corner of a triangle without a face normal).
    constexpr std::size_t kTriangleFloats = sizeof(SceneTriangle) / sizeof(float);
    constexpr std::size_t kFace = offsetof(SceneTriangle, faceNormal) / sizeof(float);
    const __m512i faceAt =
        plus(_mm512_mullo_epi32(scene, _mm512_set1_epi32(kTriangleFloats)), kFace);
    const float* triangleFloats = reinterpret_cast<const float*>(triangles);
    __m512 face[3];
    for (int c = 0; c < 3; ++c) {
        face[c] =
            _mm512_mask_i32gather_ps(zero, live, plus(faceAt, std::size_t(c)), triangleFloats, 4);
    }
    __mmask16 faced = live;
    normalize16(face, faced);
    const float* records = record(0);
    const bool lined = m_stride == kLineFloats;
    const auto gather = [&](__mmask16 mask, __m512i at, std::size_t field) {
        return _mm512_mask_i32gather_ps(zero, mask, plus(at, field), records, 4);
    };
    // The colours as columns (corner k's component c at 3k + c), then rows of 9 floats: the
    // chunk's color[i].
    alignas(64) float column[16][16];
    for (int f = 9; f < 16; ++f) {
        _mm512_store_ps(column[f], zero);
    }
    alignas(64) std::uint32_t vertexOut[3][16], passOut[3][16];
    __mmask16 partial[3];
    for (int k = 0; k < 3; ++k) {
        const __m512i corner =
            plus(_mm512_mullo_epi32(scene, _mm512_set1_epi32(3)), std::size_t(k));
        const __m512i v =
            _mm512_mask_i32gather_epi32(_mm512_set1_epi32(-1), live, corner, m_corner.data(), 4);
        __mmask16 ok =
            _mm512_mask_cmpneq_epi32_mask(live, v, _mm512_set1_epi32(std::int32_t(kNoVertex)));
        const __m512i at = _mm512_mullo_epi32(v, _mm512_set1_epi32(std::int32_t(m_stride)));
        // Where a record is one line, the 16 lanes' records are loaded whole and transposed
        // (16 loads and 64 shuffles instead of 16 gathers of 16), field f in row[f]; the
        // lanes outside a read's mask are zeroed, as the masked gathers leave them.
        __m512 row[kLineFloats];
        if (lined) {
            alignas(64) std::uint32_t index[16];
            _mm512_store_si512(index, v);
            for (int i = 0; i < 16; ++i) {
                row[i] = _mm512_load_ps((ok >> i & 1) != 0 ? record(index[i]) : kZeroLine);
            }
            transpose16(row);
        }
        const auto read = [&](__mmask16 mask, std::size_t f) {
            return lined ? _mm512_maskz_mov_ps(mask, row[f]) : gather(mask, at, f);
        };
        __m512 dir[3], normal[3], geometric[3];
        for (int c = 0; c < 3; ++c) {
            dir[c] = read(ok, kDir + std::size_t(c));
        }
        // A zero dir: a normalisation's fallback, per corner (NaN ≠ 0, as in the scalar test).
        ok &= _mm512_cmp_ps_mask(dir[0], zero, _CMP_NEQ_UQ) |
              _mm512_cmp_ps_mask(dir[1], zero, _CMP_NEQ_UQ) |
              _mm512_cmp_ps_mask(dir[2], zero, _CMP_NEQ_UQ);
        // The geometric normal turned to the eye, and the side the shading normal is turned to.
        const __mmask16 towards = _mm512_cmp_ps_mask(dot16(face, dir), zero, _CMP_LT_OQ);
        for (int c = 0; c < 3; ++c) {
            geometric[c] = _mm512_mask_mov_ps(negate16(face[c], all), towards, face[c]);
            normal[c] = read(ok, kNormal + std::size_t(c));
        }
        const __mmask16 back = _mm512_cmp_ps_mask(dot16(normal, geometric), zero, _CMP_LT_OQ);
        const __m512i keptBoth = _mm512_castps_si512(read(ok, kKept));
        const __m512i kept = _mm512_and_si512(
            _mm512_srlv_epi32(keptBoth, _mm512_maskz_mov_epi32(back, _mm512_set1_epi32(16))),
            _mm512_set1_epi32(0xFFFF));
        // localTerm's second test for every light, masked with the kept ones.
        __m512i pass = _mm512_setzero_si512();
        for (std::size_t l = 0; l < m_lights; ++l) {
            __m512 toLight[3];
            for (int c = 0; c < 3; ++c) {
                toLight[c] = read(ok, kToLight + 3 * l + std::size_t(c));
            }
            const __mmask16 passes =
                _mm512_cmp_ps_mask(dot16(geometric, toLight), zero, _CMP_NLE_UQ);
            pass =
                _mm512_mask_or_epi32(pass, passes, pass, _mm512_set1_epi32(std::int32_t(1u << l)));
        }
        pass = _mm512_and_si512(pass, kept);
        // Every kept light passes: the side's sum from the record.
        const __mmask16 whole = ok & _mm512_cmpeq_epi32_mask(pass, kept);
        // (Side −n's sum from the cold array: almost never.)
        const __mmask16 front = whole & ~back, behind = whole & back;
        const __m512i backAt = _mm512_mullo_epi32(v, _mm512_set1_epi32(3));
        const float* backSum = &m_backSum.data()->x;
        for (int c = 0; c < 3; ++c) {
            __m512 sum = read(front, kSum + std::size_t(c));
            if (behind != 0) {
                sum =
                    _mm512_mask_i32gather_ps(sum, behind, plus(backAt, std::size_t(c)), backSum, 4);
            }
            _mm512_store_ps(column[3 * k + c], sum);
        }
        partial[k] = ok & ~whole;
        if (partial[k] != 0) {
            _mm512_store_si512(vertexOut[k], v);
            _mm512_store_si512(passOut[k], pass);
        }
        done[k] = ok;
    }
    storeRows(column, 9, n, &color[0][0].x);
    for (int k = 0; k < 3; ++k) {
        for (std::uint32_t left = partial[k]; left != 0; left &= left - 1) {
            const int i = __builtin_ctz(left);
            color[i][k] = partialColor(vertexOut[k][i], passOut[k][i], shading);
        }
    }
}

#pragma GCC diagnostic pop

#else

bool SharedVertexColors::lightLanes(std::uint32_t, std::uint32_t, const Vec3d&,
                                    const SceneShading&) {
    return false; // one vertex at a time
}

void SharedVertexColors::chunkColors(const std::uint32_t* t, int n, const SceneTriangle* triangles,
                                     const SceneShading& shading, Vec3f (*color)[3],
                                     std::uint16_t (&done)[3]) const {
    chunkColorsScalar(t, n, triangles, shading, color, done);
}

#endif

} // namespace sightline

// The shared vertices lit 16 at a time (SharedVertexColors::light; see SharedVertexColors.h):
// each lane does SharedVertexColors::lightVertex's operations in its order (hsr/LaneMath.h),
// with libm's powf bits per lane (hsr/LanePow.h), so the records get the same bits. A lane
// where a normalisation would take its fallback (the vertex at the eye or at a light) goes to
// lightVertex.
#include "hsr/SharedVertexColors.h"

#include "hsr/LaneMath.h"

#include <cmath>
#include <cstring>

namespace sightline {

#if defined(__AVX512F__)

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
    alignas(64) float dirOut[3][kLanes], sumOut[2][3][kLanes];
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
            _mm512_store_ps(sumOut[0][c], sum[0][c]);
            _mm512_store_ps(sumOut[1][c], sum[1][c]);
        }
        _mm512_store_si512(keptOut, kept);
        const std::uint32_t lit = valid & ~both;
        for (int lane = 0; lane < count; ++lane) {
            const std::uint32_t v = first + std::uint32_t(lane);
            if ((lit >> lane & 1) == 0) {
                lightVertex(v, eye, shading);
                continue;
            }
            float* r = record(v);
            for (int c = 0; c < 3; ++c) {
                r[kDir + std::size_t(c)] = dirOut[c][lane];
                r[kSum + std::size_t(c)] = sumOut[0][c][lane];
                r[kSum + 3 + std::size_t(c)] = sumOut[1][c][lane];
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
                const int bit = __builtin_ctz(left);
                const std::size_t side = std::size_t(bit) / 16, l = std::size_t(bit) % 16;
                terms[side * m_lights + l] =
                    Vec3f(localOut[l][0][lane], localOut[l][1][lane], localOut[l][2][lane]);
            }
        }
    }
    return true;
}

#else

bool SharedVertexColors::lightLanes(std::uint32_t, std::uint32_t, const Vec3d&,
                                    const SceneShading&) {
    return false; // one vertex at a time
}

#endif

} // namespace sightline

// Gouraud's vertex colours 16 corners at a time: see CornerLighting.h.
#include "hsr/CornerLighting.h"

#include <cmath>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sightline {

Vec3f lightCorner(const ShadingMaterial& m, const SceneShading& shading, const Vec3f& position,
                  const Vec3f& faceNormal, const Vec3f& vertexNormal, const Vec3d& eye) {
    // ShadingPass::shadeVertices' per-corner path and ShadingPass::illuminate without shadows,
    // with the same calls in the same order.
    const Vec3d p(position);
    const Vec3f dir = normalizedOr(Vec3f(p - eye), -faceNormal);
    const FacedNormals n = faceNormals(faceNormal, vertexNormal, dir);
    const Vec3f view = -dir;
    const Vec3f pf(p);
    const Vec3f c = surfaceColor(m, pf, n.geometricNormal);
    Vec3f rgb = ambientTerm(shading.ambient(), m, c);
    const std::vector<ShadingLight>& lights = shading.lights();
    for (std::size_t l = 0; l < lights.size(); ++l) {
        const Vec3f toLight = normalizedOr(lights[l].position - pf, n.geometricNormal);
        const std::optional<Vec3f> local =
            localTerm(m, c, n.normal, n.geometricNormal, toLight, view);
        if (!local) {
            continue;
        }
        rgb += lights[l].color * *local;
    }
    return rgb;
}

#if defined(__AVX512F__)

bool cornerLanesAvailable() {
    return true;
}

namespace {

// glm::dot as g++ contracts it: x·x' rounded, then y·y' and z·z' fused in turn.
inline __m512 dot16(const __m512 (&a)[3], const __m512 (&b)[3]) {
    return _mm512_fmadd_ps(a[2], b[2], _mm512_fmadd_ps(a[1], b[1], _mm512_mul_ps(a[0], b[0])));
}

// normalizedOr without its fallback: v·(1/|v|), and in `valid` the lanes where |v| is
// positive and finite (the others are the caller's).
inline void normalize16(__m512 (&v)[3], __mmask16& valid) {
    const __m512 len = _mm512_maskz_sqrt_ps(__mmask16(0xFFFF), dot16(v, v));
    valid &= _mm512_cmp_ps_mask(len, _mm512_setzero_ps(), _CMP_GT_OQ) &
             _mm512_cmp_ps_mask(len, _mm512_set1_ps(kInfinity), _CMP_LT_OQ);
    const __m512 inverse = _mm512_div_ps(_mm512_set1_ps(1.0f), len);
    for (__m512& c : v) {
        c = _mm512_mul_ps(c, inverse);
    }
}

// −v in the lanes of `mask` by the sign bit, as the scalar negation.
inline __m512 negate16(__m512 v, __mmask16 mask) {
    const __m512i sign = _mm512_set1_epi32(std::int32_t(0x80000000u));
    return _mm512_castsi512_ps(
        _mm512_mask_xor_epi32(_mm512_castps_si512(v), mask, _mm512_castps_si512(v), sign));
}

// Vec3f(Vec3d(p) − e) for the 16 floats at `p`: the difference in double, rounded to float
// once.
inline __m512 minusInDouble(const float* p, double e) {
    const __m512d eye = _mm512_set1_pd(e);
    alignas(64) float out[CornerBatch::kLanes];
    for (int half = 0; half < 2; ++half) {
        const __m512d d = _mm512_maskz_cvtps_pd(__mmask8(0xFF), _mm256_load_ps(p + 8 * half));
        _mm256_store_ps(out + 8 * half,
                        _mm512_maskz_cvtpd_ps(__mmask8(0xFF), _mm512_sub_pd(d, eye)));
    }
    return _mm512_load_ps(out);
}

} // namespace

std::uint32_t lightCorners(CornerBatch& batch, const ShadingMaterial& m,
                           const SceneShading& shading, const Vec3d& eye) {
    const __mmask16 live = __mmask16((1u << batch.count) - 1u);
    __m512 p[3], dir[3], geometric[3], normal[3], view[3];
    for (int c = 0; c < 3; ++c) {
        // (Lanes past the count hold old values: `valid` leaves them out.)
        p[c] = _mm512_load_ps(batch.position[c]);
        dir[c] = minusInDouble(batch.position[c], eye[c]);
        geometric[c] = _mm512_load_ps(batch.face[c]);
        normal[c] = _mm512_load_ps(batch.normal[c]);
    }
    __mmask16 valid = live;
    normalize16(dir, valid);
    // faceNormals: the geometric normal turned against dir, the shading normal to its side.
    normalize16(geometric, valid);
    const __mmask16 leaving =
        _mm512_cmp_ps_mask(dot16(geometric, dir), _mm512_setzero_ps(), _CMP_NLT_UQ);
    for (__m512& c : geometric) {
        c = negate16(c, leaving);
    }
    normalize16(normal, valid);
    const __mmask16 away =
        _mm512_cmp_ps_mask(dot16(normal, geometric), _mm512_setzero_ps(), _CMP_LT_OQ);
    for (int c = 0; c < 3; ++c) {
        normal[c] = negate16(normal[c], away);
        view[c] = negate16(dir[c], __mmask16(0xFFFF));
    }
    // #37: the ambient term, then each light in front of the surface by both normals.
    const Vec3f ambient = ambientTerm(shading.ambient(), m, m.color);
    __m512 rgb[3];
    for (int c = 0; c < 3; ++c) {
        rgb[c] = _mm512_set1_ps(ambient[c]);
    }
    const __m512 zero = _mm512_setzero_ps();
    const __m512 kd = _mm512_set1_ps(m.kd), ks = _mm512_set1_ps(m.ks);
    const __m512 specularZero = _mm512_set1_ps(m.specularZero);
    for (const ShadingLight& light : shading.lights()) {
        __m512 toLight[3];
        for (int c = 0; c < 3; ++c) {
            toLight[c] = _mm512_sub_ps(_mm512_set1_ps(light.position[c]), p[c]);
        }
        normalize16(toLight, valid);
        const __m512 cosTheta = dot16(normal, toLight);
        // localTerm's tests, negated as written (cos ≤ 0 skips).
        const __mmask16 kept = _mm512_cmp_ps_mask(cosTheta, zero, _CMP_NLE_UQ) &
                               _mm512_cmp_ps_mask(dot16(geometric, toLight), zero, _CMP_NLE_UQ);
        if (kept == 0) {
            continue;
        }
        const __m512 kdCos = _mm512_mul_ps(kd, cosTheta);
        __m512 local[3];
        for (int c = 0; c < 3; ++c) {
            local[c] = _mm512_mul_ps(kdCos, _mm512_set1_ps(m.color[c]));
        }
        if (m.ks > 0.0f) {
            // #40: R = 2(n·L)n − L, then (R·V)^shininess where R·V > 0.
            const __m512 twoCos = _mm512_mul_ps(_mm512_set1_ps(2.0f), cosTheta);
            __m512 r[3];
            for (int c = 0; c < 3; ++c) {
                r[c] = _mm512_fmsub_ps(twoCos, normal[c], toLight[c]);
            }
            const __m512 cosAlpha = dot16(r, view);
            const __mmask16 specular = kept & _mm512_cmp_ps_mask(cosAlpha, zero, _CMP_GT_OQ);
            // libm's powf per lane, only above specularZero (+0 below: localTerm's shortcut).
            alignas(64) float power[CornerBatch::kLanes];
            _mm512_store_ps(power, cosAlpha);
            const __mmask16 powered =
                specular & _mm512_cmp_ps_mask(cosAlpha, specularZero, _CMP_GT_OQ);
            for (std::uint32_t left = powered; left != 0; left &= left - 1) {
                const int lane = __builtin_ctz(left);
                power[lane] = std::pow(power[lane], m.shininess);
            }
            // ks·power rounded, then added (g++ does not fuse this one: its product has three
            // uses).
            const __m512 term =
                _mm512_mul_ps(ks, _mm512_mask_mov_ps(zero, powered, _mm512_load_ps(power)));
            for (int c = 0; c < 3; ++c) {
                local[c] = _mm512_mask_add_ps(local[c], specular, local[c], term);
            }
        }
        for (int c = 0; c < 3; ++c) {
            rgb[c] = _mm512_mask_mov_ps(
                rgb[c], kept, _mm512_fmadd_ps(_mm512_set1_ps(light.color[c]), local[c], rgb[c]));
        }
    }
    for (int c = 0; c < 3; ++c) {
        _mm512_store_ps(batch.color[c], rgb[c]);
    }
    return std::uint32_t(live & ~valid);
}

#else

bool cornerLanesAvailable() {
    return false;
}

std::uint32_t lightCorners(CornerBatch& batch, const ShadingMaterial&, const SceneShading&,
                           const Vec3d&) {
    return (1u << batch.count) - 1u; // every lane to the per-corner path
}

#endif

} // namespace sightline

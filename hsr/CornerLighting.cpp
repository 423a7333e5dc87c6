// Gouraud's vertex colours 16 corners at a time: see CornerLighting.h.
#include "hsr/CornerLighting.h"

#include "hsr/LaneMath.h"

#include <cmath>
#include <vector>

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
        rgb = addLight(rgb, lights[l].color, *local);
    }
    return rgb;
}

#if defined(__AVX512F__)

bool cornerLanesAvailable() {
    return true;
}

using lanes::dot16;
using lanes::localTerm16;
using lanes::minusInDouble;
using lanes::negate16;
using lanes::normalize16;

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
        __m512 local[3];
        localTerm16(m, cosTheta, normal, toLight, view, kept, local);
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

// The simple illumination model of #37 (with #40's reflection vector), shared by every method
// that makes an image: the ray tracer and the hidden-surface rasterisers evaluate the very same
// inline functions, and only the visibility of each light differs between them (a shadow ray or
// a shadow map, #41). For one hit point with colour C, shading normal n, view direction V and
// a light at unit direction L with colour Il:
//
//   I = Ia·ka·C + Σ visibility·Il·(kd·C·(n·L) + ks·(R·V)^shininess),  R = 2(n·L)n − L,
//
// each light term only where the light is in front of the surface by both normals. Everything
// is float: the per-scene constants are converted once, in SceneShading.
//
// The dot products, R and the light sum are written with explicit fused multiply-adds, the
// other products rounded on their own (core/math/Fma.h): hsr's SIMD lanes do these very
// operations, and equal this code bit for bit in every build, -O0 included.
#pragma once

#include "core/math/Fma.h"
#include "core/math/Math.h"
#include "core/scene/Material.h"
#include "core/scene/Scene.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace sightline {

// Contributions whose weight along the ray tree falls below this are not traced (Hall's
// adaptive depth control): they are below what a half-float or 8-bit output can show. POV-Ray
// exports use it as their adc_bailout, so both trace the same tree.
constexpr float kMinRayWeight = 1.0f / 512.0f;

// One scene material's #37 constants in float.
struct ShadingMaterial {
    Vec3f color{0};
    float ka = 0, kd = 0, ks = 0, shininess = 1, reflect = 0, transmit = 0, ior = 1;
    // (R·V)^shininess is exactly +0 for every R·V in (0, specularZero]: there the specular
    // term needs no powf (see specularZeroBelow; 0: no such range, powf everywhere).
    float specularZero = 0;
    bool checker = false; // checkerColors replace `color`
    Vec3f checkerColors[2] = {Vec3f(0), Vec3f(0)};
    float checkerSize = 1;
};

ShadingMaterial shadingMaterial(const Material& material);

// The largest float x ≤ 2^(−152/shininess) for which std::pow(x, shininess) is +0, or 0 when the
// exponent is not positive and finite. x^shininess ≤ 2^−152 for every x in (0, that value], and
// powf (error below one ulp) rounds anything under 2^−150 to +0, so the whole interval gives
// +0: skipping powf there is exact. With a shininess of 200 it is R·V ≤ 0.59, most of a
// highlight's surroundings, where powf would also take its slow underflow path.
float specularZeroBelow(float shininess);

struct ShadingLight {
    Vec3f position{0};
    Vec3f color{0};
};

// What shading needs of a scene, converted once per scene: the materials (by scene material
// index), each object's material, the point lights, the ambient intensity Ia and the colour of
// rays that hit nothing.
class SceneShading {
public:
    SceneShading() = default;
    explicit SceneShading(const Scene& scene);

    const ShadingMaterial& objectMaterial(std::size_t object) const {
        return m_materials[m_objectMaterial[object]];
    }
    const std::vector<ShadingMaterial>& materials() const { return m_materials; }
    const std::vector<ShadingLight>& lights() const { return m_lights; }
    const Vec3f& ambient() const { return m_ambient; }
    const Vec3f& background() const { return m_background; }

private:
    std::vector<ShadingMaterial> m_materials;    // by scene material index
    std::vector<std::uint32_t> m_objectMaterial; // by object index
    std::vector<ShadingLight> m_lights;
    Vec3f m_ambient{0};
    Vec3f m_background{0};
};

// The colour C at a surface point: the material's colour, or its checker cell's (#37's surface
// pattern). The geometric normal picks the side of a cell boundary (CheckerPattern::cell).
inline Vec3f surfaceColor(const ShadingMaterial& m, const Vec3f& position,
                          const Vec3f& geometricNormal) {
    return m.checker
               ? m.checkerColors[CheckerPattern::cell(position, geometricNormal, m.checkerSize)]
               : m.color;
}

// #37's ambient term Ia·ka·C (products only: nothing to fuse).
inline Vec3f ambientTerm(const Vec3f& ambient, const ShadingMaterial& m, const Vec3f& color) {
    return ambient * (m.ka * color);
}

// #37's local term of one light, kd·C·(n·L) + ks·(R·V)^shininess, before the light's colour and
// visibility multiply it. `toLight` (L) and `view` (V, towards the viewer) are unit vectors.
// A light behind the surface by either normal cannot light it: then there is no term at all
// (no shadow ray or map lookup is needed), which is std::nullopt.
inline std::optional<Vec3f> localTerm(const ShadingMaterial& m, const Vec3f& color,
                                      const Vec3f& normal, const Vec3f& geometricNormal,
                                      const Vec3f& toLight, const Vec3f& view) {
    const float cosTheta = fmaDot(normal, toLight);
    if (cosTheta <= 0.0f || fmaDot(geometricNormal, toLight) <= 0.0f) {
        return std::nullopt;
    }
    // The diffuse and the specular products each rounded, then added (not fused).
    const float kdCos = m.kd * cosTheta;
    Vec3f local(unfused(kdCos * color.x), unfused(kdCos * color.y), unfused(kdCos * color.z));
    if (m.ks > 0.0f) {
        const Vec3f r = fmaSub(2.0f * cosTheta, normal, toLight); // #40: R = 2(n·L)n − L
        const float cosAlpha = fmaDot(r, view);
        if (cosAlpha > 0.0f) {
            // Bit for bit std::pow's result: +0 up to specularZero (specularZeroBelow).
            const float power = cosAlpha > m.specularZero ? std::pow(cosAlpha, m.shininess) : 0.0f;
            local += Vec3f(unfused(m.ks * power));
        }
    }
    return local;
}

// One light's share of #37's sum, rgb + Il·local, fused per channel (the lanes' order).
inline Vec3f addLight(const Vec3f& rgb, const Vec3f& lightColor, const Vec3f& local) {
    return fmaAdd(lightColor, local, rgb);
}

// ---- Which way the normals face (this defines the N channel) ----

// The normals of one surface point as shading uses them: both unit, on the side the ray came
// from, and whether the ray arrived from the side the outward normal points to.
struct FacedNormals {
    Vec3f normal{0};          // shading normal
    Vec3f geometricNormal{0}; // same side as `normal`: for spawn offsets and the checker
    bool entering = true;
};

// n / |n|, or `fallback` where n is zero or not finite.
inline Vec3f normalizedOr(const Vec3f& n, const Vec3f& fallback) {
    const float len = fmaLength(n);
    return len > 0.0f && std::isfinite(len) ? n * (1.0f / len) : fallback;
}

// Faces the outward geometric normal (any length) to a ray along `direction`. A zero gradient
// (a cone's apex) has no normal: the point then faces the ray instead of producing NaN. The
// shading normal is the geometric one.
inline FacedNormals faceNormals(const Vec3f& outwardGeometric, const Vec3f& direction) {
    FacedNormals f;
    Vec3f geometric = normalizedOr(outwardGeometric, -direction);
    f.entering = fmaDot(geometric, direction) < 0.0f;
    if (!f.entering) {
        geometric = -geometric;
    }
    f.geometricNormal = geometric;
    f.normal = geometric;
    return f;
}

// The same with an interpolated shading normal (any length; a zero one becomes the geometric
// normal). Interpolated normals can face away from the ray at silhouettes: the shading normal
// is kept on the geometric normal's side.
inline FacedNormals faceNormals(const Vec3f& outwardGeometric, const Vec3f& interpolated,
                                const Vec3f& direction) {
    FacedNormals f = faceNormals(outwardGeometric, direction);
    const Vec3f shading = normalizedOr(interpolated, f.geometricNormal);
    f.normal = fmaDot(shading, f.geometricNormal) < 0.0f ? -shading : shading;
    return f;
}

} // namespace sightline

// The shadow Z-buffer of #41 for point lights: the scene drawn from each light into a depth
// map, and a surface point is lit by that light only where nothing in the map lies nearer to
// the light than the point itself.
//
// A point light sees all around it, so each light gets a cube map: six 90° square faces along
// ±x, ±y, ±z, each a Z-buffer of `resolution` × `resolution` texels drawn with the very
// polygon pipeline and coverage rule the image methods use (hsr/PolygonPipeline.h,
// hsr/Coverage.h; depth along the face's axis, the nearest surface at each texel centre). One
// frustum would do where the scene's bounded extent lies on one side of the light, but the
// infinite floor planes of the shipped scenes surround their lights, so the cube is the one
// form used. The maps depend only on the lights and the polygons: they are built once per
// scene (setScene marks them stale; the first frame builds them, timed as "shadow map").
//
// Lookup: the face is the dominant axis of p − light, the texel the one p projects into; p is
// shadowed when its depth along that axis exceeds the texel's by more than the bias
//   bias = 1e-4·D + 1.5·w(z)·(1 + min(tanθ, 8)),   w(z) = 2z / resolution,
// D the diagonal of the bounded scene and the eye, w(z) the width of a texel at depth z, θ the
// angle between the surface normal and the direction to the light: a texel stores the depth at
// its centre, a surface tilted by θ changes depth by up to w·tanθ across it ("shadow acne"
// without the bias). Every surface casts a shadow (a transparent one too: the maps hold depth
// only). Shadow maps alias at shadow boundaries, one texel wide.
#pragma once

#include "core/math/Math.h"
#include "core/render/Renderer.h"
#include "core/scene/Scene.h"
#include "hsr/PolygonPipeline.h"

#include <cstdint>
#include <vector>

namespace sightline {

class ShadowMap {
public:
    // Marks the maps stale for these lights and polygons (nothing is drawn yet).
    void setScene(const Scene& scene, const TessellationPolicy& policy, int resolution);
    // Draws the maps if stale; times itself as "shadow map" and counts "shadow map texels".
    void build(FrameStats& stats);

    // Whether `light` reaches world point p (on a surface whose unit normal, facing the light,
    // makes cosθ = cosTheta > 0 with the direction to the light).
    bool lit(std::size_t light, const Vec3d& p, double cosTheta) const;

    int resolution() const { return m_resolution; }
    std::size_t lightCount() const { return m_lights.size(); }
    std::uint64_t bytes() const { return m_depth.capacity() * sizeof(float); }

private:
    struct Face {
        Vec3d axis{0}, right{0}, up{0}; // the face's view: forward, raster x, raster −y
    };
    static const Face& face(int index);

    PolygonPipeline m_pipeline;
    std::vector<Vec3d> m_lights;
    std::vector<float> m_depth; // light × 6 faces × resolution², row-major texels
    int m_resolution = 1024;
    double m_constantBias = 0;
    bool m_stale = true;
};

} // namespace sightline

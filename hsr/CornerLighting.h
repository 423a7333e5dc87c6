// Gouraud's vertex colours (#38: the #37 model at each corner of a shown triangle, with the
// corner's vertex normal, seen from the eye) for 16 corners at a time, in SoA, with the bits of
// the per-corner path.
//
// The per-corner path (ShadingPass::shadeVertices without shared vertices, as in a triangle
// soup, where no two triangles share a corner) does, for a corner at p of a triangle with face
// normal f and vertex normal n:
//   dir = (p − eye) normalised; the geometric normal g = f normalised, turned against dir; the
//   shading normal n normalised, turned to g's side; view = −dir; and
//   I = Ia·ka·C + Σ_l Il·(kd·C·(n·L) + ks·(R·V)^shininess), L = (light − p) normalised,
//   each light only where n·L > 0 and g·L > 0.
// Every step is a float (or, for p − eye, a double) add, multiply, fused multiply-add, square
// root or division, which IEEE rounds the same in a vector lane as in a scalar register; the
// lanes here do the scalar code's operations in its order, with the fused multiply-adds where
// the scalar code writes them out (core/math/Fma.h: fmaDot, fmaSub, addLight), so in any build
// (tests/test_hsr_corner_lighting.cpp holds the lanes to lightCorner bit for bit, and whole
// images with and without the lanes to each other). The
// specular power (only in the lanes above the material's specularZero) is libm's powf result
// bit for bit, computed in the lanes (hsr/LanePow.h; std::pow per lane where it cannot vouch). A
// lane whose normalisation would take its fallback (p at the eye or at a light, a zero face or
// vertex normal) is left to the caller's per-corner path.
//
// Not for checker materials (the colour depends on the point) nor with shadows (each light's
// term needs the shadow map's look-up): the caller keeps the per-corner path for those.
#pragma once

#include "core/shading/Shading.h"

#include <cstdint>

namespace sightline {

// Up to kLanes corners, all of one material: the inputs per lane, the colours out.
struct CornerBatch {
    static constexpr int kLanes = 16;
    alignas(64) float position[3][kLanes] = {}; // the corner's position p (x, y, z rows)
    alignas(64) float face[3][kLanes] = {};     // its triangle's outward face normal (any length)
    alignas(64) float normal[3][kLanes] = {};   // its vertex normal (any length)
    alignas(64) float color[3][kLanes] = {};    // out: the corner's colour (r, g, b rows)
    int count = 0;                              // lanes [0, count) are live

    void add(const Vec3f& p, const Vec3f& f, const Vec3f& n) {
        for (int c = 0; c < 3; ++c) {
            position[c][count] = p[c];
            face[c][count] = f[c];
            normal[c][count] = n[c];
        }
        ++count;
    }
    Vec3f colorAt(int lane) const { return Vec3f(color[0][lane], color[1][lane], color[2][lane]); }
};

// Whether lightCorners does any lane itself in this build (AVX-512); without it every lane is
// left to the caller.
bool cornerLanesAvailable();

// Lights lanes [0, batch.count) of `batch` with material `m` (not a checker) and the lights
// and ambient of `shading`, seen from `eye`, no shadows. Returns the mask of the live lanes it
// left (bit i: lane i's colour was not written; the caller lights it per corner).
std::uint32_t lightCorners(CornerBatch& batch, const ShadingMaterial& m,
                           const SceneShading& shading, const Vec3d& eye);

// One corner the per-corner way (the reference the lanes must equal where they light a corner):
// position p, the triangle's face normal, the vertex normal.
Vec3f lightCorner(const ShadingMaterial& m, const SceneShading& shading, const Vec3f& position,
                  const Vec3f& faceNormal, const Vec3f& vertexNormal, const Vec3d& eye);

} // namespace sightline

// The Gouraud pixel loop of the ShadingPass (#38), with everything that does not depend on the
// pixel done once per frame per shown triangle.
//
// Why this is exact: a pixel (i, j) at depth z shows the world point p = eye + z·d(x, y), with
// d(x, y) = F + (kx·x + ox)·R + (ky·y + oy)·U the film's direction through raster (x, y)
// (hsr/PolygonPipeline.h, FilmMapping) and (x, y) = (i + ½, j + ½) the pixel centre. With
// w = eye − v0 and n the plane's normal, p on the plane gives 1/z = −(n·d)/(n·w), so the
// barycentric b_k = g_k·(p − v0) of the scene triangle (the ray tracer's: perspective correct) is
//   b_k = g_k·w + z·g_k·d = z·(h_k·d),  h_k = g_k − (g_k·w / n·w)·n  (k = 1, 2; b_0 = 1 − b_1 −
//   b_2),
// z times a function affine in (i, j): #38's screen-linear form, divided by z for perspective.
// So is every mix of the vertex values: the colour Σ b_k·c_k = z·(A + B·u + C·v), and the
// interpolated normal Σ b_k·n_k, whose direction (all the N channel keeps) is that of
// A' + B'·u + C'·v, with (u, v) = (i, j) − a reference pixel near the triangle (so the affine
// terms stay small against their sum). The coefficients are computed per frame in double from
// the triangle and the camera and rounded to float once; per pixel there remain two
// multiply-adds and a multiply per colour channel and, only where the vertex normals differ,
// the interpolated normal and its normalisation. The depth stored in the visibility buffer
// enters as a factor only, so its rounding changes the colour relatively (not by g_k·w times
// it, as p − v0 reconstructed from it would).
//
// Facing: for a plane triangle the side the eye sees is the same at every point of it
// (the sign of n·w), so the geometric normal turned to the eye is one per triangle; where all
// three vertex normals are equal (flat faces: boxes, planes, meshes not marked smooth) the
// shading normal is one per triangle too. A triangle with no face normal (degenerate: it covers
// no pixel centre) or whose plane passes within the near distance of the eye (n·w nearly 0:
// the coefficients blow up; the plane is a sliver on the screen) is marked kExact: the loop
// hands its pixels back to the general path.
//
// Every value is a closed form of (i, j, z) and per-frame constants, nothing is accumulated
// along a row, so the image is the same for any tile size and thread count.
#pragma once

#include "core/image/Framebuffer.h"
#include "core/math/Fma.h"
#include "core/math/Math.h"
#include "hsr/PolygonPipeline.h"

#include <cmath>
#include <cstdint>

namespace sightline {

// One shown scene triangle for one frame: two cache lines, the first all a pixel of a
// flat-normal triangle needs but its normal.
struct alignas(64) GouraudTriangle {
    static constexpr std::uint32_t kConstantNormal = 1; // normalA is the shading normal
    static constexpr std::uint32_t kExact = 2;          // use the general path
    float refX = 0, refY = 0;                           // the reference pixel of u, v
    std::uint32_t objectId = 0;                         // 0: the pixel is background
    std::uint32_t flags = 0;                            // kConstantNormal | kExact
    Vec3f colorA{0}, colorB{0}, colorC{0};              // colour = z·(A + B·u + C·v)
    Vec3f geometric{0};                                 // the face normal on the eye's side
    Vec3f normalA{0}, normalB{0}, normalC{0};           // shading normal ∥ A + B·u + C·v
};
static_assert(sizeof(GouraudTriangle) == 128);

// The record of scene triangle `t` (vertex colours `colors`, already #38's model at the
// vertices) for a frame seen through `film`, the pipeline's near distance `nearDistance`. g1, g2,
// origin: the triangle's barycentric gradients and first vertex (b_k = g_k·(p − origin)).
GouraudTriangle gouraudTriangle(const SceneTriangle& t, const Vec3d& origin, const Vec3d& g1,
                                const Vec3d& g2, const Vec3f colors[3], const FilmMapping& film,
                                double nearDistance);

// The barycentric gradients of scene triangle t: b1 = g1·(p − origin), b2 = g2·(p − origin),
// origin its first vertex (zero gradients for a degenerate one). Out of line: every caller
// (the shading pass's per-scene frames, the records below) gets the same bits.
void barycentricGradients(const SceneTriangle& t, Vec3d& origin, Vec3d& g1, Vec3d& g2);

// A batch of records for one frame: out[i] = gouraudTriangle(*triangles[i], its
// barycentricGradients, colors[i], film, nearDistance), the same bits, for i < count.
void gouraudTriangles(const SceneTriangle* const* triangles, const Vec3f (*colors)[3], int count,
                      const FilmMapping& film, double nearDistance, GouraudTriangle* out);

// The operations of the pixel loop, written with explicit fused multiply-adds where g++
// contracted the plain expressions before (read from the disassembly of the Release build), so
// the scalar loop, the AVX-512 loop and a build without contraction all get the same bits.
// The mix A + B·u + C·v of one channel: (A + B·u) fused, then + C·v fused.
inline float gouraudMix(float a, float b, float c, float u, float v) {
    return std::fma(v, c, std::fma(u, b, a));
}

// The shading normal of the record at (u, v): the interpolated vertex normal, unit, on the
// geometric normal's side (core's faceNormals); the geometric one where the interpolation is
// zero.
inline Vec3f gouraudNormal(const GouraudTriangle& g, float u, float v) {
    if (g.flags & GouraudTriangle::kConstantNormal) {
        return g.normalA;
    }
    const Vec3f n(gouraudMix(g.normalA.x, g.normalB.x, g.normalC.x, u, v),
                  gouraudMix(g.normalA.y, g.normalB.y, g.normalC.y, u, v),
                  gouraudMix(g.normalA.z, g.normalB.z, g.normalC.z, u, v));
    const float len2 = fmaDot(n, n);
    if (!(len2 > 0.0f) || !std::isfinite(len2)) {
        return g.geometric;
    }
    const Vec3f unit = n * (1.0f / std::sqrt(len2));
    return fmaDot(unit, g.geometric) < 0.0f ? -unit : unit;
}

// Row y, pixels [x0, x1) of the Gouraud image: `ids` and `depths` the visibility buffer's row
// from pixel `base` on (pixel x is element x − base: 0 for a whole image's row, the tile's left
// edge for a tile's buffer), `sources` id → record index (projected → scene triangle, or a
// tile's bin position → record slot), `records` per record index (only the shown ones are
// read). Returns the first pixel it could not shade (a kExact record) or x1; the caller
// shades that pixel otherwise and calls again from the next one.
// With AVX-512, 16 pixels at a time (each run of equal ids in a block of a few runs broadcasts
// its record's fields into its lanes; a block of many runs, and every block with the N plane,
// reads its 16 pixels' records and transposes them into the lanes; the planes written with
// permutes), each lane doing the scalar loop's very operations; a block with a kExact record
// is left to the scalar loop.
int shadeGouraudRow(int y, int x0, int x1, const std::uint32_t* ids, const float* depths,
                    const std::uint32_t* sources, const GouraudTriangle* records,
                    const Vec3f& background, Framebuffer& target, int base = 0);
// The scalar loop alone, the same contract: the reference the SIMD loop must equal bit for bit.
int shadeGouraudRowScalar(int y, int x0, int x1, const std::uint32_t* ids, const float* depths,
                          const std::uint32_t* sources, const GouraudTriangle* records,
                          const Vec3f& background, Framebuffer& target, int base = 0);

} // namespace sightline

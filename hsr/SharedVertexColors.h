// Gouraud's vertex colours (#38: #37 at each vertex with its normal) lit once per frame per
// vertex of the mesh instead of once per corner of every triangle, with the same bits.
//
// Why this is exact: the ShadingPass lights corner k of triangle t at p = its position, with
//   dir = p − eye normalised, view = −dir, the geometric normal g = the face normal turned to
//   the eye, the shading normal n = the vertex normal normalised and turned to g's side, and
//   I = Ia·ka·C + Σ_l Il·local_l,  local_l = #37's diffuse and specular term for the light l
//   at toLight_l = (light − p) normalised, kept only where n·toLight_l > 0 and g·toLight_l > 0.
// Of all that only g depends on the triangle (not on the vertex), and the colour takes g only
// through (a) the side n is turned to, (b) the tests g·toLight_l > 0, (c) the checker pattern
// (C) and the shadow map's bias, and (d) the fallbacks of the normalisations (a zero vector
// takes g or −face normal). So per vertex and frame, for both sides ±n, the terms local_l
// (with n·toLight_l > 0 only) are computed once; per corner only (a) and (b) remain, and the
// sum is added in light order with the same fused multiply-adds as the per-corner path. Left to
// the per-corner path: checker materials, shadows (the whole scene), and vertices where a
// normalisation would take its fallback (a zero normal, p at the eye or at a light).
//
// Per side the vertex record also holds the whole sum Ia·ka·C + Σ Il·local_l over the lights
// it keeps: a corner whose triangle passes (b) for every one of them (most corners: (b) fails
// only for a light grazing the face) takes that sum, the very adds in the very order, and reads
// nothing else; the others add their lights from the terms local_l, kept apart (cold). (Side
// −n's sum is cold too: a corner takes it only where its shading normal is turned against the
// vertex normal, so that with up to two lights a record is one cache line.)
//
// Every vertex is lit at the start of each frame (light(), any partition over threads), in
// SIMD lanes where the build has AVX-512 (hsr/LaneMath.h: each lane does the scalar
// operations in their order, with libm's powf bits: hsr/LanePow.h): sequential, no marks, no
// claims. The vertices are the distinct (position, normal, material) triples of the scene's
// corners, found once per scene and numbered by material, then in the order of their first corners
// (so the vertices of neighbouring triangles lie close together in memory). Sharing is off for
// scenes whose corners are mostly distinct (a triangle soup: nothing to share) or with more than
// kMaxLights lights.
#pragma once

#include "core/shading/Shading.h"
#include "hsr/PolygonPipeline.h"

#include <cstdint>
#include <vector>

namespace sightline {

class SharedVertexColors {
public:
    static constexpr std::size_t kMaxLights = 16;
    static constexpr std::uint32_t kNoVertex = ~std::uint32_t(0);

    // Per scene: the corner → vertex map, or nothing (active() false) when `enabled` is false
    // or sharing cannot pay.
    void prepare(const std::vector<SceneTriangle>& triangles, const SceneShading& shading,
                 bool enabled);
    bool active() const { return !m_corner.empty(); }
    std::size_t vertexCount() const { return m_material.size(); }
    std::uint64_t bytes() const;

    // Per frame, before any colour is read: lights the vertices [begin, end) seen from `eye`
    // (any partition, any threads); returns how many (end − begin). `shading`: the one
    // prepare() had, here and below. `lanes` false: one vertex at a time (the reference).
    std::size_t light(std::uint32_t begin, std::uint32_t end, const Vec3d& eye,
                      const SceneShading& shading, bool lanes = true);

    // Corner k of triangle t (face normal `faceNormal`): sets `color` to the bits the
    // per-corner path gets and returns true, or returns false where that path must run instead.
    bool cornerColor(std::uint32_t t, int k, const Vec3f& faceNormal, const SceneShading& shading,
                     Vec3f& color) const;
    // The three corners of t at once (the face normal normalised once): bit k of the result is
    // set where color[k] was set.
    unsigned triangleColors(std::uint32_t t, const Vec3f& faceNormal, const SceneShading& shading,
                            Vec3f (&color)[3]) const;

    // The corners of the n ≤ 16 scene triangles t[0 .. n) (of `triangles`, the scene's), as
    // triangleColors would colour them, 16 triangles per corner index in SIMD lanes where the
    // build has AVX-512: bit i of done[k] set where color[i][k] was set (the others' colours
    // hold anything: the caller's).
    void chunkColors(const std::uint32_t* t, int n, const SceneTriangle* triangles,
                     const SceneShading& shading, Vec3f (*color)[3],
                     std::uint16_t (&done)[3]) const;
    // chunkColors one triangle at a time (triangleColors): what it must equal bit for bit.
    void chunkColorsScalar(const std::uint32_t* t, int n, const SceneTriangle* triangles,
                           const SceneShading& shading, Vec3f (*color)[3],
                           std::uint16_t (&done)[3]) const;

    // Cache hints for corners that come in screen order (scattered in the scene): triangle t's
    // corner → vertex entries, and (once those are in cache) its vertices' records.
    void prefetchCorners(std::uint32_t t) const {
        if (!m_corner.empty()) {
            __builtin_prefetch(m_corner.data() + 3 * std::size_t(t));
        }
    }
    void prefetchVertices(std::uint32_t t) const;

private:
    // The hot record of vertex v, m_stride floats: dir (3; zero where not lit this frame, or
    // not shareable), kept (bit l: side +n keeps light l, bit 16 + l: side −n), the unit
    // normal (3, per scene), the sum of side +n (3), then toLight (3 per light). Side −n's
    // sum is cold (m_backSum): a corner takes it only where the shading normal is turned
    // against the vertex normal (20 of the bunny's 83,262 shared corners a frame). With up to
    // two lights a record is 16 floats, one 64-byte line (the records start on a line).
    static constexpr std::size_t kDir = 0, kKept = 3, kNormal = 4, kSum = 7, kToLight = 10;
    static constexpr std::size_t kLineFloats = 16;
    float* record(std::uint32_t v) {
        return m_records.data() + m_recordOffset + std::size_t(v) * m_stride;
    }
    const float* record(std::uint32_t v) const {
        return m_records.data() + m_recordOffset + std::size_t(v) * m_stride;
    }
    // The cold terms of vertex v: local_l at [l], of the side that keeps light l (n·L and
    // (−n)·L are negatives, so at most one side keeps it; a light neither keeps: not read).
    Vec3f* local(std::uint32_t v) { return m_local.data() + std::size_t(v) * m_lights; }
    const Vec3f* local(std::uint32_t v) const { return m_local.data() + std::size_t(v) * m_lights; }
    // light()'s body for one vertex.
    void lightVertex(std::uint32_t v, const Vec3d& eye, const SceneShading& shading);
    // light() in SIMD lanes for the vertices [begin, end) of one material: returns false where
    // the build has no lanes (nothing done).
    bool lightLanes(std::uint32_t begin, std::uint32_t end, const Vec3d& eye,
                    const SceneShading& shading);
    // cornerColor() from the vertex's record, with the unit face normal.
    void colorOf(std::uint32_t v, const Vec3f& unitFace, const SceneShading& shading,
                 Vec3f& color) const;

    // The colour of a corner of vertex v whose side keeps a light the face's own test drops:
    // the ambient term plus the terms of the lights in `pass`, in light order.
    Vec3f partialColor(std::uint32_t v, std::uint32_t pass, const SceneShading& shading) const;

    bool m_gathers = false; // whether chunkColors' 32-bit gather indices reach every entry
    std::size_t m_lights = 0;
    std::size_t m_stride = 0;            // floats per hot record
    std::vector<std::uint32_t> m_corner; // 3 per scene triangle: vertex or kNoVertex
    std::vector<int> m_material;         // per vertex, per scene
    // Per vertex, per scene, the lanes' inputs: position and unit normal, one array per
    // coordinate (x of every vertex, then y, then z), padded to a multiple of 16.
    std::vector<float> m_position, m_normal;
    std::size_t m_padded = 0;         // their length per coordinate
    std::vector<float> m_records;     // per vertex from m_recordOffset on: see record()
    std::size_t m_recordOffset = 0;   // floats before record 0, the first on a 64-byte line
    std::vector<Vec3f> m_backSum;     // per vertex: the sum of side −n (see record())
    std::vector<Vec3f> m_local;       // per vertex: see local()
    std::vector<std::uint32_t> m_end; // per material: one past its last vertex
};

} // namespace sightline

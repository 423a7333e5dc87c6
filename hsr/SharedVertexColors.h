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
// The vertices are the distinct (position, normal, material) triples of the scene's corners,
// found once per scene; sharing is off for scenes whose corners are mostly distinct (a
// triangle soup: nothing to share) or with more than kMaxLights lights.
#pragma once

#include "core/shading/Shading.h"
#include "hsr/PolygonPipeline.h"

#include <atomic>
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
    std::size_t vertexCount() const { return m_position.size(); }
    std::uint64_t bytes() const;

    // Per frame: clears the marks; then mark() the shown triangles (any thread), light() every
    // vertex range (any partition, any threads), then cornerColor().
    void beginFrame();
    void mark(std::uint32_t triangle);
    // Lights the marked vertices in [begin, end) seen from `eye`; returns how many. `shading`:
    // the one prepare() had, here and in cornerColor.
    std::size_t light(std::uint32_t begin, std::uint32_t end, const Vec3d& eye,
                      const SceneShading& shading);

    // Corner k of triangle t (face normal `faceNormal`): sets `color` to the bits the
    // per-corner path gets and returns true, or returns false where that path must run instead.
    bool cornerColor(std::uint32_t t, int k, const Vec3f& faceNormal, const SceneShading& shading,
                     Vec3f& color) const;

    // The lazy form (the fused tiles of hsr/ZBufferFast.h), no mark or light pass: per frame
    // beginLazyFrame() (one thread), then lightCorners(t) from any threads for the shown
    // triangles, which lights each shared vertex of t where no call has this frame (the first
    // to reach it claims it with a compare-and-swap on its frame stamp, the others wait until
    // it is lit; `lit` counts the vertices this call lit: over a frame, light()'s count for the
    // same triangles); then cornerColor() of t's corners, the same bits.
    void beginLazyFrame();
    // A cache hint for the lazy form, whose corners come in screen order (scattered in the
    // scene): triangle t's corner → vertex entries.
    void prefetchCorners(std::uint32_t t) const {
        if (!m_corner.empty()) {
            __builtin_prefetch(m_corner.data() + 3 * std::size_t(t));
        }
    }
    void lightCorners(std::uint32_t t, const Vec3d& eye, const SceneShading& shading,
                      std::uint64_t& lit);

private:
    // One vertex's frame values, in one record so a corner reads one or two cache lines:
    // kept bit l: side +n has light l's term, bit 16 + l: side −n has it.
    struct VertexFrame {
        Vec3f dir{0}; // zero where not lit, or not shareable this frame
        std::uint32_t kept = 0;
        Vec3f normal{0};   // unit (per scene)
        int material = 0;  // (per scene)
        Vec3f position{0}; // (per scene)
        // The lazy frames' stamp: 2f + 1 while being lit in lazy frame f, 2f + 2 once lit; in
        // the record, so the corner that checks it has fetched the record's first line.
        std::atomic<std::uint32_t> stamp{0};
    };
    // The record of vertex v: a VertexFrame, then toLight[m_lights], then local[2·m_lights]
    // (side +n, then −n), as floats.
    VertexFrame& frame(std::uint32_t v) {
        return *reinterpret_cast<VertexFrame*>(m_records.data() + std::size_t(v) * m_stride);
    }
    const VertexFrame& frame(std::uint32_t v) const {
        return *reinterpret_cast<const VertexFrame*>(m_records.data() + std::size_t(v) * m_stride);
    }
    // light()'s body for vertex v.
    void lightVertex(VertexFrame& f, const Vec3d& eye, const SceneShading& shading);
    // cornerColor() from the vertex's record.
    void colorOf(const VertexFrame& f, const Vec3f& faceNormal, const SceneShading& shading,
                 Vec3f& color) const;
    // The lazy claim of vertex record f: lit this frame when it returns.
    void ensureLit(VertexFrame& f, const Vec3d& eye, const SceneShading& shading,
                   std::uint64_t& lit);

    std::size_t m_lights = 0;
    std::size_t m_stride = 0;            // floats per vertex record
    std::vector<std::uint32_t> m_corner; // 3 per scene triangle: vertex or kNoVertex
    std::vector<Vec3f> m_position;       // per vertex, per scene
    std::vector<std::uint8_t> m_marked;  // per vertex, per frame
    std::vector<float> m_records;        // per vertex: see frame()
    std::uint32_t m_lazyFrame = 0;       // see VertexFrame::stamp
};

} // namespace sightline

// The one pass that turns a VisibilityBuffer into the Framebuffer, for every image-space
// method: per pixel with a visible triangle, the world point there, the #37 illumination of
// its material (core/shading/Shading.h: the same functions the ray tracer evaluates), Z, the
// normal N and the objectId; elsewhere the background (A = 0, Z = +inf).
//
// Modes (ShadingOptions::mode; docs/hsr.md, "Shading"):
//  - flat (#37 with the face normal): the model at each pixel's world point, n the polygon's
//    face normal;
//  - gouraud (#38): the model at the three vertices of each triangle with their vertex normals,
//    once per frame (for the triangles some pixel shows), and the three colours interpolated
//    over the triangle;
//  - phong (#39): the vertex normals interpolated at each pixel, the model there.
// Interpolation uses the barycentrics of the pixel's world point in the scene triangle — the
// ones a ray hit at that point has, so perspective-correct (for a triangle facing the eye they
// are the screen-linear weights of #38's scanline form). The vertex normals are the
// tessellation's: exact normals of spheres and quadrics, a smooth mesh's file normals or the
// area-weighted averages over the triangles sharing a vertex (#38); flat shapes (boxes, planes,
// meshes not marked smooth) have their face normal at every vertex, so a crease stays sharp —
// the tessellation duplicates the vertices there. The facing rule is core's faceNormals: the
// side the eye sees is lit, the shading normal kept on that side.
//
// Transparency (#42): polygons whose material has transmit > 0 are not in the method's
// visibility buffer; their pieces in front of the opaque surface are collected per pixel
// (hsr/Transparency.h) and composited from back to front by the ray tracer's rule
//   I = I_surface + t·I_behind
// (#42's I = ka·Ia + kd·Id + ks·Is + kt·It, It what lies behind, the background where nothing
// does), t the material's transmit or the notes' curve (ShadingOptions::transparencyPower). So
// with ior 1 the image is the ray tracer's. Z, N and objectId are the nearest surface's,
// transparent or not, as in the ray tracer.
//
// With ShadingOptions::shadows, each light's term is kept only where the light's cube shadow
// map (hsr/ShadowMap.h, #41) sees the point; otherwise every light in front of the surface
// lights it. No reflected terms (reflect) and no refraction: those are the ray tracer's.
//
// Pixels are independent, so the pass runs in tiles on the TileScheduler: the image is the same
// for any thread count and tile size. Stages "shadow map" (the first frame after setScene, with
// shadows), "shading" (with the collection of transparent pieces); counters "shadow map
// texels", "shadow lookups", "shadow lookups blocked" (with shadows), "transparent fragments",
// "shared vertices lit" (gouraud where the vertices are shared: every shared vertex, each lit
// once a frame, hsr/SharedVertexColors.h),
// "corners lit in lanes" (gouraud: the corners lit 16 at a time, hsr/CornerLighting.h).
#pragma once

#include "core/image/Framebuffer.h"
#include "core/render/Renderer.h"
#include "core/render/TileScheduler.h"
#include "core/shading/Shading.h"
#include "hsr/CornerLighting.h"
#include "hsr/GouraudPixels.h"
#include "hsr/GouraudTile.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingOptions.h"
#include "hsr/ShadowMap.h"
#include "hsr/SharedVertexColors.h"
#include "hsr/Transparency.h"
#include "hsr/VisibilityBuffer.h"

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace sightline {

class ShadingPass {
public:
    // `policy` must be the one the method's PolygonPipeline tessellated with (the shadow maps
    // draw the same polygons).
    void setScene(const Scene& scene, const RenderSettings& settings,
                  const ShadingOptions& options = {}, const TessellationPolicy& policy = {});
    // The pass's parallel loops in `arena` (the method's own, which must outlive the pass's
    // use of it) from the next setScene on, instead of arenas of their own; null: their own
    // (TileScheduler says why one arena is better).
    void runIn(tbb::task_arena* arena) { m_sharedArena = arena; }
    // Writes every pixel of `target` (sized like `visible`); times itself as "shading".
    void shade(const Camera& camera, const PolygonPipeline& pipeline,
               const VisibilityBuffer& visible, Framebuffer& target, FrameStats& stats);

    // zbuffer's --section plane (unit normal), applied to the transparent polygons too.
    void setSection(const std::optional<std::array<double, 4>>& section) { m_section = section; }

    const ShadingOptions& options() const { return m_options; }
    // Whether polygons of scene material `material` are transparent (transmit > 0): a method
    // leaves those out of its visibility buffer, and shade() composites them (#42).
    bool transparent(int material) const {
        return m_transparentMaterial[std::size_t(material)] != 0;
    }
    // Whether shade() reads the pipeline's projected triangles (PolygonPipeline::triangles()):
    // only the #42 pieces do, which the pass rasterises itself. Without transparent materials a
    // method may run its pipeline with setStoreTriangles(false).
    bool readsProjectedTriangles() const {
        return std::find(m_transparentMaterial.begin(), m_transparentMaterial.end(),
                         std::uint8_t(1)) != m_transparentMaterial.end();
    }
    std::uint64_t bytes() const;

    // The fused path of the fast Z-buffer (hsr/ZBufferFast.h; hsr/ShadingPassTiles.cpp):
    // whether its frames may be shaded tile by tile, each tile from its own visibility buffer,
    // instead of by shade(): Gouraud without shadows and without transparent materials. The
    // same image and counters as shade().
    bool shadesTiles() const {
        return m_options.mode == ShadingMode::Gouraud && !m_options.shadows &&
               !readsProjectedTriangles();
    }
    // Per frame, before the tiles (one thread): the per-scene preparation at a scene's first
    // frame (which shade() does not time either), then beginTiles (the caller's "shading"):
    // sizes `target`, lights the frame's shared vertices.
    void prepareTiles(const PolygonPipeline& pipeline);
    void beginTiles(const PolygonPipeline& pipeline, int width, int height, Framebuffer& target);
    // One tile (any threads, each tile once, each thread its own scratch): #38 for the tile's
    // shown triangles and its pixels (GouraudTile in hsr/GouraudTile.h).
    void shadeTile(const GouraudTile& tile, const PolygonPipeline& pipeline,
                   GouraudTileScratch& scratch, Framebuffer& target);
    // After the tiles (one thread): the counters shade() reports.
    void endTiles(FrameStats& stats);

private:
    // Barycentrics of a world point p in scene triangle t: b1 = g1·(p − v0), b2 = g2·(p − v0);
    // with what the Gouraud pixel loop reads of the triangle, so a pixel touches one record.
    struct BarycentricFrame {
        Vec3d origin{0}, g1{0}, g2{0};
        // gouraud: the vertex colours, per frame, of the shown triangles whose pixels take the
        // general path (kExact records; every one with transparent pieces in the frame)
        Vec3f color[3];
        Vec3f normal[3];        // = the SceneTriangle's
        Vec3f faceNormal{0};    // = the SceneTriangle's
        std::uint32_t objectId; // = the SceneTriangle's
    };
    // #37 at world point p with unit normals facing the eye; `view` points to the eye.
    Vec3f illuminate(const ShadingMaterial& m, const Vec3d& p, const FacedNormals& n,
                     const Vec3f& view, std::uint64_t& lookups, std::uint64_t& blocked) const;
    void shadeGouraudPixel(int x, int y, const BarycentricFrame& f, float z,
                           const FilmMapping& film, Framebuffer& target) const;
    void shadeGouraudTile(const Tile& tile, const PolygonPipeline& pipeline,
                          const VisibilityBuffer& visible, Framebuffer& target) const;
    void markShown(const PolygonPipeline& pipeline, const VisibilityBuffer& visible);
    // The vertex colours and records of a chunk of shown scene triangles.
    static constexpr int kRecordChunk = 16;
    struct CornerTally {
        std::uint64_t lookups = 0, blocked = 0; // shadow look-ups
    };
    // Whether corners are lit in SIMD lanes (hsr/CornerLighting.h).
    bool cornerLanes() const {
        return m_options.simdVertexColors && !m_options.shadows && cornerLanesAvailable();
    }
    // For the n ≤ kRecordChunk scene triangles stored at slots chunk[i] of m_spatial: colors[i]
    // their vertex colours (shared, in lanes, or per corner), made[i] their GouraudTriangle,
    // laneCorners[i] how many of their corners the lanes lit. The shared vertices must be lit
    // (shadeVertices's light pass, or beginTiles in the fused tiles). `batch`: scratch.
    void chunkRecords(const std::uint32_t* chunk, int n, const PolygonPipeline& pipeline,
                      CornerBatch& batch, Vec3f (*colors)[3], GouraudTriangle* made,
                      std::uint8_t* laneCorners, CornerTally& tally);
    // Lights every shared vertex for this frame (in parallel); returns how many.
    std::uint64_t lightSharedVertices(const Vec3d& eye);
    // Also the frame's GouraudTriangle of each shown triangle.
    void shadeVertices(const PolygonPipeline& pipeline, FrameStats& stats);
    void prepareScene(const PolygonPipeline& pipeline);
    // #42's transparency coefficient of a surface with this unit shading normal.
    float transmission(const ShadingMaterial& m, const Vec3f& normal, const Vec3f& forward) const;

    ShadingOptions m_options;
    SceneShading m_shading;
    ShadowMap m_shadowMap;
    SharedVertexColors m_sharedColors; // gouraud without shadows, where the mesh shares vertices
    std::vector<BarycentricFrame> m_frames; // per scene triangle, built at the first frame
    // The scene triangles in a spatial storage order (hsr/SpatialOrder.h): m_spatial[slot] is
    // scene triangle m_sceneOf[slot], m_slotOf[t] its slot. chunkRecords and the shared vertex
    // colours index them by slot.
    std::vector<SceneTriangle> m_spatial;
    std::vector<std::uint32_t> m_slotOf, m_sceneOf;
    std::vector<GouraudTriangle> m_gouraud;          // gouraud: per scene triangle, per frame
    std::vector<std::uint8_t> m_transparentMaterial; // per scene material
    std::vector<std::uint8_t> m_transparentTriangle; // per scene triangle
    std::vector<std::uint8_t> m_shown; // gouraud: per scene triangle, whether a pixel shows it
    // Fused tiles: per scene triangle, its corners lit in lanes this frame (0 where it is not
    // shown), so a triangle shown in several tiles counts once, as in shade().
    std::vector<std::uint8_t> m_laneCorners;
    std::uint64_t m_sharedLit = 0; // fused tiles: the shared vertices beginTiles lit
    bool m_anyTransparent = false;
    TransparencyBuffer m_transparency;
    std::optional<std::array<double, 4>> m_section;
    tbb::task_arena* m_sharedArena = nullptr;
    std::unique_ptr<TileScheduler> m_tiles;
    std::unique_ptr<TileScheduler> m_vertexTiles; // over scene triangles, for shadeVertices
};

} // namespace sightline

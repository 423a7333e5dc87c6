// `weiler-atherton`: the notes' hidden-surface removal by polygon clipping (#31), an
// object-space method (#26): its output is the exact visible polygons on the film. Per frame,
// over the pipeline's projected triangles (opaque ones; transparent ones are the ShadingPass's):
//  1. a preliminary depth sort: nearest vertex (largest 1/z) first, ties in scene order
//     ("sort"); every triangle is one piece of the outer list;
//  2. the front piece's polygon, a copy of the whole original triangle, is the clip polygon;
//     every piece of the list, the clip polygon's own included, is clipped by it into the
//     inner and the outer list (hsr/WeilerAthertonClip.h: convex pieces, "film clip");
//  3. inner-list pieces behind the clip polygon at all their vertices are hidden and removed
//     (1/z is affine on the film, the pipeline's exact planes, so behind at the vertices of a
//     convex piece means behind on all of it);
//  4. a piece nearer somewhere violates the order: the plane is subdivided again with the
//     violating polygon (again a copy of its original) as the clip polygon, on the inner list,
//     recursively; what that leaves outside it goes back to step 3 with the same clip polygon;
//  5. when no inner piece is left but the clip polygon's own, those are visible: output;
//  6. go on with the outer list from step 2.
// Interpenetrating polygons (and depth ties) make step 4 cycle: inside both outlines each is
// nearer somewhere. A violator that is already a clip polygon higher up the recursion is
// therefore not used again; instead (the notes: "one polygon must be cut in two by the other")
// its piece is split by the line where the two planes meet on the film, 1/z equal, and the part
// where it is nearer becomes the clip polygon; the other part is hidden. The recursion is also
// bounded (kMaxDepth): at the bound a violating piece is output as it is, over the clip
// polygon's own.
//
// The visible pieces go to vectors() as FilmPolygons (flat-shaded colour from the #37 model at
// the piece's centre, no shadows; pieces are convex, so no holes), and are rasterised by the
// coverage rule (hsr/Coverage.h, "raster") into the VisibilityBuffer for the shared ShadingPass.
// The method itself is serial (the pipeline and the shading use the threads), so the result is
// the same for any thread count.
//
// Counters: "polygons in", "polygons after clip" (the pipeline), "clip polygons" (clip steps),
// "pieces inside", "pieces outside" (pieces put on the inner and outer lists), "hidden
// removed", "order violations", "recursion depth" (deepest), "visible pieces".
#pragma once

#include "core/render/Renderer.h"
#include "core/render/VectorFrame.h"
#include "core/shading/Shading.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingPass.h"
#include "hsr/VisibilityBuffer.h"
#include "hsr/WeilerAthertonClip.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct WeilerAthertonOptions {
    TessellationPolicy tessellation;
    ShadingOptions shading; // the shared pass's (--shading, --shadows, transparency)
};

class WeilerAthertonRenderer : public Renderer {
public:
    explicit WeilerAthertonRenderer(WeilerAthertonOptions options = {});

    const char* name() const override { return "weiler-atherton"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;
    const VectorFrame* vectors() const override { return &m_vectors; }

    const PolygonPipeline& pipeline() const { return m_pipeline; }
    const VisibilityBuffer& visibility() const { return m_visible; }

    static constexpr int kMaxDepth = 64;

private:
    // A projected triangle: its film outline and depth plane.
    struct Polygon {
        Vec2d v[3];
        InverseDepthPlane invZ;
        double nearest;         // the largest 1/z at a vertex: the sort key
        std::uint32_t triangle; // index into the pipeline's triangles()
    };
    struct Counters {
        std::uint64_t clips = 0, inside = 0, outside = 0, hidden = 0, violations = 0;
        std::uint64_t visible = 0;
        int depth = 0;
    };

    void prepare(int width, int height);
    // Step 2: the pieces of list `from` that the clipper's box meets (found through the bins)
    // are cut; their inside parts join list `to` (appended to `toPieces`), their outside parts
    // stay in `from` (appended to `fromPieces` when given).
    void clipList(const FilmClipper& clipper, std::uint32_t from,
                  std::vector<std::uint32_t>* fromPieces, std::uint32_t to,
                  std::vector<std::uint32_t>& toPieces);
    // Steps 2–5 below the outer loop: list `from` (m_in[depth]) clipped by `clipper`, its inner
    // list resolved at depth + 1.
    void resolve(const FilmClipper& clipper, std::uint32_t from, int depth);
    // Steps 3–5 for the inner list `list` (m_in[depth]) of `clipper`.
    void resolveInner(const FilmClipper& clipper, std::uint32_t list, int depth);
    // Step 3: whether the clip polygon is in front of piece k at all its vertices.
    bool hiddenBy(std::uint32_t k, std::uint32_t clipPolygon) const;
    // The cycle fallback of step 4: piece k of an ancestor polygon split by the line where its
    // plane meets the clip polygon's; resolves the part where it is nearer.
    void splitCycle(std::uint32_t clipPolygon, std::uint32_t k, std::uint32_t list, int depth);
    // A new piece joins `list`: its membership is set and it goes into the bins it meets.
    void join(std::uint32_t k, std::uint32_t list);
    void leave(std::uint32_t k); // removed for good (hidden, output or cut into parts)
    void emit(std::uint32_t k);
    bool isAncestor(std::uint32_t polygon) const;
    void rasterise(int width, int height);
    void shadeVectors(const Camera& camera);

    // The bins: a grid of squares over the film (guard band included), each listing the pieces
    // whose box meets it, so a clip step only looks at pieces near the clipper instead of the
    // whole list (the notes' loop is N² in polygons otherwise).
    void binRange(double minX, double minY, double maxX, double maxY, int& x0, int& y0, int& x1,
                  int& y1) const;

    WeilerAthertonOptions m_options;
    PolygonPipeline m_pipeline;
    VisibilityBuffer m_visible;
    ShadingPass m_shading;
    SceneShading m_flat; // the #37 constants for the polygons' flat colours
    VectorFrame m_vectors;
    // Per frame, reused.
    std::vector<Polygon> m_polygons; // sorted: index = rank in the preliminary depth order
    PiecePool m_pool;
    // Per piece: the list it belongs to (kDead once removed), whether it is in the bins, and
    // the stamp of the last candidate search that found it.
    std::vector<std::uint32_t> m_member;
    std::vector<std::uint32_t> m_stamp;
    std::vector<std::uint8_t> m_binned;
    std::vector<std::uint32_t> m_outerCount; // per polygon: its pieces on the outer list
    std::uint32_t m_lists = 0, m_stamps = 0;
    std::vector<std::vector<std::uint32_t>> m_bins;
    int m_binsX = 0, m_binsY = 0;
    double m_binPixels = 32;
    std::vector<std::vector<std::uint32_t>> m_in; // per recursion level: the inner list's pieces
    std::vector<std::uint32_t> m_candidates, m_outside;
    std::vector<std::uint32_t> m_ancestors;     // the clip polygons up the recursion
    std::vector<std::uint32_t> m_visiblePieces; // output, in the order found
    static constexpr std::uint32_t kDead = 0xFFFFFFFFu;
    static constexpr std::uint32_t kOuterList = 0;
    Counters m_counters;
};

} // namespace sightline

// `bsp`: the Fuchs–Kedem–Naylor BSP tree (hsr/BspTree.h) drawn back to front, a painter's
// algorithm whose order is always right: beyond the notes, it takes the list-priority idea of
// #33–#34 to the cases depth sorting cannot order (cyclic overlap, interpenetration) by
// splitting the polygons that stand in the way.
//
// Per scene (setScene): the scene's triangles (the pipeline's, the polygons export-mesh
// writes) built into the tree; its fragments become the triangle list of this method's own
// PolygonPipeline (PolygonPipeline::setTriangles), so transform, clip and project run on them
// unchanged, once per frame.
// Per frame: the pipeline; then "visibility": the tree traversed from the eye (far side, node,
// near side) and each fragment's projected triangles painted over what is there, with the
// shared coverage rule (hsr/Coverage.h) and NO depth test — painter's order is the visibility
// — writing the exact depth from the 1/z plane; then the shared ShadingPass.
//
// Counters: "polygons in" (fragments), "polygons after clip" (the pipeline), "bsp nodes",
// "bsp splits" (triangles cut at build), "bsp depth" (longest root-to-leaf path), "polygons
// drawn" (projected triangles that covered at least one pixel centre), "pixels written"
// (every paint, so pixels written / covered pixels is the overdraw).
#pragma once

#include "core/render/Renderer.h"
#include "hsr/BspTree.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingPass.h"
#include "hsr/VisibilityBuffer.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct BspOptions {
    TessellationPolicy tessellation;
    ShadingOptions shading; // the shared pass's (--shading, --shadows, transparency)
};

class BspRenderer : public Renderer {
public:
    explicit BspRenderer(BspOptions options = {}) : m_options(options) {}

    const char* name() const override { return "bsp"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;

    // The tree and the last frame's intermediate results, for tests.
    const BspTree& tree() const { return m_tree; }
    const PolygonPipeline& pipeline() const { return m_pipeline; }
    const VisibilityBuffer& visibility() const { return m_visible; }

private:
    void paint(const Camera& camera, FrameStats& stats);

    BspOptions m_options;
    BspTree m_tree;
    PolygonPipeline m_pipeline;
    VisibilityBuffer m_visible;
    ShadingPass m_shading;
    // Per frame, reused.
    std::vector<std::uint32_t> m_order;          // nodes back to front
    std::vector<std::uint32_t> m_stack;          // traversal scratch
    std::vector<std::uint32_t> m_firstProjected; // per fragment: its first projected triangle
};

} // namespace sightline

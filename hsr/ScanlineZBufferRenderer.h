// `scanline-zbuffer`: the notes' scanline algorithm with a Z-buffer (#34), step by step.
//  1. Preparation (ScanlineTables): each polygon's top scanline, ΔY, edges and plane; the
//     polygons put into y-groups by top scanline.
//  2. For each scanline, top to bottom:
//     2.2  a one-scanline frame buffer set to the background and a one-scanline Z-buffer set to
//          the farthest depth (+inf: our z grows away from the eye); the polygons of this
//          scanline's y-group join the active polygon list and their edge pairs the active
//          edge list (ScanlineActiveLists);
//     2.4  for each pair: z at the left end, then pixel by pixel along the span with the step
//          Δz_x; where z is nearer than the scanline Z-buffer's, store z and the polygon;
//     2.5  the scanline's buffers are copied into the frame's VisibilityBuffer;
//     2.6–2.7  the edge crossings and depths stepped to the next scanline, finished edges
//          replaced, finished polygons dropped.
// Depth is stepped as w = 1/z, which (not z) is linear on a perspective screen
// (ScanlineActiveLists.h). Coverage and crossings are exact (ScanlineTables.h), so the image
// is the zbuffer's: the same pixels, and the same polygon in each except where two are within
// the rounding of the stepped depth of each other. Ties at equal float depth go to the lower
// triangle index, which is what the zbuffer's strict test gives for its drawing order.
//
// The options are the zbuffer's: the tessellation, and the #32 section plane applied to each
// candidate pixel exactly as there. Shading is the shared ShadingPass.
//
// Stages: the pipeline's, then "y-groups" (step 1), "visibility" (step 2), "shading".
// Counters: the pipeline's, "polygons drawn" (polygons in y-groups), "active polygons max",
// "active edges max", "pixels tested", "pixels written".
#pragma once

#include "core/render/Renderer.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ScanlineActiveLists.h"
#include "hsr/ScanlineTables.h"
#include "hsr/ShadingPass.h"
#include "hsr/VisibilityBuffer.h"
#include "hsr/ZBufferRenderer.h"

#include <vector>

namespace sightline {

class ScanlineZBufferRenderer : public Renderer {
public:
    explicit ScanlineZBufferRenderer(ZBufferOptions options = {});

    const char* name() const override { return "scanline-zbuffer"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;

    // The last frame's intermediate results, for tests.
    const PolygonPipeline& pipeline() const { return m_pipeline; }
    const VisibilityBuffer& visibility() const { return m_visible; }

private:
    void scan(const Camera& camera, FrameStats& stats);

    ZBufferOptions m_options;
    PolygonPipeline m_pipeline;
    ScanlineTables m_tables;
    ScanlineActiveLists m_active;
    std::vector<float> m_lineDepth;            // the one-scanline Z-buffer
    std::vector<std::uint32_t> m_lineTriangle; // the one-scanline frame buffer (polygon ids)
    VisibilityBuffer m_visible;
    ShadingPass m_shading;
};

} // namespace sightline

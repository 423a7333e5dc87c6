// `zbuffer`: the notes' Z-buffer (#32), written to be read beside them.
//   1. Fill the frame buffer with the background, the Z-buffer with "farthest" (+inf: our z
//      grows away from the eye, where the notes' grows towards it).
//   2. Scan convert every polygon in any order: for each covered pixel centre (hsr/Coverage.h:
//      top-left rule) compute its z from the polygon's plane; if nearer than the Z-buffer's,
//      store z and the polygon.
// The polygons come from the PolygonPipeline, z from its exact 1/z plane; the result goes
// through the ShadingPass. Ties: a pixel keeps the first polygon drawn at its depth (strict
// "nearer" test), and polygons are drawn in scene order (objectId, then triangle order).
//
// Polygons of transparent materials (transmit > 0) are left out here and composited over the
// opaque result by the ShadingPass (#42's Z-buffer with transparency buffers).
//
// Section-plane variant (#32, "Замечание"): with `section` = (a, b, c, d), a pixel's candidate
// is accepted only where its world point p has a·p.x + b·p.y + c·p.z + d ≤ 0: what lies on the
// plane or behind it is kept, "behind" being the side (a, b, c) does not point to. With (a, b, c)
// pointing towards the eye this is the notes' condition Z ≤ Z_section; what is cut away lets
// the surfaces behind it show.
//
// Counters: "polygons in", "polygons after clip" (the pipeline), "polygons drawn" (triangles
// that covered at least one pixel centre), "pixels tested" (covered centres depth-tested),
// "pixels written" (accepted, including those overwritten later).
#pragma once

#include "core/render/Renderer.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingOptions.h"
#include "hsr/ShadingPass.h"
#include "hsr/VisibilityBuffer.h"

#include <array>
#include <optional>

namespace sightline {

struct ZBufferOptions {
    TessellationPolicy tessellation;
    std::optional<std::array<double, 4>> section; // (a, b, c, d); (a, b, c) must not be zero
    ShadingOptions shading;                       // the ShadingPass's mode and shadows
};

class ZBufferRenderer : public Renderer {
public:
    explicit ZBufferRenderer(ZBufferOptions options = {});

    const char* name() const override { return "zbuffer"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;

    // The last frame's intermediate results, for tests and other methods' comparisons.
    const PolygonPipeline& pipeline() const { return m_pipeline; }
    const VisibilityBuffer& visibility() const { return m_visible; }

private:
    void scanConvert(const Camera& camera, FrameStats& stats);

    ZBufferOptions m_options;
    PolygonPipeline m_pipeline;
    VisibilityBuffer m_visible;
    ShadingPass m_shading;
};

} // namespace sightline

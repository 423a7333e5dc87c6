// `warnock`: the notes' window subdivision (#29), with the polygon classes of #30
// (hsr/WarnockWindow.h), written to be read beside them. Per frame, over the pipeline's
// projected triangles, starting with the whole image as the window and every triangle:
//  1. classify each polygon of the window's list against it;
//  2. all disjoint: the window shows the background (#29 case 1);
//  3. one polygon alone (contained, intersecting or surrounding, cases 2–4): draw it in the
//     window by the coverage rule (hsr/Coverage.h), so the result is exactly the zbuffer's;
//  4. a surrounding polygon in front of all the others at the window's four corners (case 5):
//     fill the window with it. 1/z is affine over the screen (the pipeline's exact planes), so
//     nearer at the four corners means nearer on the whole window;
//  5. otherwise split the window into four (halves, rounded down) and go on with each,
//     passing down only the polygons whose boxes are not disjoint from it; a one-pixel window
//     shows the nearest polygon covering its centre (coverage rule, exact 1/z; ties go to the
//     first in scene order, as in zbuffer).
// The corners are the window's outermost pixel centres, the only points sampled. The result
// goes to the shared VisibilityBuffer and the ShadingPass.
//
// The recursion is an explicit stack of windows and one array of polygon lists, each child's
// list appended after its parent's; both are kept between frames, so after the first frames
// nothing is allocated.
//
// Counters: "polygons in", "polygons after clip" (the pipeline), "windows" (all windows
// examined), "window depth" (deepest subdivision level, the image being level 0), "windows
// background", "windows one polygon", "windows surrounder", "windows pixel" (resolved at one
// pixel), "classified disjoint", "classified contained", "classified intersecting",
// "classified surrounding" (polygon-window classifications).
#pragma once

#include "core/render/Renderer.h"
#include "hsr/Coverage.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/ShadingPass.h"
#include "hsr/VisibilityBuffer.h"
#include "hsr/WarnockWindow.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct WarnockOptions {
    TessellationPolicy tessellation;
    ShadingOptions shading; // the shared pass's (--shading, --shadows, transparency)
};

class WarnockRenderer : public Renderer {
public:
    explicit WarnockRenderer(WarnockOptions options = {});

    const char* name() const override { return "warnock"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;

    const PolygonPipeline& pipeline() const { return m_pipeline; }
    const VisibilityBuffer& visibility() const { return m_visible; }

private:
    // A projected triangle ready for the window tests and the coverage rule.
    struct Polygon {
        GridTriangle grid;
        TriangleCoverage cover;
        InverseDepthPlane invZ;
        std::uint32_t triangle; // index into the pipeline's triangles()
    };
    // Pixels [x0, x1) × [y0, y1); its polygons are m_lists[first, last).
    struct Window {
        int x0, y0, x1, y1;
        int level;
        std::uint32_t first, last;
    };
    struct Counters {
        std::uint64_t windows = 0, background = 0, single = 0, surrounder = 0, pixel = 0;
        std::uint64_t classified[kWindowClassCount] = {};
        int depth = 0;
    };

    void prepare(int width, int height);
    void subdivide(Counters& counters);
    // Steps 1–5 for one window; pushes its sub-windows when it must be split.
    void examine(const Window& w, Counters& counters);
    // Index into m_lists[first, last) of the surrounding polygon nearer than every other at
    // the window's corners, or `last` when there is none.
    std::uint32_t frontSurrounder(const Window& w, std::uint32_t first, std::uint32_t last,
                                  std::uint32_t surrounders) const;
    void drawCovered(const Polygon& p, const Window& w);
    void fill(const Polygon& p, const Window& w);
    void resolvePixel(const Window& w);

    WarnockOptions m_options;
    PolygonPipeline m_pipeline;
    VisibilityBuffer m_visible;
    ShadingPass m_shading;
    // Per frame, reused.
    std::vector<Polygon> m_polygons;
    std::vector<std::uint32_t> m_lists; // indices into m_polygons
    std::vector<WindowClass> m_classes; // parallel to m_lists while a window is examined
    std::vector<Window> m_stack;
};

} // namespace sightline

// `priority-list`: the list-priority algorithm of #33 (Newell, Newell and Sancha 1972), a
// painter's algorithm that orders the polygons from far to near per frame, testing each pair
// that could be out of order and cutting the polygons it cannot order.
//
// Per frame:
//  1. the shared pipeline (transform, clip, project; hsr/PolygonPipeline.h); each projected
//     triangle that covers a pixel centre and is not transparent becomes a ListPolygon
//     (hsr/PriorityListTests.h: depth as w = 1/z, the notes' Z, growing towards the eye).
//  2. "sort" (#33 step 1): the list in increasing Z_min (w_min), the farthest first.
//  3. "order" (#33 steps 2–3): the polygon P at the head of the list is compared with each Q
//     whose depth extent overlaps its own (Z_max(P) > Z_min(Q)); the tests a–e in the notes'
//     order; as soon as one passes, P does not hide that Q. When one Q fails all five, Q is
//     moved to the front of the list (the notes' swap: Q goes before P) and marked, and the
//     tests are repeated for the new head. When P has passed against every such Q it is
//     painted and leaves the list. A marked Q that would be moved again is a cyclic overlap:
//     P is cut by the plane carrying Q, P leaves the list and its pieces enter it in their
//     Z_min order, and the tests are repeated. Beyond the notes, for the two cases where that
//     cut changes nothing: when P does not cross Q's plane, Q is cut by P's plane instead; when
//     neither crosses the other's plane (a cycle of three or more polygons, each wholly on one
//     side of the others), P is halved across its longer side on the screen, so the overlap
//     shrinks until the cycle is gone.
//     The list's tail is kept sorted, so the scan for the Q of a head stops at the first whose
//     Z_min is not below Z_max(P): fewer pairs, the same tests. The polygons moved to the
//     front (a short stack right after the head) are all tested.
//  4. "paint": the list in painting order, back to front, into the VisibilityBuffer by the
//     coverage rule (hsr/Coverage.h) with no depth test (later polygons overwrite), the exact
//     depth from the 1/z plane; then the shared ShadingPass ("shading"). With threads, bands of
//     kBandRows rows are painted in parallel, each with the whole list in its order over its own
//     rows: the same image for any thread count.
//
// Termination, on any input: each step paints a polygon, moves an unmarked one (and marks it),
// or cuts one (into at most 3 unmarked triangles). Cuts are bounded per frame by
// kSplitsPerPolygon × (polygons in the list) + kMinSplits; once they are spent, a cycle is
// left as it stands (P painted where it is) and counted in "cyclic overlaps". So polygons,
// moves and paints are all bounded too.
//
// Counters: "polygons in", "polygons after clip" (the pipeline), "tests a" … "tests e" (how
// often each test was the one that decided), "overlap tests" (pairs whose depth extents
// overlap, i.e. put through the tests), "swaps", "cyclic overlaps", "splits", "polygons
// painted" (list polygons painted, pieces included).
// No allocation per frame once the arrays have grown to the largest frame's size.
#pragma once

#include "core/render/Renderer.h"
#include "hsr/Coverage.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/PriorityListTests.h"
#include "hsr/ShadingPass.h"
#include "hsr/VisibilityBuffer.h"

#include <tbb/task_arena.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace sightline {

struct PriorityListOptions {
    TessellationPolicy tessellation;
    ShadingOptions shading; // the shared pass's (--shading, --shadows, transparency)
};

class PriorityListRenderer : public Renderer {
public:
    static constexpr std::uint64_t kSplitsPerPolygon = 8;
    static constexpr std::uint64_t kMinSplits = 1024;
    static constexpr int kBandRows = 16; // rows per unit of parallel painting

    explicit PriorityListRenderer(PriorityListOptions options = {}) : m_options(options) {}

    const char* name() const override { return "priority-list"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;

    // The last frame's intermediate results, for tests.
    const PolygonPipeline& pipeline() const { return m_pipeline; }
    const VisibilityBuffer& visibility() const { return m_visible; }
    // The painted polygons in painting order (indices into polygons()).
    const std::vector<std::uint32_t>& paintOrder() const { return m_painted; }
    const std::vector<ListPolygon>& polygons() const { return m_pool; }

private:
    void buildList(int width, int height, FrameStats& stats);
    void order(FrameStats& stats);
    void paint(int width, int height, FrameStats& stats);

    // Helpers of order(): the list is m_list; [m_head] the head P; (m_head, m_sortedFrom) the
    // polygons moved to the front after it; [m_sortedFrom, end) sorted by (w_min, index).
    bool before(std::uint32_t a, std::uint32_t b) const;
    std::uint32_t addPolygon(const ListPolygon& polygon); // appended to the pool: its index
    void insertSorted(std::uint32_t polygon);
    void moveToFront(std::size_t k);
    void replaceByPieces(std::size_t k, const ListPolygon* pieces, int count);

    PriorityListOptions m_options;
    PolygonPipeline m_pipeline;
    VisibilityBuffer m_visible;
    ShadingPass m_shading;
    // Per frame, reused.
    std::vector<ListPolygon> m_pool;       // every polygon of the frame, pieces appended
    std::vector<ListPolygon> m_sortedPool; // scratch of the sort
    std::vector<ListBox> m_boxes;          // m_pool[i].box, packed for the scan
    std::vector<std::uint32_t> m_list;     // the priority list (indices into m_pool)
    std::vector<std::uint32_t> m_painted;
    std::vector<TriangleCoverage> m_covers; // per painted polygon
    std::size_t m_head = 0, m_sortedFrom = 0;
    std::unique_ptr<tbb::task_arena> m_arena; // null: paint inline
};

} // namespace sightline

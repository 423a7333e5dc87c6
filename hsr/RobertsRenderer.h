// `roberts`: the notes' hidden-line method for convex bodies (#26–#28) with penetration lines
// (#35). Output: world-space line segments (Renderer::vectors) and their one-pixel image
// (hsr/LineImage.h).
//  setScene: every `box` and `polyhedron` object becomes a body matrix (hsr/RobertsBody.h);
//    any other object type is bad input for this method. The penetration segments of every
//    pair of bodies are found once (hsr/RobertsPenetration.h): they do not depend on the view.
//  per frame, from the eye E:
//   1. transform: g·V for every column (g = [E 1], hsr/RobertsEdgeTest.h), and each body's
//      depth range and film box;
//   2. back faces (#27): with the notes' view vector, here −g, a negative component of −g·V
//      marks a face the eye cannot see (the eye lies on the inner side of its plane). An edge
//      whose two faces are both back faces is hidden by its own body; the others are tested;
//   3. edge tests (#28): each tested edge against every other body, nearest first (the notes'
//      sort, here by each body's nearest depth: a body farther than the whole edge cannot hide
//      it, and the loop stops there); a body whose film box misses the edge's is skipped too.
//      The hidden intervals are subtracted from [0, 1];
//   4. penetration (#35): a penetration segment lies on a face of A and a face of B; it is
//      hidden when either is a back face, else tested as an edge against the other bodies;
//   5. lines: the visible and hidden pieces in body order, then the image.
// Bodies are tested in parallel, each into its own list, joined in order: the output does not
// depend on the thread count.
//
// Counters: "bodies", "faces", "back faces", "edges", "edges tested", "edge-body tests" (pairs
// the LP was set up for, after the depth and film-box rejections), "hidden intervals" (non-empty
// results), "penetration segments", "visible segments". Stages: "transform", "back faces",
// "edge tests", "penetration", "lines".
//
// Limits: a body or edge that reaches behind the eye plane is handled by the same inequalities
// (they hold for any eye), but the tests do not cover it; the image clips lines to the front.
#pragma once

#include "core/render/Renderer.h"
#include "hsr/RobertsBody.h"
#include "hsr/RobertsEdgeTest.h"
#include "hsr/RobertsPenetration.h"

#include <tbb/task_arena.h>

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace sightline {

class RobertsRenderer : public Renderer {
public:
    const char* name() const override { return "roberts"; }
    // Throws InputError naming the first object that is not a box or a polyhedron.
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;
    const VectorFrame* vectors() const override { return &m_frame; }

    const std::vector<RobertsBody>& bodies() const { return m_bodies; }
    const std::vector<PenetrationSegment>& penetrations() const { return m_penetrations; }
    double margin() const { return m_margin; }

private:
    // Per body and frame: what the tests need of it.
    struct View {
        std::uint32_t firstColumn = 0; // into m_w / m_back
        double nearDepth = 0, farDepth = 0;
        Vec2d filmMin{0}, filmMax{0};
        bool onFilm = false; // every vertex in front of the eye: the film box is valid
    };
    // One parallel task's output and scratch (a body's edges, or a run of penetration segments).
    struct Work {
        std::vector<LineSegment> segments;
        std::vector<std::pair<double, double>> hidden;
        EdgeTestCounts counts;
        std::uint64_t tested = 0, pairs = 0, intervals = 0, visible = 0;
    };

    void prepareFrame(const Camera& camera);
    // The hidden intervals of p1 → p2 from every body but `skipA` and `skipB`, merged, into
    // work.hidden.
    void hideSegment(const Vec3d& p1, const Vec3d& p2, std::uint32_t skipA, std::uint32_t skipB,
                     const Camera& camera, Work& work) const;
    // Appends the visible and hidden pieces of p1 → p2 (work.hidden) to work.segments.
    static void emitPieces(const Vec3d& p1, const Vec3d& p2, std::uint32_t objectId, LineKind kind,
                           Work& work);
    void testBodyEdges(std::uint32_t body, const Camera& camera, Work& work) const;
    void testPenetrations(std::size_t begin, std::size_t end, const Camera& camera,
                          Work& work) const;
    template <class Body>
    void parallelFor(std::size_t count, const Body& body);

    const Scene* m_scene = nullptr;
    std::vector<RobertsBody> m_bodies;
    std::vector<PenetrationSegment> m_penetrations;
    double m_margin = 0;
    std::unique_ptr<tbb::task_arena> m_arena; // null: run inline
    // Per frame, reused.
    std::vector<View> m_views;
    std::vector<double> m_w;             // g·V, every body's columns one after the other
    std::vector<std::uint8_t> m_back;    // 1: a back face
    std::vector<std::uint32_t> m_order;  // bodies by nearest depth
    std::vector<Work> m_edgeWork;        // one per body
    std::vector<Work> m_penetrationWork; // one per run of kPenetrationRun segments
    VectorFrame m_frame;
    static constexpr std::size_t kPenetrationRun = 64;
};

} // namespace sightline

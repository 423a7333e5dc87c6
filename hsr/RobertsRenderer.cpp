// `roberts` (#26–#28, #35): per-frame driver of the body matrices, the edge tests and the
// penetration lines; see the header for the steps.
#include "hsr/RobertsRenderer.h"

#include "core/scene/ObjectPlace.h"
#include "core/scene/SceneError.h"
#include "hsr/LineImage.h"
#include "hsr/ParallelFor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sightline {

namespace {

// Hidden or visible pieces shorter than this (in t) are rounding, not geometry.
constexpr double kMinPiece = 1e-9;
// A vertex counts as in front of the eye when deeper than this fraction of the body's size.
constexpr double kFrontFraction = 1e-9;

} // namespace

template <class Body>
void RobertsRenderer::parallelFor(std::size_t count, const Body& body) {
    parallelForIn(m_arena.get(), count, body);
}

void RobertsRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_scene = &scene;
    m_bodies.clear();
    m_penetrations.clear();
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& object = scene.objects[i];
        if (!isRobertsBody(object)) {
            throw InputError(objectPlace(scene, i) +
                             ": roberts takes only box and polyhedron bodies, not '" +
                             shapeKindName(object.kind()) + "'");
        }
        try {
            m_bodies.push_back(makeRobertsBody(object, std::uint32_t(i + 1)));
        } catch (const std::invalid_argument& e) {
            throw InputError(objectPlace(scene, i) + ": roberts: " + e.what());
        }
    }
    Box3d extent;
    for (const RobertsBody& b : m_bodies) {
        extent.expand(b.bounds);
    }
    m_margin = extent.empty() ? 0.0 : 1e-8 * glm::length(extent.extent());
    for (std::uint32_t a = 0; a < m_bodies.size(); ++a) {
        for (std::uint32_t b = a + 1; b < m_bodies.size(); ++b) {
            penetrationSegments(m_bodies, a, b, m_margin, m_penetrations);
        }
    }
    std::uint32_t columns = 0;
    m_views.assign(m_bodies.size(), View{});
    for (std::size_t i = 0; i < m_bodies.size(); ++i) {
        m_views[i].firstColumn = columns;
        columns += std::uint32_t(m_bodies[i].matrix.size());
    }
    m_w.assign(columns, 0.0);
    m_back.assign(columns, 0);
    m_order.resize(m_bodies.size());
    m_edgeWork.resize(m_bodies.size());
    m_penetrationWork.resize((m_penetrations.size() + kPenetrationRun - 1) / kPenetrationRun);
    const int threads = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
    m_arena = threads > 1 ? std::make_unique<tbb::task_arena>(threads) : nullptr;
}

void RobertsRenderer::prepareFrame(const Camera& camera) {
    const Vec4d g(camera.eye(), 1.0);
    for (std::size_t i = 0; i < m_bodies.size(); ++i) {
        const RobertsBody& body = m_bodies[i];
        View& view = m_views[i];
        for (std::size_t j = 0; j < body.matrix.size(); ++j) {
            m_w[view.firstColumn + j] = glm::dot(g, body.matrix[j]);
        }
        view.nearDepth = std::numeric_limits<double>::infinity();
        view.farDepth = -view.nearDepth;
        for (const Vec3d& v : body.vertices) {
            const double z = camera.depth(v);
            view.nearDepth = std::min(view.nearDepth, z);
            view.farDepth = std::max(view.farDepth, z);
        }
        const double front = kFrontFraction * glm::length(body.bounds.extent());
        view.onFilm = view.nearDepth > front;
        if (view.onFilm) {
            view.filmMin = Vec2d(std::numeric_limits<double>::infinity());
            view.filmMax = -view.filmMin;
            for (const Vec3d& v : body.vertices) {
                const Vec2d f(camera.toRaster(v));
                view.filmMin = glm::min(view.filmMin, f);
                view.filmMax = glm::max(view.filmMax, f);
            }
        }
    }
    for (std::uint32_t i = 0; i < m_order.size(); ++i) {
        m_order[i] = i;
    }
    std::sort(m_order.begin(), m_order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return m_views[a].nearDepth < m_views[b].nearDepth ||
               (m_views[a].nearDepth == m_views[b].nearDepth && a < b);
    });
}

void RobertsRenderer::hideSegment(const Vec3d& p1, const Vec3d& p2, std::uint32_t skipA,
                                  std::uint32_t skipB, const Camera& camera, Work& work) const {
    work.hidden.clear();
    // Every point between the segment and the eye is at most this deep.
    const double reach = std::max({camera.depth(p1), camera.depth(p2), 0.0});
    const bool onFilm = camera.depth(p1) > 0 && camera.depth(p2) > 0;
    Vec2d lo(0), hi(0);
    if (onFilm) {
        const Vec2d f1(camera.toRaster(p1)), f2(camera.toRaster(p2));
        lo = glm::min(f1, f2);
        hi = glm::max(f1, f2);
    }
    for (const std::uint32_t b : m_order) {
        const View& view = m_views[b];
        if (view.nearDepth >= reach) {
            break; // this body and every later one lie wholly beyond the segment
        }
        if (b == skipA || b == skipB) {
            continue;
        }
        if (onFilm && view.onFilm &&
            (hi.x < view.filmMin.x || lo.x > view.filmMax.x || hi.y < view.filmMin.y ||
             lo.y > view.filmMax.y)) {
            continue; // the body's film box misses the segment's: it covers none of it
        }
        ++work.pairs;
        const RobertsBody& body = m_bodies[b];
        const HiddenInterval h = hiddenBySegment(
            body.matrix, std::span<const double>(m_w.data() + view.firstColumn, body.matrix.size()),
            p1, p2, m_margin, work.counts);
        if (h.t1 - h.t0 > kMinPiece) {
            ++work.intervals;
            work.hidden.emplace_back(h.t0, h.t1);
        }
    }
    // Merge: sorted by start, overlapping intervals joined.
    std::sort(work.hidden.begin(), work.hidden.end());
    std::size_t kept = 0;
    for (const auto& interval : work.hidden) {
        if (kept > 0 && interval.first <= work.hidden[kept - 1].second) {
            work.hidden[kept - 1].second = std::max(work.hidden[kept - 1].second, interval.second);
        } else {
            work.hidden[kept++] = interval;
        }
    }
    work.hidden.resize(kept);
}

void RobertsRenderer::emitPieces(const Vec3d& p1, const Vec3d& p2, std::uint32_t objectId,
                                 LineKind kind, Work& work) {
    const Vec3d d = p2 - p1;
    double from = 0;
    for (const auto& [t0, t1] : work.hidden) {
        if (t0 - from > kMinPiece) {
            work.segments.push_back({objectId, kind, true, p1 + from * d, p1 + t0 * d});
            ++work.visible;
        }
        work.segments.push_back({objectId, kind, false, p1 + std::max(from, t0) * d, p1 + t1 * d});
        from = t1;
    }
    if (1 - from > kMinPiece) {
        work.segments.push_back({objectId, kind, true, p1 + from * d, p2});
        ++work.visible;
    }
}

void RobertsRenderer::testBodyEdges(std::uint32_t b, const Camera& camera, Work& work) const {
    const RobertsBody& body = m_bodies[b];
    const std::uint8_t* back = m_back.data() + m_views[b].firstColumn;
    for (const RobertsEdge& e : body.edges) {
        const Vec3d& p1 = body.vertices[e.a];
        const Vec3d& p2 = body.vertices[e.b];
        if (back[e.face0] && back[e.face1]) {
            // #27: an edge of two back faces is hidden by its own body.
            work.segments.push_back({body.objectId, LineKind::Edge, false, p1, p2});
            continue;
        }
        ++work.tested;
        hideSegment(p1, p2, b, b, camera, work);
        emitPieces(p1, p2, body.objectId, LineKind::Edge, work);
    }
}

void RobertsRenderer::testPenetrations(std::size_t begin, std::size_t end, const Camera& camera,
                                       Work& work) const {
    for (std::size_t i = begin; i < end; ++i) {
        const PenetrationSegment& s = m_penetrations[i];
        const std::uint32_t id = m_bodies[s.bodyA].objectId;
        if (m_back[m_views[s.bodyA].firstColumn + s.faceA] ||
            m_back[m_views[s.bodyB].firstColumn + s.faceB]) {
            // On a back face of either body: that body lies between it and the eye.
            work.segments.push_back({id, LineKind::Penetration, false, s.a, s.b});
            continue;
        }
        hideSegment(s.a, s.b, s.bodyA, s.bodyB, camera, work);
        emitPieces(s.a, s.b, id, LineKind::Penetration, work);
    }
}

void RobertsRenderer::renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    m_frame.clear(camera.width(), camera.height());
    std::uint64_t faces = 0, backFaces = 0, edges = 0;
    {
        StageTimer timer(stats, "transform");
        prepareFrame(camera);
    }
    {
        StageTimer timer(stats, "back faces");
        // The notes' view vector is −g: a negative component of −g·V, i.e. g·V > 0 (the eye on
        // the inner side of the face's plane), marks a back face.
        for (std::size_t c = 0; c < m_w.size(); ++c) {
            m_back[c] = m_w[c] > 0 ? 1 : 0;
            backFaces += m_back[c];
        }
        for (const RobertsBody& body : m_bodies) {
            faces += body.matrix.size();
            edges += body.edges.size();
        }
    }
    for (Work& w : m_edgeWork) {
        w.segments.clear();
        w.counts = {};
        w.tested = w.pairs = w.intervals = w.visible = 0;
    }
    for (Work& w : m_penetrationWork) {
        w.segments.clear();
        w.counts = {};
        w.tested = w.pairs = w.intervals = w.visible = 0;
    }
    {
        StageTimer timer(stats, "edge tests");
        parallelFor(m_bodies.size(),
                    [&](std::size_t b) { testBodyEdges(std::uint32_t(b), camera, m_edgeWork[b]); });
    }
    {
        StageTimer timer(stats, "penetration");
        parallelFor(m_penetrationWork.size(), [&](std::size_t r) {
            testPenetrations(r * kPenetrationRun,
                             std::min(m_penetrations.size(), (r + 1) * kPenetrationRun), camera,
                             m_penetrationWork[r]);
        });
    }
    std::uint64_t tested = 0, pairs = 0, intervals = 0, visible = 0;
    {
        StageTimer timer(stats, "lines");
        for (const std::vector<Work>* list : {&m_edgeWork, &m_penetrationWork}) {
            for (const Work& w : *list) {
                m_frame.segments.insert(m_frame.segments.end(), w.segments.begin(),
                                        w.segments.end());
                tested += w.tested;
                pairs += w.pairs;
                intervals += w.intervals;
                visible += w.visible;
            }
        }
        drawVisibleLines(m_frame, *m_scene, camera, target);
    }
    stats.addCount("bodies", m_bodies.size());
    stats.addCount("faces", faces);
    stats.addCount("back faces", backFaces);
    stats.addCount("edges", edges);
    stats.addCount("edges tested", tested);
    stats.addCount("edge-body tests", pairs);
    stats.addCount("hidden intervals", intervals);
    stats.addCount("penetration segments", m_penetrations.size());
    stats.addCount("visible segments", visible);
    std::uint64_t bytes = m_frame.segments.capacity() * sizeof(LineSegment) +
                          m_w.capacity() * sizeof(double) + m_views.capacity() * sizeof(View);
    for (const std::vector<Work>* works : {&m_edgeWork, &m_penetrationWork}) {
        for (const Work& w : *works) {
            bytes += w.segments.capacity() * sizeof(LineSegment) +
                     w.hidden.capacity() * sizeof(std::pair<double, double>);
        }
    }
    stats.peakBytes = std::max<std::uint64_t>(stats.peakBytes, bytes);
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline

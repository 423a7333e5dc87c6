// The floating-horizon method (#25): see FloatingHorizonRenderer.h.
#include "hsr/FloatingHorizonRenderer.h"

#include "core/image/VectorWriters.h"
#include "core/scene/ObjectPlace.h"
#include "core/scene/SceneError.h"
#include "hsr/LineImage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <variant>

namespace sightline {

namespace {

// The world parameter of film parameter s along a piece whose ends lie at depths za and zb:
// 1/z is affine on the film, so t = s·za / ((1 − s)·zb + s·za).
double worldParameter(double s, double za, double zb) {
    return s * za / ((1 - s) * zb + s * za);
}

} // namespace

void FloatingHorizonRenderer::setScene(const Scene& scene, const RenderSettings&) {
    // INTERFACES: floating-horizon takes `heightfield` objects only, and draws one surface (its
    // horizons belong to one family of parallel curves).
    std::size_t found = scene.objects.size();
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const ShapeKind kind = scene.objects[i].kind();
        if (kind != ShapeKind::Heightfield) {
            throw InputError(objectPlace(scene, i) +
                             ": floating-horizon draws heightfield objects only, not a " +
                             shapeKindName(kind));
        }
        if (found != scene.objects.size()) {
            throw InputError(objectPlace(scene, i) +
                             ": floating-horizon draws one heightfield; this is a second one "
                             "(the first is object " +
                             std::to_string(found) + ")");
        }
        found = i;
    }
    if (found == scene.objects.size()) {
        throw InputError((scene.source.empty() ? std::string("scene") : scene.source.string()) +
                         ": /objects: floating-horizon needs a heightfield; the scene has none");
    }
    const SceneObject& object = scene.objects[found];
    const auto& shape = std::get<HeightfieldShape>(object.shape);
    if (!shape.field) {
        throw InputError(objectPlace(scene, found) + ": the heightfield has no samples");
    }
    const Heightfield& field = *shape.field;
    m_scene = &scene;
    m_objectId = std::uint32_t(found + 1);
    m_objectFromWorld = object.renderFromObject.inverse();
    m_nx = field.nx;
    m_nz = field.nz;
    m_curveZ.resize(std::size_t(m_nz));
    m_points.resize(std::size_t(m_nx) * std::size_t(m_nz));
    Box3d bounds;
    for (int j = 0; j < m_nz; ++j) {
        m_curveZ[std::size_t(j)] = field.z(j);
        for (int i = 0; i < m_nx; ++i) {
            const Vec3d p =
                object.renderFromObject.point(Vec3d(field.x(i), field.height(i, j), field.z(j)));
            m_points[std::size_t(j) * std::size_t(m_nx) + std::size_t(i)] = p;
            bounds.expand(p);
        }
    }
    m_bounds = bounds;
    m_film.resize(m_points.size());
    m_order.reserve(std::size_t(m_nz));
    m_step.reserve(std::size_t(m_nx) + 1);
    m_stepFilm.reserve(2 * (std::size_t(m_nx) + 1));
    m_runs.reserve(16);
}

void FloatingHorizonRenderer::orderCurves(const Camera& camera) {
    // The eye's distance to the curves' planes z = z_j, in object space; z_j increases with j.
    m_eyeZ = m_objectFromWorld.point(camera.eye()).z;
    m_order.clear();
    int right = int(std::lower_bound(m_curveZ.begin(), m_curveZ.end(), m_eyeZ) - m_curveZ.begin());
    int left = right - 1;
    while (left >= 0 || right < m_nz) {
        const bool takeRight =
            left < 0 || (right < m_nz && m_curveZ[std::size_t(right)] - m_eyeZ <=
                                             m_eyeZ - m_curveZ[std::size_t(left)]);
        m_order.push_back(takeRight ? right++ : left--);
    }
}

void FloatingHorizonRenderer::project(const Camera& camera) {
    const double height = camera.height();
    for (std::size_t k = 0; k < m_points.size(); ++k) {
        const Vec3d cam = camera.toCamera(m_points[k]);
        if (cam.z > m_near) {
            const Vec3d r = camera.cameraToRaster(cam);
            m_film[k] = Vec3d(r.x, height - r.y, cam.z);
        } else {
            m_film[k] = Vec3d(0, 0, cam.z); // behind the near plane: cut per piece
        }
    }
}

void FloatingHorizonRenderer::processPiece(const Piece& piece, const Camera& camera) {
    Vec3d a = m_points[piece.from], b = m_points[piece.to];
    Vec3d fa = m_film[piece.from], fb = m_film[piece.to];
    if (!(fa.z > m_near) || !(fb.z > m_near)) {
        if (!clipToFront(camera, a, b, m_near)) {
            return;
        }
        const double height = camera.height();
        fa = camera.toRaster(a);
        fb = camera.toRaster(b);
        fa.y = height - fa.y;
        fb.y = height - fb.y;
    }
    const Vec2d filmA(fa.x, fa.y), filmB(fb.x, fb.y);
    m_runs.clear();
    m_crossings += std::uint64_t(m_horizons.split(filmA, filmB, m_runs));
    m_stepFilm.push_back(filmA);
    m_stepFilm.push_back(filmB);
    for (const HorizonRun& run : m_runs) {
        const double t0 = worldParameter(run.s0, fa.z, fb.z);
        const double t1 = worldParameter(run.s1, fa.z, fb.z);
        m_vectors.segments.push_back(
            {m_objectId, piece.kind, run.visible, a + t0 * (b - a), a + t1 * (b - a)});
        (run.visible ? m_visibleSegments : m_hiddenSegments) += 1;
    }
}

void FloatingHorizonRenderer::sweep(const Camera& camera) {
    m_horizons.reset(camera.width());
    m_vectors.clear(camera.width(), camera.height());
    const auto index = [&](int i, int j) {
        return std::uint32_t(std::size_t(j) * std::size_t(m_nx) + std::size_t(i));
    };
    for (std::size_t k = 0; k < m_order.size(); ++k) {
        const int j = m_order[k];
        // The curve's neighbour on the eye's side, drawn before it (none for the first curve).
        const int n = m_curveZ[std::size_t(j)] >= m_eyeZ ? j - 1 : j + 1;
        const bool sides = k > 0 && n >= 0 && n < m_nz;
        m_step.clear();
        m_stepFilm.clear();
        // a) the left side edge; б–е) the curve's pieces; з) the right side edge.
        if (sides) {
            m_step.push_back({index(0, n), index(0, j), LineKind::Edge});
        }
        for (int i = 0; i + 1 < m_nx; ++i) {
            m_step.push_back({index(i, j), index(i + 1, j), LineKind::Horizon});
        }
        if (sides) {
            m_step.push_back({index(m_nx - 1, n), index(m_nx - 1, j), LineKind::Edge});
        }
        for (const Piece& piece : m_step) {
            processPiece(piece, camera);
        }
        // ж) the horizons take the whole step at once: a curve z = const seen from outside its
        // plane cannot hide itself, and its side edges lie behind it.
        for (std::size_t e = 0; e + 1 < m_stepFilm.size(); e += 2) {
            m_horizons.include(m_stepFilm[e], m_stepFilm[e + 1]);
        }
    }
}

void FloatingHorizonRenderer::renderFrame(const Camera& camera, Framebuffer& target,
                                          FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    // The near plane as the polygon pipeline's: 1e-5 of the diagonal of the box around the
    // surface and the eye.
    Box3d reach = m_bounds;
    reach.expand(camera.eye());
    m_near = std::max(1e-5 * glm::length(reach.max - reach.min), 1e-12);
    m_crossings = 0;
    m_visibleSegments = 0;
    m_hiddenSegments = 0;
    {
        StageTimer timer(stats, "project");
        orderCurves(camera);
        project(camera);
    }
    {
        StageTimer timer(stats, "horizon");
        sweep(camera);
    }
    std::size_t written = 0;
    {
        StageTimer timer(stats, "lines");
        written = drawVisibleLines(m_vectors, *m_scene, camera, target);
    }
    stats.addCount("curves", std::uint64_t(m_nz));
    stats.addCount("curve samples", std::uint64_t(m_points.size()));
    stats.addCount("crossings", m_crossings);
    stats.addCount("visible segments", m_visibleSegments);
    stats.addCount("hidden segments", m_hiddenSegments);
    stats.addCount("horizon columns", std::uint64_t(m_horizons.columns()));
    stats.addCount("pixels written", written);
    const std::uint64_t own = m_points.capacity() * sizeof(Vec3d) +
                              m_film.capacity() * sizeof(Vec3d) +
                              m_vectors.segments.capacity() * sizeof(LineSegment) +
                              2 * std::uint64_t(m_horizons.columns()) * sizeof(double);
    stats.peakBytes = std::max<std::uint64_t>(stats.peakBytes, own);
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline

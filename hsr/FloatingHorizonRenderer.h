// `floating-horizon`: the floating-horizon method of #25 over a heightfield y = f(x, z). It knows
// only the surface's curves z = const (the grid's sample rows, a polyline each) and draws them
// from the nearest to the eye to the farthest; per film column the upper and lower horizons
// (hsr/HorizonArrays.h) say which part of a curve is hidden — strictly between them — and the
// crossing points where a curve passes through a horizon split its pieces.
//
// Per scene (setScene): the scene must hold exactly one object, of type heightfield (INTERFACES:
// `heightfield` only); anything else is an InputError naming the object and the method. The
// curves' points go to world space once (the object's transform).
// Per frame: "project" (every curve point to the film, y up), "horizon" (the notes' steps a–з
// per curve in front-to-back order: the left side edge, the curve's pieces split against the
// horizons, the right side edge, then the horizons raised by all three), "lines" (the visible
// segments one pixel wide into the image, hsr/LineImage.h).
//
// Order: the curves lie in the parallel planes z = z_j of the object; they are taken by the
// eye's distance to their plane, |z_j − z_eye| in object space (an affine transform keeps that
// order), nearest first. With the eye beyond one end of the grid that is the notes' order; with
// the eye over the grid it goes outward from the curve under the eye.
//
// Side edges (#25 "обработка боковых рёбер"): the left one joins the previous curve's first
// point (i = 0) to this curve's, the right one the last points (i = nx − 1); they are tested
// against the horizons like a curve piece and enter the horizon arrays, so the horizons have no
// gaps at the grid's ends. In the vectors they are LineKind::Edge, the curves LineKind::Horizon.
//
// Vectors: every piece's runs as world-space segments, visible and hidden; a run's film
// parameters are mapped back along the piece with the perspective (1/z) correction. Only what
// lies over the film's column centres is decided and given; pieces behind the near plane are cut
// at it.
//
// Counters: "curves", "curve samples", "crossings" (crossing points computed), "visible
// segments", "hidden segments", "horizon columns", "pixels written".
#pragma once

#include "core/render/Renderer.h"
#include "hsr/HorizonArrays.h"

#include <cstdint>
#include <vector>

namespace sightline {

class FloatingHorizonRenderer : public Renderer {
public:
    const char* name() const override { return "floating-horizon"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;
    const VectorFrame* vectors() const override { return &m_vectors; }

    // The world-space grid: point (i, j) of curve j at m_points[j·nx + i]; for tests.
    int samplesPerCurve() const { return m_nx; }
    int curveCount() const { return m_nz; }
    const Vec3d& point(int i, int j) const {
        return m_points[std::size_t(j) * std::size_t(m_nx) + std::size_t(i)];
    }
    // The last frame's processing order (curve indices j, nearest first) and horizons.
    const std::vector<int>& order() const { return m_order; }
    const HorizonArrays& horizons() const { return m_horizons; }

private:
    // A line of the surface between two grid points, for one step of the method.
    struct Piece {
        std::uint32_t from = 0; // indices into m_points
        std::uint32_t to = 0;
        LineKind kind = LineKind::Horizon;
    };
    void orderCurves(const Camera& camera);
    void project(const Camera& camera);
    // Decides one piece against the horizons; appends its segments; keeps its film ends for
    // the horizon update of the step.
    void processPiece(const Piece& piece, const Camera& camera);
    void sweep(const Camera& camera);

    const Scene* m_scene = nullptr;
    std::uint32_t m_objectId = 0;
    Transform m_objectFromWorld;
    std::vector<double> m_curveZ; // object-space z of each curve
    int m_nx = 0, m_nz = 0;
    std::vector<Vec3d> m_points;
    Box3d m_bounds; // of m_points
    double m_near = 1e-5;
    double m_eyeZ = 0; // the eye's object-space z, this frame

    // Per frame, reused.
    std::vector<Vec3d> m_film; // (x, y up, depth) per point
    std::vector<int> m_order;
    std::vector<Piece> m_step;
    std::vector<Vec2d> m_stepFilm; // the film ends of the step's pieces, pairwise
    std::vector<HorizonRun> m_runs;
    HorizonArrays m_horizons;
    VectorFrame m_vectors;
    std::uint64_t m_crossings = 0; // this frame's counters
    std::uint64_t m_visibleSegments = 0;
    std::uint64_t m_hiddenSegments = 0;
};

} // namespace sightline

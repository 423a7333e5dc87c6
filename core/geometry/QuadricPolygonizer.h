// The implicit-surface polygoniser behind tessellateQuadric (core/geometry/Tessellation.h), in double
// precision so the world-space transform and the rounding to float happen once, at the end.
//
// Method:
//  1. Marching tetrahedra on a rectilinear grid whose outer grid planes are the faces of the
//     bounds box, each cell split into the six Kuhn (Freudenthal) tetrahedra around its main
//     diagonal, so neighbouring cells agree on every shared face.
//  2. A mesh vertex is the exact root of Q along the grid edge that changes sign (Q restricted to
//     a line is a quadratic; the stable form of the root is used). So every vertex lies on the
//     surface, and a vertex on a box face lies exactly in that face's plane: the clip edge
//     follows the box. Roots that fall on a grid vertex (Q = 0 there) share one mesh vertex.
//  3. The chord error of every triangle is estimated: at 12 barycentric samples (a 4×4 grid
//     without the vertices) the distance to the surface is bounded from above by the nearest
//     root of Q along the gradient line and along the triangle's normal, and by the distance to
//     the nearest vertex; the quadratic interpolating the edge midpoints predicts where the
//     maximum between the samples lies, which is sampled too. The estimate must be ≤ 0.85 of
//     the bound, a margin for what sampling misses (measured against a dense foot-point oracle
//     on random quadrics: the true error stays within 1.1 times the estimate).
//  4. Grid intervals under triangles that miss the bound are split, into 2–4 parts by how far
//     they miss (the error goes with the square of the cell size), and only along the axes the
//     quadratic part of Q involves (never along a cylinder's axis). Intervals are also split
//     where a piece of surface can hide from the grid: an edge whose ends have the same sign
//     but whose quadratic dips to the other sign in between, or a stationary point of Q (on a
//     grid plane, or in space) inside a face or cell whose corners all have the other sign,
//     when that piece reaches further than the bound. Refinement is local, so a cone's apex
//     (where the error falls only linearly with the cell size) mostly refines the slabs
//     through it; but a slab runs through the whole box, so surfaces whose curvature varies
//     strongly (narrow cones, thin ellipsoids) cost more triangles than an adaptive octree
//     would need.
//
// Limits: a zero set where Q does not change sign is not polygonised, except a perfect square
// Q = s·(w·p + m)² (a double plane, up to rounding that moves it by under a tenth of the
// bound), which is replaced by its linear factor: x² = 0 works, but x² + y² = 0 (a line) gives
// nothing. Pieces of surface that reach less than the bound past the grid may be missed. A
// surface lying exactly in a face of the bounds box is kept only when Q < 0 on the box's side.
// Where the surface contains grid vertices along a line (a cone's generators through an apex
// that is a grid vertex) zero-area triangles can occur; they keep the mesh closed. At a zero
// gradient (a cone's apex) the vertex normal is the average of its faces' normals.
#pragma once

#include "core/scene/Scene.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sightline::detail {

// A triangle mesh in double precision; `normals` is empty or parallel to `positions`.
struct MeshD {
    std::vector<Vec3d> positions;
    std::vector<Vec3d> normals;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

struct QuadricPolygonizerStats {
    int passes = 0;                 // marching-tetrahedra passes (1 + refinements)
    std::array<int, 3> cells{};     // grid cells per axis in the final pass
    double estimatedChordError = 0; // the largest per-triangle estimate of the final mesh
};

// Polygonises quadric.bounds ∩ {Q = 0} with an estimated chord error ≤ 0.85·maxChordError.
// Throws std::invalid_argument for non-finite coefficients or bounds, all-zero coefficients,
// maxChordError ≤ 0, or when the bound needs more than 1024 cells along an axis, 2²⁵ grid
// vertices, kMaxTessellationTriangles triangles, or 32 passes. The caps are checked before
// the expensive pass where an optimistic prediction already exceeds them, so a hopeless bound
// fails fast.
MeshD polygonizeQuadric(const QuadricShape& quadric, double maxChordError,
                        QuadricPolygonizerStats* stats = nullptr);

// "1.5e-06"-style numbers for error messages (std::to_string prints six fixed decimals).
std::string formatNumber(double value);

} // namespace sightline::detail

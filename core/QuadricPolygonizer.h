// The implicit-surface polygoniser behind tessellateQuadric (core/Tessellation.h), in double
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
//  3. The chord error of every triangle is measured: the signed distance to the surface is
//     bounded at 12 barycentric samples (a 4×4 grid without the vertices) by the nearest root of
//     Q along the gradient line through the sample (an upper bound of the true distance), and
//     the quadratic interpolating the edge midpoints predicts where the maximum between the
//     samples lies, which is sampled too. The estimate must be ≤ 0.85·bound: the margin covers
//     what sampling can miss between samples.
//  4. Grid intervals under triangles that miss the bound are split (into 2–4 parts, by how far
//     they miss, as chord error goes with the square of the cell size), and so are intervals
//     where a piece of surface can hide from the grid: an edge whose ends have the same sign but
//     whose quadratic dips to the other sign in between, or a stationary point of Q (on a grid
//     plane or in space) that lies in a face or cell with all corners of the other sign, when
//     that piece is larger than the bound. Refinement is local, so a cone's apex (where the
//     chord error only falls linearly with the cell size) refines only the slabs around it.
//
// Limits: a zero set where Q does not change sign is not polygonised, except a perfect square
// Q = s·(w·p + m)², a double plane, which is replaced by its linear factor (so x² = 0 works but
// x² + y² = 0, a line, gives nothing). Pieces smaller than the bound may be missed. A surface
// lying exactly in a face of the bounds box is kept only when Q < 0 on the box's side of it.
// At a zero gradient (a cone's apex) the vertex normal is the average of its faces' normals.
#pragma once

#include "core/Scene.h"

#include <array>
#include <cstdint>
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
// maxChordError ≤ 0, or when the bound needs more than 1024 cells along an axis, more than
// kMaxTessellationTriangles triangles, or more than 32 passes.
MeshD polygonizeQuadric(const QuadricShape& quadric, double maxChordError,
                        QuadricPolygonizerStats* stats = nullptr);

} // namespace sightline::detail

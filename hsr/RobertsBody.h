// `roberts`, step 1 (#27): a convex body as the notes' body matrix. Each `box` or `polyhedron`
// object becomes its world-space solid (#20: solid → surface → wireframe, hsr/ObjectModels.h);
// the body matrix [V] has one column [a b c d] per face, the plane through the face's vertices
// (Newell's sums over the face loop), sign-corrected by the inner point: for the centroid S of
// the vertices every component of [S][V] must be positive, else the column is negated. So a
// point X = [x y z 1] is inside the body when every component of [X][V] is positive: the notes'
// convention, the opposite of the scene format's outward planes.
#pragma once

#include "core/math/Bounds.h"
#include "core/math/Math.h"
#include "core/scene/Scene.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct RobertsEdge {
    std::uint32_t a = 0, b = 0;         // vertex indices
    std::uint32_t face0 = 0, face1 = 0; // the two faces that meet in it
};

struct RobertsBody {
    std::uint32_t objectId = 0;                    // 1-based, as the objectId channel
    std::vector<Vec3d> vertices;                   // world space
    std::vector<std::vector<std::uint32_t>> faces; // vertex loops, counter-clockwise from outside
    // The body matrix, column j (face j) as [a b c d] with (a, b, c) of unit length: positive
    // inside, so [X]·V[j] is the distance of X inside face j's plane.
    std::vector<Vec4d> matrix;
    std::vector<RobertsEdge> edges;
    Vec3d inner{0}; // the inner point the columns were corrected with (the centroid)
    Box3d bounds;
};

// Whether roberts takes the object (a `box` or a `polyhedron`).
bool isRobertsBody(const SceneObject& object);

// The body of a box or polyhedron object (isRobertsBody), in world space. Throws
// std::invalid_argument when the transformed solid is degenerate (flat or empty).
RobertsBody makeRobertsBody(const SceneObject& object, std::uint32_t objectId);

// The plane through a face's loop by the notes' sums (#27, Newell's method), d from the first
// vertex; (a, b, c) has the length of twice the loop's area, pointing out of the loop's
// counter-clockwise side.
Vec4d newellPlane(const std::vector<Vec3d>& vertices, const std::vector<std::uint32_t>& loop);

// The row vector [x y z 1] of a point, as the notes multiply it by the body matrix.
inline Vec4d homogeneous(const Vec3d& p) {
    return {p, 1.0};
}

} // namespace sightline

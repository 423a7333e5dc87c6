// #24: whether a body is convex, its inner face normals, and splitting a body by a plane into
// its two sides (and so a non-convex body into convex parts along its own face planes).
#pragma once

#include "hsr/ObjectModels.h"

#include <string>
#include <vector>

namespace sightline {

enum class BodyShape { Convex, NonConvex, Degenerate };

struct BodyConvexity {
    BodyShape shape = BodyShape::Degenerate;
    // The first face about which the body is not convex (NonConvex), or which has no area or
    // has every vertex on its plane (Degenerate); −1 for a convex body.
    int face = -1;
};

// The plane of a face: its normal from Newell's sum of cross products (so the loop's right-hand
// normal, outward for a well-oriented body) and d through the vertices' centroid. A face
// without area gives n = 0.
Plane3d facePlane(const SurfaceModel& body, std::size_t face);

// #24 steps 1-4: for every face, the signs of the coordinate perpendicular to it (the signed
// distance n̂·(v − v0), what the notes get by moving the face onto a coordinate plane) of all
// vertices off the plane must agree. Distances within `epsilon` × the body's size count as 0.
BodyConvexity analyzeBodyConvexity(const SurfaceModel& body, double epsilon = 1e-9);

// #24 step 5: the unit inner normal of every face of a convex body, its sign taken from a
// vertex off the face's plane (independent of the loops' orientation). Empty unless Convex.
std::vector<Vec3d> innerNormals(const SurfaceModel& body, double epsilon = 1e-9);

// A convex polygon cut by a plane: `back` where n·p + d ≤ 0, `front` where ≥ 0; vertices within
// `tolerance` (a length) of the plane belong to both. Order is kept; a side the polygon does not
// reach (or touches only in an edge or a vertex) has fewer than 3 vertices.
struct PolygonSplit3d {
    std::vector<Vec3d> back;
    std::vector<Vec3d> front;
};
PolygonSplit3d splitConvexPolygon(const std::vector<Vec3d>& polygon, const Plane3d& plane,
                                  double tolerance);

// A closed body with convex faces cut by a plane into its two closed sides. Each face is split
// by splitConvexPolygon; faces lying in the plane go to the side their material is on; each side
// is closed by one cap, the convex hull of its points in the plane (which replaces its faces in
// the plane). That is exact when each side's section by the plane is convex: always for a
// convex body, and for a non-convex body cut along a face plane whose section is one convex
// polygon. Otherwise (and for non-convex faces) ok is false; the closing check is that the
// faces' vector areas sum to zero. A side the plane does not reach has no faces.
struct BodySplit {
    bool ok = false;
    std::string error;
    SurfaceModel back;
    SurfaceModel front;
};
BodySplit splitBody(const SurfaceModel& body, const Plane3d& plane, double epsilon = 1e-9);

// #24: a non-convex body is split by the plane of a face it is not convex about, and the same is
// applied to each part, until every part is convex. Of the faces the body is not convex about,
// the first whose plane splitBody can close is used; ok is false when there is none.
struct ConvexParts {
    bool ok = false;
    std::string error;
    std::vector<SurfaceModel> parts;
};
ConvexParts splitIntoConvexParts(const SurfaceModel& body, double epsilon = 1e-9);

} // namespace sightline

// #20: the three models of a body. A wireframe knows vertices and edges only; a surface model
// adds the faces (but not which side is material); a solid knows where the material is. Our
// solid is the convex body of the `polyhedron` object: the set where a·x + b·y + c·z + d ≤ 0
// for every plane, (a, b, c) pointing outward. Conversions go from the most to the least
// informative model: solid → surface → wireframe.
#pragma once

#include "core/math/Math.h"

#include <array>
#include <string>
#include <vector>

namespace sightline {

// n·p + d = 0; a point p with n·p + d ≤ 0 is inside (n points out of the body).
struct Plane3d {
    Vec3d n{0, 0, 1};
    double d = 0;

    double eval(const Vec3d& p) const { return glm::dot(n, p) + d; }
    // The signed distance (n need not be unit).
    double distance(const Vec3d& p) const { return eval(p) / glm::length(n); }
};

struct WireframeModel {
    std::vector<Vec3d> vertices;
    std::vector<std::array<int, 2>> edges; // vertex indices, each edge once, first < second
};

struct SurfaceModel {
    std::vector<Vec3d> vertices;
    // Vertex indices per face, counter-clockwise seen from outside (the right-hand normal of
    // the loop points out of the body).
    std::vector<std::vector<int>> faces;
};

struct SolidModel {
    std::vector<Plane3d> planes;
};

// The faces of a solid and, for each face, the plane of `solid.planes` it lies on.
struct SolidSurface {
    SurfaceModel surface;
    std::vector<int> facePlane;
    // Planes that carry no face (redundant, touching the body only in an edge or a vertex, or
    // a repeat of an earlier plane).
    std::vector<int> redundantPlanes;
};

// What went wrong with a solid: the body is empty, flat, unbounded, or a plane is unusable.
struct SolidResult {
    bool ok = false;
    std::string error; // one line, for "polyhedron: …" messages
    SolidSurface value;
};

// Solid → surface. Every face is the polygon of its plane cut by the other planes' half-planes
// (2D Sutherland-Hodgman on the plane, each edge remembering the plane that made it); every
// vertex is then recomputed as the intersection of its three planes, so it is accurate to
// rounding, and vertices closer than `epsilon` (relative to the body's size) are merged: a
// vertex where more than three planes meet appears once, and zero-length edges disappear.
SolidResult solidToSurface(const SolidModel& solid, double epsilon = 1e-9);

// Surface → wireframe: every polygon side, each undirected edge once; vertices unchanged.
WireframeModel surfaceToWireframe(const SurfaceModel& surface);

} // namespace sightline

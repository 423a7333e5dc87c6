// The convex polyhedron of #20's solid model: the bounded set where n·p + d ≤ 0 for every plane
// [n, d] (n points outward). Built once from its planes: the vertices (#20's "vertex list",
// each the meeting point of three planes), the face of each plane as a convex polygon, and the
// bounds. Everything that draws or traces a polyhedron reads these.
#pragma once

#include "core/math/Bounds.h"
#include "core/math/Math.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace sightline {

// Vertex enumeration tries every triple of planes and checks every plane: O(n⁴) in the plane
// count, so the count is capped (128 planes: about 4·10⁷ plane tests, well under a second).
constexpr std::size_t kMaxPolyhedronPlanes = 128;

struct Polyhedron {
    // Unit outward normal (x, y, z) and offset w: the solid is where dot(n, p) + w ≤ 0.
    std::vector<Vec4d> planes;
    std::vector<Vec3d> vertices;
    // faces[k]: the vertices on plane k, counter-clockwise seen from outside (along planes[k]'s
    // normal); empty for a plane that only touches the solid in an edge or a vertex, or not at all.
    std::vector<std::vector<std::uint32_t>> faces;
    Box3d bounds; // the box of the vertices

    // The largest plane value dot(n, p) + w at p: ≤ 0 inside, 0 on the surface.
    double value(const Vec3d& p) const;
};

// The scene object: the solid, built once and shared (scenes are copied; and a variant member
// that is a single pointer keeps GCC's -Wmaybe-uninitialized quiet about the other alternatives).
struct PolyhedronShape {
    std::shared_ptr<const Polyhedron> solid;
};

// Normalises `planes` and builds the solid. Throws std::invalid_argument, with a one-line
// problem that names the plane (by 0-based index) where one is at fault, when there are fewer
// than 4 or more than kMaxPolyhedronPlanes planes, a plane has a non-finite number or a zero
// normal, or the set is empty, unbounded or of zero volume.
PolyhedronShape makePolyhedron(const std::vector<Vec4d>& planes);

} // namespace sightline

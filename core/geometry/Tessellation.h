// Tessellation of the analytic shapes into triangle meshes, for the raster and hidden-surface
// methods (which only see triangles) and for the Embree reference.
//
// Conventions shared by every function here:
//  - positions are float; `TriangleMesh::normals` is filled with unit normals of the analytic
//    surface (for the flat box and plane: the face normal, so vertices are duplicated per face);
//  - triangles are counter-clockwise seen from outside: cross(b − a, c − a) points outward
//    (for a quadric: along ∇Q; for a plane: along its normal);
//  - "chord error" is the largest distance from any point of any triangle to the analytic
//    surface. The bound includes the rounding of the vertices to float.
//  - invalid input (non-finite numbers, maxChordError ≤ 0) and an error bound that cannot be met
//    within the resolution caps, or is below twice the float rounding of the vertices, throw
//    std::invalid_argument; no output ever holds NaN or inf.
//  - far from the origin, a triangle smaller than the float spacing there can come out folded
//    (wound the wrong way) once its vertices are rounded to float.
#pragma once

#include "core/geometry/TessellationLimits.h"
#include "core/geometry/TriangleMesh.h"
#include "core/math/Bounds.h"
#include "core/scene/Scene.h"

namespace sightline {

// A latitude/longitude grid with every vertex on the sphere, just fine enough that the exact
// chord error of every triangle is ≤ maxChordError (object space).
TriangleMesh tessellateSphere(const SphereShape& sphere, double maxChordError);

// The six faces, 24 vertices, 12 triangles (exact). An empty box gives an empty mesh.
TriangleMesh tessellateBox(const BoxShape& box);

// The convex polygon plane ∩ extent, fan-triangulated (exact). Empty when they do not meet in
// a polygon of positive area. `extent` must be finite.
TriangleMesh tessellatePlane(const PlaneShape& plane, const Box3d& extent);

// The faces of the convex polyhedron (#20): each face polygon (exact, from the plane triples of
// makePolyhedron) fanned from its first vertex, counter-clockwise from outside, flat: every face
// has its own vertices with the plane's normal.
TriangleMesh tessellatePolyhedron(const PolyhedronShape& polyhedron);

// The heightfield's grid: nx·nz vertices (x(i), f(x(i), z(j)), z(j)), row by row (vertex
// j·nx + i), and 2(nx − 1)(nz − 1) triangles, cell by cell in the same order, each cell split
// along its diagonal from (i, j) to (i + 1, j + 1) into (i,j)(i,j+1)(i+1,j+1) and
// (i,j)(i+1,j+1)(i+1,j), counter-clockwise seen from +y (the outward side). Vertex normals are
// HeightfieldShape::normal: the samples' finite differences, not averaged faces.
TriangleMesh tessellateHeightfield(const HeightfieldShape& heightfield);

// The surface Q = 0 clipped to quadric.bounds: marching tetrahedra on a rectilinear grid that
// covers the bounds exactly, vertices exactly on the surface, refined until the measured chord
// error is within maxChordError (see core/geometry/QuadricPolygonizer.h for the method, its caps
// and its limits). Outward is along ∇Q. An ellipsoid inside its bounds gives a closed mesh. A
// unit-sized quadric with maxChordError = 1e-3 takes about 0.03–0.3 s (Release).
TriangleMesh tessellateQuadric(const QuadricShape& quadric, double maxChordError);

// The object in world (render) space. Curved shapes are tessellated in object space with the
// bound divided by renderFromObject.maxStretch(), so the world-space chord error stays within
// maxChordError; points and normals are then transformed in double precision (normals with
// Transform::normal, renormalised), and the winding is flipped for mirroring transforms so it
// stays outward. A plane is moved into world space and clipped to `planeExtent` (world space;
// only used for planes). Meshes are copied and transformed: smooth ones keep (transformed)
// normals, or get computeSmoothNormals() when they have none; flat ones lose their normals.
// Polyhedra and heightfields are exact (their own triangles) and transformed like a box.
// maxChordError is only checked for spheres and quadrics.
TriangleMesh tessellate(const SceneObject& object, double maxChordError, const Box3d& planeExtent);

} // namespace sightline

// A storage order of the scene triangles that follows space, for the per-triangle reads of
// the shading pass (#38, docs/performance.md "#10: the per-shown-triangle half of Gouraud
// shading (session 13)").
//
// A tile shows the triangles of a small patch of the screen, met in draw order (the scene's
// triangle order, which decides ties and must stay). Where the scene's order is scattered over
// the mesh, their 92-byte scene triangles and their vertex records are scattered cache misses;
// stored in the order of a curve through space, the triangles of one patch lie in a few short
// runs of memory instead. Only the storage moves: the draw order and every value are unchanged.
#pragma once

#include "hsr/PolygonPipeline.h"

#include <cstdint>
#include <vector>

namespace sightline {

// The 30-bit Morton code of a point quantised to 1024 cells per axis of the box
// [lo, lo + size): bits x0 y0 z0 x1 y1 z1 ... from the lowest (coordinates outside clamp).
std::uint32_t mortonCode(const Vec3f& p, const Vec3f& lo, const Vec3f& size);

// The scene triangles' storage order: element `slot` is the scene triangle stored there. The
// triangles of each object (objectId) together, objects in order of their first triangle,
// within an object by the Morton code of the centroid in the object's bounding box, ties in
// scene order. A permutation of 0 .. triangles.size() − 1.
std::vector<std::uint32_t> spatialOrder(const std::vector<SceneTriangle>& triangles);

} // namespace sightline

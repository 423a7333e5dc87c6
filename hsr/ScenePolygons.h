// The one set of polygons every hidden-surface method draws and `sightline export-mesh`
// writes (INTERFACES.md, "One set of polygons"): each scene object tessellated into a
// world-space triangle mesh, counter-clockwise seen from outside, tagged with its 1-based
// objectId and its material.
//
// The policy lives here and nowhere else, so every method, the export and the tests agree:
//  - chord error: 1e-3 × the diagonal of the object's world bounds (spheres and quadrics; the
//    other shapes are exact), or the absolute world-space `chordError` when it is > 0;
//  - an infinite plane is clipped to the cube of half-size 1e3·max(1, |E|) centred on E's
//    centre, where E is the box around every bounded object and the eye and |E| its diagonal.
//    So the floor reaches a thousand scene sizes beyond the eye in every direction.
#pragma once

#include "core/geometry/TriangleMesh.h"
#include "core/math/Bounds.h"
#include "core/scene/Scene.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct TessellationPolicy {
    double chordError = 0; // > 0: absolute world-space bound for every curved object
};

struct ObjectPolygons {
    std::uint32_t objectId = 0; // 1-based index in Scene::objects
    int material = 0;           // index in Scene::materials
    TriangleMesh mesh;          // world space; normals per vertex, or empty for flat faces
};

// The world-space box a plane is clipped to (see above).
Box3d planeExtent(const Scene& scene);

// Every object of the scene, in scene order (objects whose tessellation is empty, e.g. a
// plane missing the extent, are kept with an empty mesh so objectId = index + 1 throughout).
// Throws std::invalid_argument when a curved object cannot meet the chord error.
std::vector<ObjectPolygons> scenePolygons(const Scene& scene, const TessellationPolicy& policy);

} // namespace sightline

// The one set of polygons every hidden-surface method draws and `sightline export-mesh`
// writes (docs/hsr.md, "One set of polygons"): core's tessellateScene
// (core/geometry/SceneTessellation.h, the one place the chord-error and plane-extent policy is
// defined, shared with the Embree path), each object tagged with its material.
#pragma once

#include "core/geometry/SceneTessellation.h"
#include "core/geometry/TriangleMesh.h"
#include "core/scene/Scene.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct ObjectPolygons {
    std::uint32_t objectId = 0; // 1-based index in Scene::objects
    int material = 0;           // index in Scene::materials
    TriangleMesh mesh;          // world space; normals per vertex, or empty for flat faces
};

// Every object of the scene, in scene order (objects whose tessellation is empty, e.g. a
// plane missing the extent, are kept with an empty mesh so objectId = index + 1 throughout).
// Throws std::invalid_argument when a curved object cannot meet the chord error.
std::vector<ObjectPolygons> scenePolygons(const Scene& scene, const TessellationPolicy& policy);

} // namespace sightline

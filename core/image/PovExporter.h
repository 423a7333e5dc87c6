// The POV-Ray 3.7 version of a scene (`sightline export-pov`), for speed comparisons against
// POV-Ray at the same image size, trace depth and thread count, without antialiasing. The
// mapping of coordinates, camera, materials and shapes is documented in PovExporter.cpp.
#pragma once

#include "core/scene/Scene.h"

#include <string>

namespace sightline {

// POV-Ray 3.7 scene description language for `scene` at its own image size (scene.width ×
// scene.height fixes the camera's aspect ratio: render it with +W<width> +H<height>), with
// `maxDepth` reflection/refraction bounces after the primary hit (max_trace_level maxDepth + 1).
// Pure: reads nothing from disk, the meshes come from the scene's loaded TriangleMesh data.
std::string exportPov(const Scene& scene, int maxDepth);

} // namespace sightline

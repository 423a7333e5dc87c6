// File output of a method's vectors (core/render/VectorFrame.h): `--lines OUT.json`, the
// segments in world space, and `--svg OUT.svg`, the segments projected onto the film and the
// exact visible polygons, both resolution-independent. Written through an AtomicFile: the
// destination is replaced by the complete file or left untouched.
#pragma once

#include "core/math/Camera.h"
#include "core/render/VectorFrame.h"
#include "core/scene/Scene.h"

#include <filesystem>
#include <string>

namespace sightline {

// {"segments": [{"object": ID, "kind": "edge"|"penetration"|"horizon", "visible": true|false,
//   "a": [x, y, z], "b": [x, y, z]}, ...]} (docs/cli.md). Throws std::runtime_error naming
// `path` on any failure.
void writeLinesJson(const std::filesystem::path& path, const VectorFrame& vectors);

// The SVG document: a viewBox of the film (width x height, y down), the background, then the
// polygons filled in their colours (even-odd, holes cut out) and the visible segments as
// strokes in their object's material colour (hidden segments are left out). Colours are sRGB.
std::string svgDocument(const VectorFrame& vectors, const Camera& camera, const Scene& scene);
void writeSvg(const std::filesystem::path& path, const VectorFrame& vectors, const Camera& camera,
              const Scene& scene);

// The colour a line of object `objectId` (1-based) is drawn in: its material's colour; white
// for an id outside the scene.
Vec3d materialColour(const Scene& scene, std::uint32_t objectId);

// The part of segment a-b in front of the camera (depth >= nearDepth), or false when none is.
bool clipToFront(const Camera& camera, Vec3d& a, Vec3d& b, double nearDepth);

} // namespace sightline

// Wavefront OBJ → TriangleMesh through Debian's tinyobjloader, with the checks it leaves out
// (index ranges, finite coordinates, at least one triangle, the caps below).
#pragma once

#include "core/geometry/TriangleMesh.h"

#include <filesystem>

namespace sightline {

// Caps on what an OBJ file may hold (docs/cli.md, "Limits"): a face is triangulated by ear
// clipping, quadratic in its vertex count, so one face of 10^5 vertices would take a minute;
// indices are 32-bit; coordinates have the scene file's magnitude bound.
constexpr std::size_t kMaxObjPolygonVertices = 1024;
constexpr long long kMaxObjIndex = 2147483647;
constexpr double kMaxObjCoordinate = 1e30;

// Throws InputError "FILE: PLACE: problem" (the place is a line or a face number).
TriangleMesh loadObj(const std::filesystem::path& path);

} // namespace sightline

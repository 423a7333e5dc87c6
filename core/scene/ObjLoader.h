// Wavefront OBJ → TriangleMesh through Debian's tinyobjloader, with the checks it leaves out
// (index ranges, finite coordinates, at least one triangle).
#pragma once

#include "core/geometry/TriangleMesh.h"

#include <filesystem>

namespace sightline {

// Throws InputError "FILE: PLACE: problem" (the place is a line or a face number).
TriangleMesh loadObj(const std::filesystem::path& path);

} // namespace sightline

// Loading the scene a command names, or the built-in default scene when it names none.
#pragma once

#include "core/scene/Scene.h"

#include <string>

namespace sightline {

// Empty `path`: the built-in scenes/whitted.json.
Scene loadSceneArgument(const std::string& path);

} // namespace sightline

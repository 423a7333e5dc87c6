// Where an object stands in its scene file, for one-line error messages: "FILE: /objects/N"
// (the object's JSON pointer; "scene" when the scene was built in memory).
#pragma once

#include "core/scene/Scene.h"

#include <string>

namespace sightline {

inline std::string objectPlace(const Scene& scene, std::size_t index) {
    const std::string file = scene.source.empty() ? std::string("scene") : scene.source.string();
    const std::string& pointer = scene.objects[index].pointer;
    return file + ": " + (pointer.empty() ? "/objects/" + std::to_string(index) : pointer);
}

} // namespace sightline

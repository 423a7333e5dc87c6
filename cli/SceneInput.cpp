#include "cli/SceneInput.h"

#include "DefaultScene.h"
#include "core/scene/SceneLoader.h"

namespace sightline {

Scene loadSceneArgument(const std::string& path) {
    if (path.empty()) {
        return loadSceneFromText(kDefaultSceneText, "scenes/whitted.json");
    }
    return loadScene(path);
}

} // namespace sightline

// The views the pipeline and bin tests run their frames through: a scene seen from its own
// camera moved part of the way towards its look-at point (1: the scene's camera), so a test
// covers far, close and inside views of the same triangles.
#pragma once

#include "core/math/Camera.h"
#include "core/scene/Scene.h"

#include <string>

namespace sightline {

struct PipelineView {
    Scene scene;
    double closeness; // the eye's distance from look_at, as a fraction of the scene's
    std::string name;

    CameraDesc camera() const {
        CameraDesc desc = scene.camera;
        desc.eye = desc.lookAt + closeness * (desc.eye - desc.lookAt);
        return desc;
    }
};

} // namespace sightline

// The views the pipeline and bin tests run their frames through: a scene seen from its own
// camera moved part of the way towards its look-at point (1: the scene's camera), so a test
// covers far, close and inside views of the same triangles.
#pragma once

#include "bench/Sweep.h"
#include "core/math/Camera.h"
#include "core/scene/Scene.h"

#include <algorithm>
#include <memory>
#include <string>
#include <variant>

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

// The random soup of the bench (gen:triangles:N, each triangle with vertices 3t, 3t + 1,
// 3t + 2 of its own), or with `reversed` the same soup with its triangles listed back to front,
// so the vertices are no longer in triangle order (the pipeline then reads them through the
// index).
inline Scene soupScene(long long n, bool reversed, int width, int height) {
    Scene scene = generateNamedScene({SweepGenerator::Triangles, n}, width, height);
    if (reversed) {
        const auto& shape = std::get<MeshShape>(scene.objects.at(0).shape);
        auto mesh = std::make_shared<TriangleMesh>(*shape.mesh);
        std::reverse(mesh->triangles.begin(), mesh->triangles.end());
        scene.objects[0].shape = MeshShape{mesh, shape.file, shape.smooth};
    }
    return scene;
}

} // namespace sightline

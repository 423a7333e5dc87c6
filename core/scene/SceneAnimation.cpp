#include "core/scene/SceneAnimation.h"

#include <algorithm>

namespace sightline {

Vec3d objectPivot(const SceneObject& object) {
    if (const auto* plane = std::get_if<PlaneShape>(&object.shape)) {
        return plane->normal * plane->offset;
    }
    return object.objectBounds().center();
}

bool hasObjectMotion(const Scene& scene) {
    return std::any_of(scene.objects.begin(), scene.objects.end(),
                       [](const SceneObject& o) { return !o.motion.empty(); });
}

void applyAnimation(const Scene& base, double seconds, Scene& out) {
    out = base;
    if (base.animation) {
        out.camera = base.animation->camera.at(base.camera, seconds);
    }
    for (SceneObject& o : out.objects) {
        if (o.motion.empty()) {
            continue;
        }
        const Vec3d pivotObject = objectPivot(o);
        Transform t = o.renderFromObject;
        for (const MotionOp& op : o.motion) {
            t = t.then(op.at(seconds, t.point(pivotObject)));
        }
        o.renderFromObject = t;
    }
}

Scene sceneAtTime(const Scene& base, double seconds) {
    Scene out;
    applyAnimation(base, seconds, out);
    return out;
}

} // namespace sightline

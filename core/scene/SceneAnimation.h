// A scene at a moment of its animation: the objects' motion (core/scene/Animation.h) applied
// to a whole Scene. Kept apart from Animation.h, which the scene model itself includes.
#pragma once

#include "core/scene/Scene.h"

namespace sightline {

// An object's pivot in object space: the centre of its object-space bounds, or for a plane the
// point of the plane nearest the origin.
Vec3d objectPivot(const SceneObject& object);

// Whether any object of the scene moves (then every frame must rebuild the renderers' per-scene
// structures); false when only the camera moves or nothing does.
bool hasObjectMotion(const Scene& scene);

// The scene at time `seconds`: every object's motion composed after its static transform and
// the camera on its path. `out` is overwritten (its storage reused); `base` is unchanged.
void applyAnimation(const Scene& base, double seconds, Scene& out);
Scene sceneAtTime(const Scene& base, double seconds);

} // namespace sightline

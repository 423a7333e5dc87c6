#include "core/geometry/SceneTessellation.h"

#include "core/geometry/Tessellation.h"

#include <algorithm>

namespace sightline {

Box3d planeClipExtent(const Scene& scene) {
    // Embree and the rasterisers have no infinite primitives: a plane becomes a polygon far
    // larger than everything else, centred on the scene.
    Box3d extent = scene.boundedExtent();
    extent.expand(scene.camera.eye);
    const double reach = 1e3 * std::max(1.0, glm::length(extent.extent()));
    return {extent.center() - Vec3d(reach), extent.center() + Vec3d(reach)};
}

namespace {

// The shapes whose tessellation approximates the surface; every other kind is exact.
bool curved(const SceneObject& object) {
    return object.kind() == ShapeKind::Sphere || object.kind() == ShapeKind::Quadric;
}

} // namespace

double objectChordError(const SceneObject& object, const TessellationPolicy& policy) {
    if (!curved(object)) {
        return 0.0;
    }
    if (policy.absoluteChordError) {
        return *policy.absoluteChordError;
    }
    return kDefaultRelativeChordError * glm::length(object.worldBounds().extent());
}

TessellatedObject tessellateObject(const Scene& scene, std::size_t index,
                                   const TessellationPolicy& policy, const Box3d& planeExtent) {
    const SceneObject& object = scene.objects[index];
    TessellatedObject out;
    out.objectId = std::uint32_t(index + 1);
    out.chordError = objectChordError(object, policy);
    // tessellate() only reads the bound for curved shapes (and rejects a bad one there).
    out.mesh = tessellate(object, curved(object) ? out.chordError : 1.0, planeExtent);
    return out;
}

std::vector<TessellatedObject> tessellateScene(const Scene& scene,
                                               const TessellationPolicy& policy) {
    const Box3d planeExtent = planeClipExtent(scene);
    std::vector<TessellatedObject> out;
    out.reserve(scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        out.push_back(tessellateObject(scene, i, policy, planeExtent));
    }
    return out;
}

} // namespace sightline

// Stand-in for the shared scene tessellation: the policy of ScenePolygons.h in one function,
// built on tessellate(object, chord, planeExtent).
#include "hsr/ScenePolygons.h"

#include "core/geometry/Tessellation.h"

#include <algorithm>

namespace sightline {

Box3d planeExtent(const Scene& scene) {
    Box3d around = scene.boundedExtent();
    around.expand(scene.camera.eye);
    const double half = 1e3 * std::max(1.0, glm::length(around.extent()));
    const Vec3d c = around.center();
    Box3d box;
    box.min = c - Vec3d(half);
    box.max = c + Vec3d(half);
    return box;
}

std::vector<ObjectPolygons> scenePolygons(const Scene& scene, const TessellationPolicy& policy) {
    const Box3d extent = planeExtent(scene);
    std::vector<ObjectPolygons> out;
    out.reserve(scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& object = scene.objects[i];
        double chord = policy.chordError;
        if (chord <= 0) {
            // Flat shapes ignore the bound; any positive value does for them.
            const double diagonal =
                object.bounded() ? glm::length(object.worldBounds().extent()) : 1.0;
            chord = 1e-3 * (diagonal > 0 ? diagonal : 1.0);
        }
        ObjectPolygons p;
        p.objectId = std::uint32_t(i + 1);
        p.material = object.material;
        p.mesh = tessellate(object, chord, extent);
        out.push_back(std::move(p));
    }
    return out;
}

} // namespace sightline

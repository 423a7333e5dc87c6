// The scene's polygons with their materials: see ScenePolygons.h.
#include "hsr/ScenePolygons.h"

namespace sightline {

std::vector<ObjectPolygons> scenePolygons(const Scene& scene, const TessellationPolicy& policy) {
    std::vector<TessellatedObject> tessellated = tessellateScene(scene, policy);
    std::vector<ObjectPolygons> out;
    out.reserve(tessellated.size());
    for (std::size_t i = 0; i < tessellated.size(); ++i) {
        ObjectPolygons p;
        p.objectId = tessellated[i].objectId;
        p.material = scene.objects[i].material;
        p.mesh = std::move(tessellated[i].mesh);
        out.push_back(std::move(p));
    }
    return out;
}

} // namespace sightline

// `sightline info SCENE`: what a scene holds — image, camera, lights, materials, objects with
// their world bounds — or, for a bad scene, the one-line error (exit 2).
#include "cli/Commands.h"
#include "cli/SceneInput.h"

#include <algorithm>
#include <cstdio>
#include <memory>

namespace sightline {

namespace {

std::string vec(const Vec3d& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "[%g, %g, %g]", v.x, v.y, v.z);
    return buf;
}

std::string boundsText(const SceneObject& o) {
    if (!o.bounded()) {
        return "unbounded";
    }
    const Box3d b = o.worldBounds();
    const BoundingSphere s = o.worldSphere();
    char buf[64];
    std::snprintf(buf, sizeof buf, ", sphere r=%g", s.radius);
    return "box " + vec(b.min) + " .. " + vec(b.max) + buf;
}

std::string shapeDetail(const SceneObject& o) {
    if (const auto* m = std::get_if<MeshShape>(&o.shape)) {
        return m->file.string() + ", " + std::to_string(m->mesh->triangleCount()) + " triangles, " +
               (m->smooth ? "smooth" : "flat");
    }
    if (const auto* shape = std::get_if<PolyhedronShape>(&o.shape)) {
        const Polyhedron* p = shape->solid.get();
        const auto faces = std::count_if(p->faces.begin(), p->faces.end(),
                                         [](const auto& f) { return f.size() >= 3; });
        return std::to_string(p->planes.size()) + " planes, " + std::to_string(faces) + " faces, " +
               std::to_string(p->vertices.size()) + " vertices";
    }
    if (const auto* shape = std::get_if<HeightfieldShape>(&o.shape)) {
        const Heightfield* h = shape->field.get();
        char buf[160];
        std::snprintf(buf, sizeof buf, "x [%g, %g], z [%g, %g], %dx%d samples, %zu triangles",
                      h->xRange[0], h->xRange[1], h->zRange[0], h->zRange[1], h->nx, h->nz,
                      2 * std::size_t(h->nx - 1) * std::size_t(h->nz - 1));
        return "y = " + h->function + ", " + buf;
    }
    return "";
}

int runInfo(const std::string& path) {
    const Scene scene = loadSceneArgument(path);
    std::printf("scene      %s\n", path.empty() ? "scenes/whitted.json (built in)" : path.c_str());
    std::printf("format     sightline-scene/1\n");
    std::printf("image      %dx%d\n", scene.width, scene.height);
    std::printf("camera     eye %s, look_at %s, up %s, fov_y %g\n", vec(scene.camera.eye).c_str(),
                vec(scene.camera.lookAt).c_str(), vec(scene.camera.up).c_str(), scene.camera.fovY);
    std::printf("background %s, ambient %s, max_depth %d\n", vec(scene.background).c_str(),
                vec(scene.ambient).c_str(), scene.maxDepth);
    std::printf("lights     %zu\n", scene.lights.size());
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        std::printf("  %zu: point at %s, color %s\n", i, vec(scene.lights[i].position).c_str(),
                    vec(scene.lights[i].color).c_str());
    }
    std::printf("materials  %zu\n", scene.materials.size() - 1);
    for (std::size_t i = 1; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        std::printf("  %s: %s ka %g kd %g ks %g shininess %g reflect %g transmit %g ior %g\n",
                    m.name.c_str(), m.pattern ? "checker" : vec(m.color).c_str(), m.ka, m.kd, m.ks,
                    m.shininess, m.reflect, m.transmit, m.ior);
    }
    std::printf("objects    %zu\n", scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& o = scene.objects[i];
        const std::string detail = shapeDetail(o);
        std::printf("  %zu: %s%s%s, material %s, %s%s%s\n", i + 1, shapeKindName(o.kind()),
                    o.name.empty() ? "" : " \"", o.name.empty() ? "" : (o.name + "\"").c_str(),
                    o.material == 0 ? "(default)"
                                    : scene.materials[std::size_t(o.material)].name.c_str(),
                    boundsText(o).c_str(), detail.empty() ? "" : ", ", detail.c_str());
    }
    const Box3d extent = scene.boundedExtent();
    if (!extent.empty()) {
        std::printf("extent     %s .. %s (bounded objects)\n", vec(extent.min).c_str(),
                    vec(extent.max).c_str());
    }
    return 0;
}

} // namespace

void addInfoCommand(CLI::App& app, std::function<int()>& run) {
    auto path = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("info", "describe a scene, or report what is wrong with it");
    cmd->add_option("scene", *path, "scene file (default: the built-in scenes/whitted.json)");
    cmd->callback([path, &run] { run = [path] { return runInfo(*path); }; });
}

} // namespace sightline

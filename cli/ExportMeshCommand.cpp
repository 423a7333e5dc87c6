// `sightline export-mesh SCENE -o OUT.obj [--chord-error E]`: exactly the polygons the
// hidden-surface methods draw (hsr/ScenePolygons.h over core's tessellateScene, same default), as a
// Wavefront OBJ: world space, faces counter-clockwise seen from outside, `o object<ID>` before
// each object's faces, its `v` lines then its `f` lines (1-based indices, counted over the
// whole file). Written whole or not at all.
#include "cli/Commands.h"
#include "cli/Methods.h"
#include "cli/SceneInput.h"
#include "core/image/AtomicFile.h"
#include "core/scene/SceneError.h"
#include "hsr/ScenePolygons.h"

#include <cstdio>
#include <memory>
#include <ostream>

namespace sightline {

namespace {

struct ExportMeshOptions {
    std::string scene;
    std::string output;
    std::string chordError;
};

int runExportMesh(const ExportMeshOptions& o) {
    MethodOptions flags;
    parsePolygonFlags("", o.chordError, flags);
    checkOutputPath("-o", o.output);
    const Scene scene = loadSceneArgument(o.scene);

    TessellationPolicy policy;
    if (flags.chordError > 0) {
        policy.absoluteChordError = flags.chordError;
    }
    const std::vector<ObjectPolygons> objects = scenePolygons(scene, policy);

    std::size_t vertices = 0, faces = 0;
    writeFileAtomically(o.output, [&](std::ostream& out) {
        out << "# sightline export-mesh: the polygons of the hidden-surface methods, world space\n";
        char line[160];
        for (const ObjectPolygons& object : objects) {
            out << "o object" << object.objectId << '\n';
            const std::size_t base = vertices + 1;
            for (const Vec3f& p : object.mesh.positions) {
                // %.9g: a float read back from it is the same float.
                std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", double(p.x), double(p.y),
                              double(p.z));
                out << line;
            }
            for (const auto& t : object.mesh.triangles) {
                out << "f " << base + t[0] << ' ' << base + t[1] << ' ' << base + t[2] << '\n';
            }
            vertices += object.mesh.positions.size();
            faces += object.mesh.triangleCount();
        }
    });
    std::printf("%s: %zu objects, %zu vertices, %zu triangles -> %s\n",
                o.scene.empty() ? "scenes/whitted.json (built in)" : o.scene.c_str(),
                objects.size(), vertices, faces, o.output.c_str());
    return 0;
}

} // namespace

void addExportMeshCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<ExportMeshOptions>();
    CLI::App* cmd = app.add_subcommand(
        "export-mesh", "write the polygons the hidden-surface methods draw, as OBJ (world space)");
    cmd->add_option("scene", o->scene, "scene file (default: the built-in scenes/whitted.json)");
    cmd->add_option("-o,--output", o->output, "OBJ file to write")->required();
    cmd->add_option("--chord-error", o->chordError,
                    "absolute world-space tessellation error (default 1e-3 x each object's "
                    "bounds diagonal, as the methods)");
    cmd->callback([o, &run] { run = [o] { return runExportMesh(*o); }; });
}

} // namespace sightline

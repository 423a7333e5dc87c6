// `sightline export-pov SCENE -o OUT.pov`: the POV-Ray 3.7 version of a scene, for speed
// comparisons (bench/pov_compare.sh). The file is written whole or not at all.
#include "cli/Commands.h"
#include "cli/SceneInput.h"
#include "core/image/AtomicFile.h"
#include "core/image/PovExporter.h"
#include "core/scene/SceneError.h"

#include <cstdio>
#include <memory>
#include <ostream>

namespace sightline {

namespace {

struct ExportPovOptions {
    std::string scene;
    std::string output;
    int width = 0;
    int height = 0;
    int maxDepth = -1;
};

int runExportPov(const ExportPovOptions& o) {
    // A bad -o is bad input, found before any work is done.
    checkOutputPath("-o", o.output);
    Scene scene = loadSceneArgument(o.scene);
    if (o.width > 0) {
        scene.width = o.width;
    }
    if (o.height > 0) {
        scene.height = o.height;
    }
    const int maxDepth = o.maxDepth >= 0 ? o.maxDepth : scene.maxDepth;

    const std::string text = exportPov(scene, maxDepth);
    writeFileAtomically(
        o.output, [&](std::ostream& out) { out.write(text.data(), std::streamsize(text.size())); });
    std::printf("%s: %dx%d, max depth %d -> %s\n",
                o.scene.empty() ? "scenes/whitted.json (built in)" : o.scene.c_str(), scene.width,
                scene.height, maxDepth, o.output.c_str());
    return 0;
}

} // namespace

void addExportPovCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<ExportPovOptions>();
    CLI::App* cmd =
        app.add_subcommand("export-pov", "write the POV-Ray 3.7 version of a scene (.pov)");
    cmd->add_option("scene", o->scene, "scene file (default: the built-in scenes/whitted.json)");
    cmd->add_option("-o,--output", o->output, "POV-Ray file to write")->required();
    cmd->add_option("--width", o->width,
                    "image width the camera is set up for, overrides the scene")
        ->check(CLI::Range(1, 16384));
    cmd->add_option("--height", o->height,
                    "image height the camera is set up for, overrides the scene")
        ->check(CLI::Range(1, 16384));
    cmd->add_option("--max-depth", o->maxDepth,
                    "reflection/refraction bounces, overrides the scene")
        ->check(CLI::Range(0, 64));
    cmd->callback([o, &run] { run = [o] { return runExportPov(*o); }; });
}

} // namespace sightline

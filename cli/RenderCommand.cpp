// `sightline render`: one frame of a scene with any method, to EXR (and optionally PNG).
#include "cli/Commands.h"
#include "cli/Methods.h"
#include "cli/SceneInput.h"
#include "core/ExrWriter.h"
#include "core/PngWriter.h"
#include "core/SceneError.h"
#include "core/SceneLoader.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace sightline {

namespace {

struct RenderOptions {
    std::string scene;
    std::string output;
    std::string method = "raytrace";
    std::string rtPath = "fast";
    int width = 0;
    int height = 0;
    int threads = 0;
    int tile = 16;
    int maxDepth = -1;
    std::string aovs = "all";
    bool floatColor = false;
    std::string png;
    bool stats = false;
};

// The directory an output goes into must exist before any work is done, so a bad -o costs
// nothing and leaves nothing behind.
void checkWritable(const std::string& flag, const std::filesystem::path& path) {
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) {
        throw InputError(flag + " " + path.string() + ": directory '" + dir.string() +
                         "' does not exist");
    }
    if (std::filesystem::is_directory(path, ec)) {
        throw InputError(flag + " " + path.string() + ": is a directory");
    }
}

int runRender(const RenderOptions& o) {
    const MethodInfo* method = findMethod(o.method);
    if (o.method == "list") {
        printMethodList();
        return 0;
    }
    if (!method) {
        throw InputError("--method: unknown method '" + o.method + "' (see --method list)");
    }
    const ExrOptions exrOptions{o.floatColor, [&] {
                                    try {
                                        return AovSelection::parse(o.aovs);
                                    } catch (const std::invalid_argument& e) {
                                        throw InputError(std::string("--aov: ") + e.what());
                                    }
                                }()};

    Scene scene = loadSceneArgument(o.scene);
    if (o.width > 0) {
        scene.width = o.width;
    }
    if (o.height > 0) {
        scene.height = o.height;
    }
    if ((long long)scene.width * scene.height > kMaxImagePixels) {
        throw InputError("--width/--height: " + std::to_string(scene.width) + "x" +
                         std::to_string(scene.height) + " has more than " +
                         std::to_string(kMaxImagePixels) + " pixels");
    }
    if (o.maxDepth >= 0) {
        scene.maxDepth = o.maxDepth;
    }

    const std::string stem =
        o.scene.empty() ? "whitted" : std::filesystem::path(o.scene).stem().string();
    const std::string exrPath = !o.output.empty() ? o.output : (o.png.empty() ? stem + ".exr" : "");
    if (!exrPath.empty()) {
        checkWritable("-o", exrPath);
    }
    if (!o.png.empty()) {
        checkWritable("--png", o.png);
    }

    RenderSettings settings;
    settings.threads = o.threads;
    settings.tileSize = o.tile;
    settings.maxDepth = scene.maxDepth;
    settings.rtPath = o.rtPath;
    std::unique_ptr<Renderer> renderer = method->create();
    renderer->setScene(scene, settings);

    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer image(scene.width, scene.height);
    FrameStats stats;
    renderer->renderFrame(camera, image, stats);

    if (!exrPath.empty()) {
        writeExr(exrPath, image, exrOptions);
    }
    if (!o.png.empty()) {
        writePng(o.png, image);
    }

    std::printf("%s: %dx%d, method %s, frame %.2f ms",
                o.scene.empty() ? "scenes/whitted.json (built in)" : o.scene.c_str(), scene.width,
                scene.height, method->name, stats.wallMs);
    if (!exrPath.empty()) {
        std::printf(" -> %s", exrPath.c_str());
    }
    if (!o.png.empty()) {
        std::printf("%s%s", exrPath.empty() ? " -> " : ", ", o.png.c_str());
    }
    std::printf("\n");
    if (o.stats) {
        const double seconds = stats.wallMs * 1e-3;
        std::printf("frame 0: %.3f ms; rays: primary %llu, shadow %llu, reflection %llu, "
                    "refraction %llu; %.2f Mrays/s\n",
                    stats.wallMs, (unsigned long long)stats.primaryRays,
                    (unsigned long long)stats.shadowRays, (unsigned long long)stats.reflectionRays,
                    (unsigned long long)stats.refractionRays,
                    seconds > 0 ? double(stats.totalRays()) / seconds * 1e-6 : 0.0);
    }
    return 0;
}

} // namespace

void printMethodList() {
    for (const MethodInfo& m : methods()) {
        std::printf("%-18s %s\n", m.name, m.description);
    }
}

void addRenderCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "render one frame of a scene to EXR / PNG");
    cmd->add_option("scene", o->scene, "scene file (default: the built-in scenes/whitted.json)");
    cmd->add_option("-o,--output", o->output, "EXR file to write (default: SCENE-STEM.exr)");
    cmd->add_option("--method", o->method, "visible-surface method, or 'list'");
    cmd->add_option("--rt-path", o->rtPath,
                    "ray tracer's intersection path: fast (BVH), seed (#36) or embree")
        ->check(CLI::IsMember({"fast", "seed", "embree"}));
    cmd->add_option("--width", o->width, "image width, overrides the scene")
        ->check(CLI::Range(1, 16384));
    cmd->add_option("--height", o->height, "image height, overrides the scene")
        ->check(CLI::Range(1, 16384));
    cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")
        ->check(CLI::Range(0, 1024));
    cmd->add_option("--tile", o->tile, "tile edge in pixels")->check(CLI::Range(1, 4096));
    cmd->add_option("--max-depth", o->maxDepth,
                    "reflection/refraction bounces, overrides the scene")
        ->check(CLI::Range(0, 64));
    cmd->add_option("--aov", o->aovs, "channels to write: rgba,rgb,z,n,id or all");
    cmd->add_flag("--float", o->floatColor, "write R, G, B, A as 32-bit float instead of half");
    cmd->add_option("--png", o->png, "also write an sRGB PNG preview");
    cmd->add_flag("--stats", o->stats, "print frame time, rays by type and Mrays/s");
    cmd->callback([o, &run] { run = [o] { return runRender(*o); }; });
}

} // namespace sightline

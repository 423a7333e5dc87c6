// sightline-llvmpipe: times Mesa's llvmpipe on one scene (bench/LlvmpipePeer.h) and prints one
// JSON object. llvmpipe fixes its thread count per process, so comparing thread counts means one
// run of this tool per count.
//
//   sightline-llvmpipe SCENE.json|soup:N [--size WxH] [--threads T] [--frames F] [--warmup W]
//                      [--upload arrays|vbo|list]
//
// soup:N is the complexity sweep's random triangle soup of N triangles (bench/Sweep.h,
// generateSweepScene(SweepGenerator::Triangles, N, ...)), seen from (0, 0, −4.5).
#include "bench/LlvmpipePeer.h"
#include "bench/Sweep.h"
#include "core/scene/SceneError.h"
#include "core/scene/SceneLoader.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

using namespace sightline;

[[noreturn]] void usage(const std::string& problem) {
    std::fprintf(stderr, "sightline-llvmpipe: %s\n", problem.c_str());
    std::exit(2);
}

int positive(const std::string& flag, const char* text) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < 1 || v > 1000000000) {
        usage(flag + ": '" + text + "' is not a positive integer");
    }
    return int(v);
}

// A JSON string literal for the few strings printed here (renderer name, scene path).
std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
        }
        out += (static_cast<unsigned char>(c) < 0x20) ? ' ' : c;
    }
    return out + "\"";
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        usage("usage: sightline-llvmpipe SCENE.json|soup:N [--size WxH] [--threads T] "
              "[--frames F] [--warmup W] [--upload arrays|vbo|list]");
    }
    const std::string source = argv[1];
    int width = 0, height = 0, threads = 1, frames = 10;
    LlvmpipeOptions options;
    for (int i = 2; i < argc; ++i) {
        const std::string flag = argv[i];
        if (i + 1 >= argc) {
            usage(flag + ": missing value");
        }
        const char* value = argv[++i];
        if (flag == "--size") {
            int used = 0;
            if (std::sscanf(value, "%dx%d%n", &width, &height, &used) != 2 || value[used] != '\0' ||
                width < 1 || height < 1) {
                usage(std::string("--size: '") + value + "' is not WxH");
            }
        } else if (flag == "--threads") {
            threads = positive(flag, value);
        } else if (flag == "--frames") {
            frames = positive(flag, value);
        } else if (flag == "--warmup") {
            options.warmupFrames = std::string(value) == "0" ? 0 : positive(flag, value);
        } else if (flag == "--upload") {
            const std::string v = value;
            if (v == "arrays") {
                options.upload = LlvmpipeUpload::ClientArrays;
            } else if (v == "vbo") {
                options.upload = LlvmpipeUpload::VertexBuffer;
            } else if (v == "list") {
                options.upload = LlvmpipeUpload::DisplayList;
            } else {
                usage("--upload: '" + v + "' is not arrays, vbo or list");
            }
        } else {
            usage("unknown flag '" + flag + "'");
        }
    }

    Scene scene;
    try {
        if (source.rfind("soup:", 0) == 0) {
            const int n = positive("soup:N", source.c_str() + 5);
            scene = generateSweepScene(SweepGenerator::Triangles, n, width > 0 ? width : 1280,
                                       height > 0 ? height : 720);
        } else {
            scene = loadScene(source);
        }
    } catch (const InputError& e) {
        usage(e.what());
    }
    if (width == 0) {
        width = scene.width;
        height = scene.height;
    }

    try {
        const LlvmpipeResult r = runLlvmpipe(scene, width, height, threads, frames, options);
        std::printf("{\"scene\": %s, \"width\": %d, \"height\": %d, \"threads\": %d, "
                    "\"upload\": \"%s\", \"renderer\": %s, \"version\": %s, "
                    "\"worker_threads\": %d, \"triangles\": %zu, \"lights\": %d, "
                    "\"near\": %.9g, \"far\": %.9g, \"upload_ms\": %.3f, \"median_ms\": %.3f, "
                    "\"median_cpu_ms\": %.3f, \"frame_ms\": [",
                    quoted(source).c_str(), width, height, threads,
                    llvmpipeUploadName(options.upload), quoted(r.renderer).c_str(),
                    quoted(r.version).c_str(), r.workerThreads, r.triangles, r.lights, r.nearPlane,
                    r.farPlane, r.uploadMs, r.medianMs, r.medianCpuMs);
        for (std::size_t i = 0; i < r.frameMs.size(); ++i) {
            std::printf("%s%.3f", i ? ", " : "", r.frameMs[i]);
        }
        std::printf("]}\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sightline-llvmpipe: %s\n", e.what());
        return 1;
    }
    return 0;
}

// libFuzzer target: sightline::loadObj (core/scene/ObjLoader.h) on arbitrary bytes written to a
// file, since the loader reads a path. Rejecting the input with sightline::InputError is the
// expected outcome for most inputs; any other exception, a crash or a sanitizer report is a
// finding, and so is an accepted mesh that breaks the loader's contract (an index out of range,
// normals not parallel to the positions, a coordinate that is not finite or passes
// kMaxObjCoordinate, no triangle at all).
//
// With SIGHTLINE_FUZZ_CHECK_MESSAGES=1 in the environment the target also checks the messages
// (docs/cli.md): one line, starting with the OBJ file's path. Seeds: tests/fuzz/obj-corpus/.
#include "core/scene/ObjLoader.h"
#include "core/scene/SceneError.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

fs::path g_dir;
fs::path g_objPath;
bool g_checkMessages = false;

void removeDir() {
    std::error_code ec;
    fs::remove_all(g_dir, ec);
}

[[noreturn]] void finding(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz_obj_loader: %s: %s\n", what, detail.c_str());
    std::fflush(stderr);
    std::abort();
}

void checkMesh(const sightline::TriangleMesh& mesh) {
    if (mesh.triangles.empty()) {
        finding("accepted mesh", "no triangle");
    }
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
        finding("accepted mesh", "normals not parallel to the positions");
    }
    for (const auto& t : mesh.triangles) {
        for (std::size_t k = 0; k < 3; ++k) {
            if (std::size_t(t[k]) >= mesh.positions.size()) {
                finding("accepted mesh", "index out of range");
            }
        }
    }
    for (const auto& p : mesh.positions) {
        for (int k = 0; k < 3; ++k) {
            const double c = double(p[k]);
            if (!std::isfinite(c) || std::abs(c) > sightline::kMaxObjCoordinate) {
                finding("accepted mesh", "coordinate not finite or past the cap");
            }
        }
    }
}

} // namespace

// Undefined behaviour is a finding, not a warning to scroll past.
extern "C" const char* __ubsan_default_options() {
    return "halt_on_error=1:print_stacktrace=1";
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    std::string pattern = (fs::temp_directory_path() / "sightline-fuzz-obj-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) {
        std::perror("fuzz_obj_loader: mkdtemp");
        std::exit(1);
    }
    g_dir = pattern;
    std::atexit(removeDir);
    g_objPath = g_dir / "input.obj";
    const char* check = std::getenv("SIGHTLINE_FUZZ_CHECK_MESSAGES");
    g_checkMessages = check && std::string_view(check) == "1";
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    {
        std::ofstream out(g_objPath, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
        if (!out) {
            finding("cannot write the input file", g_objPath.string());
        }
    }
    try {
        checkMesh(sightline::loadObj(g_objPath));
    } catch (const sightline::InputError& e) {
        if (g_checkMessages) {
            const std::string_view message = e.what();
            if (message.find('\n') != std::string_view::npos ||
                message.find('\r') != std::string_view::npos) {
                finding("InputError message spans several lines", std::string(message));
            }
            if (message.substr(0, g_objPath.string().size()) != g_objPath.string()) {
                finding("InputError message does not start with the OBJ file",
                        std::string(message));
            }
        }
    } catch (const std::exception& e) {
        finding("exception other than InputError", e.what());
    } catch (...) {
        finding("exception other than InputError", "(not a std::exception)");
    }
    return 0;
}

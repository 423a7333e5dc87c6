// libFuzzer target: sightline::loadSceneFromText on arbitrary bytes. Rejecting the input with
// sightline::InputError is the expected outcome for nearly every input; any other exception, a
// crash, or a sanitizer report (ASan, UBSan: halt_on_error below) is a finding.
//
// The scene's virtual path lies in a private temporary directory that holds a few OBJ files
// (tri.obj, quad.obj, normals.obj, bad.obj, empty.obj), so inputs that name them exercise the
// mesh path too; seeds in tests/fuzz/corpus/ refer to them.
//
// With SIGHTLINE_FUZZ_CHECK_MESSAGES=1 in the environment the target also checks the contract
// of the messages (docs/cli.md): one line, starting with the scene file's path.
#include "core/scene/SceneError.h"
#include "core/scene/SceneLoader.h"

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
fs::path g_scenePath;
bool g_checkMessages = false;

void writeFile(const fs::path& path, const char* text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

void removeDir() {
    std::error_code ec;
    fs::remove_all(g_dir, ec);
}

[[noreturn]] void finding(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz_scene_loader: %s: %s\n", what, detail.c_str());
    std::fflush(stderr);
    std::abort();
}

} // namespace

// Undefined behaviour is a finding, not a warning to scroll past.
extern "C" const char* __ubsan_default_options() {
    return "halt_on_error=1:print_stacktrace=1";
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    std::string pattern = (fs::temp_directory_path() / "sightline-fuzz-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) {
        std::perror("fuzz_scene_loader: mkdtemp");
        std::exit(1);
    }
    g_dir = pattern;
    std::atexit(removeDir);
    writeFile(g_dir / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    writeFile(g_dir / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    writeFile(g_dir / "normals.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
    writeFile(g_dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    writeFile(g_dir / "empty.obj", "v 0 0 0\n");
    g_scenePath = g_dir / "scene.json"; // never written: the text comes from the fuzzer
    const char* check = std::getenv("SIGHTLINE_FUZZ_CHECK_MESSAGES");
    g_checkMessages = check && std::string_view(check) == "1";
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const sightline::Scene scene = sightline::loadSceneFromText(text, g_scenePath);
        (void)scene;
    } catch (const sightline::InputError& e) {
        if (g_checkMessages) {
            const std::string_view message = e.what();
            if (message.find('\n') != std::string_view::npos ||
                message.find('\r') != std::string_view::npos) {
                finding("InputError message spans several lines", std::string(message));
            }
            if (message.substr(0, g_scenePath.string().size()) != g_scenePath.string()) {
                finding("InputError message does not start with the scene file",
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

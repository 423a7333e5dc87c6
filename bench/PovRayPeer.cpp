#include "bench/PovRayPeer.h"

#include "bench/FrameStatistics.h"
#include "core/image/PovExporter.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

namespace sightline {

namespace {

std::string readAll(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Single quotes for /bin/sh, with embedded quotes escaped.
std::string shellQuote(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return out + "'";
}

} // namespace

std::string findPovRay() {
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/bin:/bin";
    std::size_t start = 0;
    while (start <= dirs.size()) {
        const std::size_t end = std::min(dirs.find(':', start), dirs.size());
        const std::filesystem::path candidate =
            std::filesystem::path(dirs.substr(start, end - start)) / "povray";
        if (::access(candidate.c_str(), X_OK) == 0) {
            return candidate.string();
        }
        start = end + 1;
    }
    return "";
}

std::string povRayVersion(const std::string& executable) {
    const std::string command = shellQuote(executable) + " --version 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) {
        return "unknown";
    }
    // The version line is on stderr, after warnings such as a missing user configuration file.
    char line[256] = {};
    std::string version = "unknown";
    while (std::fgets(line, sizeof line, pipe) != nullptr) {
        std::string s = line;
        while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) {
            s.pop_back();
        }
        if (s.rfind("POV-Ray ", 0) == 0 && version == "unknown") {
            version = s;
        }
    }
    ::pclose(pipe);
    return version;
}

double parsePovTraceMs(const std::string& statistics) {
    static const std::regex line(R"(Trace Time:[^(\n]*\(\s*([0-9]+(?:\.[0-9]*)?)\s*seconds\))");
    std::smatch m;
    if (!std::regex_search(statistics, m, line)) {
        return -1;
    }
    return std::stod(m[1].str()) * 1000.0;
}

PovRayRun runPovRay(const std::string& executable, const Scene& scene, int width, int height,
                    int maxDepth, int threads, int runs) {
    Scene sized = scene;
    sized.width = width;
    sized.height = height;
    const std::string text = exportPov(sized, maxDepth);

    char pattern[] = "/tmp/sightline-povray.XXXXXX";
    const char* made = ::mkdtemp(pattern);
    if (!made) {
        throw std::runtime_error("--vs-povray: cannot create a temporary directory");
    }
    const std::filesystem::path dir = made;
    struct Cleanup {
        std::filesystem::path dir;
        ~Cleanup() {
            std::error_code ec;
            std::filesystem::remove_all(dir, ec);
        }
    } cleanup{dir};
    {
        std::ofstream out(dir / "scene.pov", std::ios::binary);
        out << text;
        if (!out) {
            throw std::runtime_error("--vs-povray: cannot write " + (dir / "scene.pov").string());
        }
    }
    PovRayRun run;
    run.command = "povray +Iscene.pov +W" + std::to_string(width) + " +H" + std::to_string(height) +
                  " -A +WT" + std::to_string(threads) + " +MV3.7 -D -F";
    const std::string shell = "cd " + shellQuote(dir.string()) + " && " + shellQuote(executable) +
                              run.command.substr(6) + " > pov.out 2> pov.err < /dev/null";
    for (int i = 0; i < runs; ++i) {
        const int status = std::system(shell.c_str());
        const std::string err = readAll(dir / "pov.err");
        if (status != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            const std::size_t tail = err.size() > 400 ? err.size() - 400 : 0;
            std::string last = err.substr(tail);
            for (char& c : last) {
                c = c == '\n' ? ' ' : c;
            }
            throw std::runtime_error("--vs-povray: povray failed (status " +
                                     std::to_string(status) + "): " + last);
        }
        const double ms = parsePovTraceMs(err);
        if (ms < 0) {
            throw std::runtime_error("--vs-povray: no 'Trace Time' in POV-Ray's statistics");
        }
        run.traceMs.push_back(ms);
    }
    run.medianMs = percentile(run.traceMs, 50);
    return run;
}

} // namespace sightline

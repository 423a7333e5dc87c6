#include "core/image/AtomicFile.h"

#include "core/scene/SceneError.h"

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

namespace sightline {

namespace {

std::atomic<unsigned long long> g_tempCounter{0};

// The destination's name in its temp file's name is cut to this many bytes, so that with
// ".tmp-<pid>-<counter>" (at most 36 bytes) the temp name stays within NAME_MAX (255).
constexpr std::size_t kTempNameBytes = 200;

std::filesystem::path directoryOf(const std::filesystem::path& path) {
    return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

// What is wrong with `path` as a destination that would be replaced by a rename, or "".
std::string destinationProblem(const std::filesystem::path& path) {
    std::error_code ec;
    const std::filesystem::file_status target = std::filesystem::status(path, ec);
    if (target.type() == std::filesystem::file_type::not_found) {
        return ""; // a new file (or a dangling symlink, which the rename replaces)
    }
    if (ec) {
        return ec.message();
    }
    if (target.type() == std::filesystem::file_type::directory) {
        return "is a directory";
    }
    if (target.type() != std::filesystem::file_type::regular) {
        return "exists and is not a regular file (a device, FIFO or socket is never replaced)";
    }
    return "";
}

// "<digits>-<digits>" with the first number as a process id, or -1.
long tempOwner(std::string_view rest) {
    const std::size_t dash = rest.find('-');
    if (dash == std::string_view::npos || dash == 0 || dash + 1 == rest.size()) {
        return -1;
    }
    long pid = -1;
    const auto [end, err] = std::from_chars(rest.data(), rest.data() + dash, pid);
    if (err != std::errc() || end != rest.data() + dash || pid <= 0) {
        return -1;
    }
    for (std::size_t i = dash + 1; i < rest.size(); ++i) {
        if (rest[i] < '0' || rest[i] > '9') {
            return -1;
        }
    }
    return pid;
}

} // namespace

AtomicFile::AtomicFile(std::filesystem::path destination) : m_destination(std::move(destination)) {
    if (!m_destination.has_filename()) {
        throw std::runtime_error("cannot write '" + m_destination.string() +
                                 "': the path names no file");
    }
    if (const std::string problem = destinationProblem(m_destination); !problem.empty()) {
        throw std::runtime_error("cannot write '" + m_destination.string() + "': " + problem);
    }
    const std::string name = m_destination.filename().string();
    m_tempPrefix = name.substr(0, kTempNameBytes) + ".tmp-";
    m_tempPath = directoryOf(m_destination) /
                 (m_tempPrefix + std::to_string(::getpid()) + "-" +
                  std::to_string(g_tempCounter.fetch_add(1, std::memory_order_relaxed)));
}

AtomicFile::~AtomicFile() {
    if (!m_committed) {
        std::error_code ignored;
        std::filesystem::remove(m_tempPath, ignored);
    }
}

void AtomicFile::commit() {
    if (m_committed) {
        throw std::runtime_error("cannot write '" + m_destination.string() +
                                 "': already committed");
    }
    // Checked again just before the rename: the node may have appeared since the constructor.
    if (const std::string problem = destinationProblem(m_destination); !problem.empty()) {
        throw std::runtime_error("cannot write '" + m_destination.string() + "': " + problem);
    }
    std::error_code ec;
    std::filesystem::rename(m_tempPath, m_destination, ec);
    if (ec) {
        throw std::runtime_error("cannot write '" + m_destination.string() + "': renaming '" +
                                 m_tempPath.string() + "' failed: " + ec.message());
    }
    m_committed = true;

    // Temp files of this destination left by a process killed part-way (SIGKILL runs no
    // destructor): a process id that no longer runs cannot be writing them.
    const pid_t self = ::getpid();
    for (const auto& entry : std::filesystem::directory_iterator(directoryOf(m_destination), ec)) {
        const std::string name = entry.path().filename().string();
        if (name.size() <= m_tempPrefix.size() ||
            name.compare(0, m_tempPrefix.size(), m_tempPrefix) != 0) {
            continue;
        }
        const long pid = tempOwner(std::string_view(name).substr(m_tempPrefix.size()));
        std::error_code ignored;
        if (pid > 0 && pid != long(self) && entry.is_regular_file(ignored) &&
            !entry.is_symlink(ignored) && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH) {
            std::filesystem::remove(entry.path(), ignored);
        }
    }
}

void checkOutputPath(const std::string& flag, const std::filesystem::path& path) {
    const std::string where = flag + " " + path.string() + ": ";
    if (path.empty() || !path.has_filename()) {
        throw InputError(where + "the path names no file");
    }
    if (const std::string problem = destinationProblem(path); !problem.empty()) {
        throw InputError(where + problem);
    }
    const std::filesystem::path dir = directoryOf(path);
    std::error_code ec;
    if (!std::filesystem::exists(dir, ec)) {
        throw InputError(where + "directory '" + dir.string() + "' does not exist");
    }
    if (!std::filesystem::is_directory(dir, ec)) {
        throw InputError(where + "'" + dir.string() + "' is not a directory");
    }
    const long nameMax = ::pathconf(dir.c_str(), _PC_NAME_MAX);
    const std::size_t nameBytes = path.filename().string().size();
    if (nameBytes > std::size_t(nameMax > 0 ? nameMax : 255)) {
        throw InputError(where + "the file name has " + std::to_string(nameBytes) +
                         " bytes, more than the " + std::to_string(nameMax > 0 ? nameMax : 255) +
                         " the file system allows");
    }
    // Whether a file can be created there (read-only file system, permissions, a name too
    // long) is known only by creating one: the temp file the write will use, removed at once.
    const AtomicFile probe(path);
    const int fd = ::open(probe.tempPath().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) {
        throw InputError(where + "cannot create a file in directory '" + dir.string() +
                         "': " + std::strerror(errno));
    }
    ::close(fd);
}

void checkDistinctOutputs(const std::vector<OutputPath>& outputs) {
    std::vector<std::filesystem::path> resolved;
    for (const OutputPath& o : outputs) {
        // Absolute first: weakly_canonical leaves a relative path whose first part does not
        // exist as it is ("x" but "./x" becomes "/cwd/x").
        std::error_code ec;
        const std::filesystem::path absolute = std::filesystem::absolute(o.path, ec);
        const std::filesystem::path r = std::filesystem::weakly_canonical(absolute, ec);
        resolved.push_back(ec ? absolute.lexically_normal() : r);
    }
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
            if (!outputs[i].path.empty() && !outputs[j].path.empty() &&
                resolved[i] == resolved[j]) {
                throw InputError(outputs[j].flag + " " + outputs[j].path.string() + " and " +
                                 outputs[i].flag + " " + outputs[i].path.string() +
                                 " name the same file");
            }
        }
    }
}

void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write) {
    AtomicFile file(path);
    const auto fail = [&](const std::string& why) {
        throw std::runtime_error("cannot write '" + path.string() + "': " + why);
    };
    errno = 0;
    std::ofstream out(file.tempPath(), std::ios::binary | std::ios::trunc);
    if (!out) {
        fail("cannot create '" + file.tempPath().string() + "'" +
             (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()));
    }
    errno = 0;
    write(out);
    out.flush();
    out.close();
    if (!out) {
        fail("error writing '" + file.tempPath().string() + "'" +
             (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()) +
             "; the old file is kept");
    }
    file.commit();
}

} // namespace sightline

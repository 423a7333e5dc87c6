// All-or-nothing output files: write to a temporary file next to the destination, then
// rename it over the destination. On POSIX the rename is atomic, so a reader (or a crashed
// run) sees either the old file, the complete new file, or no file, never a half-written one.
//
//     checkOutputPath("-o", path);       // before any work: bad -o is bad input (exit 2)
//     ...
//     writeFileAtomically(path, [&](std::ostream& out) { out << everything; });
//
// or, for writers that need the file name (OpenEXR, ...):
//
//     AtomicFile out(path);
//     writeEverythingTo(out.tempPath()); // may throw: the destructor then removes the temp
//     out.commit();                      // rename temp -> path
//
// Only regular files are ever replaced: a destination that exists and is anything else (a
// character device such as /dev/null, a FIFO, a directory, a symlink to one of these) is
// refused, because the rename would replace the node itself.
//
// Scope: this protects against the writing process failing or being killed part-way. The
// temp file is not fsync'ed before the rename, so it is not a guarantee across power loss.
// The new file gets default permissions (umask), not those of the file it replaces. A temp
// file left by a process killed with SIGKILL is removed by the next successful commit to the
// same destination (its process id no longer runs).
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace sightline {

class AtomicFile {
public:
    // Throws std::runtime_error naming the path if it has no file name (e.g. "out/") or if it
    // exists and is not a regular file. Creates nothing on disk: whoever writes the output
    // creates tempPath().
    explicit AtomicFile(std::filesystem::path destination);
    // Removes the temp file unless commit() succeeded. Never throws.
    ~AtomicFile();

    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::filesystem::path& destination() const { return m_destination; }
    // "<name>.tmp-<pid>-<counter>" in the destination's directory (so the rename never crosses
    // file systems), unique per process and per AtomicFile. <name> is the destination's file
    // name, cut so that the temp name stays within the 255-byte limit of a file name.
    const std::filesystem::path& tempPath() const { return m_tempPath; }
    bool committed() const { return m_committed; }

    // Renames the temp file onto the destination, replacing an existing regular file. Throws
    // std::runtime_error naming both paths on failure (the temp file is then still removed by
    // the destructor), if the destination has meanwhile become something other than a regular
    // file, or if already committed. After the rename, removes the temp files of this
    // destination whose process no longer runs.
    void commit();

private:
    std::filesystem::path m_destination;
    std::filesystem::path m_tempPath;
    std::string m_tempPrefix; // "<name>.tmp-": what every temp file of this destination starts with
    bool m_committed = false;
};

// The checks every command makes on each output path before it does any work. Throws
// InputError "FLAG PATH: problem" (exit status 2) when the path names no file, exists and is
// not a regular file (after following symlinks), or its directory does not exist, is not a
// directory or cannot be written to (checked by creating and removing a temp file there).
void checkOutputPath(const std::string& flag, const std::filesystem::path& path);

// One output of a command: the flag that names it and the path.
struct OutputPath {
    std::string flag;
    std::filesystem::path path;
};

// Throws InputError "FLAG1 PATH and FLAG2 PATH name the same file" when two of `outputs` (the
// empty paths skipped) resolve to the same file: one would overwrite the other.
void checkDistinctOutputs(const std::vector<OutputPath>& outputs);

// Writes the file whole or not at all: `write` fills the stream of the temp file, which is
// then flushed, closed and checked before the rename. Any failure (disk full, file size
// limit, I/O error) throws std::runtime_error "cannot write 'PATH': ..." and leaves the old
// file as it was.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write);

} // namespace sightline

// All-or-nothing output files: write to a temporary file next to the destination, then
// rename it over the destination. On POSIX the rename is atomic, so a reader (or a crashed
// run) sees either the old file, the complete new file, or no file, never a half-written one.
//
//     AtomicFile out(path);
//     writeEverythingTo(out.tempPath()); // may throw: the destructor then removes the temp
//     out.commit();                      // rename temp -> path
//
// Scope: this protects against the writing process failing or being killed part-way. The
// temp file is not fsync'ed before the rename, so it is not a guarantee across power loss.
// The new file gets default permissions (umask), not those of the file it replaces.
#pragma once

#include <filesystem>

namespace sightline {

class AtomicFile {
public:
    // Throws std::runtime_error naming the path if it has no file name (e.g. "out/").
    // Creates nothing on disk: whoever writes the output creates tempPath().
    explicit AtomicFile(std::filesystem::path destination);
    // Removes the temp file unless commit() succeeded. Never throws.
    ~AtomicFile();

    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::filesystem::path& destination() const { return m_destination; }
    // "<destination>.tmp-<pid>-<counter>": same directory as the destination (so the rename
    // never crosses file systems) and unique per process and per AtomicFile.
    const std::filesystem::path& tempPath() const { return m_tempPath; }
    bool committed() const { return m_committed; }

    // Renames the temp file onto the destination, replacing any existing file. Throws
    // std::runtime_error naming both paths on failure (the temp file is then still removed
    // by the destructor), or if already committed.
    void commit();

private:
    std::filesystem::path m_destination;
    std::filesystem::path m_tempPath;
    bool m_committed = false;
};

} // namespace sightline

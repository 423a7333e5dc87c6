#include "core/image/AtomicFile.h"

#include <atomic>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include <unistd.h>

namespace sightline {

namespace {

std::atomic<unsigned long long> g_tempCounter{0};

} // namespace

AtomicFile::AtomicFile(std::filesystem::path destination) : m_destination(std::move(destination)) {
    if (!m_destination.has_filename()) {
        throw std::runtime_error("cannot write '" + m_destination.string() +
                                 "': the path names no file");
    }
    m_tempPath = m_destination;
    m_tempPath += ".tmp-" + std::to_string(::getpid()) + "-" +
                  std::to_string(g_tempCounter.fetch_add(1, std::memory_order_relaxed));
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
    std::error_code ec;
    std::filesystem::rename(m_tempPath, m_destination, ec);
    if (ec) {
        throw std::runtime_error("cannot write '" + m_destination.string() + "': renaming '" +
                                 m_tempPath.string() + "' failed: " + ec.message());
    }
    m_committed = true;
}

} // namespace sightline

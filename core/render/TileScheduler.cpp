#include "core/render/TileScheduler.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace sightline {

TileScheduler::TileScheduler(int threads, int tileSize, tbb::task_arena* shared)
    : m_threads(shared != nullptr ? shared->max_concurrency()
                : threads > 0     ? threads
                                  : tbb::info::default_concurrency()),
      m_tileSize(std::max(1, tileSize)),
      m_arena(shared != nullptr ? nullptr : std::make_unique<tbb::task_arena>(m_threads)),
      m_run(shared != nullptr ? shared : m_arena.get()) {}

void TileScheduler::run(int width, int height, const std::function<void(const Tile&)>& body) {
    const int tilesX = (width + m_tileSize - 1) / m_tileSize;
    const int tilesY = (height + m_tileSize - 1) / m_tileSize;
    m_run->execute([&] {
        // Grain 1 in tiles: a tile is already the unit of work.
        tbb::parallel_for(tbb::blocked_range2d<int>(0, tilesY, 1, 0, tilesX, 1),
                          [&](const tbb::blocked_range2d<int>& r) {
                              for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty) {
                                  for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
                                      const Tile tile{tx * m_tileSize, ty * m_tileSize,
                                                      std::min(width, (tx + 1) * m_tileSize),
                                                      std::min(height, (ty + 1) * m_tileSize)};
                                      body(tile);
                                  }
                              }
                          });
    });
}

} // namespace sightline

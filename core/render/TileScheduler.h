// Splits the image into square tiles and runs them on a oneTBB arena of a chosen size. Each
// pixel is written by exactly one tile and depends on nothing else, so the image is the same
// for any thread count and tile size.
#pragma once

#include <tbb/task_arena.h>

#include <functional>
#include <memory>

namespace sightline {

struct Tile {
    int x0, y0, x1, y1; // half-open pixel ranges [x0, x1) × [y0, y1)
};

class TileScheduler {
public:
    // threads ≤ 0: every hardware thread. With `shared`, the tiles run in that arena (which
    // must outlive this scheduler; its thread count then counts): a method whose stages
    // already run in an arena of its own keeps one arena, since moving the threads from one
    // arena to another costs a tenth of a millisecond or more a switch on this machine
    // (docs/performance.md, "#10: one task arena for the fast Z-buffer").
    TileScheduler(int threads, int tileSize, tbb::task_arena* shared = nullptr);

    int threads() const { return m_threads; }
    int tileSize() const { return m_tileSize; }
    // Calls `body` once per tile, in parallel.
    void run(int width, int height, const std::function<void(const Tile&)>& body);

private:
    int m_threads;
    int m_tileSize;
    std::unique_ptr<tbb::task_arena> m_arena; // null with a shared arena
    tbb::task_arena* m_run;                   // the arena the tiles run in
};

} // namespace sightline

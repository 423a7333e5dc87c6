// core/render/TileScheduler: every pixel in exactly one tile (counted by brute force over the
// image), for its own arena and for a shared one; with a shared arena the tiles run in that
// arena (its thread count, not the scheduler's argument, inside the bodies) and threads()
// reports it.
#include "core/render/TileScheduler.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <vector>

namespace sightline {
namespace {

// How many tiles covered each pixel of a width × height image, and the largest arena
// concurrency any body saw.
struct Coverage {
    std::vector<int> perPixel;
    int concurrency = 0;
};

Coverage run(TileScheduler& scheduler, int width, int height) {
    std::vector<std::atomic<int>> counts(std::size_t(width) * std::size_t(height));
    std::atomic<int> concurrency = 0;
    scheduler.run(width, height, [&](const Tile& tile) {
        const int here = tbb::this_task_arena::max_concurrency();
        int seen = concurrency.load();
        while (here > seen && !concurrency.compare_exchange_weak(seen, here)) {
        }
        for (int y = tile.y0; y < tile.y1; ++y) {
            for (int x = tile.x0; x < tile.x1; ++x) {
                ++counts[std::size_t(y) * std::size_t(width) + std::size_t(x)];
            }
        }
    });
    Coverage out;
    for (const std::atomic<int>& c : counts) {
        out.perPixel.push_back(c.load());
    }
    out.concurrency = concurrency.load();
    return out;
}

void expectEveryPixelOnce(const Coverage& c, const char* what) {
    int wrong = 0;
    for (int n : c.perPixel) {
        wrong += n != 1 ? 1 : 0;
    }
    EXPECT_EQ(wrong, 0) << what;
}

TEST(TileScheduler, EveryPixelInOneTileWithItsOwnArena) {
    for (int tileSize : {1, 7, 16, 64, 500}) {
        TileScheduler scheduler(3, tileSize);
        EXPECT_EQ(scheduler.threads(), 3);
        const Coverage c = run(scheduler, 100, 70);
        expectEveryPixelOnce(c, "own arena");
        EXPECT_EQ(c.concurrency, 3);
    }
}

TEST(TileScheduler, RunsInASharedArena) {
    tbb::task_arena shared(2);
    for (int tileSize : {1, 16, 64}) {
        // The argument 3 is overruled by the shared arena's 2 threads.
        TileScheduler scheduler(3, tileSize, &shared);
        EXPECT_EQ(scheduler.threads(), 2);
        const Coverage c = run(scheduler, 100, 70);
        expectEveryPixelOnce(c, "shared arena");
        EXPECT_EQ(c.concurrency, 2);
    }
}

} // namespace
} // namespace sightline

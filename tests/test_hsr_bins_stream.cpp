// The fast Z-buffer's bins (hsr/TileBins.h) with the record copies written by streaming
// (non-temporal) stores, which bin() uses where the copies take TileBins::kStreamBytes or more
// (the 1M soup): every list and copy bit for bit those of the bins written with plain stores,
// and every tile's list and copies against the brute force of tests/BinOracle.h (the boxes of
// setupCoverage meeting the tile, snapTriangle's record, the triangle's plane). On pipeline
// frames (the bunny, a soup, a soup from inside whose sheets the near plane cuts; 1 and 2
// threads; tiles of 16 and 64; two frames each, the second reusing the arrays) with streaming
// forced, and on an array of made-up triangles large enough that the default threshold streams.
#include "tests/BinOracle.h"

#include "bench/Sweep.h"
#include "core/scene/SceneLoader.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/TileBins.h"
#include "tests/PipelineView.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace sightline {
namespace {

constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();

// `got` against `plain`: the same entries, lists and copies, bit for bit. Returns the entries.
std::uint64_t expectSameAsPlain(const TileBins& got, const TileBins& plain,
                                const std::string& what) {
    EXPECT_EQ(got.entries(), plain.entries()) << what;
    EXPECT_EQ(got.triangles(), plain.triangles()) << what;
    EXPECT_EQ(got.tileCount(), plain.tileCount()) << what;
    std::uint64_t entries = 0;
    for (int tile = 0; tile < got.tileCount() && tile < plain.tileCount(); ++tile) {
        const std::span<const std::uint32_t> list = got.list(tile), want = plain.list(tile);
        EXPECT_EQ(std::vector<std::uint32_t>(list.begin(), list.end()),
                  std::vector<std::uint32_t>(want.begin(), want.end()))
            << what << ", tile " << tile;
        const std::span<const BinRecord> copies = got.binned(tile), wanted = plain.binned(tile);
        EXPECT_EQ(copies.size(), wanted.size()) << what << ", tile " << tile;
        if (copies.size() == wanted.size() && !copies.empty()) {
            EXPECT_EQ(std::memcmp(copies.data(), wanted.data(), copies.size() * sizeof(BinRecord)),
                      0)
                << what << ", tile " << tile;
        }
        entries += list.size();
    }
    return entries;
}

TEST(HsrBinsStream, StreamedCopiesOfPipelineFramesEqualThePlainOnes) {
    const int width = 320, height = 240;
    std::vector<PipelineView> views;
    const Scene bunny = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
    views.push_back({bunny, 1.0, "bunny"});
    views.push_back({soupScene(30000, false, width, height), 1.0, "soup"});
    views.push_back({soupScene(30000, false, width, height), 0.02, "soup from inside"});
    int layouts = 0;
    std::uint64_t entries = 0;
    for (const PipelineView& view : views) {
        CameraDesc desc = view.camera();
        const Camera camera(desc, width, height);
        for (const int threads : {1, 2}) {
            tbb::task_arena arena(threads);
            for (const int tileSize : {16, 64}) {
                const std::string what = view.name + ", threads " + std::to_string(threads) +
                                         ", tile " + std::to_string(tileSize);
                PolygonPipeline pipeline;
                pipeline.setScene(view.scene, {});
                pipeline.setThreads(threads);
                TileBins streamed, plain;
                streamed.configure(width, height, tileSize, 1 + 2 * threads);
                plain.configure(width, height, tileSize, 1 + 2 * threads);
                streamed.setStreamBytes(0);
                plain.setStreamBytes(kNever);
                FrameStats stats;
                // Two frames: the second reuses (and streams over) the arrays.
                for (int frame = 0; frame < 2; ++frame) {
                    pipeline.run(camera, stats, &streamed);
                    streamed.bin(arena);
                }
                pipeline.run(camera, stats, &plain);
                plain.bin(arena);
                const std::uint64_t checked = expectSameAsPlain(streamed, plain, what);
                ASSERT_FALSE(::testing::Test::HasFailure()) << what;
                ASSERT_GT(checked, 1000u) << what;
                if (tileSize == 64) {
                    for (int tile = 0; tile < streamed.tileCount(); ++tile) {
                        expectTileAsBruteForce(streamed, tile, pipeline.triangles(), width, height,
                                               what);
                    }
                    ASSERT_FALSE(::testing::Test::HasFailure()) << what;
                }
                entries += checked;
                ++layouts;
            }
        }
    }
    EXPECT_EQ(layouts, 12);
    EXPECT_GT(entries, 300000u);
}

// Made-up small triangles whose copies take more than kStreamBytes: the default threshold
// streams them; the bins equal the plain ones and one group's.
TEST(HsrBinsStream, CopiesAboveTheThresholdAreStreamedAsThePlainOnes) {
    constexpr int kWidth = 1280, kHeight = 720;
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> x(-4, kWidth + 4), y(-4, kHeight + 4), unit(-1, 1);
    std::vector<ProjectedTriangle> triangles;
    const std::size_t count = TileBins::kStreamBytes / sizeof(BinRecord) + 20000;
    triangles.reserve(count);
    while (triangles.size() < count) {
        ProjectedTriangle p{};
        const double cx = x(rng), cy = y(rng);
        const double reach = triangles.size() % 50 == 0 ? 40 : 3; // some over several tiles
        for (int v = 0; v < 3; ++v) {
            p.raster[v] = Vec3d(cx + reach * unit(rng), cy + reach * unit(rng), 1);
        }
        p.invZ = {unit(rng), unit(rng), 2 + unit(rng)};
        triangles.push_back(p);
    }
    tbb::task_arena arena(2);
    TileBins byDefault, plain, one;
    byDefault.configure(kWidth, kHeight, 64, 4);
    plain.configure(kWidth, kHeight, 64, 4);
    plain.setStreamBytes(kNever);
    one.configure(kWidth, kHeight, 64, 1);
    one.setStreamBytes(kNever);
    byDefault.bin(triangles, arena);
    byDefault.bin(triangles, arena); // again over the same arrays
    plain.bin(triangles, arena);
    one.bin(triangles, arena);
    ASSERT_GE(byDefault.entries() * sizeof(BinRecord), TileBins::kStreamBytes);
    EXPECT_EQ(expectSameAsPlain(byDefault, plain, "default against plain"), plain.entries());
    EXPECT_EQ(expectSameAsPlain(byDefault, one, "default against one group"), one.entries());
    EXPECT_GT(plain.entries(), count);
    // The brute force on a few tiles (it is quadratic in the triangles).
    int tiles = 0;
    for (int tile = 0; tile < byDefault.tileCount(); tile += 37) {
        expectTileAsBruteForce(byDefault, tile, triangles, kWidth, kHeight, "default");
        ++tiles;
    }
    EXPECT_EQ(tiles, 7);
}

} // namespace
} // namespace sightline

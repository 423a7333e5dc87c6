// The fast Z-buffer's bins (hsr/TileBins.h) filled by pipeline frames inside "project" and then
// listed by bin(): every tile's list against a brute-force overlap of setupCoverage's boxes
// (hsr/Coverage.h) with the tile, every copied record against snapTriangle and the triangle's
// plane, and bit for bit against the bins of the stored triangles binned as one array; on the
// bunny, a soup, both from close up and from inside the soup (straddling triangles clipped by
// the near and side planes into fans), stored and streamed triangles, SIMD and scalar, 1, 2 and
// 3 threads, several group counts and tile sizes; and arrays of made-up triangles with group
// counts from one to more groups than triangles (empty groups), and handed over in pieces of
// every length.
#include "tests/BinOracle.h"

#include "bench/Sweep.h"
#include "core/scene/SceneLoader.h"
#include "hsr/Coverage.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/TileBins.h"
#include "tests/PipelineView.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

namespace sightline {
namespace {

// Every tile's expected list in one pass over the triangles: the tiles each setupCoverage box
// meets (BinOracle.h's brute force, a tile at a time, is quadratic in the frame).
std::vector<std::vector<std::uint32_t>>
bruteForceLists(const std::vector<ProjectedTriangle>& triangles, int width, int height,
                const TileBins& bins) {
    std::vector<std::vector<std::uint32_t>> lists(std::size_t(bins.tileCount()));
    const int size = bins.tileSize();
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        TriangleCoverage c;
        if (!setupCoverage(triangles[t], width, height, c)) {
            continue;
        }
        for (int ty = 0; ty < bins.tilesY(); ++ty) {
            for (int tx = 0; tx < bins.tilesX(); ++tx) {
                const int x0 = tx * size, y0 = ty * size;
                const int x1 = std::min(width, x0 + size), y1 = std::min(height, y0 + size);
                if (c.x0 < x1 && c.x1 > x0 && c.y0 < y1 && c.y1 > y0) {
                    lists[std::size_t(ty * bins.tilesX() + tx)].push_back(t);
                }
            }
        }
    }
    return lists;
}

// `got` against `sorted` (the same triangles binned as one array) and the brute force over
// `triangles`: the same
// lists, entries, triangles binned and records bit for bit, each record also against
// snapTriangle and the triangle's plane. Returns the entries checked.
std::uint64_t expectSameBins(const TileBins& got, const TileBins& sorted,
                             const std::vector<ProjectedTriangle>& triangles, int width, int height,
                             const std::string& what) {
    EXPECT_EQ(got.entries(), sorted.entries()) << what;
    EXPECT_EQ(got.triangles(), sorted.triangles()) << what;
    const std::vector<std::vector<std::uint32_t>> expected =
        bruteForceLists(triangles, width, height, got);
    std::uint64_t entries = 0, binned = 0;
    for (int tile = 0; tile < got.tileCount(); ++tile) {
        const std::span<const std::uint32_t> list = got.list(tile);
        const std::span<const std::uint32_t> want = sorted.list(tile);
        const std::vector<std::uint32_t> listed(list.begin(), list.end());
        EXPECT_EQ(listed, std::vector<std::uint32_t>(want.begin(), want.end()))
            << what << ", tile " << tile;
        EXPECT_EQ(listed, expected[std::size_t(tile)]) << what << ", tile " << tile;
        const std::span<const BinRecord> records = got.binned(tile);
        const std::span<const BinRecord> copies = sorted.binned(tile);
        EXPECT_EQ(records.size(), list.size()) << what << ", tile " << tile;
        if (::testing::Test::HasFailure()) {
            return entries;
        }
        for (std::size_t k = 0; k < list.size(); ++k) {
            const BinRecord& r = records[k];
            EXPECT_EQ(std::memcmp(&r, &copies[k], sizeof(BinRecord)), 0)
                << what << ", tile " << tile << ", entry " << k;
            SnappedTriangle s;
            EXPECT_TRUE(snapTriangle(triangles[list[k]], width, height, s)) << what;
            EXPECT_EQ(std::memcmp(&r.snapped, &s, sizeof s), 0) << what << ", " << list[k];
            EXPECT_EQ(r.invZ.a, triangles[list[k]].invZ.a) << what << ", " << list[k];
            EXPECT_EQ(r.invZ.b, triangles[list[k]].invZ.b) << what << ", " << list[k];
            EXPECT_EQ(r.invZ.c, triangles[list[k]].invZ.c) << what << ", " << list[k];
        }
        if (::testing::Test::HasFailure()) {
            return entries;
        }
        entries += list.size();
    }
    for (const std::vector<std::uint32_t>& l : expected) {
        binned += l.size();
    }
    EXPECT_EQ(entries, binned) << what;
    return entries;
}

// `scene` with large triangles added to its first mesh that pass beside the eye at a third of
// the pipeline's near distance (sheets along the view direction at `count` angles), so the
// near plane cuts them.
Scene withSheetsBesideTheEye(Scene scene, const CameraDesc& desc, int count) {
    PolygonPipeline probe;
    probe.setScene(scene, {});
    const double offset = probe.nearDistance() / 3;
    const double reach = glm::length(scene.boundedExtent().extent()) / 8;
    const Vec3d forward = glm::normalize(desc.lookAt - desc.eye);
    const Vec3d right = glm::normalize(glm::cross(forward, desc.up));
    const Vec3d up = glm::cross(right, forward);
    const auto& shape = std::get<MeshShape>(scene.objects.at(0).shape);
    auto mesh = std::make_shared<TriangleMesh>(*shape.mesh);
    for (int k = 0; k < count; ++k) {
        const double angle = 6.283185307179586 * (k + 0.25) / count;
        const Vec3d normal = std::cos(angle) * right + std::sin(angle) * up;
        const Vec3d along = glm::cross(normal, forward);
        const Vec3d beside = desc.eye + offset * normal;
        const auto first = std::uint32_t(mesh->positions.size());
        for (const Vec3d& p :
             {beside - reach * forward - reach * along, beside - reach * forward + reach * along,
              beside + reach * forward}) {
            mesh->positions.push_back(Vec3f(p));
        }
        if (!mesh->normals.empty()) {
            mesh->normals.insert(mesh->normals.end(), 3, Vec3f(normal));
        }
        mesh->triangles.push_back({first, first + 1, first + 2});
    }
    scene.objects[0].shape = MeshShape{mesh, shape.file, shape.smooth};
    return scene;
}

// The bins a pipeline fills, stored and streamed triangles, SIMD snapping (and scalar at one
// tile size), against
// the bins of its stored triangles binned as one array (another group count) and the brute
// force.
TEST(HsrBinsFrames, PipelineFramesGiveTheBinsOfTheStoredTriangles) {
    const Scene bunny = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
    const int width = 320, height = 240;
    std::vector<PipelineView> views;
    views.push_back({bunny, 1.0, "bunny"});
    views.push_back({bunny, 0.08, "bunny close"});
    views.push_back({soupScene(30000, false, width, height), 1.0, "soup"});
    views.push_back({soupScene(30000, true, width, height), 0.3, "indexed soup close"});
    {
        Scene soup = soupScene(30000, false, width, height);
        CameraDesc inside = soup.camera;
        inside.eye = inside.lookAt + 0.02 * (inside.eye - inside.lookAt);
        soup.camera = inside;
        views.push_back({withSheetsBesideTheEye(soup, inside, 40), 1.0, "soup from inside"});
    }
    int layouts = 0;
    std::uint64_t entries = 0, pieces = 0, nearVertices = 0;
    for (const PipelineView& view : views) {
        CameraDesc desc = view.camera();
        const Camera camera(desc, width, height);
        for (const int threads : {1, 2, 3}) {
            tbb::task_arena arena(threads);
            PolygonPipeline reference;
            reference.setScene(view.scene, {});
            reference.setThreads(threads);
            FrameStats r;
            reference.run(camera, r);
            const std::vector<ProjectedTriangle>& triangles = reference.triangles();
            ASSERT_GT(triangles.size(), 1000u) << view.name;
            // Several of the pipeline's chunks of 4096 triangles, run in parallel.
            ASSERT_GT(reference.sceneTriangles().size(), 3 * 4096u) << view.name;
            if (threads == 1) {
                for (std::size_t i = 1; i < triangles.size(); ++i) {
                    pieces += triangles[i].source == triangles[i - 1].source ? 1 : 0;
                }
                // Vertices the near plane made (at z = near, to rounding).
                for (const ProjectedTriangle& t : triangles) {
                    for (const Vec3d& v : t.raster) {
                        nearVertices += v.z < 1.5 * reference.nearDistance() ? 1 : 0;
                    }
                }
            }
            for (const int tileSize : {16, 50, 64}) {
                TileBins sorted;
                sorted.configure(width, height, tileSize, 1);
                sorted.bin(triangles, arena);
                for (const bool store : {true, false}) {
                    for (const bool simd : {true, false}) {
                        if (!simd && tileSize != 50) {
                            continue; // the scalar snapping at one tile size
                        }
                        const std::string what =
                            view.name + ", threads " + std::to_string(threads) + ", tile " +
                            std::to_string(tileSize) + (store ? ", stored" : ", streamed") +
                            (simd ? ", simd" : ", scalar");
                        PolygonPipeline pipeline;
                        pipeline.setScene(view.scene, {});
                        pipeline.setThreads(threads);
                        pipeline.setStoreTriangles(store);
                        pipeline.setSimd(simd);
                        TileBins bins;
                        bins.configure(width, height, tileSize, 1 + 2 * threads);
                        bins.setSimd(simd);
                        FrameStats stats;
                        // Two frames: the second reuses the arrays.
                        for (int frame = 0; frame < 2; ++frame) {
                            pipeline.run(camera, stats, &bins);
                            bins.bin(arena);
                        }
                        const std::uint64_t checked =
                            expectSameBins(bins, sorted, triangles, width, height, what);
                        ASSERT_FALSE(::testing::Test::HasFailure()) << what;
                        entries += checked;
                        ++layouts;
                    }
                }
            }
        }
    }
    EXPECT_EQ(layouts, 120);
    EXPECT_GT(entries, 2000000u);
    EXPECT_GT(pieces, 1000u);     // clipped fans
    EXPECT_GT(nearVertices, 10u); // cut by the near plane
}

// Made-up triangles in a width × height image: small ones in runs, large ones over many tiles,
// some without area, some outside the image, boxes from tile border to tile border.
std::vector<ProjectedTriangle> madeUpTriangles(int width, int height) {
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> x(-10, width + 10), y(-10, height + 10), unit(-1, 1);
    std::uniform_int_distribution<int> kind(0, 9), run(1, 30);
    std::vector<ProjectedTriangle> triangles;
    while (triangles.size() < 3000) {
        const double cx = x(rng), cy = y(rng);
        const int k = kind(rng);
        for (int n = k < 6 ? run(rng) : 1; n > 0; --n) {
            ProjectedTriangle p{};
            const double reach = k == 6 ? 90 : 3;
            for (int v = 0; v < 3; ++v) {
                p.raster[v] = Vec3d(cx + reach * unit(rng), cy + reach * unit(rng), 1);
            }
            if (k == 7) {
                p.raster[2] = p.raster[0]; // no area
            } else if (k == 8) {
                // A box from one tile border to another (16 and 64 divide 64, 50 does not).
                p.raster[0] = Vec3d(63.5, 15.5, 1);
                p.raster[1] = Vec3d(128.6, 15.5, 1);
                p.raster[2] = Vec3d(63.5, 64.6, 1);
            }
            p.invZ = {unit(rng), unit(rng), 2 + unit(rng)};
            triangles.push_back(p);
        }
    }
    return triangles;
}

// The made-up triangles binned as arrays with 2 to 5000 groups (more groups than triangles:
// empty groups) against one group and the brute force (BinOracle.h's too, tile by tile); tile
// sizes that are and are not a power of two.
TEST(HsrBinsFrames, ArraysWithEveryGroupCountGiveTheBinsOfOneGroup) {
    constexpr int kWidth = 203, kHeight = 141;
    const std::vector<ProjectedTriangle> triangles = madeUpTriangles(kWidth, kHeight);
    tbb::task_arena arena(2);
    int layouts = 0;
    std::uint64_t entries = 0;
    for (const int tileSize : {8, 16, 50, 64}) {
        TileBins one;
        one.configure(kWidth, kHeight, tileSize, 1);
        one.bin(triangles, arena);
        for (const int groups : {2, 3, 7, 64, 5000}) {
            const std::string what =
                "tile " + std::to_string(tileSize) + ", groups " + std::to_string(groups);
            TileBins bins;
            bins.configure(kWidth, kHeight, tileSize, groups);
            bins.bin(triangles, arena);
            const std::uint64_t checked =
                expectSameBins(bins, one, triangles, kWidth, kHeight, what);
            ASSERT_FALSE(::testing::Test::HasFailure()) << what;
            if (groups == 7) {
                for (int tile = 0; tile < bins.tileCount(); ++tile) {
                    expectTileAsBruteForce(bins, tile, triangles, kWidth, kHeight, what);
                }
                ASSERT_FALSE(::testing::Test::HasFailure()) << what;
            }
            entries += checked;
            ++layouts;
        }
    }
    EXPECT_EQ(layouts, 20);
    EXPECT_GT(entries, 60000u);
}

// The made-up triangles handed to the bins in pieces of 1 to 17 (ProjectedSink::chunk, as the
// pipeline gives a clipped triangle's fan and the few triangles before a SIMD batch: the
// eight-lane snapping of a tail of two to seven), each piece copied to the very end of a page
// that is followed by an inaccessible one, so a read past a piece faults; every tile against
// the brute force, SIMD and scalar snapping.
TEST(HsrBinsFrames, PiecesOfEveryLengthGiveTheBruteForceBins) {
    constexpr int kWidth = 203, kHeight = 141;
    const std::vector<ProjectedTriangle> triangles = madeUpTriangles(kWidth, kHeight);
    const auto page = std::size_t(sysconf(_SC_PAGESIZE));
    void* mapped =
        mmap(nullptr, 2 * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(mapped, MAP_FAILED);
    auto* bytes = static_cast<unsigned char*>(mapped);
    ASSERT_EQ(mprotect(bytes + page, page, PROT_NONE), 0);
    static_assert(17 * sizeof(ProjectedTriangle) <= 4096 && alignof(ProjectedTriangle) <= 8);
    tbb::task_arena arena(2);
    std::size_t tails = 0;
    for (const bool simd : {true, false}) {
        for (const int tileSize : {16, 64}) {
            const std::string what =
                std::string(simd ? "SIMD" : "scalar") + ", tile " + std::to_string(tileSize);
            TileBins bins;
            bins.configure(kWidth, kHeight, tileSize, 3);
            bins.setSimd(simd);
            bins.begin(triangles.size());
            for (std::size_t first = 0, n = 1; first < triangles.size();
                 first += n, n = n % 17 + 1) {
                n = std::min(n, triangles.size() - first);
                auto* piece = reinterpret_cast<ProjectedTriangle*>(bytes + page) - n;
                std::copy_n(triangles.begin() + std::ptrdiff_t(first), n, piece);
                bins.chunk(piece, first, n);
                tails += simd && n % 8 >= 2 ? 1 : 0;
            }
            bins.bin(arena);
            for (int tile = 0; tile < bins.tileCount(); ++tile) {
                expectTileAsBruteForce(bins, tile, triangles, kWidth, kHeight, what);
            }
            ASSERT_FALSE(::testing::Test::HasFailure()) << what;
        }
    }
    munmap(mapped, 2 * page);
    EXPECT_GT(tails, 400u); // pieces with a tail of two to seven, SIMD
}

} // namespace
} // namespace sightline

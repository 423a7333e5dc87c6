// The polygon pipeline's soup paths and its hand-over to the fast Z-buffer's bins
// (hsr/PolygonPipeline.h, hsr/TileBins.h): the SIMD corner loads of in-order and indexed
// soups against the scalar pipeline, and the bins filled from the pipeline's SIMD lanes
// (ProjectedSink::lanes) against a brute-force overlap of setupCoverage's boxes (Coverage.h)
// with every tile.
#include "bench/Sweep.h"
#include "core/scene/SceneLoader.h"
#include "hsr/Coverage.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/TileBins.h"
#include "tests/BinOracle.h"
#include "tests/PipelineTriangles.h"
#include "tests/PipelineView.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace sightline {
namespace {

// The AVX-512 classification and projection of soups (corners loaded without gathers where the
// vertices are in triangle order, gathered through the index where not) against the scalar
// stages: the same projected triangles bit for bit, one and two threads, the whole soup in view
// and from close up (where the side and near planes clip, so runs of wholly inside triangles
// are cut short: the partial batches).
TEST(HsrPipelineSoup, SimdCornerLoadsGiveTheScalarTriangles) {
    int cases = 0;
    std::size_t clipped = 0;
    for (const bool reversed : {false, true}) {
        for (const double closeness : {1.0, 0.3}) {
            Scene scene = soupScene(20011, reversed, 320, 180);
            CameraDesc& desc = scene.camera;
            desc.eye = desc.lookAt + closeness * (desc.eye - desc.lookAt);
            const Camera camera(desc, 320, 180);
            for (const int threads : {1, 2}) {
                PolygonPipeline simd, scalar;
                for (PolygonPipeline* p : {&simd, &scalar}) {
                    p->setScene(scene, {});
                    p->setThreads(threads);
                }
                EXPECT_EQ(simd.soupInOrder(), !reversed);
                scalar.setSimd(false);
                FrameStats a, b;
                simd.run(camera, a);
                scalar.run(camera, b);
                ASSERT_GT(scalar.triangles().size(), 2000u);
                std::size_t pieces = 0;
                for (std::size_t i = 1; i < scalar.sources().size(); ++i) {
                    pieces += scalar.sources()[i] == scalar.sources()[i - 1] ? 1 : 0;
                }
                clipped += pieces;
                expectSameTriangles(scalar, simd,
                                    std::string(reversed ? "indexed" : "in order") + " soup at " +
                                        std::to_string(closeness) + ", threads " +
                                        std::to_string(threads));
                ++cases;
            }
        }
    }
    EXPECT_EQ(cases, 8);
    EXPECT_GT(clipped, 100u); // fan pieces: straddling triangles cut the runs
}

// The bins a frame's pipeline fills (step 1 inside "project": from the SIMD lanes where
// projectRows made the triangles, from the array elsewhere) list, for every tile, exactly the
// triangles whose setupCoverage box meets it, in order, with their records; the same with the
// scalar pipeline and snapping (setSimd(false) on both), for tile sizes that are and are not a
// power of two.
TEST(HsrPipelineBins, BinsFromThePipelineListEveryTriangleOfEveryTile) {
    const Scene bunny = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
    const int width = 320, height = 240;
    std::vector<PipelineView> views;
    views.push_back({bunny, 1.0, "bunny"});
    views.push_back({bunny, 0.08, "bunny close"});
    views.push_back({soupScene(15000, false, width, height), 1.0, "soup"});
    views.push_back({soupScene(15000, true, width, height), 0.3, "indexed soup close"});
    tbb::task_arena arena(2);
    int layouts = 0;
    std::uint64_t checkedEntries = 0, laneTriangles = 0;
    for (const PipelineView& view : views) {
        CameraDesc desc = view.camera();
        const Camera camera(desc, width, height);
        for (const int tileSize : {16, 50, 64}) {
            for (const bool simd : {true, false}) {
                const std::string what = view.name + ", tile " + std::to_string(tileSize) +
                                         (simd ? ", simd" : ", scalar");
                PolygonPipeline pipeline;
                pipeline.setScene(view.scene, {});
                pipeline.setThreads(2);
                pipeline.setSimd(simd);
                TileBins bins;
                bins.configure(width, height, tileSize, 3);
                bins.setSimd(simd);
                FrameStats stats;
                pipeline.run(camera, stats, &bins);
                bins.bin(arena);
                const std::vector<ProjectedTriangle>& triangles = pipeline.triangles();
                ASSERT_GT(triangles.size(), 1000u) << what;
                std::uint64_t entries = 0;
                for (int tile = 0; tile < bins.tileCount(); ++tile) {
                    const std::span<const std::uint32_t> got =
                        expectTileAsBruteForce(bins, tile, triangles, width, height, what);
                    ASSERT_FALSE(::testing::Test::HasFailure()) << what << ", tile " << tile;
                    entries += got.size();
                }
                EXPECT_EQ(bins.entries(), entries) << what;
                checkedEntries += entries;
                laneTriangles += simd ? triangles.size() : 0;
                ++layouts;
            }
        }
    }
    EXPECT_EQ(layouts, 24);
    EXPECT_GT(checkedEntries, 100000u);
    EXPECT_GT(laneTriangles, 50000u);
}

} // namespace
} // namespace sightline

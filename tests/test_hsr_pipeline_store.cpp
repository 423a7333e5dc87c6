// The polygon pipeline without its projected-triangle array (PolygonPipeline::
// setStoreTriangles(false)): the sink gets, from a reused scratch window, every triangle the
// storing pipeline writes into triangles(), bit for bit, each once, with the same sources(); and
// the fast Z-buffer's bins filled that way equal the bins filled from the storing pipeline.
#include "PipelineTriangles.h"

#include "bench/Sweep.h"
#include "core/scene/SceneLoader.h"
#include "hsr/PolygonPipeline.h"
#include "hsr/TileBins.h"
#include "tests/PipelineView.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <cstring>
#include <string>
#include <vector>

namespace sightline {
namespace {

// Keeps a copy of every triangle it is given, at its frame index; `takeLanes`: take the SIMD
// batches through lanes() (checking their lane arrays against the triangles) or leave them
// to chunk().
class RecordingSink final : public ProjectedSink {
public:
    explicit RecordingSink(bool takeLanes) : m_takeLanes(takeLanes) {}
    void begin(std::size_t total) override {
        triangles.assign(total, ProjectedTriangle{});
        given.assign(total, 0);
        laneTriangles = 0; // per frame
    }
    void chunk(const ProjectedTriangle* t, std::size_t first, std::size_t count) override {
        for (std::size_t i = 0; i < count; ++i) {
            take(t[i], first + i);
        }
    }
    bool lanes(const ProjectedTriangle* t, std::size_t first, int count,
               const double (*raster)[8]) override {
        if (!m_takeLanes) {
            return false;
        }
        for (int l = 0; l < count; ++l) {
            for (int k = 0; k < 3; ++k) {
                laneMismatches += raster[3 * k][l] != t[l].raster[k].x ? 1u : 0u;
                laneMismatches += raster[3 * k + 1][l] != t[l].raster[k].y ? 1u : 0u;
            }
            take(t[l], first + std::size_t(l));
            ++laneTriangles;
        }
        return true;
    }

    std::vector<ProjectedTriangle> triangles;
    std::vector<int> given;
    // lanes() runs on every pipeline thread at once: the counts are atomic.
    std::atomic<std::size_t> laneTriangles = 0, laneMismatches = 0;

private:
    void take(const ProjectedTriangle& t, std::size_t at) {
        triangles[at] = t;
        ++given[at];
    }
    bool m_takeLanes;
};

std::vector<PipelineView> views(int width, int height) {
    const Scene bunny = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
    std::vector<PipelineView> out;
    out.push_back({bunny, 1.0, "bunny"});
    out.push_back({bunny, 0.08, "bunny close"}); // near and side planes clip
    out.push_back(
        {generateNamedScene({SweepGenerator::Triangles, 30011}, width, height), 0.3, "soup close"});
    return out;
}

TEST(HsrPipelineStore, SinkGetsTheStoredTrianglesWithoutTheArray) {
    const int width = 320, height = 240;
    int cases = 0;
    std::size_t lanes = 0, fans = 0;
    for (const PipelineView& view : views(width, height)) {
        CameraDesc desc = view.camera();
        const Camera camera(desc, width, height);
        for (const int threads : {1, 2}) {
            for (const bool simd : {true, false}) {
                for (const bool takeLanes : {true, false}) {
                    const std::string what = view.name + ", threads " + std::to_string(threads) +
                                             (simd ? ", simd" : ", scalar") +
                                             (takeLanes ? ", lanes" : ", chunks");
                    PolygonPipeline stored, streamed;
                    for (PolygonPipeline* p : {&stored, &streamed}) {
                        p->setScene(view.scene, {});
                        p->setThreads(threads);
                        p->setSimd(simd);
                    }
                    streamed.setStoreTriangles(false);
                    RecordingSink storedSink(takeLanes), streamedSink(takeLanes);
                    FrameStats a, b;
                    stored.run(camera, a, &storedSink);
                    // Twice: the second frame reuses every array and the window.
                    streamed.run(camera, b, &streamedSink);
                    streamed.run(camera, b, &streamedSink);
                    const std::vector<ProjectedTriangle>& expected = stored.triangles();
                    ASSERT_GT(expected.size(), 1000u) << what;
                    EXPECT_TRUE(streamed.triangles().empty()) << what;
                    EXPECT_EQ(streamed.triangleCount(), expected.size()) << what;
                    EXPECT_EQ(streamed.sources(), stored.sources()) << what;
                    expectSameProjected(expected, streamedSink.triangles, what);
                    for (std::size_t i = 0; i < expected.size(); ++i) {
                        ASSERT_EQ(streamedSink.given[i], 1) << what << " " << i;
                    }
                    EXPECT_EQ(streamedSink.laneMismatches, 0u) << what;
                    EXPECT_EQ(streamedSink.laneTriangles, storedSink.laneTriangles) << what;
                    EXPECT_LT(streamed.frameBytes() + expected.size() * sizeof(ProjectedTriangle),
                              stored.frameBytes() + 1)
                        << what;
                    lanes += streamedSink.laneTriangles;
                    for (std::size_t i = 1; i < expected.size(); ++i) {
                        fans += expected[i].source == expected[i - 1].source ? 1 : 0;
                    }
                    ++cases;
                }
            }
        }
    }
    EXPECT_EQ(cases, 24);
    EXPECT_GT(lanes, 100000u); // SIMD batches went through lanes()
    EXPECT_GT(fans, 100u);     // clipped triangles' fans went through the window
}

// The bins filled from a pipeline that stores nothing list the same triangles with the same
// records, tile by tile, as the bins filled from the storing pipeline.
TEST(HsrPipelineStore, BinsWithoutTheArrayEqualTheBinsWithIt) {
    const int width = 320, height = 240;
    tbb::task_arena arena(2);
    int cases = 0;
    std::uint64_t entries = 0;
    for (const PipelineView& view : views(width, height)) {
        CameraDesc desc = view.camera();
        const Camera camera(desc, width, height);
        for (const bool simd : {true, false}) {
            PolygonPipeline stored, streamed;
            TileBins storedBins, streamedBins;
            for (PolygonPipeline* p : {&stored, &streamed}) {
                p->setScene(view.scene, {});
                p->setThreads(2);
                p->setSimd(simd);
            }
            streamed.setStoreTriangles(false);
            for (TileBins* b : {&storedBins, &streamedBins}) {
                b->configure(width, height, 64, 3);
                b->setSimd(simd);
            }
            FrameStats a, b;
            stored.run(camera, a, &storedBins);
            streamed.run(camera, b, &streamedBins);
            storedBins.bin(arena);
            streamedBins.bin(arena);
            const std::string what = view.name + (simd ? ", simd" : ", scalar");
            ASSERT_EQ(streamedBins.entries(), storedBins.entries()) << what;
            ASSERT_EQ(streamedBins.triangles(), storedBins.triangles()) << what;
            for (int tile = 0; tile < storedBins.tileCount(); ++tile) {
                const auto e = storedBins.list(tile);
                const auto g = streamedBins.list(tile);
                ASSERT_EQ(std::vector<std::uint32_t>(g.begin(), g.end()),
                          std::vector<std::uint32_t>(e.begin(), e.end()))
                    << what << ", tile " << tile;
                ASSERT_EQ(std::memcmp(streamedBins.binned(tile).data(),
                                      storedBins.binned(tile).data(), e.size() * sizeof(BinRecord)),
                          0)
                    << what << ", tile " << tile;
            }
            entries += storedBins.entries();
            ++cases;
        }
    }
    EXPECT_EQ(cases, 6);
    EXPECT_GT(entries, 50000u);
}

} // namespace
} // namespace sightline

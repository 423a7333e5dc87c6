// The polygon pipeline's hand-over of SIMD batches as rows only (ProjectedSink::laneRows, where
// the pipeline does not store its triangles): every triangle a storing pipeline writes reaches
// the sink once, either as lane rows (x, y, z of each corner, the depth plane, with its source
// and material) or through chunk(), bit for bit the stored one; and the rows offered to lanes()
// carry the same z and depth plane as the triangles beside them.
#include "PipelineTriangles.h"

#include "bench/Sweep.h"
#include "core/scene/SceneLoader.h"
#include "hsr/PolygonPipeline.h"
#include "tests/PipelineView.h"

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <vector>

namespace sightline {
namespace {

// Rebuilds every triangle it is given at its frame index: from laneRows' rows (objectId from
// the scene triangle of its source) or from chunk()'s triangles; `takeRows` false: declines
// the rows, and checks lanes()' rows against the triangles instead.
class RowSink final : public ProjectedSink {
public:
    RowSink(const PolygonPipeline& pipeline, bool takeRows)
        : m_pipeline(pipeline), m_takeRows(takeRows) {}
    void begin(std::size_t total) override {
        triangles.assign(total, ProjectedTriangle{});
        given.assign(total, 0);
    }
    void chunk(const ProjectedTriangle* t, std::size_t first, std::size_t count) override {
        for (std::size_t i = 0; i < count; ++i) {
            take(t[i], first + i);
        }
    }
    bool lanes(const ProjectedTriangle* t, std::size_t first, int count,
               const double (*raster)[8]) override {
        for (int l = 0; l < count; ++l) {
            for (int k = 0; k < 3; ++k) {
                mismatches += raster[3 * k + 2][l] != t[l].raster[k].z ? 1u : 0u;
            }
            mismatches += raster[9][l] != t[l].invZ.a ? 1u : 0u;
            mismatches += raster[10][l] != t[l].invZ.b ? 1u : 0u;
            mismatches += raster[11][l] != t[l].invZ.c ? 1u : 0u;
            take(t[l], first + std::size_t(l));
            ++laneTriangles;
        }
        return true;
    }
    bool laneRows(std::size_t first, int count, const double (*rows)[8],
                  const std::uint32_t* sources, const int* materials) override {
        if (!m_takeRows) {
            return false;
        }
        for (int l = 0; l < count; ++l) {
            ProjectedTriangle p{};
            for (int k = 0; k < 3; ++k) {
                p.raster[k] = Vec3d(rows[3 * k][l], rows[3 * k + 1][l], rows[3 * k + 2][l]);
            }
            p.invZ = {rows[9][l], rows[10][l], rows[11][l]};
            p.source = sources[l];
            p.objectId = m_pipeline.sceneTriangles()[sources[l]].objectId;
            p.material = materials[l];
            take(p, first + std::size_t(l));
            ++rowTriangles;
        }
        return true;
    }

    std::vector<ProjectedTriangle> triangles;
    std::vector<int> given;
    // Called on every pipeline thread at once: the counts are atomic.
    std::atomic<std::size_t> rowTriangles = 0, laneTriangles = 0, mismatches = 0;

private:
    void take(const ProjectedTriangle& t, std::size_t at) {
        triangles[at] = t;
        ++given[at];
    }
    const PolygonPipeline& m_pipeline;
    bool m_takeRows;
};

TEST(HsrPipelineRows, SinkTakingTheRowsGetsTheStoredTriangles) {
    const int width = 320, height = 240;
    const Scene bunny = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/bunny.json");
    std::vector<PipelineView> views;
    views.push_back({bunny, 1.0, "bunny"});
    views.push_back({bunny, 0.08, "bunny close"}); // near and side planes clip
    views.push_back(
        {generateNamedScene({SweepGenerator::Triangles, 30011}, width, height), 0.3, "soup close"});
    int cases = 0;
    std::size_t rowTriangles = 0, laneTriangles = 0, fans = 0;
    for (const PipelineView& view : views) {
        CameraDesc desc = view.camera();
        const Camera camera(desc, width, height);
        for (const int threads : {1, 2}) {
            for (const bool takeRows : {true, false}) {
                const std::string what = view.name + ", threads " + std::to_string(threads) +
                                         (takeRows ? ", rows" : ", lanes");
                PolygonPipeline stored, streamed;
                for (PolygonPipeline* p : {&stored, &streamed}) {
                    p->setScene(view.scene, {});
                    p->setThreads(threads);
                }
                streamed.setStoreTriangles(false);
                RowSink sink(streamed, takeRows);
                FrameStats a, b;
                stored.run(camera, a);
                // Twice: the second frame reuses every array and the window.
                streamed.run(camera, b, &sink);
                streamed.run(camera, b, &sink);
                const std::vector<ProjectedTriangle>& expected = stored.triangles();
                ASSERT_GT(expected.size(), 1000u) << what;
                EXPECT_EQ(streamed.sources(), stored.sources()) << what;
                expectSameProjected(expected, sink.triangles, what);
                for (std::size_t i = 0; i < expected.size(); ++i) {
                    ASSERT_EQ(sink.given[i], 1) << what << " " << i;
                }
                EXPECT_EQ(sink.mismatches, 0u) << what;
                if (takeRows) {
                    EXPECT_EQ(sink.laneTriangles, 0u) << what; // lanes() is not offered them
                }
                rowTriangles += sink.rowTriangles;
                laneTriangles += sink.laneTriangles;
                for (std::size_t i = 1; i < expected.size(); ++i) {
                    fans += expected[i].source == expected[i - 1].source ? 1 : 0;
                }
                ++cases;
            }
        }
    }
    EXPECT_EQ(cases, 12);
    if (rowTriangles == 0 && laneTriangles == 0) {
        GTEST_SKIP() << "no SIMD stages in this build";
    }
    EXPECT_GT(rowTriangles, 50000u);  // SIMD batches went through laneRows()
    EXPECT_GT(laneTriangles, 50000u); // and, declined, through lanes()
    EXPECT_GT(fans, 100u);            // clipped triangles' fans went through chunk() between
}

} // namespace
} // namespace sightline

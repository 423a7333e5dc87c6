// The AVX-512 classification's outcodes (hsr/PolygonPipeline.cpp, classifySimd: the least and
// the greatest of the clip-plane distances instead of one compare per distance) against the
// scalar loop's decisions (setSimd(false): one compare per corner and plane, as written in
// #18's outcode test) where they are hardest to get equal: corners at the eye (+0 and −0 in
// every coordinate), on the plane z = 0 through it and on the planes x = 0 and y = 0, corners
// with a NaN or an infinite coordinate (dropped by both whatever their outcodes: their plane's
// d is not finite), corners at ±1e30, and many triangles straddling the side and near planes.
// The same projected triangles bit for bit, hence the same decisions: kept or not, wholly
// inside or clipped.
#include "hsr/PolygonPipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace sightline {
namespace {

// Coordinate `value` of a corner, or (one time in 41 each) +0, −0, ±1e30, or
// ±∞ or NaN (one time in 41 between them).
float hardValue(std::mt19937& rng, float value) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const float nonFinite[] = {kInf, -kInf, std::numeric_limits<float>::quiet_NaN()};
    switch (std::uniform_int_distribution<int>(0, 40)(rng)) {
    case 0:
        return 0.0f;
    case 1:
        return -0.0f;
    case 2:
        return 1e30f;
    case 3:
        return -1e30f;
    case 4:
        return nonFinite[rng() % 3];
    default:
        return value;
    }
}

TEST(HsrPipelineOutcodes, SimdOutcodesDecideAsTheScalarLoopOnZerosPlanesAndNonFiniteCorners) {
    Scene scene;
    scene.width = 160;
    scene.height = 120;
    scene.camera.eye = {0, 0, 0};
    scene.camera.lookAt = {0, 0, 1};
    scene.camera.fovY = 60;
    scene.materials.push_back(Material{});
    std::mt19937 rng(41);
    std::uniform_real_distribution<float> spread(-2, 2), depth(-0.5f, 3);
    std::vector<SceneTriangle> triangles;
    int nonFinite = 0;
    for (int i = 0; i < 4005; ++i) {
        SceneTriangle t{};
        bool finite = true;
        for (int k = 0; k < 3; ++k) {
            // A corner somewhere around the view (many beyond the sides, some behind the
            // eye), its coordinates replaced by hard values now and then.
            const float z = depth(rng);
            Vec3f p(spread(rng) * (z + 0.5f), spread(rng) * (z + 0.5f), z);
            for (int a = 0; a < 3; ++a) {
                p[a] = hardValue(rng, p[a]);
                finite = finite && std::isfinite(p[a]);
            }
            t.position[k] = p;
        }
        nonFinite += finite ? 0 : 1;
        t.objectId = 1;
        triangles.push_back(t);
    }
    const Camera camera(scene.camera, scene.width, scene.height);
    int cases = 0;
    std::size_t shownTotal = 0, clippedTotal = 0, droppedTotal = 0;
    for (const int threads : {1, 2}) {
        PolygonPipeline simd, scalar;
        for (PolygonPipeline* p : {&simd, &scalar}) {
            p->setTriangles(scene, triangles);
            p->setThreads(threads);
        }
        scalar.setSimd(false);
        FrameStats a, b;
        simd.run(camera, a);
        scalar.run(camera, b);
        const std::string what = "threads " + std::to_string(threads);
        // Bit for bit (clipping a corner at 1e30 can leave a NaN raster coordinate, the same
        // in both, which compares unequal as a number).
        ASSERT_EQ(simd.triangles().size(), scalar.triangles().size()) << what;
        ASSERT_EQ(simd.sources(), scalar.sources()) << what;
        for (std::size_t i = 0; i < scalar.triangles().size(); ++i) {
            const ProjectedTriangle& e = scalar.triangles()[i];
            const ProjectedTriangle& g = simd.triangles()[i];
            ASSERT_EQ(std::memcmp(&g.raster, &e.raster, sizeof e.raster), 0) << what << " " << i;
            ASSERT_EQ(std::memcmp(&g.invZ, &e.invZ, sizeof e.invZ), 0) << what << " " << i;
            ASSERT_EQ(g.source, e.source) << what << " " << i;
            ASSERT_EQ(g.objectId, e.objectId) << what << " " << i;
            ASSERT_EQ(g.material, e.material) << what << " " << i;
        }
        const std::set<std::uint32_t> shown(scalar.sources().begin(), scalar.sources().end());
        for (const std::uint32_t s : shown) {
            for (const Vec3f& p : triangles[s].position) {
                ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
                    << what << ", triangle " << s;
            }
        }
        shownTotal += shown.size();
        clippedTotal += scalar.triangles().size() - shown.size();
        droppedTotal += triangles.size() - shown.size();
        ++cases;
    }
    EXPECT_EQ(cases, 2);
    EXPECT_GT(nonFinite, 500);      // about a fifth of the triangles
    EXPECT_GT(shownTotal, 1000u);   // kept, wholly inside or clipped
    EXPECT_GT(clippedTotal, 500u);  // fan pieces beyond the first of clipped triangles
    EXPECT_GT(droppedTotal, 1000u); // outside a plane, edge-on or not finite
}

} // namespace
} // namespace sightline

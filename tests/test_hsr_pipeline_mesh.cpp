// The polygon pipeline on meshes (hsr/PolygonPipeline.h): the SIMD stages read every
// triangle's world corners from the per-scene corner array in triangle order; the scalar
// stages (setSimd(false)) transform each shared vertex once into the per-vertex camera array
// and read the corners through the index, the code the SIMD stages replaced for meshes. The two
// must give the same projected triangles bit for bit, and each triangle's 1/z plane must give
// its own vertices' depths (an oracle independent of both), on random meshes around the eye (near
// and side planes clipping, triangles culled between kept ones, edge-on triangles through the
// eye, several objects, counts that are not a multiple of eight).
#include "hsr/PolygonPipeline.h"
#include "tests/PipelineTriangles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace sightline {
namespace {

// A random height field of `side` × `side` shared vertices over x in [−4, 4], z in [−2, 6]
// (the eye at the origin looks along +z), two triangles a cell; `flatRows` rows from the middle
// on at y = 0 exactly, so the triangles between them lie in a plane through the eye (edge-on).
// `shuffled`: the triangles listed in random order, so the kept ones of a run are not neighbours in
// memory.
std::shared_ptr<TriangleMesh> randomMesh(std::mt19937& rng, int side, int flatRows, bool shuffled,
                                         double height) {
    auto mesh = std::make_shared<TriangleMesh>();
    std::uniform_real_distribution<double> jitter(-0.4, 0.4), y(-height, height);
    for (int j = 0; j < side; ++j) {
        for (int i = 0; i < side; ++i) {
            const double step = 8.0 / (side - 1);
            const bool flat = j >= side / 2 && j < side / 2 + flatRows;
            mesh->positions.push_back(Vec3f(float(-4 + step * (i + (flat ? 0 : jitter(rng)))),
                                            flat ? 0.0f : float(y(rng)),
                                            float(-2 + step * (j + (flat ? 0 : jitter(rng))))));
        }
    }
    const auto at = [&](int i, int j) { return std::uint32_t(j * side + i); };
    for (int j = 0; j + 1 < side; ++j) {
        for (int i = 0; i + 1 < side; ++i) {
            mesh->triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            mesh->triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
    mesh->triangles.push_back({at(0, 0), at(side - 1, side - 1), at(0, side - 1)}); // odd count
    if (shuffled) {
        std::shuffle(mesh->triangles.begin(), mesh->triangles.end(), rng);
    }
    return mesh;
}

Scene meshScene(std::mt19937& rng, bool shuffled) {
    Scene scene;
    scene.width = 320;
    scene.height = 180;
    scene.camera.eye = {0, 0, 0};
    scene.camera.lookAt = {0, 0, 1};
    scene.camera.fovY = 60;
    scene.materials.push_back(Material{});
    scene.materials.push_back(Material{});
    // Two objects (the second's vertices after the first's in the pipeline), sizes whose
    // triangle counts are not multiples of eight.
    const int sides[2] = {47, 38};
    for (int o = 0; o < 2; ++o) {
        SceneObject object;
        object.shape =
            MeshShape{randomMesh(rng, sides[o], o == 0 ? 3 : 0, shuffled, o == 0 ? 1.0 : 3.0),
                      "random", o == 1};
        object.material = o;
        object.name = "mesh " + std::to_string(o);
        scene.objects.push_back(std::move(object));
    }
    return scene;
}

TEST(HsrPipelineMesh, CornerArrayGivesThePerVertexTriangles) {
    std::mt19937 rng(2026);
    int cases = 0;
    std::size_t clipped = 0, dropped = 0, kept = 0, planes = 0;
    for (const bool shuffled : {false, true}) {
        const Scene scene = meshScene(rng, shuffled);
        // Looking along +z from the origin, then turned and moved so other planes clip.
        std::vector<CameraDesc> views(3, scene.camera);
        views[1].lookAt = {0.7, -0.3, 1};
        views[2].eye = {0.3, 1.5, -3};
        views[2].lookAt = {0, 0, 2};
        for (const CameraDesc& desc : views) {
            const Camera camera(desc, scene.width, scene.height);
            for (const int threads : {1, 2}) {
                const std::string what = std::string(shuffled ? "shuffled" : "in grid order") +
                                         ", view " + std::to_string(&desc - views.data()) +
                                         ", threads " + std::to_string(threads);
                PolygonPipeline simd, scalar;
                for (PolygonPipeline* p : {&simd, &scalar}) {
                    p->setScene(scene, {});
                    p->setThreads(threads);
                }
                scalar.setSimd(false);
                ASSERT_FALSE(simd.soupInOrder()) << what;
                ASSERT_EQ(simd.cornerBytes(), 3 * sizeof(Vec3f) * simd.sceneTriangles().size());
                FrameStats a, b;
                simd.run(camera, a);
                scalar.run(camera, b);
                ASSERT_GT(scalar.triangles().size(), 300u) << what;
                expectSameTriangles(scalar, simd, what);
                // Independently of both: each triangle's 1/z plane gives its own vertices'
                // depths (the plane of the source triangle, which its clipped pieces lie in);
                // not for triangles seen edge-on within rounding (screen area under 0.01
                // pixel: no pixel centre to cover, and the plane is ill-conditioned).
                for (const ProjectedTriangle& t : simd.triangles()) {
                    const Vec3d e1 = t.raster[1] - t.raster[0], e2 = t.raster[2] - t.raster[0];
                    if (std::abs(e1.x * e2.y - e1.y * e2.x) < 0.02) {
                        continue;
                    }
                    for (int k = 0; k < 3; ++k) {
                        const Vec3d& r = t.raster[k];
                        ASSERT_NEAR(t.invZ.at(r.x, r.y) * r.z, 1.0, 1e-9) << what;
                    }
                    ++planes;
                }
                std::set<std::uint32_t> shown(scalar.sources().begin(), scalar.sources().end());
                clipped += scalar.triangles().size() - shown.size();
                dropped += scalar.sceneTriangles().size() - shown.size();
                kept += shown.size();
                // A second frame through the same arrays gives the same again.
                simd.run(camera, a);
                expectSameTriangles(scalar, simd, what + ", second frame");
                ++cases;
            }
        }
    }
    EXPECT_EQ(cases, 12);
    EXPECT_GT(clipped, 500u);  // fan pieces: near and side planes cut triangles
    EXPECT_GT(dropped, 5000u); // outside the view, behind the eye, or edge-on
    EXPECT_GT(kept, 20000u);
    EXPECT_GT(planes, 20000u);
}

// The edge-on triangles (the flat rows at y = 0, in a plane through the eye) are dropped by the
// SIMD stages as by the scalar ones: none of them is projected when the eye looks along +z.
TEST(HsrPipelineMesh, TrianglesThroughTheEyeAreDropped) {
    std::mt19937 rng(7);
    const Scene scene = meshScene(rng, false);
    const Camera camera(scene.camera, scene.width, scene.height);
    PolygonPipeline pipeline;
    pipeline.setScene(scene, {});
    FrameStats stats;
    pipeline.run(camera, stats);
    std::size_t flat = 0, projected = 0;
    for (std::size_t t = 0; t < pipeline.sceneTriangles().size(); ++t) {
        const SceneTriangle& s = pipeline.sceneTriangles()[t];
        flat += s.position[0].y == 0 && s.position[1].y == 0 && s.position[2].y == 0 ? 1 : 0;
    }
    for (const std::uint32_t s : pipeline.sources()) {
        const SceneTriangle& t = pipeline.sceneTriangles()[s];
        ASSERT_FALSE(t.position[0].y == 0 && t.position[1].y == 0 && t.position[2].y == 0) << s;
        ++projected;
    }
    EXPECT_GT(flat, 100u);
    EXPECT_GT(projected, 1000u);
}

} // namespace
} // namespace sightline

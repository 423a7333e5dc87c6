// tessellateScene (core/geometry/SceneTessellation.h) against the policy as the header states
// it, recomputed here by hand from the scene's numbers: one mesh per object in order with
// objectId = index + 1, the plane polygon spanning the stated cube, the sphere within the asked
// chord error of the exact sphere (distance |‖p − c‖ − r| at points all over every triangle),
// and finite vertices everywhere.
#include "core/geometry/SceneTessellation.h"
#include "core/scene/SceneLoader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace sightline {
namespace {

// Camera eye (0, 2, -6); sphere centre (1, 1, 0) radius 1 (bounds [0, 2]×[0, 2]×[−1, 1]);
// box [−3, −1]×[0, 1]×[2, 3]; an ellipsoid x² + 4y² + 4z² = 1 moved by (0, 3, 0). The bounded
// box with the eye: [−3, 2]×[0, 3.5]×[−6, 3], diagonal √(25 + 12.25 + 81) = √118.25.
constexpr const char* kScene = R"({
  "format": "sightline-scene/1",
  "camera": { "eye": [0, 2, -6], "look_at": [0, 1, 0], "up": [0, 1, 0], "fov_y": 45 },
  "lights": [ { "type": "point", "position": [0, 10, 0] } ],
  "objects": [
    { "type": "plane", "normal": [0, 1, 0], "offset": 0 },
    { "type": "sphere", "center": [1, 1, 0], "radius": 1 },
    { "type": "box", "min": [-3, 0, 2], "max": [-1, 1, 3] },
    { "type": "quadric", "coefficients": [1, 4, 4, 0, 0, 0, 0, 0, 0, -1],
      "bounds": { "min": [-1, -0.5, -0.5], "max": [1, 0.5, 0.5] },
      "transform": [ { "translate": [0, 3, 0] } ] } ] })";

Scene testScene() {
    return loadSceneFromText(kScene, "tessellation.json");
}

bool allFinite(const TriangleMesh& m) {
    return std::all_of(m.positions.begin(), m.positions.end(), [](const Vec3f& p) {
        return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    });
}

// The largest |‖p − c‖ − r| over the points (i·a + j·b + l·c)/k of every triangle.
double maxSphereDistance(const TriangleMesh& m, const Vec3d& center, double radius, int k) {
    double worst = 0;
    for (const auto& tri : m.triangles) {
        const Vec3d a(m.positions[tri[0]]), b(m.positions[tri[1]]), c(m.positions[tri[2]]);
        for (int i = 0; i <= k; ++i) {
            for (int j = 0; i + j <= k; ++j) {
                const Vec3d p = (double(i) * a + double(j) * b + double(k - i - j) * c) / double(k);
                worst = std::max(worst, std::abs(glm::length(p - center) - radius));
            }
        }
    }
    return worst;
}

TEST(SceneTessellation, OneMeshPerObjectInOrder) {
    const Scene scene = testScene();
    const std::vector<TessellatedObject> objects = tessellateScene(scene);
    ASSERT_EQ(objects.size(), 4u);
    for (std::size_t i = 0; i < objects.size(); ++i) {
        EXPECT_EQ(objects[i].objectId, i + 1);
        EXPECT_GT(objects[i].mesh.triangleCount(), 0u) << i;
        EXPECT_TRUE(allFinite(objects[i].mesh)) << i;
    }
    EXPECT_EQ(objects[2].mesh.triangleCount(), 12u); // the box: six faces, two triangles each
    // Exact shapes carry no chord error; curved ones 1e-3 of their world-bounds diagonal.
    EXPECT_EQ(objects[0].chordError, 0.0);
    EXPECT_EQ(objects[2].chordError, 0.0);
    EXPECT_DOUBLE_EQ(objects[1].chordError, 1e-3 * std::sqrt(12.0));
    EXPECT_DOUBLE_EQ(objects[3].chordError, 1e-3 * std::sqrt(4.0 + 1.0 + 1.0));
    // The box's vertices are its corners.
    const Box3d box = objects[2].mesh.bounds();
    EXPECT_EQ(box.min, Vec3d(-3, 0, 2));
    EXPECT_EQ(box.max, Vec3d(-1, 1, 3));
}

TEST(SceneTessellation, PlaneSpansTheStatedCube) {
    const Scene scene = testScene();
    const double reach = 1e3 * std::sqrt(118.25);
    const Vec3d centre(-0.5, 1.75, -1.5);
    const Box3d cube = planeClipExtent(scene);
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(cube.min[a], centre[a] - reach, 1e-9 * reach);
        EXPECT_NEAR(cube.max[a], centre[a] + reach, 1e-9 * reach);
    }
    // y = 0 cuts the cube in the square [cx ± reach] × [cz ± reach].
    const std::vector<TessellatedObject> objects = tessellateScene(scene);
    const TriangleMesh& plane = objects[0].mesh;
    const Box3d b = plane.bounds();
    const double tol = 1e-6 * reach; // float vertices
    EXPECT_NEAR(b.min.x, centre.x - reach, tol);
    EXPECT_NEAR(b.max.x, centre.x + reach, tol);
    EXPECT_NEAR(b.min.z, centre.z - reach, tol);
    EXPECT_NEAR(b.max.z, centre.z + reach, tol);
    EXPECT_EQ(b.min.y, 0.0);
    EXPECT_EQ(b.max.y, 0.0);
    double area = 0;
    for (std::size_t t = 0; t < plane.triangleCount(); ++t) {
        const auto& tri = plane.triangles[t];
        const Vec3d p0(plane.positions[tri[0]]);
        area += 0.5 * glm::length(glm::cross(Vec3d(plane.positions[tri[1]]) - p0,
                                             Vec3d(plane.positions[tri[2]]) - p0));
    }
    EXPECT_NEAR(area, 4 * reach * reach, 1e-5 * reach * reach);
}

TEST(SceneTessellation, PlaneCubeHasAMinimumSize) {
    // A plane alone, the eye at the origin: the bounded box is one point, the cube half-edge 1e3.
    const Scene scene = loadSceneFromText(R"({
      "format": "sightline-scene/1",
      "camera": { "eye": [0, 0, 0], "look_at": [0, 0, 1], "up": [0, 1, 0], "fov_y": 45 },
      "objects": [ { "type": "plane", "normal": [0, 0, 1], "offset": 5 } ] })",
                                          "plane.json");
    const Box3d b = tessellateScene(scene)[0].mesh.bounds();
    EXPECT_NEAR(b.min.x, -1e3, 1e-3);
    EXPECT_NEAR(b.max.x, 1e3, 1e-3);
    EXPECT_NEAR(b.min.y, -1e3, 1e-3);
    EXPECT_NEAR(b.max.y, 1e3, 1e-3);
    EXPECT_EQ(b.min.z, 5.0);
}

TEST(SceneTessellation, DefaultChordErrorHolds) {
    const TessellatedObject sphere = tessellateScene(testScene())[1];
    const double d = maxSphereDistance(sphere.mesh, Vec3d(1, 1, 0), 1, 8);
    EXPECT_LE(d, 1e-3 * std::sqrt(12.0));
}

TEST(SceneTessellation, AbsoluteChordErrorOverridesTheDefault) {
    const Scene scene = testScene();
    const std::size_t fine = tessellateScene(scene)[1].mesh.triangleCount();
    int cases = 0;
    for (double e : {0.2, 0.05, 0.01}) {
        TessellationPolicy policy;
        policy.absoluteChordError = e;
        const std::vector<TessellatedObject> objects = tessellateScene(scene, policy);
        ASSERT_EQ(objects.size(), 4u);
        EXPECT_EQ(objects[1].chordError, e);
        EXPECT_EQ(objects[3].chordError, e);
        EXPECT_EQ(objects[2].chordError, 0.0); // the box stays exact
        const TriangleMesh& mesh = objects[1].mesh;
        EXPECT_TRUE(allFinite(mesh));
        EXPECT_LE(maxSphereDistance(mesh, Vec3d(1, 1, 0), 1, 8), e) << e;
        // Coarser than the default 0.0035 asks for: the override took effect.
        EXPECT_LT(mesh.triangleCount(), fine) << e;
        ++cases;
    }
    EXPECT_EQ(cases, 3);
}

TEST(SceneTessellation, BadAbsoluteChordErrorThrows) {
    TessellationPolicy policy;
    policy.absoluteChordError = 0.0;
    EXPECT_THROW(tessellateScene(testScene(), policy), std::invalid_argument);
    policy.absoluteChordError = -1.0;
    EXPECT_THROW(tessellateScene(testScene(), policy), std::invalid_argument);
}

} // namespace
} // namespace sightline

// The scene loader on valid input (docs/scene-format.md): every field of a
// complete scene lands in the Scene model with the right value, defaults are the documented
// ones, transforms apply first to last, meshes load relative to the scene file and are shared.
#include "core/math/Camera.h"
#include "core/scene/SceneError.h"
#include "core/scene/SceneLoader.h"

#include "tests/TempDirTest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <unistd.h>

namespace sightline {
namespace {

namespace fs = std::filesystem;

constexpr double kEps = 1e-12;

void expectVec(const Vec3d& actual, const Vec3d& expected, double eps = kEps) {
    EXPECT_NEAR(actual.x, expected.x, eps) << "x";
    EXPECT_NEAR(actual.y, expected.y, eps) << "y";
    EXPECT_NEAR(actual.z, expected.z, eps) << "z";
}

void expectVecF(const Vec3f& actual, const Vec3f& expected, float eps = 1e-6f) {
    EXPECT_NEAR(actual.x, expected.x, eps) << "x";
    EXPECT_NEAR(actual.y, expected.y, eps) << "y";
    EXPECT_NEAR(actual.z, expected.z, eps) << "z";
}

const Material& materialNamed(const Scene& scene, const std::string& name) {
    const auto it = std::find_if(scene.materials.begin(), scene.materials.end(),
                                 [&](const Material& m) { return m.name == name; });
    if (it == scene.materials.end()) {
        throw std::runtime_error("no material named " + name);
    }
    return *it;
}

const std::string& materialNameOf(const Scene& scene, const SceneObject& object) {
    return scene.materials.at(std::size_t(object.material)).name;
}

// The documented defaults of a material (docs/scene-format.md), written out.
void expectDefaultMaterial(const Material& m) {
    expectVec(m.color, Vec3d(1, 1, 1));
    EXPECT_DOUBLE_EQ(m.ka, 0.1);
    EXPECT_DOUBLE_EQ(m.kd, 0.7);
    EXPECT_DOUBLE_EQ(m.ks, 0);
    EXPECT_DOUBLE_EQ(m.shininess, 32);
    EXPECT_DOUBLE_EQ(m.reflect, 0);
    EXPECT_DOUBLE_EQ(m.transmit, 0);
    EXPECT_DOUBLE_EQ(m.ior, 1);
    EXPECT_FALSE(m.pattern.has_value());
}

// Two triangles of the unit square in z = 0, wound counter-clockwise seen from +z.
const char* const kSquareObj = "v 0 0 0\n"
                               "v 1 0 0\n"
                               "v 0 1 0\n"
                               "v 1 1 0\n"
                               "f 1 2 3\n"
                               "f 2 4 3\n";

class SceneLoaderTest : public sightline::test::TempDirTest {
protected:
    void write(const fs::path& relative, const std::string& text) {
        const fs::path path = dir() / relative;
        fs::create_directories(path.parent_path());
        std::ofstream out(path, std::ios::binary);
        out << text;
        ASSERT_TRUE(out.good());
    }

    // A scene with the given camera-less remainder; the camera is a plain valid one.
    static std::string minimal(const std::string& objects = "[]", const std::string& extra = "") {
        return R"({"format": "sightline-scene/1",
                   "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]},)" +
               extra + R"("objects": )" + objects + "}";
    }
};

// ---------------------------------------------------------------------------------------------
// A complete scene: every field

const char* const kCompleteScene = R"({
  "format": "sightline-scene/1",
  "image": { "width": 320, "height": 200 },
  "camera": { "eye": [1, 2, -10], "look_at": [0, 1, 0], "up": [0, 2, 0.5], "fov_y": 50 },
  "background": [0.1, 0.15, 0.3],
  "ambient": [0.5, 0.6, 0.7],
  "max_depth": 7,
  "lights": [
    { "type": "point", "position": [-8, 12, -6], "color": [0.8, 0.7, 0.6] },
    { "position": [1, 2, 3] }
  ],
  "materials": {
    "red":   { "color": [0.9, 0.2, 0.2], "ka": 0.2, "kd": 0.6, "ks": 0.5, "shininess": 60,
               "reflect": 0.3, "transmit": 0.25, "ior": 1.33 },
    "plain": {},
    "floor": { "pattern": { "type": "checker", "colors": [[0.9, 0.8, 0.7], [0.1, 0.2, 0.3]],
                            "size": 2 }, "kd": 0.8 },
    "tiles": { "pattern": { "type": "checker", "colors": [[1, 0, 0], [0, 0, 1]] } }
  },
  "objects": [
    { "type": "plane", "name": "floor", "normal": [0, 2, 0], "offset": 3, "material": "floor" },
    { "type": "sphere", "name": "ball", "center": [-2.5, 1, 0.5], "radius": 1.5,
      "material": "red" },
    { "type": "sphere", "radius": 2 },
    { "type": "box", "min": [-1, 0, -3], "max": [0.5, 1.5, -1.5], "material": "plain",
      "transform": [ { "rotate": { "axis": [0, 1, 0], "deg": 30 } } ] },
    { "type": "quadric", "coefficients": [1, -1, 1, 0.5, 0.25, 0.125, 1, 2, 3, -0.25],
      "bounds": { "min": [-1, -2, -3], "max": [1, 2, 3] }, "material": "tiles",
      "transform": [ { "scale": 0.7 }, { "translate": [1.6, 1.2, -2.5] } ] },
    { "type": "mesh", "file": "models/square.obj", "material": "red" },
    { "type": "mesh", "file": "models/square.obj", "smooth": false }
  ]
})";

TEST_F(SceneLoaderTest, CompleteSceneTopLevelAndCamera) {
    write("models/square.obj", kSquareObj);
    const fs::path path = dir() / "complete.json";
    write("complete.json", kCompleteScene);
    const Scene scene = loadScene(path);

    EXPECT_EQ(scene.source, path);
    EXPECT_EQ(scene.width, 320);
    EXPECT_EQ(scene.height, 200);
    expectVec(scene.camera.eye, Vec3d(1, 2, -10));
    expectVec(scene.camera.lookAt, Vec3d(0, 1, 0));
    expectVec(scene.camera.up, Vec3d(0, 2, 0.5)); // as written: the camera orthonormalises
    EXPECT_DOUBLE_EQ(scene.camera.fovY, 50);
    expectVec(scene.background, Vec3d(0.1, 0.15, 0.3));
    expectVec(scene.ambient, Vec3d(0.5, 0.6, 0.7));
    EXPECT_EQ(scene.maxDepth, 7);

    ASSERT_EQ(scene.lights.size(), 2u);
    expectVec(scene.lights[0].position, Vec3d(-8, 12, -6));
    expectVec(scene.lights[0].color, Vec3d(0.8, 0.7, 0.6));
    expectVec(scene.lights[1].position, Vec3d(1, 2, 3));
    expectVec(scene.lights[1].color, Vec3d(1, 1, 1)); // color defaults to white
}

TEST_F(SceneLoaderTest, CompleteSceneMaterials) {
    write("models/square.obj", kSquareObj);
    const Scene scene = loadSceneFromText(kCompleteScene, dir() / "complete.json");

    // Index 0 is the default material, then one per named material.
    ASSERT_EQ(scene.materials.size(), 5u);
    expectDefaultMaterial(scene.materials[0]);

    const Material& red = materialNamed(scene, "red");
    expectVec(red.color, Vec3d(0.9, 0.2, 0.2));
    EXPECT_DOUBLE_EQ(red.ka, 0.2);
    EXPECT_DOUBLE_EQ(red.kd, 0.6);
    EXPECT_DOUBLE_EQ(red.ks, 0.5);
    EXPECT_DOUBLE_EQ(red.shininess, 60);
    EXPECT_DOUBLE_EQ(red.reflect, 0.3);
    EXPECT_DOUBLE_EQ(red.transmit, 0.25);
    EXPECT_DOUBLE_EQ(red.ior, 1.33);
    EXPECT_FALSE(red.pattern.has_value());

    expectDefaultMaterial(materialNamed(scene, "plain"));

    const Material& floor = materialNamed(scene, "floor");
    ASSERT_TRUE(floor.pattern.has_value());
    expectVec(floor.pattern->colors[0], Vec3d(0.9, 0.8, 0.7));
    expectVec(floor.pattern->colors[1], Vec3d(0.1, 0.2, 0.3));
    EXPECT_DOUBLE_EQ(floor.pattern->size, 2);
    EXPECT_DOUBLE_EQ(floor.kd, 0.8);
    EXPECT_DOUBLE_EQ(floor.ka, 0.1); // the rest are defaults
    EXPECT_DOUBLE_EQ(floor.shininess, 32);

    const Material& tiles = materialNamed(scene, "tiles");
    ASSERT_TRUE(tiles.pattern.has_value());
    expectVec(tiles.pattern->colors[0], Vec3d(1, 0, 0));
    expectVec(tiles.pattern->colors[1], Vec3d(0, 0, 1));
    EXPECT_DOUBLE_EQ(tiles.pattern->size, 1); // size defaults to 1
    // The pattern replaces the colour: cells of edge 1 alternate (normal +y, so the sample point
    // steps a thousandth of a cell down, well inside each cell).
    expectVec(tiles.colorAt(Vec3d(0.5, 0.5, 0.5), Vec3d(0, 1, 0)), Vec3d(1, 0, 0));
    expectVec(tiles.colorAt(Vec3d(1.5, 0.5, 0.5), Vec3d(0, 1, 0)), Vec3d(0, 0, 1));
}

TEST_F(SceneLoaderTest, CompleteSceneObjects) {
    write("models/square.obj", kSquareObj);
    const Scene scene = loadSceneFromText(kCompleteScene, dir() / "complete.json");
    ASSERT_EQ(scene.objects.size(), 7u);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        EXPECT_EQ(scene.objects[i].pointer, "/objects/" + std::to_string(i));
    }

    // Plane: the normal normalised, the offset scaled with it.
    const SceneObject& plane = scene.objects[0];
    ASSERT_EQ(plane.kind(), ShapeKind::Plane);
    EXPECT_EQ(plane.name, "floor");
    EXPECT_EQ(materialNameOf(scene, plane), "floor");
    const auto& p = std::get<PlaneShape>(plane.shape);
    expectVec(p.normal, Vec3d(0, 1, 0));
    EXPECT_DOUBLE_EQ(p.offset, 1.5);
    EXPECT_TRUE(plane.renderFromObject.isIdentity());
    EXPECT_FALSE(plane.bounded());

    const SceneObject& ball = scene.objects[1];
    ASSERT_EQ(ball.kind(), ShapeKind::Sphere);
    EXPECT_EQ(ball.name, "ball");
    EXPECT_EQ(materialNameOf(scene, ball), "red");
    expectVec(std::get<SphereShape>(ball.shape).center, Vec3d(-2.5, 1, 0.5));
    EXPECT_DOUBLE_EQ(std::get<SphereShape>(ball.shape).radius, 1.5);

    // Defaults: centre at the origin, no name, the default material, no transform.
    const SceneObject& bare = scene.objects[2];
    ASSERT_EQ(bare.kind(), ShapeKind::Sphere);
    EXPECT_EQ(bare.name, "");
    EXPECT_EQ(bare.material, 0);
    expectVec(std::get<SphereShape>(bare.shape).center, Vec3d(0, 0, 0));
    EXPECT_DOUBLE_EQ(std::get<SphereShape>(bare.shape).radius, 2);
    EXPECT_TRUE(bare.renderFromObject.isIdentity());

    const SceneObject& box = scene.objects[3];
    ASSERT_EQ(box.kind(), ShapeKind::Box);
    EXPECT_EQ(materialNameOf(scene, box), "plain");
    expectVec(std::get<BoxShape>(box.shape).box.min, Vec3d(-1, 0, -3));
    expectVec(std::get<BoxShape>(box.shape).box.max, Vec3d(0.5, 1.5, -1.5));
    // Right-handed 30° about +y: (1, 0, 0) -> (cos 30°, 0, -sin 30°).
    expectVec(box.renderFromObject.point(Vec3d(1, 0, 0)), Vec3d(std::sqrt(3.0) / 2, 0, -0.5),
              1e-12);

    const SceneObject& quadric = scene.objects[4];
    ASSERT_EQ(quadric.kind(), ShapeKind::Quadric);
    EXPECT_EQ(materialNameOf(scene, quadric), "tiles");
    const auto& q = std::get<QuadricShape>(quadric.shape);
    const std::array<double, 10> expected{1, -1, 1, 0.5, 0.25, 0.125, 1, 2, 3, -0.25};
    for (std::size_t i = 0; i < 10; ++i) {
        EXPECT_DOUBLE_EQ(q.coefficients[i], expected[i]) << "coefficient " << i;
    }
    expectVec(q.bounds.min, Vec3d(-1, -2, -3));
    expectVec(q.bounds.max, Vec3d(1, 2, 3));
    // Scale 0.7 first, then translate: (1, 1, 1) -> (0.7, 0.7, 0.7) -> (2.3, 1.9, -1.8).
    expectVec(quadric.renderFromObject.point(Vec3d(1, 1, 1)), Vec3d(2.3, 1.9, -1.8), 1e-12);

    const SceneObject& smooth = scene.objects[5];
    ASSERT_EQ(smooth.kind(), ShapeKind::Mesh);
    EXPECT_EQ(materialNameOf(scene, smooth), "red");
    const auto& ms = std::get<MeshShape>(smooth.shape);
    EXPECT_EQ(ms.file, fs::path("models/square.obj"));
    EXPECT_TRUE(ms.smooth); // smooth defaults to true
    ASSERT_NE(ms.mesh, nullptr);
    EXPECT_EQ(ms.mesh->triangleCount(), 2u);
    EXPECT_EQ(ms.mesh->positions.size(), 4u);

    const SceneObject& flat = scene.objects[6];
    ASSERT_EQ(flat.kind(), ShapeKind::Mesh);
    EXPECT_FALSE(std::get<MeshShape>(flat.shape).smooth);
}

// ---------------------------------------------------------------------------------------------
// Defaults of a minimal scene

TEST_F(SceneLoaderTest, MinimalSceneGetsTheDocumentedDefaults) {
    const Scene scene = loadSceneFromText(minimal(), dir() / "minimal.json");
    EXPECT_EQ(scene.width, 640);
    EXPECT_EQ(scene.height, 480);
    expectVec(scene.camera.up, Vec3d(0, 1, 0));
    EXPECT_DOUBLE_EQ(scene.camera.fovY, 45);
    expectVec(scene.background, Vec3d(0, 0, 0));
    expectVec(scene.ambient, Vec3d(1, 1, 1));
    EXPECT_EQ(scene.maxDepth, 5);
    EXPECT_TRUE(scene.lights.empty());
    ASSERT_EQ(scene.materials.size(), 1u); // the default one
    expectDefaultMaterial(scene.materials[0]);
    EXPECT_TRUE(scene.objects.empty());
    EXPECT_TRUE(scene.boundedExtent().empty());
}

TEST_F(SceneLoaderTest, ObjectWithoutMaterialUsesTheDefaults) {
    const Scene scene = loadSceneFromText(
        minimal(R"([{"type": "sphere", "radius": 1}])", R"("materials": {"a": {"ka": 0.5}},)"),
        dir() / "s.json");
    ASSERT_EQ(scene.objects.size(), 1u);
    expectDefaultMaterial(scene.materials.at(std::size_t(scene.objects[0].material)));
}

TEST_F(SceneLoaderTest, LimitsAreInclusive) {
    const Scene scene = loadSceneFromText(
        minimal("[]", R"("image": {"width": 16384, "height": 1}, "max_depth": 64,)"),
        dir() / "s.json");
    EXPECT_EQ(scene.width, 16384);
    EXPECT_EQ(scene.height, 1);
    EXPECT_EQ(scene.maxDepth, 64);
    const Scene zero = loadSceneFromText(
        minimal("[]", R"("image": {"width": 8192, "height": 8192}, "max_depth": 0,)"),
        dir() / "s.json");
    EXPECT_EQ(zero.width, 8192);
    EXPECT_EQ(zero.maxDepth, 0);
}

TEST_F(SceneLoaderTest, PlaneNormalIsNormalisedAndOffsetScaled) {
    const Scene scene =
        loadSceneFromText(minimal(R"([{"type": "plane", "normal": [3, 0, 4], "offset": 10},
                    {"type": "plane", "normal": [0, 0, -0.5]}])"),
                          dir() / "s.json");
    ASSERT_EQ(scene.objects.size(), 2u);
    const auto& a = std::get<PlaneShape>(scene.objects[0].shape);
    expectVec(a.normal, Vec3d(0.6, 0, 0.8));
    EXPECT_DOUBLE_EQ(a.offset, 2);
    const auto& b = std::get<PlaneShape>(scene.objects[1].shape);
    expectVec(b.normal, Vec3d(0, 0, -1));
    EXPECT_DOUBLE_EQ(b.offset, 0); // offset defaults to 0
}

TEST_F(SceneLoaderTest, PolyhedronPlanesAreNormalisedWithFacesAndBounds) {
    // A unit cube given with planes of assorted lengths, and a tetrahedron.
    const Scene scene =
        loadSceneFromText(minimal(R"([{"type": "polyhedron", "name": "cube", "material": "m",
                     "planes": [[2, 0, 0, -2], [-1, 0, 0, -1], [0, 3, 0, -3], [0, -1, 0, -1],
                                [0, 0, 0.5, -0.5], [0, 0, -1, -1]],
                     "transform": [{"translate": [1, 2, 3]}]},
                    {"type": "polyhedron",
                     "planes": [[1, 1, 1, -1], [1, -1, -1, -1], [-1, 1, -1, -1], [-1, -1, 1, -1]]}])",
                                  R"("materials": {"m": {}},)"),
                          dir() / "s.json");
    ASSERT_EQ(scene.objects.size(), 2u);
    const SceneObject& cube = scene.objects[0];
    ASSERT_EQ(cube.kind(), ShapeKind::Polyhedron);
    EXPECT_EQ(cube.name, "cube");
    EXPECT_EQ(cube.material, 1);
    const Polyhedron& p = *std::get<PolyhedronShape>(cube.shape).solid;
    ASSERT_EQ(p.planes.size(), 6u);
    for (const Vec4d& plane : p.planes) {
        EXPECT_NEAR(glm::length(Vec3d(plane)), 1, kEps);
        EXPECT_NEAR(plane.w, -1, kEps);
    }
    EXPECT_EQ(p.vertices.size(), 8u);
    for (const auto& face : p.faces) {
        EXPECT_EQ(face.size(), 4u);
    }
    expectVec(cube.objectBounds().min, Vec3d(-1));
    expectVec(cube.objectBounds().max, Vec3d(1));
    expectVec(cube.worldBounds().min, Vec3d(0, 1, 2));
    EXPECT_TRUE(cube.bounded());
    const Polyhedron& tetra = *std::get<PolyhedronShape>(scene.objects[1].shape).solid;
    EXPECT_EQ(tetra.vertices.size(), 4u);
    expectVec(scene.objects[1].objectBounds().min, Vec3d(-1));
    expectVec(scene.objects[1].objectBounds().max, Vec3d(1));
    EXPECT_STREQ(shapeKindName(ShapeKind::Polyhedron), "polyhedron");
}

TEST_F(SceneLoaderTest, HeightfieldIsSampledAtLoad) {
    const Scene scene =
        loadSceneFromText(minimal(R"([{"type": "heightfield", "function": "0.5*sin(x)*cos(z) + pi",
                     "x": [-3, 3], "z": [-1, 2], "samples": [61, 41]}])"),
                          dir() / "s.json");
    ASSERT_EQ(scene.objects.size(), 1u);
    const SceneObject& o = scene.objects[0];
    ASSERT_EQ(o.kind(), ShapeKind::Heightfield);
    const Heightfield& h = *std::get<HeightfieldShape>(o.shape).field;
    EXPECT_EQ(h.function, "0.5*sin(x)*cos(z) + pi");
    EXPECT_EQ(h.nx, 61);
    EXPECT_EQ(h.nz, 41);
    ASSERT_EQ(h.heights.size(), 61u * 41u);
    int checked = 0;
    for (int j = 0; j < 41; ++j) {
        for (int i = 0; i < 61; ++i) {
            const double x = -3 + 6.0 * i / 60, z = -1 + 3.0 * j / 40;
            EXPECT_NEAR(h.height(i, j), 0.5 * std::sin(x) * std::cos(z) + kPi, 1e-12);
            ++checked;
        }
    }
    EXPECT_EQ(checked, 61 * 41);
    EXPECT_EQ(h.x(0), -3);
    EXPECT_EQ(h.x(60), 3);
    EXPECT_EQ(h.z(40), 2);
    // Bounds: the rectangle, and the heights' range (within float rounding).
    EXPECT_EQ(o.objectBounds().min.x, -3);
    EXPECT_EQ(o.objectBounds().max.z, 2);
    EXPECT_NEAR(o.objectBounds().min.y, kPi - 0.5, 2e-3); // f = −0.5 at x = −π/2, z = 0
    EXPECT_LE(o.objectBounds().max.y, kPi + 0.5 + 1e-6);
    EXPECT_STREQ(shapeKindName(ShapeKind::Heightfield), "heightfield");
}

// ---------------------------------------------------------------------------------------------
// Transforms: first to last

Transform transformOf(const std::string& steps, const fs::path& file) {
    const std::string text =
        R"({"format": "sightline-scene/1", "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]},
            "objects": [{"type": "sphere", "radius": 1, "transform": )" +
        steps + "}]}";
    return loadSceneFromText(text, file).objects.at(0).renderFromObject;
}

TEST_F(SceneLoaderTest, TransformStepsApplyFirstToLast) {
    // scale 2: (1,0,0) -> (2,0,0); rotate +90° about y (right-handed: +x -> -z): (0,0,-2);
    // translate: (1,2,1).
    const Transform t = transformOf(R"([{"scale": 2}, {"rotate": {"axis": [0, 1, 0], "deg": 90}},
                                        {"translate": [1, 2, 3]}])",
                                    dir() / "s.json");
    expectVec(t.point(Vec3d(1, 0, 0)), Vec3d(1, 2, 1), 1e-12);
    expectVec(t.point(Vec3d(0, 0, 0)), Vec3d(1, 2, 3), 1e-12);
    expectVec(t.inverse().point(Vec3d(1, 2, 1)), Vec3d(1, 0, 0), 1e-12);
    // Vectors ignore the translation.
    expectVec(t.vector(Vec3d(0, 0, 1)), Vec3d(2, 0, 0), 1e-12);
}

TEST_F(SceneLoaderTest, TransformOrderMatters) {
    const Transform scaleThenMove =
        transformOf(R"([{"scale": 2}, {"translate": [1, 0, 0]}])", dir() / "s.json");
    const Transform moveThenScale =
        transformOf(R"([{"translate": [1, 0, 0]}, {"scale": 2}])", dir() / "s.json");
    expectVec(scaleThenMove.point(Vec3d(0, 0, 0)), Vec3d(1, 0, 0));
    expectVec(moveThenScale.point(Vec3d(0, 0, 0)), Vec3d(2, 0, 0));
}

TEST_F(SceneLoaderTest, TransformVectorScaleAndAxisOfAnyLength) {
    // scale [1, 2, 3]: (1,1,1) -> (1,2,3); rotate 90° about +z (axis given as length 5):
    // +x -> +y, +y -> -x: (-2, 1, 3).
    const Transform t = transformOf(
        R"([{"scale": [1, 2, 3]}, {"rotate": {"axis": [0, 0, 5], "deg": 90}}])", dir() / "s.json");
    expectVec(t.point(Vec3d(1, 1, 1)), Vec3d(-2, 1, 3), 1e-12);
    // A negative scale mirrors.
    const Transform m = transformOf(R"([{"scale": [-1, 1, 1]}])", dir() / "s.json");
    expectVec(m.point(Vec3d(2, 3, 4)), Vec3d(-2, 3, 4));
    // An empty list is the identity.
    EXPECT_TRUE(transformOf("[]", dir() / "s.json").isIdentity());
}

// ---------------------------------------------------------------------------------------------
// Meshes

TEST_F(SceneLoaderTest, MeshIsLoadedRelativeToTheSceneFile) {
    write("sub/models/square.obj", kSquareObj);
    // The scene text is given in memory with a path that does not exist: only its directory
    // matters.
    const Scene scene = loadSceneFromText(
        minimal(R"([{"type": "mesh", "file": "models/square.obj"}])"), dir() / "sub/virtual.json");
    const auto& m = std::get<MeshShape>(scene.objects.at(0).shape);
    ASSERT_NE(m.mesh, nullptr);
    EXPECT_EQ(m.mesh->triangleCount(), 2u);
    const Box3d b = m.mesh->bounds();
    expectVec(b.min, Vec3d(0, 0, 0));
    expectVec(b.max, Vec3d(1, 1, 0));
    // Not relative to the working directory: the same text one directory up finds nothing.
    EXPECT_THROW(loadSceneFromText(minimal(R"([{"type": "mesh", "file": "models/square.obj"}])"),
                                   dir() / "virtual.json"),
                 InputError);
}

TEST_F(SceneLoaderTest, MeshWithAbsolutePath) {
    write("elsewhere/square.obj", kSquareObj);
    const std::string objects =
        R"([{"type": "mesh", "file": ")" + (dir() / "elsewhere/square.obj").string() + R"("}])";
    const Scene scene = loadSceneFromText(minimal(objects), dir() / "scenes/s.json");
    EXPECT_EQ(std::get<MeshShape>(scene.objects.at(0).shape).mesh->triangleCount(), 2u);
}

TEST_F(SceneLoaderTest, SmoothMeshGetsAveragedNormalsFlatMeshNone) {
    write("square.obj", kSquareObj);
    const Scene scene =
        loadSceneFromText(minimal(R"([{"type": "mesh", "file": "square.obj", "smooth": true},
                                      {"type": "mesh", "file": "square.obj", "smooth": false}])"),
                          dir() / "s.json");
    const auto& smooth = std::get<MeshShape>(scene.objects.at(0).shape);
    ASSERT_EQ(smooth.mesh->normals.size(), smooth.mesh->positions.size());
    for (const Vec3f& n : smooth.mesh->normals) {
        expectVecF(n, Vec3f(0, 0, 1)); // both faces face +z
    }
    const auto& flat = std::get<MeshShape>(scene.objects.at(1).shape);
    EXPECT_FALSE(flat.smooth);
    EXPECT_TRUE(flat.mesh->normals.empty());
    EXPECT_EQ(flat.mesh->triangleCount(), 2u);
    expectVecF(flat.mesh->faceNormal(0), Vec3f(0, 0, 1));
    // Different shading, different meshes.
    EXPECT_NE(smooth.mesh.get(), flat.mesh.get());
}

TEST_F(SceneLoaderTest, SmoothMeshKeepsTheFilesNormalsNormalised) {
    write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 3 4\nf 1//1 2//1 3//1\n");
    const Scene scene =
        loadSceneFromText(minimal(R"([{"type": "mesh", "file": "tri.obj"}])"), dir() / "s.json");
    const auto& m = std::get<MeshShape>(scene.objects.at(0).shape);
    ASSERT_EQ(m.mesh->normals.size(), 3u);
    for (const Vec3f& n : m.mesh->normals) {
        expectVecF(n, Vec3f(0, 0.6f, 0.8f)); // the file's normal, not the face's
    }
}

TEST_F(SceneLoaderTest, QuadsAreTriangulated) {
    write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    const Scene scene =
        loadSceneFromText(minimal(R"([{"type": "mesh", "file": "quad.obj"}])"), dir() / "s.json");
    EXPECT_EQ(std::get<MeshShape>(scene.objects.at(0).shape).mesh->triangleCount(), 2u);
}

TEST_F(SceneLoaderTest, SameObjUsedTwiceIsLoadedOnce) {
    write("models/square.obj", kSquareObj);
    const Scene scene = loadSceneFromText(minimal(R"([{"type": "mesh", "file": "models/square.obj"},
                    {"type": "mesh", "file": "models/square.obj",
                     "transform": [{"translate": [2, 0, 0]}]},
                    {"type": "mesh", "file": "./models/../models/square.obj", "smooth": true}])"),
                                          dir() / "s.json");
    ASSERT_EQ(scene.objects.size(), 3u);
    const auto& a = std::get<MeshShape>(scene.objects[0].shape).mesh;
    const auto& b = std::get<MeshShape>(scene.objects[1].shape).mesh;
    const auto& c = std::get<MeshShape>(scene.objects[2].shape).mesh;
    EXPECT_EQ(a.get(), b.get());
    EXPECT_EQ(a.get(), c.get()); // the same file however the path is spelt
    EXPECT_EQ(a.use_count(), 3);
    // Each object keeps its own transform.
    EXPECT_TRUE(scene.objects[0].renderFromObject.isIdentity());
    expectVec(scene.objects[1].renderFromObject.point(Vec3d(0)), Vec3d(2, 0, 0));
}

// ---------------------------------------------------------------------------------------------
// Other valid input

TEST_F(SceneLoaderTest, NamesAreFree) {
    // Material names are any strings, including ones that need escaping in a JSON pointer.
    const Scene scene = loadSceneFromText(
        minimal(R"([{"type": "sphere", "radius": 1, "material": "a/b~c", "name": "über"}])",
                R"("materials": {"a/b~c": {"ks": 0.5}},)"),
        dir() / "s.json");
    EXPECT_EQ(materialNameOf(scene, scene.objects.at(0)), "a/b~c");
    EXPECT_EQ(scene.objects[0].name, "über");
}

TEST_F(SceneLoaderTest, LoadSceneAndLoadSceneFromTextAgree) {
    write("models/square.obj", kSquareObj);
    write("complete.json", kCompleteScene);
    const Scene fromFile = loadScene(dir() / "complete.json");
    const Scene fromText = loadSceneFromText(kCompleteScene, dir() / "complete.json");
    EXPECT_EQ(fromFile.objects.size(), fromText.objects.size());
    EXPECT_EQ(fromFile.materials.size(), fromText.materials.size());
    EXPECT_EQ(fromFile.source, fromText.source);
}

TEST_F(SceneLoaderTest, CameraIsUsable) {
    // The loaded camera builds the camera of docs/scene-format.md: the centre ray of an odd-sized
    // image points from eye to look_at.
    const Scene scene = loadSceneFromText(minimal("[]", R"("image": {"width": 3, "height": 3},)"),
                                          dir() / "s.json");
    const Camera camera(scene.camera, scene.width, scene.height);
    const RayD ray = camera.generateRayD(1.5, 1.5);
    expectVec(ray.direction, Vec3d(0, 0, 1), 1e-12);
}

// Every scene the project ships loads.
TEST(ShippedScenes, EveryScenesJsonLoads) {
    const fs::path scenes = fs::path(SIGHTLINE_SOURCE_DIR) / "scenes";
    int count = 0;
    for (const auto& entry : fs::directory_iterator(scenes)) {
        if (entry.path().extension() != ".json") {
            continue;
        }
        ++count;
        SCOPED_TRACE(entry.path().string());
        try {
            const Scene scene = loadScene(entry.path());
            EXPECT_GT(scene.objects.size(), 0u);
            EXPECT_GE(scene.materials.size(), 1u);
        } catch (const InputError& e) {
            ADD_FAILURE() << e.what();
        }
    }
    EXPECT_GT(count, 0) << "no scenes in " << scenes;
}

} // namespace
} // namespace sightline

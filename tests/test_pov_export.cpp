// `sightline export-pov` (core/image/PovExporter): the SDL text for known inputs, and an end-to-end
// oracle that renders one scene with sightline and with POV-Ray and compares the images, which
// proves the z mirror, the camera and the object matrices together.
#include "core/image/PovExporter.h"
#include "core/scene/Scene.h"

#include <gtest/gtest.h>

#include <stb_image.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

namespace sightline {
namespace {

namespace fs = std::filesystem;

// The `count` numbers that follow the first `key` in `text`, skipping the SDL punctuation
// between them (<, >, commas, white space). Fails the test if there are fewer.
std::vector<double> numbersAfter(const std::string& text, const std::string& key,
                                 std::size_t count) {
    std::vector<double> out;
    std::size_t at = text.find(key);
    if (at == std::string::npos) {
        ADD_FAILURE() << "no '" << key << "' in\n" << text;
        return out;
    }
    const char* p = text.c_str() + at + key.size();
    while (out.size() < count && *p) {
        if (*p == '<' || *p == '>' || *p == ',' || *p == ' ' || *p == '\n') {
            ++p;
            continue;
        }
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p) {
            break;
        }
        out.push_back(v);
        p = end;
    }
    EXPECT_EQ(out.size(), count) << "after '" << key << "' in\n" << text;
    return out;
}

Scene baseScene() {
    Scene s;
    s.width = 640;
    s.height = 480;
    s.camera = {{0, 3, -10}, {0, 1, 0}, {0, 1, 0}, 45};
    s.materials = {Material{}};
    return s;
}

void expectNumbers(const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_NEAR(got[i], want[i], 1e-12) << "number " << i;
    }
}

TEST(PovExportText, QuadricCrossTermsInPovOrder) {
    Scene s = baseScene();
    SceneObject q;
    // Ours: a1 a2 a3 b1(yz) b2(xz) b3(xy) c1 c2 c3 d.
    q.shape = QuadricShape{{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, Box3d{Vec3d(-1), Vec3d(1)}};
    s.objects.push_back(q);
    const std::string pov = exportPov(s, 5);
    // POV-Ray: <xx, yy, zz>, <xy, xz, yz>, <x, y, z>, constant.
    expectNumbers(numbersAfter(pov, "quadric {", 10), {1, 2, 3, 6, 5, 4, 7, 8, 9, 10});
    // Clipped in object space, before the matrix.
    const std::size_t clip = pov.find("clipped_by { box {");
    ASSERT_NE(clip, std::string::npos);
    EXPECT_LT(clip, pov.find("matrix <", pov.find("quadric {")));
    expectNumbers(numbersAfter(pov, "clipped_by { box {", 6), {-1, -1, -1, 1, 1, 1});
}

TEST(PovExportText, CameraAngleIsTheHorizontalFov) {
    for (const auto& [w, h, fov] :
         {std::tuple{640, 480, 45.0}, std::tuple{1280, 720, 60.0}, std::tuple{100, 400, 30.0}}) {
        Scene s = baseScene();
        s.width = w;
        s.height = h;
        s.camera.fovY = fov;
        const std::string pov = exportPov(s, 5);
        const double aspect = double(w) / double(h);
        const double want = 2 * std::atan(std::tan(fov / 2 * kPi / 180) * aspect) * 180 / kPi;
        EXPECT_NEAR(numbersAfter(pov, "    angle ", 1).at(0), want, 1e-9) << w << "x" << h;
        EXPECT_NEAR(numbersAfter(pov, "right x * ", 1).at(0), aspect, 1e-12);
    }
    // 45° vertical at 4:3 is 57.82° horizontal.
    EXPECT_NEAR(numbersAfter(exportPov(baseScene(), 5), "    angle ", 1).at(0), 57.82, 0.01);
}

TEST(PovExportText, CameraAndLightsAreMirroredInZ) {
    Scene s = baseScene();
    s.camera = {{1, 3, -10}, {0.5, 1, 2}, {0.1, 1, 0.2}, 45};
    s.lights.push_back({{-8, 12, -6}, {0.8, 0.7, 0.6}});
    const std::string pov = exportPov(s, 5);
    expectNumbers(numbersAfter(pov, "location", 3), {1, 3, 10});
    expectNumbers(numbersAfter(pov, "look_at", 3), {0.5, 1, -2});
    expectNumbers(numbersAfter(pov, "sky", 3), {0.1, 1, -0.2});
    expectNumbers(numbersAfter(pov, "light_source {", 3), {-8, 12, 6});
    expectNumbers(numbersAfter(pov, "> color rgb", 3), {0.8, 0.7, 0.6});
}

TEST(PovExportText, MatrixIsMirroredRowVectorForm) {
    Scene s = baseScene();
    SceneObject box;
    box.shape = BoxShape{Box3d{Vec3d(0), Vec3d(1)}};
    box.renderFromObject = Transform::translate({1, 2, 3});
    s.objects.push_back(box);
    SceneObject sphere;
    sphere.shape = SphereShape{};
    // Rotating 90° about z takes x to y and y to −x; then the translation.
    sphere.renderFromObject =
        Transform::rotate({0, 0, 1}, 90).then(Transform::translate({1, 2, 3}));
    s.objects.push_back(sphere);
    const std::string pov = exportPov(s, 5);
    // Rows: images of x, y, z, then the translation, each with z negated (S·M).
    expectNumbers(numbersAfter(pov, "matrix <", 12), {1, 0, 0, 0, 1, 0, 0, 0, -1, 1, 2, -3});
    std::vector<double> rotated = numbersAfter(pov.substr(pov.find("sphere {")), "matrix <", 12);
    ASSERT_EQ(rotated.size(), 12u);
    const std::vector<double> want{0, 1, 0, -1, 0, 0, 0, 0, -1, 1, 2, -3};
    for (std::size_t i = 0; i < 12; ++i) {
        EXPECT_NEAR(rotated[i], want[i], 1e-15) << "number " << i;
    }
    EXPECT_EQ(pov.find("-0,"), std::string::npos) << "negative zeros are written as 0";
}

TEST(PovExportText, SettingsAndMaterials) {
    Scene s = baseScene();
    s.ambient = {0.5, 0.6, 0.7};
    s.background = {0.1, 0.15, 0.3};
    Material glass;
    glass.name = "glass";
    glass.ka = 0.2;
    glass.kd = 0.1;
    glass.ks = 0.9;
    glass.shininess = 120;
    glass.reflect = 0.1;
    glass.transmit = 0.5;
    glass.ior = 1.5;
    Material floor;
    floor.name = "floor";
    floor.pattern = CheckerPattern{{Vec3d(0.9), Vec3d(0.1)}, 2};
    s.materials = {Material{}, glass, floor};
    SceneObject plane;
    plane.shape = PlaneShape{{0, 1, 0}, 0};
    plane.material = 2;
    s.objects.push_back(plane);
    const std::string pov = exportPov(s, 3);

    EXPECT_EQ(pov.rfind("// ", 0), 0u);
    EXPECT_NE(pov.find("\n#version 3.7;\n"), std::string::npos);
    EXPECT_EQ(numbersAfter(pov, "max_trace_level", 1).at(0), 4);
    expectNumbers(numbersAfter(pov, "ambient_light rgb", 3), {0.5, 0.6, 0.7});
    expectNumbers(numbersAfter(pov, "background { color rgb", 3), {0.1, 0.15, 0.3});
    // Transmit 0.5: POV-Ray scales ambient and diffuse by the opacity 0.5, so they double.
    const std::string glassDecl = pov.substr(pov.find("#declare Mat_1"));
    expectNumbers(numbersAfter(glassDecl, "color rgbt", 4), {1, 1, 1, 0.5});
    EXPECT_NEAR(numbersAfter(glassDecl, "ambient", 1).at(0), 0.4, 1e-12);
    EXPECT_NEAR(numbersAfter(glassDecl, "diffuse", 1).at(0), 0.2, 1e-12);
    EXPECT_EQ(numbersAfter(glassDecl, "phong", 1).at(0), 0.9);
    EXPECT_EQ(numbersAfter(glassDecl, "phong_size", 1).at(0), 120);
    EXPECT_EQ(numbersAfter(glassDecl, "reflection", 1).at(0), 0.1);
    EXPECT_EQ(numbersAfter(glassDecl, "interior { ior", 1).at(0), 1.5);
    // The checker: scaled by the cell size, mirrored back in z.
    const std::size_t floorAt = pov.find("#declare Mat_2");
    const std::string floorDecl = pov.substr(floorAt, pov.find("// object", floorAt) - floorAt);
    expectNumbers(numbersAfter(floorDecl, "checker color rgb", 3), {0.9, 0.9, 0.9});
    expectNumbers(numbersAfter(floorDecl, "scale", 3), {2, 2, -2});
    EXPECT_EQ(floorDecl.find("interior"), std::string::npos) << "no interior without transmit";
    // The floor, seen from above, takes its cells from a thousandth of a cell below it.
    expectNumbers(numbersAfter(pov, "material { Mat_2 translate", 3), {0, 0.002, 0});
}

// ---------------------------------------------------------------------------------------------
// End to end: the same scene through `sightline render` and POV-Ray.

class PovOracle : public ::testing::Test {
protected:
    void SetUp() override {
        if (std::system("command -v povray > /dev/null 2>&1") != 0) {
            GTEST_SKIP() << "povray is not installed";
        }
        static std::atomic<int> counter{0};
        m_dir =
            fs::temp_directory_path() / ("sightline-test_pov_export-" + std::to_string(::getpid()) +
                                         "-" + std::to_string(counter++));
        fs::remove_all(m_dir);
        ASSERT_TRUE(fs::create_directories(m_dir));
    }
    void TearDown() override {
        if (!m_dir.empty() && !HasFailure()) {
            std::error_code ec;
            fs::remove_all(m_dir, ec);
        }
    }

    static std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }
    void write(const std::string& name, const std::string& text) {
        std::ofstream out(m_dir / name, std::ios::binary);
        out << text;
        ASSERT_TRUE(out.good());
    }
    int shell(const std::string& command) {
        const int status = std::system(("cd " + quoted(m_dir) + " && " + command).c_str());
        return status;
    }
    std::string readText(const std::string& name) {
        std::ifstream in(m_dir / name, std::ios::binary);
        return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }

    void expectSameImages();

    fs::path m_dir;
};

struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
};

Image loadPng(const fs::path& path) {
    Image image;
    int channels = 0;
    unsigned char* data = stbi_load(path.c_str(), &image.width, &image.height, &channels, 3);
    if (data) {
        image.rgb.assign(data, data + std::size_t(image.width) * std::size_t(image.height) * 3);
        stbi_image_free(data);
    }
    return image;
}

// Every surface is one flat colour with each channel 0 or 1 (so gamma cannot matter): the
// palette index of the nearest, or -1 when no palette colour is near.
constexpr int kPalette[][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                               {0, 1, 1}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0}};
constexpr const char* kPaletteLetters = ".RGBCMWY";

int classify(const Image& image, int x, int y) {
    const unsigned char* p = &image.rgb[(std::size_t(y) * std::size_t(image.width) + x) * 3];
    for (int i = 0; i < 8; ++i) {
        int distance = 0;
        for (int c = 0; c < 3; ++c) {
            distance = std::max(distance, std::abs(int(p[c]) - 255 * kPalette[i][c]));
        }
        if (distance <= 24) {
            return i;
        }
    }
    return -1;
}

std::string letters(const Image& image) {
    std::string out;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const int c = classify(image, x, y);
            out += c < 0 ? '?' : kPaletteLetters[c];
        }
        out += '\n';
    }
    return out;
}

// An asymmetric scene of every shape: a checker floor (white/yellow), a red sphere, a green box
// turned about two axes, a blue clipped ellipsoid whose only off-diagonal term is xy (a yz or
// xz term would tilt it the other way), a cyan sphere squashed and turned, a magenta
// tetrahedron from an OBJ file. Ambient light only, ka = 1, kd = 0: each pixel is its
// surface's colour, or black for the background.
constexpr const char* kOracleScene = R"({
  "format": "sightline-scene/1",
  "image": { "width": 64, "height": 48 },
  "camera": { "eye": [3, 4, -9], "look_at": [0, 1.3, 0], "up": [0, 1, 0], "fov_y": 45 },
  "background": [0, 0, 0],
  "ambient": [1, 1, 1],
  "max_depth": 0,
  "materials": {
    "floor":   { "pattern": { "type": "checker", "colors": [[1, 1, 1], [1, 1, 0]], "size": 2 },
                 "ka": 1, "kd": 0 },
    "red":     { "color": [1, 0, 0], "ka": 1, "kd": 0 },
    "green":   { "color": [0, 1, 0], "ka": 1, "kd": 0 },
    "blue":    { "color": [0, 0, 1], "ka": 1, "kd": 0 },
    "cyan":    { "color": [0, 1, 1], "ka": 1, "kd": 0 },
    "magenta": { "color": [1, 0, 1], "ka": 1, "kd": 0 }
  },
  "objects": [
    { "type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "floor" },
    { "type": "sphere", "center": [-2.5, 1, 0.5], "radius": 1, "material": "red" },
    { "type": "box", "min": [-0.7, 0, -0.5], "max": [0.7, 1.6, 0.5],
      "transform": [ { "rotate": { "axis": [1, 0, 0], "deg": 20 } },
                     { "rotate": { "axis": [0, 1, 0], "deg": 35 } },
                     { "translate": [0.3, 0.2, -2.8] } ], "material": "green" },
    { "type": "quadric", "coefficients": [1, 1, 1, 0, 0, 1.2, 0, 0, 0, -0.5],
      "bounds": { "min": [-2, -0.6, -2], "max": [2, 2, 2] },
      "transform": [ { "scale": 0.9 }, { "translate": [2.2, 1.1, 0.8] } ], "material": "blue" },
    { "type": "sphere", "radius": 1,
      "transform": [ { "scale": [1.4, 0.5, 0.7] }, { "rotate": { "axis": [0, 0, 1], "deg": 30 } },
                     { "translate": [0.2, 2.6, 2.5] } ], "material": "cyan" },
    { "type": "mesh", "file": "tetra.obj", "smooth": false,
      "transform": [ { "rotate": { "axis": [0, 1, 0], "deg": -25 } },
                     { "translate": [-2.6, 0, -3.2] } ], "material": "magenta" }
  ]
})";

constexpr const char* kTetrahedron = "v 0 0 0\nv 1.4 0 0\nv 0 0 1.2\nv 0.2 1.8 0.3\n"
                                     "f 1 2 3\nf 1 4 2\nf 2 4 3\nf 3 4 1\n";

// Renders oracle.json (written by the caller) with sightline and, exported, with POV-Ray, and
// compares the two 64×48 images pixel by pixel.
void PovOracle::expectSameImages() {
    const std::string exe = quoted(SIGHTLINE_EXE);
    ASSERT_EQ(shell(exe + " render oracle.json --width 64 --height 48 --png ours.png > render.log" +
                    " 2>&1"),
              0)
        << readText("render.log");
    ASSERT_EQ(shell(exe + " export-pov oracle.json -o oracle.pov > export.log 2>&1"), 0)
        << readText("export.log");
    ASSERT_EQ(shell("povray +Ioracle.pov +Opov.png +W64 +H48 -A +FN +MV3.7 +WT1 -D -V > pov.log "
                    "2>&1"),
              0)
        << readText("pov.log");

    const Image ours = loadPng(m_dir / "ours.png");
    const Image pov = loadPng(m_dir / "pov.png");
    ASSERT_EQ(ours.width, 64);
    ASSERT_EQ(ours.height, 48);
    ASSERT_EQ(pov.width, 64);
    ASSERT_EQ(pov.height, 48);

    int coverageAgree = 0, colourAgree = 0;
    int seen[8] = {}, both[8] = {}, either[8] = {};
    const int total = 64 * 48;
    for (int y = 0; y < 48; ++y) {
        for (int x = 0; x < 64; ++x) {
            const int a = classify(ours, x, y);
            const int b = classify(pov, x, y);
            coverageAgree += (a == 0) == (b == 0);
            colourAgree += a >= 0 && a == b;
            for (int i = 0; i < 8; ++i) {
                both[i] += a == i && b == i;
                either[i] += a == i || b == i;
            }
            if (a >= 0) {
                ++seen[a];
            }
        }
    }
    const std::string maps = "sightline:\n" + letters(ours) + "POV-Ray:\n" + letters(pov);
    EXPECT_GE(coverageAgree, int(0.97 * total)) << maps;
    EXPECT_GE(colourAgree, int(0.97 * total)) << maps;
    for (int i = 0; i < 8; ++i) {
        // The scene is what the test means it to be: every colour is on screen.
        EXPECT_GE(seen[i], 8) << "colour " << kPaletteLetters[i] << " barely visible\n" << maps;
        // Each object on its own: a transposed matrix or a quadric's xy term written as yz
        // moves a few dozen pixels, under 3 % of the image but a third of that object's.
        EXPECT_GE(double(both[i]), 0.9 * double(either[i]))
            << "colour " << kPaletteLetters[i] << ": masks overlap " << both[i] << " of "
            << either[i] << " pixels\n"
            << maps;
    }
}

TEST_F(PovOracle, SameImageAsSightline) {
    write("oracle.json", kOracleScene);
    write("tetra.obj", kTetrahedron);
    expectSameImages();
}

// The #20 bodies: polyhedra as POV-Ray intersections of planes (its own CSG, not our faces),
// a heightfield as the mesh2 of its grid; one colour each, so each must cover the same pixels.
constexpr const char* kBodiesScene = R"({
  "format": "sightline-scene/1",
  "image": { "width": 64, "height": 48 },
  "camera": { "eye": [3, 3.5, -9], "look_at": [0, 1, 0], "up": [0, 1, 0], "fov_y": 45 },
  "background": [0, 0, 0],
  "ambient": [1, 1, 1],
  "max_depth": 0,
  "materials": {
    "floor":   { "pattern": { "type": "checker", "colors": [[1, 1, 1], [1, 1, 0]], "size": 2 },
                 "ka": 1, "kd": 0 },
    "red":     { "color": [1, 0, 0], "ka": 1, "kd": 0 },
    "green":   { "color": [0, 1, 0], "ka": 1, "kd": 0 },
    "blue":    { "color": [0, 0, 1], "ka": 1, "kd": 0 },
    "cyan":    { "color": [0, 1, 1], "ka": 1, "kd": 0 },
    "magenta": { "color": [1, 0, 1], "ka": 1, "kd": 0 }
  },
  "objects": [
    { "type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "floor" },
    { "type": "polyhedron", "material": "red",
      "planes": [[1, 0, 0, -0.8], [-1, 0, 0, -0.8], [0, 1, 0, -0.8], [0, -1, 0, -0.8],
                 [0, 0, 1, -0.8], [0, 0, -1, -0.8]],
      "transform": [ { "rotate": { "axis": [1, 1, 0], "deg": 25 } },
                     { "translate": [-2.6, 1, -1.5] } ] },
    { "type": "polyhedron", "material": "green",
      "planes": [[1, 1, 1, -1], [1, -1, -1, -1], [-1, 1, -1, -1], [-1, -1, 1, -1]],
      "transform": [ { "scale": [1.2, 0.8, 1] }, { "translate": [0.2, 1, -3] } ] },
    { "type": "polyhedron", "material": "blue",
      "planes": [[0, 0, 2, -1], [-1.732, 0, -1, -1], [1.732, 0, -1, -1], [0, 1, 0, -1.5],
                 [0, -1, 0, 0]],
      "transform": [ { "rotate": { "axis": [0, 1, 0], "deg": 20 } },
                     { "translate": [2.4, 0, -1] } ] },
    { "type": "polyhedron", "material": "magenta",
      "planes": [[1, 1, 1, -1], [1, 1, -1, -1], [1, -1, 1, -1], [1, -1, -1, -1],
                 [-1, 1, 1, -1], [-1, 1, -1, -1], [-1, -1, 1, -1], [-1, -1, -1, -1]],
      "transform": [ { "translate": [-0.5, 1.2, 2.5] } ] },
    { "type": "heightfield", "function": "0.4*sin(1.5*x)*cos(z) + 0.6", "material": "cyan",
      "x": [-5, 5], "z": [4, 7], "samples": [41, 13] }
  ]
})";

TEST_F(PovOracle, BodiesSameImageAsSightline) {
    write("oracle.json", kBodiesScene);
    expectSameImages();
}

TEST(PovExportText, PolyhedronIsAnIntersectionOfPlanes) {
    Scene s = baseScene();
    SceneObject cube;
    // Normalised on export: POV-Ray's plane { n, d } keeps n·p ≤ d, ours n·p + w ≤ 0.
    cube.shape = makePolyhedron({{2, 0, 0, -2},
                                 {-1, 0, 0, -3},
                                 {0, 1, 0, -1},
                                 {0, -1, 0, -1},
                                 {0, 0, 1, -1},
                                 {0, 0, -1, -1}});
    s.objects.push_back(cube);
    const std::string pov = exportPov(s, 5);
    const std::string body = pov.substr(pov.find("intersection {"));
    expectNumbers(numbersAfter(body, "plane {", 4), {1, 0, 0, 1});
    const std::string second = body.substr(body.find("plane {") + 1);
    expectNumbers(numbersAfter(second, "plane {", 4), {-1, 0, 0, 3});
    std::size_t planes = 0;
    for (std::size_t at = body.find("plane {"); at != std::string::npos;
         at = body.find("plane {", at + 1)) {
        ++planes;
    }
    EXPECT_EQ(planes, 6u);
    EXPECT_NE(pov.find("// object 1: polyhedron"), std::string::npos);
}

TEST(PovExportText, HeightfieldIsTheMesh2OfItsGrid) {
    Scene s = baseScene();
    SceneObject field;
    field.shape = makeHeightfield("x*z", {0, 2}, {0, 1}, 3, 2);
    s.objects.push_back(field);
    const std::string pov = exportPov(s, 5);
    // 6 vertices (x(i), x·z, z(j)) row by row, their normals, 4 triangles.
    expectNumbers(numbersAfter(pov, "vertex_vectors {", 1 + 6 * 3),
                  {6, 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 1});
    EXPECT_EQ(numbersAfter(pov, "normal_vectors {", 1).at(0), 6);
    expectNumbers(numbersAfter(pov, "face_indices {", 1 + 4 * 3),
                  {4, 0, 3, 4, 0, 4, 1, 1, 4, 5, 1, 5, 2});
}

} // namespace
} // namespace sightline

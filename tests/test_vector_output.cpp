// The vector outputs every line method and Weiler–Atherton share: the `--lines` JSON, the SVG,
// the near-plane cut and the one-pixel line image. Oracles: the camera's own projection of the
// endpoints, hand-placed segments whose pixels and depths are known in closed form.
#include "CliRunner.h"
#include "TempDirTest.h"
#include "core/image/VectorWriters.h"
#include "hsr/LineImage.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

namespace sightline {
namespace {

// A camera at the origin looking down +z with up +y, 90° vertical field on a square film. Its
// right is f × up = −x, so a point (x, y, z) lands at film ((1 − x/z)·W/2, (1 − y/z)·H/2).
Camera squareCamera(int size) {
    CameraDesc d;
    d.eye = {0, 0, 0};
    d.lookAt = {0, 0, 1};
    d.up = {0, 1, 0};
    d.fovY = 90;
    return Camera(d, size, size);
}

Scene oneMaterialScene(int objects) {
    Scene scene;
    scene.background = {0.1, 0.2, 0.3};
    Material red;
    red.name = "red";
    red.color = {1, 0, 0};
    scene.materials = {Material{}, red};
    for (int i = 0; i < objects; ++i) {
        SceneObject o;
        o.material = 1;
        scene.objects.push_back(o);
    }
    return scene;
}

class VectorFiles : public test::TempDirTest {};

TEST_F(VectorFiles, LinesJsonCarriesEverySegmentAsGiven) {
    VectorFrame frame;
    frame.segments.push_back({3, LineKind::Penetration, false, {1, 2, 3}, {4, 5, 6}});
    frame.segments.push_back({1, LineKind::Horizon, true, {-1, 0.5, 2}, {0, 0, 7.25}});
    const auto path = dir() / "lines.json";
    writeLinesJson(path, frame);
    std::ifstream in(path);
    const nlohmann::json doc = nlohmann::json::parse(in);
    ASSERT_EQ(doc.at("segments").size(), 2u);
    const auto& s0 = doc["segments"][0];
    EXPECT_EQ(s0.at("object"), 3);
    EXPECT_EQ(s0.at("kind"), "penetration");
    EXPECT_EQ(s0.at("visible"), false);
    EXPECT_EQ(s0.at("a"), nlohmann::json({1.0, 2.0, 3.0}));
    EXPECT_EQ(s0.at("b"), nlohmann::json({4.0, 5.0, 6.0}));
    const auto& s1 = doc["segments"][1];
    EXPECT_EQ(s1.at("kind"), "horizon");
    EXPECT_EQ(s1.at("visible"), true);
    EXPECT_EQ(s1.at("b"), nlohmann::json({0.0, 0.0, 7.25}));
    EXPECT_EQ(listing(), std::set<std::string>{"lines.json"}); // no temp file left
}

TEST(VectorSvg, VisibleSegmentsAreProjectedByTheCameraAndHiddenOnesLeftOut) {
    const Camera camera = squareCamera(100);
    const Scene scene = oneMaterialScene(1);
    VectorFrame frame;
    frame.segments.push_back({1, LineKind::Edge, true, {-1, 0, 2}, {1, 1, 4}});
    frame.segments.push_back({1, LineKind::Edge, false, {-1, -1, 2}, {1, -1, 2}});
    const std::string svg = svgDocument(frame, camera, scene);
    const std::regex line(
        R"re(<line x1="([-0-9.]+)" y1="([-0-9.]+)" x2="([-0-9.]+)" y2="([-0-9.]+)" stroke="(#[0-9a-f]{6})")re");
    std::vector<std::smatch> found;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), line); it != std::sregex_iterator();
         ++it) {
        found.push_back(*it);
    }
    ASSERT_EQ(found.size(), 1u);
    // (−1, 0, 2) -> ((1 + 0.5)·50, (1 − 0)·50) = (75, 50); (1, 1, 4) -> (37.5, 37.5).
    EXPECT_NEAR(std::stod(found[0][1]), 75.0, 1e-3);
    EXPECT_NEAR(std::stod(found[0][2]), 50.0, 1e-3);
    EXPECT_NEAR(std::stod(found[0][3]), 37.5, 1e-3);
    EXPECT_NEAR(std::stod(found[0][4]), 37.5, 1e-3);
    EXPECT_EQ(found[0][5], "#ff0000");
    EXPECT_NE(svg.find("viewBox=\"0 0 100 100\""), std::string::npos);
}

TEST(VectorSvg, PolygonsWithHolesAreOnePathFilledEvenOdd) {
    const Camera camera = squareCamera(10);
    const Scene scene = oneMaterialScene(2);
    VectorFrame frame;
    frame.polygons.push_back({1, {1, 1, 1}, false, {{0, 0}, {8, 0}, {8, 8}, {0, 8}}});
    frame.polygons.push_back({1, {1, 1, 1}, true, {{2, 2}, {4, 2}, {4, 4}}});
    frame.polygons.push_back({2, {0, 0, 0}, false, {{9, 9}, {10, 9}, {10, 10}}});
    const std::string svg = svgDocument(frame, camera, scene);
    std::size_t paths = 0;
    for (std::size_t at = svg.find("<path"); at != std::string::npos;
         at = svg.find("<path", at + 1)) {
        ++paths;
    }
    EXPECT_EQ(paths, 2u);
    EXPECT_NE(svg.find("d=\"M0.0000 0.0000L8.0000 0.0000L8.0000 8.0000L0.0000 8.0000ZM2.0000"),
              std::string::npos);
    EXPECT_NE(svg.find("fill=\"#000000\" d=\"M9.0000 9.0000"), std::string::npos);
}

TEST(VectorClip, TheNearPlaneCutLandsOnThePlane) {
    const Camera camera = squareCamera(10);
    Vec3d a{0, 0, -1}, b{0, 1, 3};
    ASSERT_TRUE(clipToFront(camera, a, b, 0.5));
    EXPECT_NEAR(camera.depth(a), 0.5, 1e-12);
    EXPECT_NEAR(a.y, 0.375, 1e-12); // 1.5 of the 4 units of depth: y = 1.5 / 4
    EXPECT_EQ(b, Vec3d(0, 1, 3));
    Vec3d c{0, 0, -1}, d{1, 0, -2};
    EXPECT_FALSE(clipToFront(camera, c, d, 0.5));
}

TEST(LineImage, AHorizontalSegmentFillsItsRowAtItsDepth) {
    const int size = 64;
    const Camera camera = squareCamera(size);
    const Scene scene = oneMaterialScene(1);
    VectorFrame frame;
    // At depth 4 the film row of y = 0.0625 is (1 − 0.015625)·32 = 31.5: the centre of row 31.
    frame.segments.push_back({1, LineKind::Edge, true, {-2, 0.0625, 4}, {2, 0.0625, 4}});
    frame.segments.push_back({1, LineKind::Edge, false, {-2, -1, 4}, {2, -1, 4}});
    Framebuffer image(size, size);
    drawVisibleLines(frame, scene, camera, image);
    int written = 0;
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            if (image.objectId(x, y) == 0) {
                EXPECT_EQ(image.rgba(x, y), Vec4f(0.1f, 0.2f, 0.3f, 0.0f));
                continue;
            }
            ++written;
            EXPECT_EQ(y, 31);
            EXPECT_FLOAT_EQ(image.depth(x, y), 4.0f);
            EXPECT_EQ(image.rgba(x, y), Vec4f(1, 0, 0, 1));
        }
    }
    // Film x from (1 + 0.5)·32 = 48 to (1 − 0.5)·32 = 16: pixels 16..48.
    EXPECT_EQ(written, 33);
}

TEST(LineImage, DepthIsPerspectiveCorrectAndTheNearerLineWins) {
    const int size = 64;
    const Camera camera = squareCamera(size);
    const Scene scene = oneMaterialScene(2);
    VectorFrame frame;
    // A line across the row y = 0, receding: x from −1 to 1 while z goes from 2 to 6.
    frame.segments.push_back({1, LineKind::Edge, true, {-1, 0, 2}, {1, 0, 6}});
    // A nearer crossing line at depth 1.5, object 2, across the same row.
    frame.segments.push_back({2, LineKind::Edge, true, {0.1, -0.5, 1.5}, {0.1, 0.5, 1.5}});
    Framebuffer image(size, size);
    drawVisibleLines(frame, scene, camera, image);
    int checked = 0;
    for (int x = 0; x < size; ++x) {
        for (int y = 31; y <= 32; ++y) {
            if (image.objectId(x, y) != 1) {
                continue;
            }
            // Oracle: the segment's points whose film x falls in pixel x. x(t) = −1 + 2t,
            // z(t) = 2 + 4t; u = x/z = 1 − 2·fx/W over the pixel's film span [x, x + 1).
            const double u0 = 1.0 - 2.0 * x / size, u1 = 1.0 - 2.0 * (x + 1) / size;
            // x/z = u  <=>  −1 + 2t = u(2 + 4t)  <=>  t = (1 + 2u) / (2 − 4u).
            const double z0 = 2 + 4 * (1 + 2 * u0) / (2 - 4 * u0);
            const double z1 = 2 + 4 * (1 + 2 * u1) / (2 - 4 * u1);
            EXPECT_GE(image.depth(x, y), float(std::min(z0, z1)) * (1 - 1e-5f)) << x;
            EXPECT_LE(image.depth(x, y), float(std::max(z0, z1)) * (1 + 1e-5f)) << x;
            ++checked;
        }
    }
    EXPECT_GT(checked, 20);
    // Object 2 sits at film x = (1 − 0.1/1.5)·32 = 29.87: pixel 29, over object 1 on row 32.
    EXPECT_EQ(image.objectId(29, 32), 2u);
    EXPECT_FLOAT_EQ(image.depth(29, 32), 1.5f);
}

// `--lines` needs a line method and `--svg` a method with vectors: anything else is a bad flag,
// refused before the frame is drawn, so no file of any kind appears.
TEST_F(VectorFiles, VectorFlagsOnAMethodWithoutVectorsExitTwoAndWriteNothing) {
    const std::string scene = std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/whitted.json";
    const std::string exr = (dir() / "out.exr").string();
    int cases = 0;
    for (const char* method : {"raytrace", "zbuffer", "warnock"}) {
        test::expectBadInput({"render", scene, "--method", method, "--width", "32", "--height",
                              "24", "-o", exr, "--lines", (dir() / "l.json").string()},
                             "--lines", dir());
        test::expectBadInput({"render", scene, "--method", method, "--width", "32", "--height",
                              "24", "-o", exr, "--svg", (dir() / "v.svg").string()},
                             "--svg", dir());
        cases += 2;
    }
    EXPECT_EQ(cases, 6);
    EXPECT_EQ(listing(), (std::set<std::string>{"stderr.txt", "stdout.txt"}));
}

} // namespace
} // namespace sightline

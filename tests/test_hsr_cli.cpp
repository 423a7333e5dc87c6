// The CLI of the polygon methods: `export-mesh` (its OBJ parsed back: `o object<ID>` lines, and
// ray casting it equals ray casting the polygons the methods draw), `render --method zbuffer`,
// and bad input to --section / --chord-error / export-mesh (exit 2, one line, no file).
#include "CliRunner.h"
#include "HsrOracle.h"
#include "TempDirTest.h"

#include "core/scene/SceneLoader.h"

#include <gtest/gtest.h>

#include <sstream>

namespace sightline {
namespace {

class HsrCli : public test::TempDirTest {};

std::string sceneFile(const char* name) {
    return std::string(SIGHTLINE_SOURCE_DIR) + "/" + name;
}

// A reader for the subset of OBJ export-mesh writes (o, v, f with 1-based indices).
struct ParsedObj {
    std::vector<ObjectPolygons> objects;
    std::vector<std::uint32_t> order; // ids of the `o` lines, in file order
};

ParsedObj parseObj(const std::string& text) {
    ParsedObj out;
    std::vector<Vec3f> positions;
    std::size_t objectFirst = 0;
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
        std::istringstream in(line);
        std::string tag;
        in >> tag;
        if (tag == "o") {
            std::string name;
            in >> name;
            EXPECT_EQ(name.rfind("object", 0), 0u) << line;
            ObjectPolygons o;
            o.objectId = std::uint32_t(std::stoul(name.substr(6)));
            out.order.push_back(o.objectId);
            out.objects.push_back(o);
            objectFirst = positions.size();
        } else if (tag == "v") {
            Vec3f p;
            in >> p.x >> p.y >> p.z;
            positions.push_back(p);
            out.objects.back().mesh.positions.push_back(p);
        } else if (tag == "f") {
            std::array<std::uint32_t, 3> t{};
            for (std::uint32_t& k : t) {
                std::size_t index = 0;
                in >> index;
                EXPECT_GT(index, objectFirst) << "a face of one object uses another's vertex";
                k = std::uint32_t(index - 1 - objectFirst);
            }
            EXPECT_TRUE(in) << line;
            out.objects.back().mesh.triangles.push_back(t);
        }
    }
    return out;
}

TEST_F(HsrCli, ExportMeshRayCastsLikeTheMethodsPolygons) {
    for (const char* name : {"scenes/whitted.json", "tests/scenes/interpenetrating.json"}) {
        SCOPED_TRACE(name);
        const std::string obj = (dir() / "mesh.obj").string();
        const test::CliResult r = test::runCli({"export-mesh", sceneFile(name), "-o", obj}, dir());
        ASSERT_EQ(r.status, 0) << r.err;
        const ParsedObj parsed = parseObj(test::readText(obj));
        Scene scene = loadScene(sceneFile(name));
        scene.width = 96;
        scene.height = 72;
        const std::vector<ObjectPolygons> drawn = scenePolygons(scene, {});
        ASSERT_EQ(parsed.order.size(), scene.objects.size());
        for (std::size_t i = 0; i < parsed.order.size(); ++i) {
            EXPECT_EQ(parsed.order[i], i + 1);
            EXPECT_EQ(parsed.objects[i].mesh.triangleCount(), drawn[i].mesh.triangleCount());
        }
        const Camera camera(scene.camera, scene.width, scene.height);
        const test::OracleImage fromFile = test::RayCastOracle(parsed.objects).render(camera);
        const test::OracleImage fromScene = test::RayCastOracle(drawn).render(camera);
        EXPECT_EQ(fromFile.objectId, fromScene.objectId);
        EXPECT_EQ(fromFile.depth, fromScene.depth);
        EXPECT_GT(fromScene.hits(), std::size_t(scene.width * scene.height / 8));
    }
}

TEST_F(HsrCli, ExportMeshChordErrorChangesTheSphere) {
    const std::string coarse = (dir() / "coarse.obj").string();
    const std::string fine = (dir() / "fine.obj").string();
    const std::string scene = sceneFile("tests/scenes/interpenetrating.json");
    ASSERT_EQ(
        test::runCli({"export-mesh", scene, "-o", coarse, "--chord-error", "0.05"}, dir()).status,
        0);
    ASSERT_EQ(
        test::runCli({"export-mesh", scene, "-o", fine, "--chord-error", "0.001"}, dir()).status,
        0);
    const ParsedObj a = parseObj(test::readText(coarse));
    const ParsedObj b = parseObj(test::readText(fine));
    ASSERT_EQ(a.objects.size(), 3u);
    ASSERT_EQ(b.objects.size(), 3u);
    EXPECT_LT(a.objects[2].mesh.triangleCount(), b.objects[2].mesh.triangleCount());
    EXPECT_EQ(a.objects[0].mesh.triangleCount(), 12u); // a box is exact at any bound
}

TEST_F(HsrCli, RenderZBufferWritesTheImage) {
    const std::string exr = (dir() / "z.exr").string();
    const test::CliResult r =
        test::runCli({"render", sceneFile("tests/scenes/interpenetrating.json"), "--method",
                      "zbuffer", "--section", "0.5,0.4,-0.8,0", "--chord-error", "0.01", "-o", exr},
                     dir());
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(exr));
    const test::CliResult list = test::runCli({"render", "--method", "list"}, dir());
    EXPECT_NE(list.out.find("zbuffer"), std::string::npos);
}

TEST_F(HsrCli, BadFlagsAndInputExitTwoWithOneLineAndNoFile) {
    const std::string scene = sceneFile("tests/scenes/interpenetrating.json");
    const std::string exr = (dir() / "out.exr").string();
    const std::string obj = (dir() / "out.obj").string();
    int cases = 0;
    for (const char* section : {"1,2,3", "1,2,3,4,5", "a,b,c,d", "0,0,0,1", "1,nan,0,0"}) {
        test::expectBadInput(
            {"render", scene, "--method", "zbuffer", "--section", std::string(section), "-o", exr},
            "--section", dir());
        ++cases;
    }
    for (const char* e : {"0", "-1", "abc", "inf", "1e-3x"}) {
        test::expectBadInput(
            {"render", scene, "--method", "zbuffer", "--chord-error", std::string(e), "-o", exr},
            "--chord-error", dir());
        test::expectBadInput({"export-mesh", scene, "--chord-error", std::string(e), "-o", obj},
                             "--chord-error", dir());
        test::expectBadInput({"bench", scene, "--methods", "zbuffer", "--chord-error",
                              std::string(e), "--frames", "1"},
                             "--chord-error", dir());
        cases += 3;
    }
    test::expectBadInput(
        {"bench", scene, "--methods", "zbuffer", "--section", "1,2", "--frames", "1"}, "--section",
        dir());
    test::expectBadInput({"export-mesh", sceneFile("tests/scenes/missing.json"), "-o", obj},
                         "missing.json", dir());
    test::expectBadInput({"export-mesh", scene, "-o", (dir() / "no/such/dir.obj").string()}, "-o",
                         dir());
    cases += 3;
    EXPECT_EQ(cases, 23);
    // Nothing but the captured stdout and stderr was written.
    EXPECT_EQ(listing(), (std::set<std::string>{"stderr.txt", "stdout.txt"}));
}

} // namespace
} // namespace sightline

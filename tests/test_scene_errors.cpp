// Bad input through the real CLI (docs/cli.md, "Exit status"): every malformed scene, bad OBJ
// and bad flag must end the run with exit status 2 and exactly one line on stderr that names
// the file, the place (line:column or JSON pointer) and the problem, and must leave nothing
// behind: no EXR, no PNG, no temporary file.
#include "CliRunner.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace sightline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::CliResult;
using test::readText;
using test::runCli;
using test::writeText;

// ---------------------------------------------------------------------------------------------
// Running the CLI

// Exit 2 and exactly one non-empty line on stderr, ended by a newline.
void expectOneLineError(const CliResult& r) {
    EXPECT_FALSE(r.hung) << "the CLI blocked and was killed";
    EXPECT_EQ(r.status, 2) << "stderr: " << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: [" << r.err << "]";
    EXPECT_EQ(r.err.back(), '\n') << "stderr: [" << r.err << "]";
    EXPECT_GT(r.err.size(), 1u);
    EXPECT_EQ(r.out, "") << "nothing is printed on stdout when the input is bad";
}

// A fresh directory per test: `dir()` holds the scene and its files (and is where the outputs
// would go); the CLI's captured stdout/stderr live beside it, so `dir()` lists exactly what the
// test wrote plus whatever the CLI left behind.
class CliFixture {
protected:
    void makeDirs(const std::string& name) {
        static std::atomic<int> counter{0};
        m_root = fs::temp_directory_path() /
                 ("sightline-test_scene_errors-" + name + "-" + std::to_string(::getpid()) + "-" +
                  std::to_string(counter++));
        fs::remove_all(m_root);
        m_dir = m_root / "scene";
        ASSERT_TRUE(fs::create_directories(m_dir));
    }
    void removeDirs() {
        std::error_code ec;
        fs::remove_all(m_root, ec);
    }

    const fs::path& dir() const { return m_dir; }
    const fs::path& root() const { return m_root; }

    std::set<std::string> listing() const {
        std::set<std::string> names;
        for (const auto& entry : fs::directory_iterator(m_dir)) {
            names.insert(entry.path().filename().string());
        }
        return names;
    }

    // The arguments that write both outputs into dir().
    std::vector<std::string> outputArgs() const {
        return {"-o", (m_dir / "out.exr").string(), "--png", (m_dir / "out.png").string()};
    }

private:
    fs::path m_root;
    fs::path m_dir;
};

std::string join(const std::set<std::string>& names) {
    std::string s;
    for (const std::string& n : names) {
        s += (s.empty() ? "" : ", ") + n;
    }
    return s;
}

// ---------------------------------------------------------------------------------------------
// The cases

struct ExtraFile {
    std::string name; // relative to the scene's directory
    std::string content;
    bool fifo = false; // a named pipe instead of a regular file (content unused)
};

struct ErrorCase {
    std::string name;
    std::optional<std::string> text; // the scene file's contents; nullopt: no file at all
    // Where the message must say the problem is: ":LINE:COLUMN" right after the file name, a
    // JSON pointer ("/objects/0/radius", printed as "FILE: POINTER: "), or "" for a message
    // about the file as a whole ("FILE: ").
    std::string place;
    std::string phrase; // part of the problem's description
    std::vector<ExtraFile> files = {};
    int hangGuardSeconds = 60;
};

// gtest prints a failing parameter with this instead of its bytes.
void PrintTo(const ErrorCase& c, std::ostream* os) {
    *os << c.name;
}

// A small valid scene; each case below changes one thing in it with a JSON merge patch
// (RFC 7386: objects merge, `null` removes a member, anything else replaces).
json baseScene() {
    return json::parse(R"({
        "format": "sightline-scene/1",
        "image": { "width": 32, "height": 24 },
        "camera": { "eye": [0, 1, -5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45 },
        "background": [0.1, 0.1, 0.2],
        "ambient": [1, 1, 1],
        "max_depth": 3,
        "lights": [ { "type": "point", "position": [5, 5, -5], "color": [1, 1, 1] } ],
        "materials": {
            "red": { "color": [0.9, 0.1, 0.1], "ka": 0.1, "kd": 0.7 },
            "floor": { "pattern": { "type": "checker", "colors": [[1, 1, 1], [0, 0, 0]],
                                    "size": 1 } }
        },
        "objects": [
            { "type": "plane", "normal": [0, 1, 0], "offset": -1, "material": "floor" },
            { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red" }
        ]
    })");
}

std::string patched(std::string_view patch) {
    json scene = baseScene();
    scene.merge_patch(json::parse(patch));
    return scene.dump(2);
}

// The base scene with its objects replaced by `objects` (a JSON array).
std::string withObjects(std::string_view objects) {
    return patched(std::string(R"({"objects": )") + std::string(objects) + "}");
}

const std::string kTriangleVertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

std::vector<ErrorCase> errorCases() {
    std::vector<ErrorCase> c;
    auto add = [&c](ErrorCase e) { c.push_back(std::move(e)); };

    // --- Syntax: the place is the line:column where the parser stopped (for a multi-character
    // token, its last character).
    add({"SyntaxMissingCommaBetweenMembers",
         "{\n  \"format\": \"sightline-scene/1\"\n  \"camera\": {}\n}\n", ":3:10", "syntax error"});
    add({"SyntaxMissingCommaInArray",
         "{\n  \"format\": \"sightline-scene/1\",\n  \"background\": [0.1 0.2, 0.3]\n}\n", ":3:24",
         "unexpected number literal"});
    add({"SyntaxTrailingCommaInArray",
         "{\n  \"format\": \"sightline-scene/1\",\n  \"objects\": [1, 2,]\n}\n", ":3:20",
         "unexpected ']'"});
    add({"SyntaxTrailingCommaInObject", "{\n  \"format\": \"sightline-scene/1\",\n}\n", ":3:1",
         "unexpected '}'"});
    add({"SyntaxUnterminatedStringAtEnd", "{\n  \"format\": \"sightline-scene/1\",\n  \"x\": \"abc",
         ":3:12", "missing closing quote"});
    add({"SyntaxUnterminatedStringAtNewline",
         "{\n  \"format\": \"sightline-scene/1\",\n  \"name\": \"abc\n}\n", ":3:15",
         "control character U+000A"});
    add({"SyntaxGarbageAfterDocument", "{}\n  x\n", ":2:3", "expected end of input"});
    add({"EmptyFile", "", ":1:1", "the file is empty"});
    add({"WhitespaceOnlyFile", "  \n\t \n   ", ":1:1", "the file is empty"});
    // 1e400 parses to infinity: the place is the literal's first character.
    add({"NumberOverflowsToInfinity",
         "{\n  \"format\": \"sightline-scene/1\",\n"
         "  \"camera\": { \"eye\": [0, 1e400, -5], \"look_at\": [0, 0, 0] },\n"
         "  \"objects\": []\n}\n",
         ":3:26", "number 1e400 overflows"});
    add({"NegativeNumberOverflowsToInfinity", "{\n  \"max_depth\":  -1e400\n}\n", ":2:17",
         "overflows"});
    // The same characters inside a string earlier on must not be taken for the literal.
    add({"NumberOverflowAfterSameTextInAString",
         "{\n  \"format\": \"sightline-scene/1\",\n"
         "  \"materials\": { \"1e400\": { \"ka\": 1e400 } }\n}\n",
         ":3:35", "overflows"});

    // --- Structure
    add({"RootIsAnArray", "[1, 2, 3]\n", "/", "expected an object, got an array"});
    add({"RootIsAString", "\"sightline-scene/1\"\n", "/", "expected an object, got a string"});
    add({"UnknownTopLevelKey", patched(R"({"colour": [1, 0, 0]})"), "/colour",
         "unknown key 'colour'"});
    add({"UnknownCameraKey", patched(R"({"camera": {"fov": 40}})"), "/camera/fov",
         "unknown key 'fov'"});
    add({"UnknownMaterialKey", patched(R"({"materials": {"red": {"shine": 3}}})"),
         "/materials/red/shine", "unknown key 'shine'"});
    add({"UnknownObjectKey",
         withObjects(R"([{"type": "sphere", "radius": 1}, {"type": "sphere", "radius": 1,
                          "colour": [1, 1, 1]}])"),
         "/objects/1/colour", "unknown key 'colour'"});
    add({"UnknownImageKey", patched(R"({"image": {"depth": 8}})"), "/image/depth",
         "unknown key 'depth'"});
    add({"UnknownLightKey", patched(R"({"lights": [{"position": [0, 5, 0], "power": 3}]})"),
         "/lights/0/power", "unknown key 'power'"});
    add({"UnknownTransformStepKey",
         withObjects(R"([{"type": "sphere", "radius": 1, "transform": [{"shear": 1}]}])"),
         "/objects/0/transform/0/shear", "unknown key 'shear'"});

    // --- Types
    add({"StringWhereNumberExpected", withObjects(R"([{"type": "sphere", "radius": "1"}])"),
         "/objects/0/radius", "expected a number, got a string"});
    add({"NumberWhereArrayExpected", patched(R"({"camera": {"eye": 5}})"), "/camera/eye",
         "expected an array of 3 numbers, got a number"});
    add({"ObjectsIsNotAnArray", patched(R"({"objects": {"type": "sphere"}})"), "/objects",
         "expected an array, got an object"});
    add({"ObjectIsNotAnObject", withObjects(R"([{"type": "sphere", "radius": 1}, 7])"),
         "/objects/1", "expected an object"});
    add({"MaterialsIsAnArray", patched(R"({"materials": [], "objects": []})"), "/materials",
         "expected an object"});
    add({"SmoothIsNotABoolean",
         withObjects(R"([{"type": "mesh", "file": "tri.obj", "smooth": 1}])"),
         "/objects/0/smooth",
         "expected true or false",
         {{"tri.obj", kTriangleVertices + "f 1 2 3\n"}}});
    add({"FormatIsANumber", patched(R"({"format": 1})"), "/format", "expected a string"});

    // --- Missing required fields: the pointer names the object that lacks the field.
    add({"MissingFormat", patched(R"({"format": null})"), "/", "missing required field 'format'"});
    add({"MissingCamera", patched(R"({"camera": null})"), "/", "missing required field 'camera'"});
    add({"MissingCameraEye", patched(R"({"camera": {"eye": null}})"), "/camera",
         "missing required field 'eye'"});
    add({"MissingCameraLookAt", patched(R"({"camera": {"look_at": null}})"), "/camera",
         "missing required field 'look_at'"});
    add({"MissingObjects", patched(R"({"objects": null})"), "/",
         "missing required field 'objects'"});
    add({"MissingObjectType", withObjects(R"([{"radius": 1}])"), "/objects/0",
         "missing required field 'type'"});
    add({"MissingSphereRadius",
         withObjects(
             R"([{"type": "sphere", "radius": 1}, {"type": "sphere", "center": [1, 2, 3]}])"),
         "/objects/1", "missing required field 'radius'"});
    add({"MissingBoxMin", withObjects(R"([{"type": "box", "max": [1, 1, 1]}])"), "/objects/0",
         "missing required field 'min'"});
    add({"MissingMeshFile", withObjects(R"([{"type": "mesh"}])"), "/objects/0",
         "missing required field 'file'"});
    add({"MissingImageHeight", patched(R"({"image": {"height": null}})"), "/image",
         "missing required field 'height'"});

    // --- Values
    add({"WrongFormatVersion", patched(R"({"format": "sightline-scene/2"})"), "/format",
         "unsupported format 'sightline-scene/2'"});
    add({"UnknownObjectType", withObjects(R"([{"type": "torus", "radius": 1}])"), "/objects/0/type",
         "unknown object type 'torus'"});
    add({"UnknownMaterial",
         withObjects(R"([{"type": "sphere", "radius": 1, "material": "chrome"}])"),
         "/objects/0/material", "unknown material 'chrome'"});
    add({"NegativeRadius",
         withObjects(R"([{"type": "sphere", "radius": 1}, {"type": "sphere", "radius": -2}])"),
         "/objects/1/radius", "radius must be positive"});
    add({"ZeroRadius", withObjects(R"([{"type": "sphere", "radius": 0}])"), "/objects/0/radius",
         "radius must be positive"});
    add({"BoxMinGreaterThanMax",
         withObjects(R"([{"type": "box", "min": [0, 0, 2], "max": [1, 1, 1]}])"), "/objects/0",
         "min must be less than max"});
    add({"ZeroPlaneNormal", withObjects(R"([{"type": "plane", "normal": [0, 0, 0]}])"),
         "/objects/0/normal", "normal must not be zero"});
    add({"QuadricAllZero",
         withObjects(R"([{"type": "quadric", "coefficients": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                          "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]}}])"),
         "/objects/0/coefficients", "all coefficients are zero"});
    add({"QuadricOnlyConstantTerm",
         withObjects(R"([{"type": "quadric", "coefficients": [0, 0, 0, 0, 0, 0, 0, 0, 0, 2],
                          "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]}}])"),
         "/objects/0/coefficients", "only the constant term"});
    add({"QuadricWithoutBounds",
         withObjects(R"([{"type": "quadric", "coefficients": [1, 1, 1, 0, 0, 0, 0, 0, 0, -1]}])"),
         "/objects/0", "missing required field 'bounds'"});
    add({"QuadricNineCoefficients",
         withObjects(R"([{"type": "quadric", "coefficients": [1, 1, 1, 0, 0, 0, 0, 0, -1],
                          "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]}}])"),
         "/objects/0/coefficients", "expected 10 coefficients"});
    add({"QuadricElevenCoefficients",
         withObjects(R"([{"type": "quadric", "coefficients": [1, 1, 1, 0, 0, 0, 0, 0, 0, -1, 0],
                          "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]}}])"),
         "/objects/0/coefficients", "expected 10 coefficients"});
    add({"QuadricBoundsMinGreaterThanMax",
         withObjects(R"([{"type": "quadric", "coefficients": [1, 1, 1, 0, 0, 0, 0, 0, 0, -1],
                          "bounds": {"min": [-1, 2, -1], "max": [1, 1, 1]}}])"),
         "/objects/0/bounds", "min must be less than max"});
    add({"ZeroRotationAxis", withObjects(R"([{"type": "sphere", "radius": 1,
                          "transform": [{"rotate": {"axis": [0, 0, 0], "deg": 30}}]}])"),
         "/objects/0/transform/0/rotate/axis", "rotation axis must not be zero"});
    add({"ZeroScale", withObjects(R"([{"type": "sphere", "radius": 1,
                          "transform": [{"translate": [1, 0, 0]}, {"scale": 0}]}])"),
         "/objects/0/transform/1/scale", "scale factors must be non-zero"});
    add({"ZeroScaleComponent", withObjects(R"([{"type": "box", "min": [0, 0, 0], "max": [1, 1, 1],
                          "transform": [{"scale": [1, 0, 2]}]}])"),
         "/objects/0/transform/0/scale", "scale factors must be non-zero"});
    add({"TransformStepWithTwoKeys", withObjects(R"([{"type": "sphere", "radius": 1,
                          "transform": [{"scale": 2, "translate": [1, 2, 3]}]}])"),
         "/objects/0/transform/0", "exactly one of scale, rotate, translate"});
    add({"EyeEqualsLookAt", patched(R"({"camera": {"eye": [1, 2, 3], "look_at": [1, 2, 3]}})"),
         "/camera", "eye and look_at coincide"});
    add({"UpParallelToView", patched(R"({"camera": {"eye": [0, 0, 0], "look_at": [0, 5, 0]}})"),
         "/camera", "up is parallel to the view direction"});
    add({"UpZero", patched(R"({"camera": {"up": [0, 0, 0]}})"), "/camera", "up must not be zero"});
    add({"FovZero", patched(R"({"camera": {"fov_y": 0}})"), "/camera/fov_y", "is outside (0"});
    add({"Fov180", patched(R"({"camera": {"fov_y": 180}})"), "/camera/fov_y", "is outside (0"});
    add({"FovNegative", patched(R"({"camera": {"fov_y": -5}})"), "/camera/fov_y", "is outside (0"});
    add({"ImageWidthZero", patched(R"({"image": {"width": 0}})"), "/image/width",
         "expected an integer in [1, 16384], got 0"});
    // Must be rejected by the loader before anything is allocated.
    add({"ImageHuge", patched(R"({"image": {"width": 100000, "height": 100000}})"), "/image/width",
         "expected an integer in [1, 16384], got 100000"});
    add({"ImageTooManyPixels", patched(R"({"image": {"width": 16384, "height": 16384}})"), "/image",
         "has more than 67108864 pixels"});
    add({"ImageWidthNotInteger", patched(R"({"image": {"width": 640.5}})"), "/image/width",
         "expected an integer, got 640.5"});
    add({"ColorWithTwoComponents", patched(R"({"background": [0.1, 0.2]})"), "/background",
         "expected 3 numbers, got 2"});
    add({"NegativeColorComponent", patched(R"({"materials": {"red": {"color": [1, -0.5, 0]}}})"),
         "/materials/red/color", "colour components must be non-negative"});
    add({"NegativeKd", patched(R"({"materials": {"red": {"kd": -0.5}}})"), "/materials/red/kd",
         "is outside [0"});
    add({"ZeroIor", patched(R"({"materials": {"red": {"ior": 0}}})"), "/materials/red/ior",
         "is outside [0.01, 100.0]"});
    add({"IorHuge", patched(R"({"materials": {"red": {"ior": 1e30}}})"), "/materials/red/ior",
         "is outside [0.01, 100.0]"});
    add({"LightWithoutPosition", patched(R"({"lights": [{"type": "point"}]})"), "/lights/0",
         "missing required field 'position'"});
    add({"UnknownLightType", patched(R"({"lights": [{"type": "point", "position": [0, 5, 0]},
                                {"type": "spot", "position": [0, 5, 0]}]})"),
         "/lights/1/type", "unknown light type 'spot'"});
    add({"PatternWithOneColor",
         patched(R"({"materials": {"floor": {"pattern": {"colors": [[1, 1, 1]]}}}})"),
         "/materials/floor/pattern/colors", "expected 2 colours, got 1"});
    add({"UnknownPatternType",
         patched(R"({"materials": {"floor": {"pattern": {"type": "stripes"}}}})"),
         "/materials/floor/pattern/type", "unknown pattern type 'stripes'"});
    add({"MaxDepthNegative", patched(R"({"max_depth": -1})"), "/max_depth",
         "expected an integer in [0, 64], got -1"});
    add({"MaxDepthTooLarge", patched(R"({"max_depth": 1000})"), "/max_depth",
         "expected an integer in [0, 64], got 1000"});
    add({"NonExistentSceneFile", std::nullopt, "", "cannot read scene file"});

    // --- Polyhedra: the pointer is the "planes" member (or the one plane at fault).
    add({"PolyhedronThreePlanes",
         withObjects(R"([{"type": "polyhedron", "planes": [[1, 0, 0, -1], [0, 1, 0, -1],
                                                             [0, 0, 1, -1]]}])"),
         "/objects/0/planes", "at least 4 planes, got 3"});
    add({"PolyhedronUnbounded",
         withObjects(R"([{"type": "polyhedron", "planes": [[1, 0, 0, -1], [-1, 0, 0, -1],
                          [0, -1, 0, -1], [0, 0, 1, -1], [0, 0, -1, -1]]}])"),
         "/objects/0/planes", "unbounded"});
    add({"PolyhedronEmpty",
         withObjects(R"([{"type": "polyhedron", "planes": [[1, 0, 0, 2], [-1, 0, 0, -1],
                          [0, 1, 0, -1], [0, -1, 0, -1], [0, 0, 1, -1], [0, 0, -1, -1]]}])"),
         "/objects/0/planes", "empty"});
    add({"PolyhedronZeroVolume",
         withObjects(R"([{"type": "polyhedron", "planes": [[1, 0, 0, 0], [-1, 0, 0, 0],
                          [0, 1, 0, -1], [0, -1, 0, -1], [0, 0, 1, -1], [0, 0, -1, -1]]}])"),
         "/objects/0/planes", "zero volume"});
    add({"PolyhedronZeroNormal",
         withObjects(R"([{"type": "polyhedron", "planes": [[1, 0, 0, -1], [-1, 0, 0, -1],
                          [0, 0, 0, -1], [0, -1, 0, -1], [0, 0, 1, -1], [0, 0, -1, -1]]}])"),
         "/objects/0/planes/2", "normal (a, b, c) must not be zero"});
    add({"PolyhedronPlaneOfThreeNumbers",
         withObjects(R"([{"type": "polyhedron", "planes": [[1, 0, 0, -1], [-1, 0, 0, -1],
                          [0, 1, 0], [0, -1, 0, -1], [0, 0, 1, -1], [0, 0, -1, -1]]}])"),
         "/objects/0/planes/2", "expected a plane [a, b, c, d]"});
    add({"PolyhedronNumberOutOfRange",
         withObjects(R"([{"type": "polyhedron", "planes": [[1, 0, 0, -1], [-1, 0, 0, -1],
                          [0, 1, 0, -1e31], [0, -1, 0, -1], [0, 0, 1, -1], [0, 0, -1, -1]]}])"),
         "/objects/0/planes/2/3", "number out of range"});
    add({"PolyhedronWithoutPlanes", withObjects(R"([{"type": "polyhedron"}])"), "/objects/0",
         "missing required field 'planes'"});

    // --- Heightfields: the pointer is the member at fault.
    add({"HeightfieldSyntaxError",
         withObjects(R"([{"type": "heightfield", "function": "sin(x", "x": [0, 1], "z": [0, 1],
                          "samples": [4, 4]}])"),
         "/objects/0/function", "does not parse"});
    add({"HeightfieldOtherVariable",
         withObjects(R"([{"type": "heightfield", "function": "x + y", "x": [0, 1], "z": [0, 1],
                          "samples": [4, 4]}])"),
         "/objects/0/function", "unknown name 'y'"});
    add({"HeightfieldNotFiniteAtASample",
         withObjects(R"j([{"type": "heightfield", "function": "1/(x - 0.5)", "x": [0, 1],
                            "z": [0, 1], "samples": [3, 2]}])j"),
         "/objects/0/function", "not finite (inf) at sample [1, 0] (x = 0.5, z = 0)"});
    add({"HeightfieldOneByOneGrid",
         withObjects(R"([{"type": "heightfield", "function": "x", "x": [0, 1], "z": [0, 1],
                          "samples": [1, 1]}])"),
         "/objects/0/samples/0", "expected an integer in [2, 4096]"});
    add({"HeightfieldTooManySamples",
         withObjects(R"([{"type": "heightfield", "function": "x", "x": [0, 1], "z": [0, 1],
                          "samples": [2000, 1000]}])"),
         "/objects/0/samples", "more than the 1000000 allowed"});
    add({"HeightfieldSamplesNotAPair",
         withObjects(R"([{"type": "heightfield", "function": "x", "x": [0, 1], "z": [0, 1],
                          "samples": [4]}])"),
         "/objects/0/samples", "expected [nx, nz]"});
    add({"HeightfieldEmptyRange",
         withObjects(R"([{"type": "heightfield", "function": "x", "x": [0, 1], "z": [2, 2],
                          "samples": [4, 4]}])"),
         "/objects/0/z", "min must be less than its max"});
    add({"HeightfieldUnknownKey",
         withObjects(R"([{"type": "heightfield", "function": "x", "x": [0, 1], "z": [0, 1],
                          "samples": [4, 4], "y": [0, 1]}])"),
         "/objects/0/y", "unknown key 'y'"});

    // --- Animation (docs/scene-format.md, "Animation")
    add({"AnimationUnknownKey", patched(R"({"animation": {"frames": 10, "speed": 2}})"),
         "/animation/speed", "unknown key 'speed'"});
    add({"AnimationWithoutFrames", patched(R"({"animation": {"fps": 30}})"), "/animation",
         "missing required field 'frames'"});
    add({"AnimationTooManyFrames", patched(R"({"animation": {"frames": 1000000000}})"),
         "/animation/frames", "expected an integer in [1, 100000]"});
    add({"AnimationZeroFps", patched(R"({"animation": {"frames": 10, "fps": 0}})"),
         "/animation/fps", "is outside [1"});
    add({"AnimationFramesAsString", patched(R"({"animation": {"frames": "10"}})"),
         "/animation/frames", "expected an integer"});
    add({"CameraPathBothOrbitAndKeys",
         patched(R"({"animation": {"frames": 2, "camera": {"orbit": {"deg_per_s": 1},
                     "keys": [{"time": 0, "eye": [0, 1, -5], "look_at": [0, 0, 0]}]}}})"),
         "/animation/camera", "exactly one of orbit, keys"});
    add({"CameraPathOrbitWithoutSpeed",
         patched(R"({"animation": {"frames": 2, "camera": {"orbit": {"axis": [0, 1, 0]}}}})"),
         "/animation/camera/orbit", "missing required field 'deg_per_s'"});
    add({"CameraKeysNotIncreasing", patched(R"({"animation": {"frames": 2, "camera": {"keys": [
                     {"time": 1, "eye": [0, 1, -5], "look_at": [0, 0, 0]},
                     {"time": 1, "eye": [0, 2, -5], "look_at": [0, 0, 0]}]}}})"),
         "/animation/camera/keys/1/time", "key times must increase strictly"});
    add({"CameraKeyEyeOnLookAt", patched(R"({"animation": {"frames": 2, "camera": {"keys": [
                     {"time": 0, "eye": [0, 0, 0], "look_at": [0, 0, 0]}]}}})"),
         "/animation/camera/keys/0", "eye and look_at coincide"});
    // Each key is fine, but half-way the eye passes through look_at.
    add({"CameraKeysDegenerateBetweenKeys",
         patched(R"({"animation": {"frames": 30, "fps": 10, "camera": {"keys": [
                     {"time": 0, "eye": [0, 0, -5], "look_at": [0, 0, 0]},
                     {"time": 2, "eye": [0, 0, 5], "look_at": [0, 0, 0]}]}}})"),
         "/animation/camera", "undefined at frame 10"});
    add({"CameraKeysUnknownInterpolation",
         patched(R"({"animation": {"frames": 2, "camera": {"interpolation": "cubic", "keys": [
                     {"time": 0, "eye": [0, 1, -5], "look_at": [0, 0, 0]}]}}})"),
         "/animation/camera/interpolation", "unknown interpolation 'cubic'"});
    add({"MotionWithoutAnimation", withObjects(R"([{"type": "sphere", "radius": 1,
                          "motion": [{"translate": {"velocity": [1, 0, 0]}}]}])"),
         "/objects/0/motion", "motion needs a top-level"});
    add({"MotionUnknownStep",
         patched(R"({"animation": {"frames": 2}, "objects": [{"type": "sphere", "radius": 1,
                     "motion": [{"wobble": {}}]}]})"),
         "/objects/0/motion/0/wobble", "unknown key 'wobble'"});
    add({"MotionStepWithTwoKeys",
         patched(R"({"animation": {"frames": 2}, "objects": [{"type": "sphere", "radius": 1,
                     "motion": [{"translate": {"velocity": [1, 0, 0]},
                                 "orbit": {"center": [0, 0, 0], "deg_per_s": 1}}]}]})"),
         "/objects/0/motion/0", "exactly one of rotate, translate, orbit"});
    add({"MotionZeroRotationAxis",
         patched(R"({"animation": {"frames": 2}, "objects": [{"type": "sphere", "radius": 1,
                     "motion": [{"rotate": {"axis": [0, 0, 0], "deg_per_s": 10}}]}]})"),
         "/objects/0/motion/0/rotate/axis", "rotation axis must not be zero"});
    add({"MotionSpeedTooLarge",
         patched(R"({"animation": {"frames": 2}, "objects": [{"type": "sphere", "radius": 1,
                     "motion": [{"orbit": {"center": [0, 0, 0], "deg_per_s": 1e20}}]}]})"),
         "/objects/0/motion/0/orbit/deg_per_s", "is outside [-1"});
    add({"MotionVelocityTooLarge",
         patched(R"({"animation": {"frames": 2}, "objects": [{"type": "sphere", "radius": 1,
                     "motion": [{"translate": {"velocity": [0, 1e9, 0]}}]}]})"),
         "/objects/0/motion/0/translate/velocity", "velocity components must be at most"});

    // --- OBJ files: the pointer is the mesh's "file" member, and the OBJ's path follows.
    add({"ObjMissing", withObjects(R"([{"type": "mesh", "file": "models/missing.obj"}])"),
         "/objects/0/file", "missing.obj: cannot open OBJ file"});
    add({"ObjFaceIndexOutOfRange",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "vertex index 9 is out of range (the file has 3 vertices)",
         {{"tri.obj", kTriangleVertices + "f 1 2 9\n"}}});
    add({"ObjFaceIndexZero",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "zero value for face index",
         {{"tri.obj", kTriangleVertices + "f 0 1 2\n"}}});
    add({"ObjNormalIndexOutOfRange",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "normal index 4 is out of range",
         {{"tri.obj", kTriangleVertices + "vn 0 0 1\nf 1//1 2//1 3//4\n"}}});
    add({"ObjWithoutFaces",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "has no faces",
         {{"tri.obj", kTriangleVertices}}});
    add({"ObjIsADirectory",
         withObjects(R"([{"type": "mesh", "file": "models"}])"),
         "/objects/0/file",
         "is a directory",
         {{"models/readme.txt", "not a mesh\n"}}});

    // --- Robustness: the message stays one line whatever the file holds, and a mesh path
    // that is not a regular file (here a FIFO nobody writes to) is refused, not waited on.
    add({"NewlineInUnknownKey", "{\"format\": \"sightline-scene/1\", \"a\\nb\": 1}\n", "/a\\nb",
         "unknown key"});
    add({"NewlineInFormatString", patched(R"({"format": "sightline-scene/1\nx"})"), "/format",
         "unsupported format"});
    add({"NewlineInMaterialName",
         withObjects(R"([{"type": "sphere", "radius": 1, "material": "re\nd"}])"),
         "/objects/0/material", "unknown material"});
    add({"ObjIsAFifo",
         withObjects(R"([{"type": "mesh", "file": "pipe.obj"}])"),
         "/objects/0/file",
         "not a regular file",
         {{"pipe.obj", "", true}},
         3});

    // --- Issue #13: data that used to be accepted silently, or made the run unbounded.
    add({"DuplicateTopLevelKey",
         "{\"format\": \"sightline-scene/1\", \"max_depth\": 2,\n"
         " \"max_depth\": 3, \"camera\": {}, \"objects\": []}\n",
         "/max_depth", "duplicate key 'max_depth'"});
    add({"DuplicateNestedKey",
         "{\"format\": \"sightline-scene/1\", \"objects\": [{\"type\": \"sphere\"}, "
         "{\"type\": \"sphere\", \"radius\": 1, \"radius\": 2}]}\n",
         "/objects/1/radius", "duplicate key 'radius'"});
    const std::string base = patched("{}");
    add({"NulByteAfterTheDocument", base + std::string("\n\0{\"objects\": 7}", 16),
         std::string(":")
             .append(std::to_string(std::count(base.begin(), base.end(), '\n') + 2))
             .append(":1"),
         "a NUL byte"});
    add({"ReflectPlusTransmitAboveOne",
         patched(R"({"materials": {"red": {"reflect": 1, "transmit": 1}}})"),
         "/materials/red/transmit", "reflect + transmit is 2.0, more than 1"});
    add({"ReflectAboveOne", patched(R"({"materials": {"red": {"reflect": 1.5}}})"),
         "/materials/red/reflect", "more than 1"});
    add({"FovJustUnder180", patched(R"({"camera": {"fov_y": 179.9999999}})"), "/camera/fov_y",
         "is outside (0.0, 179.0]"});
    add({"ObjVertexNan",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "tri.obj:2: coordinate 'nan' is not a finite number",
         {{"tri.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"}}});
    add({"ObjVertexInf",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "tri.obj:3: coordinate 'inf' is not a finite number",
         {{"tri.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n"}}});
    add({"ObjVertexOverflows",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "coordinate '1e999' is not a finite number",
         {{"tri.obj", "v 0 0 1e999\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}}});
    add({"ObjFaceIndexPast64Bits",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "tri.obj:4: face index '18446744073709551617' is not an integer",
         {{"tri.obj", kTriangleVertices + "f 1 2 18446744073709551617\n"}}});
    add({"ObjFaceIndexPast32Bits",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "face index '4294967297' is not an integer",
         {{"tri.obj", kTriangleVertices + "f 1/1 2/4294967297 3\n"}}});
    add({"ObjPolygonTooLarge",
         withObjects(R"([{"type": "mesh", "file": "big.obj"}])"),
         "/objects/0/file",
         "a face of 1025 vertices (at most 1024)",
         {{"big.obj", [] {
               std::string obj, face = "f";
               for (int i = 0; i < 1025; ++i) {
                   // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on
                   // "literal" + std::string&&.
                   obj.append("v ").append(std::to_string(std::cos(i * 6.283185307 / 1025)));
                   obj.append(" ").append(std::to_string(std::sin(i * 6.283185307 / 1025)));
                   obj.append(" 0\n");
                   face.append(" ").append(std::to_string(i + 1));
               }
               return obj + face + "\n";
           }()}}});
    add({"ObjNulByte",
         withObjects(R"([{"type": "mesh", "file": "tri.obj"}])"),
         "/objects/0/file",
         "tri.obj:4: a NUL byte",
         {{"tri.obj", kTriangleVertices + std::string("f 1 2 3\0 garbage\n", 17)}}});
    add({"QuadricBoundsHuge",
         withObjects(R"([{"type": "quadric", "coefficients": [1, 1, 0, 0, 0, 0, 0, 0, 0, -1],
                          "bounds": {"min": [-1, -1, -1e30], "max": [1, 1, 1]}}])"),
         "/objects/0/bounds/min", "at most 1e15 in magnitude"});
    add({"TransformScaleTiny", withObjects(R"([{"type": "box", "min": [0, 0, 0], "max": [1, 1, 1],
                          "transform": [{"scale": 1e-300}]}])"),
         "/objects/0/transform/0", "less than 1e-9 (singular or out of range)"});
    add({"TransformScaleProductOverflows", withObjects(R"([{"type": "sphere", "radius": 1,
                          "transform": [{"scale": 1e5}, {"rotate": {"axis": [0, 1, 0], "deg": 30}},
                                        {"scale": [1, 1e5, 1]}]}])"),
         "/objects/0/transform/2", "scales by more than 1e9"});
    return c;
}

class SceneErrorTest : public CliFixture, public ::testing::TestWithParam<ErrorCase> {
protected:
    void SetUp() override { makeDirs(GetParam().name); }
    void TearDown() override { removeDirs(); }

    // Writes the case's scene and files; returns the scene's path and what dir() then holds.
    fs::path writeCase(std::set<std::string>& written) {
        const ErrorCase& c = GetParam();
        for (const ExtraFile& f : c.files) {
            const fs::path path = dir() / f.name;
            fs::create_directories(path.parent_path());
            if (f.fifo) {
                EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0) << "mkfifo " << path;
            } else {
                writeText(path, f.content);
            }
        }
        const fs::path scene = dir() / "bad.json";
        if (c.text) {
            writeText(scene, *c.text);
        }
        written = listing();
        return scene;
    }

    void expectMessage(const CliResult& r, const fs::path& scene) {
        const ErrorCase& c = GetParam();
        expectOneLineError(r);
        const std::string file = scene.string();
        EXPECT_NE(r.err.find(file), std::string::npos) << "names the file: " << r.err;
        std::string place;
        if (c.place.empty()) {
            place = file + ": ";
        } else if (c.place[0] == ':') {
            place = file + c.place + ": ";
        } else {
            place = file + ": " + c.place + ": ";
        }
        EXPECT_NE(r.err.find(place), std::string::npos)
            << "expected the place '" << place << "' in: " << r.err;
        EXPECT_NE(r.err.find(c.phrase), std::string::npos)
            << "expected '" << c.phrase << "' in: " << r.err;
    }
};

TEST_P(SceneErrorTest, RenderExitsTwoWithOneLineAndWritesNothing) {
    std::set<std::string> written;
    const fs::path scene = writeCase(written);
    std::vector<std::string> args{"render", scene.string()};
    for (const std::string& a : outputArgs()) {
        args.push_back(a);
    }
    const CliResult r = runCli(args, root(), std::chrono::seconds(GetParam().hangGuardSeconds));
    expectMessage(r, scene);
    EXPECT_EQ(listing(), written) << "left behind: " << join(listing());
    EXPECT_FALSE(fs::exists(dir() / "out.exr"));
    EXPECT_FALSE(fs::exists(dir() / "out.png"));
}

INSTANTIATE_TEST_SUITE_P(Cli, SceneErrorTest, ::testing::ValuesIn(errorCases()),
                         [](const ::testing::TestParamInfo<ErrorCase>& info) {
                             return info.param.name;
                         });

// `info` reports exactly the line that `render` does.
class InfoErrorTest : public SceneErrorTest {};

TEST_P(InfoErrorTest, InfoPrintsTheSameLineAsRender) {
    std::set<std::string> written;
    const fs::path scene = writeCase(written);
    const CliResult info = runCli({"info", scene.string()}, root());
    expectMessage(info, scene);
    std::vector<std::string> args{"render", scene.string()};
    for (const std::string& a : outputArgs()) {
        args.push_back(a);
    }
    const CliResult render = runCli(args, root());
    EXPECT_EQ(info.err, render.err);
    EXPECT_EQ(listing(), written) << "left behind: " << join(listing());
}

std::vector<ErrorCase> infoCases() {
    std::vector<ErrorCase> picked;
    for (const ErrorCase& c : errorCases()) {
        if (c.name == "SyntaxMissingCommaBetweenMembers" || c.name == "NegativeRadius" ||
            c.name == "ObjFaceIndexOutOfRange") {
            picked.push_back(c);
        }
    }
    return picked;
}

INSTANTIATE_TEST_SUITE_P(Cli, InfoErrorTest, ::testing::ValuesIn(infoCases()),
                         [](const ::testing::TestParamInfo<ErrorCase>& info) {
                             return info.param.name;
                         });

// ---------------------------------------------------------------------------------------------
// Bad flags: a valid scene, one bad flag.

struct FlagCase {
    std::string name;
    std::vector<std::string> flags;
    std::string phrase; // must appear in the one line, as must the flag's name
    std::string flag;
};

void PrintTo(const FlagCase& c, std::ostream* os) {
    *os << c.name;
}

class BadFlagTest : public CliFixture, public ::testing::TestWithParam<FlagCase> {
protected:
    void SetUp() override { makeDirs(GetParam().name); }
    void TearDown() override { removeDirs(); }
};

TEST_P(BadFlagTest, RenderExitsTwoWithOneLineAndWritesNothing) {
    const FlagCase& c = GetParam();
    std::vector<std::string> args{"render",
                                  std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/whitted.json"};
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    // Outputs into dir() unless the case names its own -o.
    if (std::find(c.flags.begin(), c.flags.end(), "-o") == c.flags.end()) {
        args.push_back("-o");
        args.push_back((dir() / "out.exr").string());
    }
    args.push_back("--png");
    args.push_back((dir() / "out.png").string());
    const CliResult r = runCli(args, root());
    expectOneLineError(r);
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.phrase), std::string::npos)
        << "expected '" << c.phrase << "' in: " << r.err;
    EXPECT_TRUE(listing().empty()) << "left behind: " << join(listing());
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadFlagTest,
    ::testing::Values(
        FlagCase{"WidthZero", {"--width", "0"}, "not in range", "--width"},
        FlagCase{"HeightTooLarge", {"--height", "100000"}, "not in range", "--height"},
        FlagCase{"WidthNotANumber", {"--width", "wide"}, "wide", "--width"},
        FlagCase{"ThreadsNegative", {"--threads", "-1"}, "not in range", "--threads"},
        FlagCase{"AovUnknown", {"--aov", "foo"}, "unknown AOV 'foo'", "--aov"},
        FlagCase{"AovEmptyEntry", {"--aov", "rgba,,z"}, "empty entry", "--aov"},
        FlagCase{"MethodUnknown", {"--method", "nosuch"}, "unknown method 'nosuch'", "--method"},
        FlagCase{"MaxDepthTooLarge", {"--max-depth", "65"}, "not in range", "--max-depth"},
        FlagCase{"TooManyPixels",
                 {"--width", "16384", "--height", "16384"},
                 "more than 67108864 pixels",
                 "--width"},
        FlagCase{"OutputDirectoryMissing",
                 {"-o", "/nonexistent-dir/x.exr"},
                 "/nonexistent-dir' does not exist",
                 "/nonexistent-dir/x.exr"},
        FlagCase{"UnknownFlag", {"--colour", "red"}, "--colour", "--colour"}),
    [](const ::testing::TestParamInfo<FlagCase>& info) { return info.param.name; });

// ---------------------------------------------------------------------------------------------
// Positive control: the same harness sees a good scene succeed.

class SceneErrorControl : public CliFixture, public ::testing::Test {
protected:
    void SetUp() override { makeDirs("control"); }
    void TearDown() override { removeDirs(); }
};

TEST_F(SceneErrorControl, ValidSceneRendersBothFiles) {
    std::vector<std::string> args{
        "render",   std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/whitted.json",
        "--width",  "32",
        "--height", "24"};
    for (const std::string& a : outputArgs()) {
        args.push_back(a);
    }
    const CliResult r = runCli(args, root());
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(listing(), (std::set<std::string>{"out.exr", "out.png"}));
    EXPECT_GT(fs::file_size(dir() / "out.exr"), 0u);
    EXPECT_GT(fs::file_size(dir() / "out.png"), 0u);
}

TEST_F(SceneErrorControl, ValidSceneInfoSucceeds) {
    const CliResult r =
        runCli({"info", std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/whitted.json"}, root());
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_NE(r.out.find("objects"), std::string::npos) << r.out;
}

// The base scene the error cases patch is itself valid, so each case fails for its one change.
TEST_F(SceneErrorControl, BaseSceneOfTheCasesIsValid) {
    writeText(dir() / "base.json", baseScene().dump(2));
    std::vector<std::string> args{"render", (dir() / "base.json").string()};
    for (const std::string& a : outputArgs()) {
        args.push_back(a);
    }
    const CliResult r = runCli(args, root());
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(listing(), (std::set<std::string>{"base.json", "out.exr", "out.png"}));
}

// A valid mesh scene through the same harness, so the OBJ cases fail for their OBJ alone.
TEST_F(SceneErrorControl, ValidMeshSceneRenders) {
    writeText(dir() / "tri.obj", kTriangleVertices + "f 1 2 3\n");
    writeText(dir() / "mesh.json",
              withObjects(R"([{"type": "mesh", "file": "tri.obj", "smooth": false}])"));
    std::vector<std::string> args{"render", (dir() / "mesh.json").string()};
    for (const std::string& a : outputArgs()) {
        args.push_back(a);
    }
    const CliResult r = runCli(args, root());
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(listing(), (std::set<std::string>{"mesh.json", "tri.obj", "out.exr", "out.png"}));
}

} // namespace
} // namespace sightline

// Animation (core/scene/Animation.h): motion operators and camera paths at given times against closed
// forms (Rodrigues' rotation formula in long double, v·t, circles), the loader's reading of the
// "animation" / "motion" keys, and `sightline render --frames` through the real CLI: the file
// names and that each frame shows the object where its motion puts it.
#include "core/scene/Animation.h"
#include "core/scene/AnimationPlayer.h"
#include "core/scene/SceneAnimation.h"
#include "core/scene/SceneLoader.h"
#include "tests/CliRunner.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include <cmath>
#include <random>

namespace sightline {
namespace {

using LVec = std::array<long double, 3>;

// Rodrigues: q rotated by `deg` about the unit axis k through p, right-handed.
LVec rodrigues(const Vec3d& q, const Vec3d& p, const Vec3d& axis, long double deg) {
    const long double len = std::sqrt((long double)axis.x * axis.x + (long double)axis.y * axis.y +
                                      (long double)axis.z * axis.z);
    const long double k[3] = {axis.x / len, axis.y / len, axis.z / len};
    const long double v[3] = {(long double)q.x - p.x, (long double)q.y - p.y,
                              (long double)q.z - p.z};
    const long double th = deg * 3.14159265358979323846264338327950288L / 180.0L;
    const long double c = std::cos(th), s = std::sin(th);
    const long double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    const long double kxv[3] = {k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2],
                                k[0] * v[1] - k[1] * v[0]};
    LVec out;
    for (int i = 0; i < 3; ++i) {
        out[i] = v[i] * c + kxv[i] * s + k[i] * kv * (1 - c) + (i == 0 ? p.x : i == 1 ? p.y : p.z);
    }
    return out;
}

void expectNear(const Vec3d& actual, const LVec& expected, double tol) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(actual[i], double(expected[i]), tol) << "component " << i;
    }
}

void expectNear(const Vec3d& actual, const Vec3d& expected, double tol) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
    }
}

SceneObject sphereAt(const Vec3d& c, double r = 1) {
    SceneObject o;
    o.shape = SphereShape{c, r};
    return o;
}

Scene oneObjectScene(SceneObject o) {
    Scene s;
    s.camera.eye = {0, 0, -5};
    s.camera.lookAt = {0, 0, 0};
    s.objects.push_back(std::move(o));
    s.animation = AnimationDesc{};
    return s;
}

TEST(Animation, RotationAboutAxisThroughPointMatchesRodrigues) {
    std::mt19937 rng(20261215);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int i = 0; i < 2000; ++i) {
        MotionOp op;
        op.kind = MotionOp::Kind::Rotate;
        op.axis = {u(rng), u(rng), u(rng)};
        if (glm::length(op.axis) < 0.1) {
            op.axis.x += 1;
        }
        op.point = {u(rng), u(rng), u(rng)};
        op.degPerSecond = 60 * u(rng);
        const double t = std::abs(u(rng));
        const Vec3d q{u(rng), u(rng), u(rng)};
        const Transform m = op.at(t, Vec3d(99)); // the pivot is not used with an explicit point
        expectNear(m.point(q), rodrigues(q, op.point, op.axis, op.degPerSecond * t), 1e-11);
        // The inverse undoes it.
        expectNear(m.inverse().point(m.point(q)), q, 1e-11);
    }
}

TEST(Animation, HandPickedRotationsAndTranslations) {
    MotionOp spin;
    spin.kind = MotionOp::Kind::Rotate;
    spin.axis = {0, 0, 2};
    spin.point = {1, 1, 0};
    spin.degPerSecond = 90;
    // After 1 s a quarter turn about z through (1,1,0): (2,1,0) -> (1,2,0).
    expectNear(spin.at(1, {}).point({2, 1, 0}), Vec3d(1, 2, 0), 1e-14);
    // After 2 s a half turn: (2,1,5) -> (0,1,5).
    expectNear(spin.at(2, {}).point({2, 1, 5}), Vec3d(0, 1, 5), 1e-14);
    expectNear(spin.at(0, {}).point({2, 1, 5}), Vec3d(2, 1, 5), 0);

    MotionOp move;
    move.kind = MotionOp::Kind::Translate;
    move.velocity = {1, -2, 0.5};
    expectNear(move.at(0.25, {}).point({1, 1, 1}), Vec3d(1.25, 0.5, 1.125), 1e-15);
}

TEST(Animation, OrbitCarriesThePivotOnItsCircleAndKeepsOrientation) {
    SceneObject o = sphereAt({3, 0, 0}, 0.5);
    MotionOp orbit;
    orbit.kind = MotionOp::Kind::Orbit;
    orbit.point = {0, 0, 0};
    orbit.axis = {0, 1, 0};
    orbit.degPerSecond = 30;
    o.motion.push_back(orbit);
    const Scene base = oneObjectScene(o);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 20);
    for (int i = 0; i < 1000; ++i) {
        const double t = u(rng);
        const Scene s = sceneAtTime(base, t);
        const Transform& m = s.objects[0].renderFromObject;
        // Right-handed about +y: (x, z) -> (x cos θ + z sin θ, −x sin θ + z cos θ).
        const double th = radians(30 * t);
        expectNear(m.point({3, 0, 0}), Vec3d(3 * std::cos(th), 0, -3 * std::sin(th)), 1e-12);
        // Pure translation: the linear part stays the identity.
        expectNear(m.vector({1, 0, 0}), Vec3d(1, 0, 0), 1e-15);
        expectNear(m.vector({0, 0, 1}), Vec3d(0, 0, 1), 1e-15);
        // Distance to the centre stays 3.
        EXPECT_NEAR(glm::length(m.point({3, 0, 0})), 3, 1e-12);
    }
    // The base scene is unchanged.
    EXPECT_TRUE(base.objects[0].renderFromObject.isIdentity());
}

TEST(Animation, MotionComposesAfterTheStaticTransformInOrder) {
    // A unit sphere at the origin, statically moved to (2,0,0); then spin in place about y (its
    // pivot is its centre: it stays put), then translate with velocity (0,1,0).
    SceneObject o = sphereAt({0, 0, 0});
    o.renderFromObject = Transform::translate({2, 0, 0});
    MotionOp spin;
    spin.kind = MotionOp::Kind::Rotate;
    spin.aboutPivot = true;
    spin.axis = {0, 1, 0};
    spin.degPerSecond = 90;
    MotionOp move;
    move.kind = MotionOp::Kind::Translate;
    move.velocity = {0, 1, 0};
    o.motion = {spin, move};
    const Scene s = sceneAtTime(oneObjectScene(o), 1.0);
    const Transform& m = s.objects[0].renderFromObject;
    expectNear(m.point({0, 0, 0}), Vec3d(2, 1, 0), 1e-14);
    // Object +x turned a quarter about +y: it points along −z.
    expectNear(m.point({1, 0, 0}), Vec3d(2, 1, -1), 1e-14);
    // The rotation about an explicit point (the origin) instead swings the centre round.
    o.motion[0].aboutPivot = false;
    const Scene s2 = sceneAtTime(oneObjectScene(o), 1.0);
    expectNear(s2.objects[0].renderFromObject.point({0, 0, 0}), Vec3d(0, 1, -2), 1e-14);
}

TEST(Animation, CameraOrbitPositions) {
    CameraDesc c;
    c.eye = {0, 2, -10};
    c.lookAt = {0, 2, 0};
    const CameraPath orbit = defaultOrbit(c);
    EXPECT_EQ(orbit.degPerSecond, kDefaultOrbitDegPerSecond);
    for (int f = 0; f < 240; ++f) {
        const double t = f / 30.0;
        const CameraDesc at = orbit.at(c, t);
        const double th = radians(kDefaultOrbitDegPerSecond * t);
        // (x, z) = (0, −10) turned about +y: (−10 sin θ, −10 cos θ).
        expectNear(at.eye, Vec3d(-10 * std::sin(th), 2, -10 * std::cos(th)), 1e-12);
        expectNear(at.lookAt, c.lookAt, 1e-12);
        expectNear(at.up, c.up, 1e-12);
    }
}

CameraKey key(double t, Vec3d eye, double fov = 45) {
    CameraKey k;
    k.time = t;
    k.camera.eye = eye;
    k.camera.lookAt = {0, 0, 10};
    k.camera.fovY = fov;
    return k;
}

TEST(Animation, CameraKeysLinear) {
    CameraPath p;
    p.kind = CameraPath::Kind::Keys;
    p.keys = {key(1, {0, 0, 0}, 40), key(3, {4, 2, 0}, 60)};
    const CameraDesc base;
    expectNear(p.at(base, 0).eye, Vec3d(0, 0, 0), 0); // held before the first key
    expectNear(p.at(base, 1).eye, Vec3d(0, 0, 0), 0);
    expectNear(p.at(base, 2).eye, Vec3d(2, 1, 0), 1e-15);
    expectNear(p.at(base, 2.5).eye, Vec3d(3, 1.5, 0), 1e-15);
    EXPECT_NEAR(p.at(base, 2.5).fovY, 55, 1e-13);
    expectNear(p.at(base, 3).eye, Vec3d(4, 2, 0), 0);
    expectNear(p.at(base, 9).eye, Vec3d(4, 2, 0), 0); // held after the last key
}

TEST(Animation, CameraKeysCatmullRom) {
    CameraPath p;
    p.kind = CameraPath::Kind::Keys;
    p.catmullRom = true;
    p.keys = {key(0, {0, 0, 0}), key(1, {1, 0, 0}), key(2, {1, 1, 0})};
    const CameraDesc base;
    // Through every key.
    for (const CameraKey& k : p.keys) {
        expectNear(p.at(base, k.time).eye, k.camera.eye, 1e-15);
    }
    // Hand-computed: tangents m0 = P1 − P0 = (1,0,0), m1 = (P2 − P0)/2 = (0.5,0.5,0); at u = ½
    // the Hermite weights are ½, ⅛, ½, −⅛: (0.125,0,0) + (0.5,0,0) − (0.0625,0.0625,0).
    expectNear(p.at(base, 0.5).eye, Vec3d(0.5625, -0.0625, 0), 1e-15);
    // On keys in uniform motion along a line it is exactly the linear motion.
    CameraPath line = p;
    line.keys = {key(0, {0, 0, 0}), key(1, {1, 2, 0}), key(2, {2, 4, 0}), key(4, {4, 8, 0})};
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 4);
    for (int i = 0; i < 1000; ++i) {
        const double t = u(rng);
        expectNear(line.at(base, t).eye, Vec3d(t, 2 * t, 0), 1e-12);
    }
}

std::string animatedSceneText(const std::string& extra = "") {
    return R"({
        "format": "sightline-scene/1",
        "image": { "width": 64, "height": 48 },
        "camera": { "eye": [0, 0, -5], "look_at": [0, 0, 0], "fov_y": 45 },
        "lights": [ { "position": [0, 5, -5] } ],
        "animation": { "frames": 5, "fps": 10 )" +
           extra + R"( },
        "objects": [
            { "type": "sphere", "radius": 0.3,
              "motion": [ { "translate": { "velocity": [-2, 0, 0] } } ] }
        ]
    })";
}

TEST(Animation, LoaderReadsAnimationAndMotion) {
    const Scene s = loadSceneFromText(animatedSceneText(R"(, "camera": { "keys": [
            { "time": 0, "eye": [0, 0, -5], "look_at": [0, 0, 0] },
            { "time": 0.4, "eye": [0, 1, -5], "look_at": [0, 0, 0], "fov_y": 50 } ],
            "interpolation": "catmull-rom" })"),
                                      "mem.json");
    ASSERT_TRUE(s.animation);
    EXPECT_EQ(s.animation->frames, 5);
    EXPECT_EQ(s.animation->fps, 10);
    EXPECT_EQ(s.animation->camera.kind, CameraPath::Kind::Keys);
    EXPECT_TRUE(s.animation->camera.catmullRom);
    ASSERT_EQ(s.animation->camera.keys.size(), 2u);
    EXPECT_EQ(s.animation->camera.keys[1].camera.fovY, 50);
    ASSERT_EQ(s.objects[0].motion.size(), 1u);
    EXPECT_EQ(s.objects[0].motion[0].kind, MotionOp::Kind::Translate);
    const Scene at = sceneAtTime(s, 0.3);
    expectNear(at.objects[0].renderFromObject.point({0, 0, 0}), Vec3d(-0.6, 0, 0), 1e-15);
    EXPECT_TRUE(hasObjectMotion(s));
    // A scene without animation loads with none.
    const Scene still = loadSceneFromText(
        R"({"format": "sightline-scene/1", "camera": {"eye": [0,0,-5], "look_at": [0,0,0]},
            "objects": []})",
        "still.json");
    EXPECT_FALSE(still.animation);
    EXPECT_EQ(chooseAnimationMode(still, false), AnimationMode::DefaultOrbit);
    EXPECT_EQ(chooseAnimationMode(s, false), AnimationMode::Scene);
    EXPECT_EQ(chooseAnimationMode(s, true), AnimationMode::Static);
}

class AnimationCli : public test::TempDirTest {};

// Per frame of an objectId EXR: the centroid of the pixels that show object 1.
std::array<double, 2> idCentroid(const std::filesystem::path& path) {
    Imf::InputFile file(path.string().c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    std::vector<std::uint32_t> ids(std::size_t(w) * std::size_t(h));
    Imf::FrameBuffer fb;
    fb.insert("objectId", Imf::Slice(Imf::UINT, reinterpret_cast<char*>(ids.data()),
                                     sizeof(std::uint32_t), sizeof(std::uint32_t) * w));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    double sx = 0, sy = 0, n = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (ids[std::size_t(y) * std::size_t(w) + std::size_t(x)] == 1) {
                sx += x + 0.5;
                sy += y + 0.5;
                n += 1;
            }
        }
    }
    EXPECT_GT(n, 10);
    return {sx / n, sy / n};
}

TEST_F(AnimationCli, RenderFramesNamesFilesAndFollowsTheMotion) {
    const auto scene = dir() / "anim.json";
    test::writeText(scene, animatedSceneText());
    const test::CliResult r =
        test::runCli({"render", scene.string(), "--frames", "1-3", "--aov", "id", "--threads", "1",
                      "-o", (dir() / "out.exr").string()},
                     dir());
    ASSERT_EQ(r.status, 0) << r.err;
    for (int f = 1; f <= 3; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "out_%04d.exr", f);
        ASSERT_TRUE(std::filesystem::exists(dir() / name)) << name << "\n" << r.out;
        // The sphere's centre at t = f/10 is x = −2t; seen from (0,0,−5) down +z with y up,
        // world −x is on the image's right: raster x = W/2 − (x/z)/(tan(fov/2)·W/H)·W/2.
        const double x = -2.0 * f / 10.0;
        const double tanHalf = std::tan(radians(22.5));
        const double expectedX = 32 - (x / 5.0) / (tanHalf * 64.0 / 48.0) * 32;
        const auto c = idCentroid(dir() / name);
        EXPECT_NEAR(c[0], expectedX, 0.5) << "frame " << f;
        EXPECT_NEAR(c[1], 24, 0.5) << "frame " << f;
    }
    EXPECT_FALSE(std::filesystem::exists(dir() / "out_0000.exr"));
    EXPECT_FALSE(std::filesystem::exists(dir() / "out_0004.exr"));
    // A printf pattern is honoured.
    const test::CliResult r2 =
        test::runCli({"render", scene.string(), "--frames", "4", "--aov", "id", "--threads", "1",
                      "-o", (dir() / "f%03d.exr").string()},
                     dir());
    ASSERT_EQ(r2.status, 0) << r2.err;
    EXPECT_TRUE(std::filesystem::exists(dir() / "f004.exr"));
}

TEST_F(AnimationCli, RenderFramesOfAStillSceneFollowTheDefaultOrbit) {
    const auto scene = dir() / "still.json";
    test::writeText(scene, R"({
        "format": "sightline-scene/1",
        "image": { "width": 64, "height": 48 },
        "camera": { "eye": [0, 0, -5], "look_at": [0, 0, 0], "fov_y": 45 },
        "lights": [ { "position": [0, 5, -5] } ],
        "objects": [ { "type": "sphere", "center": [1, 0, 0], "radius": 0.3 } ]
    })");
    const test::CliResult r =
        test::runCli({"render", scene.string(), "--frames", "30", "--aov", "id", "--threads", "1",
                      "-o", (dir() / "orbit.exr").string()},
                     dir());
    ASSERT_EQ(r.status, 0) << r.err;
    // Frame 30 at 30 fps: t = 1 s, the eye turned 45° about +y round look_at:
    // eye = (−5 sin 45°, 0, −5 cos 45°). The sphere's centre in that camera's frame
    // (f = −eye/|eye|, r = f × up), then the pinhole projection.
    const double s45 = std::sqrt(0.5);
    const Vec3d eye(-5 * s45, 0, -5 * s45);
    const Vec3d f = glm::normalize(-eye);
    const Vec3d right = glm::normalize(glm::cross(f, Vec3d(0, 1, 0)));
    const Vec3d rel = Vec3d(1, 0, 0) - eye;
    const double x = glm::dot(rel, right), z = glm::dot(rel, f);
    const double tanHalf = std::tan(radians(22.5));
    const double expectedX = 32 * (1 + x / (z * tanHalf * 64.0 / 48.0));
    const auto c = idCentroid(dir() / "orbit_0030.exr");
    EXPECT_NEAR(c[0], expectedX, 0.5);
    EXPECT_NEAR(c[1], 24, 0.5);
    EXPECT_NE(r.out.find("default orbit"), std::string::npos) << r.out;
}

TEST_F(AnimationCli, RenderFramesRejectsBadRanges) {
    const auto scene = dir() / "anim.json";
    test::writeText(scene, animatedSceneText());
    for (const char* range : {"3-1", "0-5", "x", "-1-2", "1-2x"}) {
        const test::CliResult r = test::runCli(
            {"render", scene.string(), "--frames", range, "-o", (dir() / "o.exr").string()}, dir());
        EXPECT_EQ(r.status, 2) << range << ": " << r.err;
        EXPECT_NE(r.err.find("--frames"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir() / "o_0000.exr"));
    }
}

} // namespace
} // namespace sightline

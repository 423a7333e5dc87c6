// The fast Z-buffer's fused path (hsr/ZBufferFast.h, ShadingPass::shadeTile): visibility and
// Gouraud shading per tile, from a visibility buffer of the tile's own, with the shared
// vertices lit lazily. Oracle: the two-phase path (ZBufferFastOptions::fuse = false: the
// full-frame visibility buffer, then ShadingPass::shade), which the other tests hold to the
// notes path and the per-pixel references; the two must agree bit for bit in every plane of
// the image and in every counter, on the shipped scenes, on random soups with twins and with
// near-plane clipping (so one scene triangle gives several projected ones), on meshes with
// shared vertices, with kExact records (a floor through the near distance of the eye), with a
// tile showing more triangles than any fixed chunk, over consecutive frames (the lazy
// lighting's frame stamps), for 1 and 2 threads and bin tiles of 8, 16 and 64 pixels.
#include "HsrOracle.h"
#include "TriangleSoup.h"

#include "core/scene/SceneLoader.h"
#include "hsr/ZBufferFast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <vector>

namespace sightline {
namespace {

struct FuseRun {
    std::vector<Framebuffer> images; // one per frame
    std::vector<FrameStats> stats;
    std::size_t visibleWidth = 0;     // of visibility() after the last frame
    std::set<std::uint32_t> shownIds; // the last frame's visible projected triangles (two-phase)
};

struct FuseSetup {
    int threads = 2;
    int binTile = 128; // the renderer's default
    int tile = 16;
    bool allPlanes = true; // else RGBA and Z only
    int frames = 1;        // the later frames orbit the eye about the look-at point
};

FuseRun render(const Scene& scene, bool fuse, const FuseSetup& setup) {
    ZBufferFastOptions options;
    options.shading.mode = ShadingMode::Gouraud;
    options.binTileSize = setup.binTile;
    options.fuse = fuse;
    ZBufferFastRenderer renderer(options);
    RenderSettings settings;
    settings.threads = setup.threads;
    settings.tileSize = setup.tile;
    renderer.setScene(scene, settings);
    FuseRun run;
    for (int frame = 0; frame < setup.frames; ++frame) {
        CameraDesc view = scene.camera;
        const double angle = 0.3 * frame;
        const Vec3d d = view.eye - view.lookAt;
        view.eye = view.lookAt + Vec3d(std::cos(angle) * d.x + std::sin(angle) * d.z, d.y,
                                       -std::sin(angle) * d.x + std::cos(angle) * d.z);
        const Camera camera(view, scene.width, scene.height);
        Framebuffer image(scene.width, scene.height);
        if (!setup.allPlanes) {
            image.setPlanes(FramebufferPlanes{false, false});
        }
        FrameStats stats;
        renderer.renderFrame(camera, image, stats);
        run.images.push_back(std::move(image));
        run.stats.push_back(stats);
    }
    const VisibilityBuffer& visible = renderer.visibility();
    run.visibleWidth = std::size_t(visible.width());
    for (std::uint32_t id : visible.trianglePlane()) {
        if (id != VisibilityBuffer::kNone) {
            run.shownIds.insert(id);
        }
    }
    return run;
}

template <typename T>
std::size_t differing(const std::vector<T>& a, const std::vector<T>& b) {
    if (a.size() != b.size()) {
        return std::max(a.size(), b.size()) + 1;
    }
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        n += std::memcmp(&a[i], &b[i], sizeof(T)) != 0 ? 1 : 0;
    }
    return n;
}

// The fused run against the two-phase one: every plane bit for bit, every counter, the stage
// names. Returns the two-phase run.
FuseRun expectSameAsTwoPhase(const Scene& scene, const FuseSetup& setup, const std::string& what) {
    const FuseRun twoPhase = render(scene, false, setup);
    const FuseRun fused = render(scene, true, setup);
    EXPECT_GT(twoPhase.visibleWidth, 0u) << what;
    EXPECT_EQ(fused.visibleWidth, 0u) << what << ": the fused path leaves visibility() empty";
    for (int f = 0; f < setup.frames; ++f) {
        const Framebuffer& a = twoPhase.images[std::size_t(f)];
        const Framebuffer& b = fused.images[std::size_t(f)];
        const std::string at = what + " frame " + std::to_string(f);
        EXPECT_EQ(differing(a.rgbaPlane(), b.rgbaPlane()), 0u) << at;
        EXPECT_EQ(differing(a.depthPlane(), b.depthPlane()), 0u) << at;
        EXPECT_EQ(differing(a.normalPlane(), b.normalPlane()), 0u) << at;
        EXPECT_EQ(differing(a.objectIdPlane(), b.objectIdPlane()), 0u) << at;
        const FrameStats& sa = twoPhase.stats[std::size_t(f)];
        const FrameStats& sb = fused.stats[std::size_t(f)];
        EXPECT_GE(sa.counters().size(), 6u) << at;
        EXPECT_EQ(sa.counters().size(), sb.counters().size()) << at;
        for (std::size_t c = 0; c < std::min(sa.counters().size(), sb.counters().size()); ++c) {
            EXPECT_STREQ(sa.counters()[c].name, sb.counters()[c].name) << at;
            EXPECT_EQ(sa.counters()[c].value, sb.counters()[c].value)
                << at << ": " << sa.counters()[c].name;
        }
        EXPECT_EQ(sa.stages().size(), sb.stages().size()) << at;
        for (std::size_t s = 0; s < std::min(sa.stages().size(), sb.stages().size()); ++s) {
            EXPECT_STREQ(sa.stages()[s].name, sb.stages()[s].name) << at;
        }
        // Not a blank frame.
        std::size_t covered = 0;
        for (const Vec4f& p : a.rgbaPlane()) {
            covered += p.w > 0 ? 1 : 0;
        }
        EXPECT_GE(covered, a.pixelCount() / 50) << at;
    }
    return twoPhase;
}

// A smooth wavy grid (every inner vertex shared by six triangles) over a checker floor and a
// sphere: shared vertices, per-corner (checker) and lane corners in one frame.
Scene sharedMesh(int n, int width, int height) {
    const std::string text = R"({
      "format": "sightline-scene/1",
      "image": { "width": 64, "height": 64 },
      "camera": { "eye": [0.3, 2.2, -3.2], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 50 },
      "lights": [ { "type": "point", "position": [-3, 5, -4], "color": [0.9, 0.9, 0.9] },
                  { "type": "point", "position": [4, 3, -2], "color": [0.3, 0.3, 0.4] } ],
      "materials": {
        "grid": { "color": [0.7, 0.6, 0.5], "ka": 0.1, "kd": 0.7, "ks": 0.4, "shininess": 30 },
        "floor": { "pattern": { "type": "checker", "colors": [[0.9, 0.9, 0.9], [0.1, 0.1, 0.1]],
                                "size": 0.5 }, "ka": 0.1, "kd": 0.8 }
      },
      "objects": [
        { "type": "plane", "normal": [0, 1, 0], "offset": -0.6, "material": "floor" },
        { "type": "sphere", "center": [1.2, 0.1, 0.8], "radius": 0.5, "material": "grid" }
      ]
    })";
    Scene scene = loadSceneFromText(text, "fuse.json");
    scene.width = width;
    scene.height = height;
    auto mesh = std::make_shared<TriangleMesh>();
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const float x = -1.5f + 3.0f * float(i) / float(n);
            const float z = -1.5f + 3.0f * float(j) / float(n);
            mesh->positions.push_back(Vec3f(x, 0.25f * std::sin(3 * x) * std::cos(2 * z), z));
        }
    }
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const auto v = std::uint32_t(j * (n + 1) + i);
            const auto up = v + std::uint32_t(n + 1);
            mesh->triangles.push_back({v, up, v + 1});
            mesh->triangles.push_back({v + 1, up, up + 1});
        }
    }
    SceneObject o;
    o.shape = MeshShape{mesh, "grid", true};
    o.material = 0;
    scene.objects.push_back(std::move(o));
    return scene;
}

TEST(HsrZBufferFuse, ShippedScenesAsTheTwoPhasePath) {
    // whitted and whitted2 have transparent materials: as shipped both runs take the two phases;
    // with every transmit set to 0 (opaque copies) the fused path.
    int cases = 0;
    for (const char* file : {"scenes/bunny.json", "scenes/quadrics.json", "scenes/bodies.json",
                             "scenes/whitted2.json", "scenes/whitted.json"}) {
        const Scene shipped = test::loadSmall(file, 203, 117);
        bool transparent = false;
        Scene opaque = shipped;
        for (Material& m : opaque.materials) {
            transparent = transparent || m.transmit > 0;
            m.transmit = 0;
        }
        for (int threads : {1, 2}) {
            for (int binTile : {8, 16, 64, 128}) {
                FuseSetup setup;
                setup.threads = threads;
                setup.binTile = binTile;
                setup.allPlanes = binTile != 16;
                const std::string what = std::string(file) + " threads " + std::to_string(threads) +
                                         " bin " + std::to_string(binTile);
                if (transparent) {
                    const FuseRun a = render(shipped, true, setup);
                    const FuseRun b = render(shipped, false, setup);
                    EXPECT_GT(a.visibleWidth, 0u) << what;
                    EXPECT_EQ(differing(a.images[0].rgbaPlane(), b.images[0].rgbaPlane()), 0u)
                        << what;
                }
                expectSameAsTwoPhase(opaque, setup, what);
                ++cases;
            }
        }
    }
    EXPECT_EQ(cases, 5 * 2 * 4);
}

TEST(HsrZBufferFuse, SharedVerticesLitOnceOverConsecutiveFrames) {
    int cases = 0;
    for (int threads : {1, 2}) {
        for (int binTile : {8, 64, 128}) {
            FuseSetup setup;
            setup.threads = threads;
            setup.binTile = binTile;
            setup.frames = 3;
            const FuseRun run = expectSameAsTwoPhase(sharedMesh(40, 160, 120), setup,
                                                     "grid threads " + std::to_string(threads) +
                                                         " bin " + std::to_string(binTile));
            for (const FrameStats& stats : run.stats) {
                EXPECT_GT(stats.count("shared vertices lit"), 200u);
            }
            ++cases;
        }
    }
    EXPECT_EQ(cases, 2 * 3);
}

TEST(HsrZBufferFuse, SoupsWithTwinsAndClippedTriangles) {
    int cases = 0;
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
        // spread 0.12: small triangles, one pixel or a few; spread 3 with the eye at 2: many
        // cross the near plane, clipped into two projected triangles of one scene triangle.
        for (const double spread : {0.12, 3.0}) {
            const Scene scene =
                test::triangleSoup(spread < 1 ? 3000 : 300, spread, 2.0, 131, 97, seed, 5);
            FuseSetup setup;
            setup.threads = 1 + int(seed % 2);
            setup.binTile = seed <= 2 ? 16 : 8;
            setup.frames = 2;
            setup.allPlanes = seed % 2 == 0;
            const FuseRun run = expectSameAsTwoPhase(scene, setup,
                                                     "soup seed " + std::to_string(seed) +
                                                         " spread " + std::to_string(spread));
            if (spread > 1) {
                EXPECT_GT(run.stats[0].count("polygons after clip"),
                          run.stats[0].count("polygons in"));
            }
            ++cases;
        }
    }
    EXPECT_EQ(cases, 4 * 2);
}

TEST(HsrZBufferFuse, ExactRecordsTakeTheTilesColours) {
    // A floor lower than the near distance under the eye: its records are kExact
    // (hsr/GouraudPixels.h), its pixels the general path's, with the tile's vertex colours.
    const std::string text = R"({
      "format": "sightline-scene/1",
      "image": { "width": 150, "height": 90 },
      "camera": { "eye": [0, 0.02, 0], "look_at": [0.1, 0.02, 1], "up": [0, 1, 0], "fov_y": 60 },
      "lights": [ { "type": "point", "position": [-2, 3, 1], "color": [1, 1, 1] } ],
      "materials": { "grey": { "color": [0.8, 0.4, 0.2], "ka": 0.2, "kd": 0.7 } },
      "objects": [
        { "type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "grey" },
        { "type": "sphere", "center": [0.5, 1, 6], "radius": 1, "material": "grey" }
      ]
    })";
    Scene scene = loadSceneFromText(text, "floor.json");
    ZBufferFastRenderer probe;
    const double near = test::renderOneFrame(probe, scene).near;
    int cases = 0;
    for (double eyeInNear : {0.5, 0.25}) {
        scene.camera.eye.y = scene.camera.lookAt.y = eyeInNear * near;
        for (int threads : {1, 2}) {
            FuseSetup setup;
            setup.threads = threads;
            setup.binTile = 16;
            setup.frames = 2;
            expectSameAsTwoPhase(scene, setup, "floor " + std::to_string(eyeInNear));
            ++cases;
        }
    }
    EXPECT_EQ(cases, 2 * 2);
}

TEST(HsrZBufferFuse, ATileShowingMoreTrianglesThanAnyChunk) {
    // One 64-pixel bin tile holds the whole image: thousands of one-pixel triangles shown in
    // it, more than the 16-triangle chunks and the 1024-triangle lists of the two-phase pass.
    const Scene scene = test::triangleSoup(20000, 0.03, 2.5, 64, 64, 9, 7);
    int cases = 0;
    for (int threads : {1, 2}) {
        FuseSetup setup;
        setup.threads = threads;
        setup.binTile = 64;
        const FuseRun run = expectSameAsTwoPhase(scene, setup, "dense " + std::to_string(threads));
        EXPECT_GT(run.shownIds.size(), 1100u);
        ++cases;
    }
    EXPECT_EQ(cases, 2);
}

TEST(HsrZBufferFuse, OtherShadingModesKeepTheTwoPhases) {
    const Scene scene = test::loadSmall("scenes/bunny.json", 96, 64);
    for (ShadingMode mode : {ShadingMode::Flat, ShadingMode::Phong}) {
        ZBufferFastOptions options;
        options.shading.mode = mode;
        ZBufferFastRenderer renderer(options);
        test::renderOneFrame(renderer, scene, 2, 16);
        EXPECT_EQ(renderer.visibility().width(), 96); // written: not the fused path
    }
    ZBufferFastOptions options;
    options.shading.mode = ShadingMode::Gouraud;
    options.shading.shadows = true;
    options.shading.shadowResolution = 64;
    ZBufferFastRenderer shadows(options);
    test::renderOneFrame(shadows, scene, 2, 16);
    EXPECT_EQ(shadows.visibility().width(), 96);
}

} // namespace
} // namespace sightline

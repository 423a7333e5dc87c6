// The shared shading pass of the image methods (hsr/ShadingPass.h): --shading flat, gouraud
// and phong (#37–#40) and --shadows (#41).
// Oracles: the ray tracer (raytrace/WhittedRenderer, max depth 0) on a smooth mesh that nothing
// shadows; the #37 formula written out in the test for a plane, a fan of triangles and one of
// its vertices, with Gouraud's interpolation done on the screen from the projected vertices;
// a brute-force ray cast over the same triangles for the shadow mask.
#include "CliRunner.h"
#include "TempDirTest.h"

#include "core/scene/SceneLoader.h"
#include "hsr/ScenePolygons.h"
#include "hsr/ShadowMap.h"
#include "hsr/ShadowMapCap.h"
#include "hsr/ZBufferRenderer.h"
#include "raytrace/WhittedRenderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>

namespace sightline {
namespace {

Framebuffer renderZBuffer(const Scene& scene, const ShadingOptions& shading, int threads = 1,
                          int tile = 16, FrameStats* statsOut = nullptr) {
    ZBufferOptions options;
    options.shading = shading;
    ZBufferRenderer renderer(options);
    RenderSettings settings;
    settings.threads = threads;
    settings.tileSize = tile;
    renderer.setScene(scene, settings);
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer image(scene.width, scene.height);
    FrameStats stats;
    renderer.renderFrame(camera, image, stats);
    if (statsOut) {
        *statsOut = stats;
    }
    return image;
}

ShadingOptions mode(ShadingMode m, bool shadows = false) {
    ShadingOptions o;
    o.mode = m;
    o.shadows = shadows;
    return o;
}

double maxDifference(const Vec4f& a, const Vec4f& b) {
    return std::max(
        {std::abs(double(a.x) - b.x), std::abs(double(a.y) - b.y), std::abs(double(a.z) - b.z)});
}

// #37 written out: I = Ia·ka·C + Il·(kd·C·(n·L) + ks·(R·V)^s), one light, n facing the eye.
struct Model {
    Vec3d ambient, color, light, lightColor;
    double ka, kd, ks, shininess;
    Vec3d at(const Vec3d& p, const Vec3d& normal, const Vec3d& eye) const {
        const Vec3d n = glm::normalize(normal);
        const Vec3d l = glm::normalize(light - p);
        const Vec3d v = glm::normalize(eye - p);
        Vec3d i = ambient * ka * color;
        const double cosTheta = glm::dot(n, l);
        if (cosTheta > 0) {
            const Vec3d r = 2.0 * cosTheta * n - l;
            const double spec =
                ks > 0 ? ks * std::pow(std::max(0.0, glm::dot(r, v)), shininess) : 0.0;
            i += lightColor * (kd * cosTheta * color + Vec3d(spec));
        }
        return i;
    }
};

// ---- Phong against the ray tracer ----

// The bunny alone, lit by one light at the eye: every point the eye sees, the light sees, so the
// ray tracer's shadow rays change nothing and the two methods must agree.
TEST(HsrShading, PhongMatchesTheRayTracerOnTheSmoothBunny) {
    const std::string text = R"({
      "format": "sightline-scene/1",
      "image": { "width": 240, "height": 135 },
      "camera": { "eye": [-2.6, 3.1, -7.6], "look_at": [-0.75, 1.15, 0.4], "up": [0, 1, 0],
                  "fov_y": 22 },
      "background": [0.1, 0.14, 0.26], "ambient": [1, 1, 1],
      "lights": [ { "type": "point", "position": [-2.6, 3.1, -7.6], "color": [0.9, 0.9, 0.85] } ],
      "materials": { "bunny": { "color": [0.92, 0.82, 0.68], "ka": 0.12, "kd": 0.75, "ks": 0.35,
                                "shininess": 50 } },
      "objects": [ { "type": "mesh", "file": "/usr/share/glmark2/models/bunny.obj",
                     "smooth": true,
                     "transform": [ { "scale": 1.5 }, { "translate": [0, 1.4869, 0] } ],
                     "material": "bunny" } ]
    })";
    const Scene scene = loadSceneFromText(text, "bunny-from-eye.json");
    const Framebuffer phong = renderZBuffer(scene, mode(ShadingMode::Phong));
    const Framebuffer flat = renderZBuffer(scene, mode(ShadingMode::Flat));

    WhittedRenderer tracer(TracePath::Fast);
    RenderSettings settings;
    settings.threads = 1;
    settings.maxDepth = 0;
    tracer.setScene(scene, settings);
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer traced(scene.width, scene.height);
    FrameStats stats;
    tracer.renderFrame(camera, traced, stats);

    const std::size_t pixels = traced.rgbaPlane().size();
    std::size_t bunny = 0, equal = 0, flatEqual = 0;
    for (std::size_t k = 0; k < pixels; ++k) {
        bunny += traced.objectIdPlane()[k] != 0 ? 1 : 0;
        equal += maxDifference(phong.rgbaPlane()[k], traced.rgbaPlane()[k]) <= 1.0 / 255 ? 1 : 0;
        flatEqual += maxDifference(flat.rgbaPlane()[k], traced.rgbaPlane()[k]) <= 1.0 / 255 ? 1 : 0;
    }
    ASSERT_EQ(pixels, 240u * 135u);
    EXPECT_GE(double(bunny), 0.2 * double(pixels));
    EXPECT_GE(double(equal), 0.99 * double(pixels));
    // Flat shading is visibly different on the same mesh: the comparison can tell.
    EXPECT_LT(double(flatEqual), double(pixels - bunny) + 0.7 * double(bunny));
    std::cout << "[ phong vs ray tracer ] " << equal << " of " << pixels << " pixels within 1/255 ("
              << bunny << " on the bunny)\n";
}

// ---- Flat: a plane lit from above ----

TEST(HsrShading, FlatPlaneIsAmbientPlusKdCosTheta) {
    const std::string text = R"({
      "format": "sightline-scene/1",
      "image": { "width": 96, "height": 64 },
      "camera": { "eye": [0, 2, -4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 50 },
      "ambient": [0.5, 0.5, 0.5],
      "lights": [ { "type": "point", "position": [0.3, 4, 0.5], "color": [0.9, 0.8, 1.0] } ],
      "materials": { "m": { "color": [0.8, 0.6, 0.4], "ka": 0.2, "kd": 0.7, "ks": 0 } },
      "objects": [ { "type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "m" } ]
    })";
    const Scene scene = loadSceneFromText(text, "plane.json");
    const Model model{Vec3d(0.5), {0.8, 0.6, 0.4}, {0.3, 4, 0.5}, {0.9, 0.8, 1.0}, 0.2, 0.7, 0, 1};
    const Camera camera(scene.camera, scene.width, scene.height);
    int cases = 0;
    for (ShadingMode m : {ShadingMode::Flat, ShadingMode::Phong}) {
        const Framebuffer image = renderZBuffer(scene, mode(m));
        std::size_t floor = 0;
        for (int j = 0; j < scene.height; ++j) {
            for (int i = 0; i < scene.width; ++i) {
                const RayD ray = camera.generateRayD(i + 0.5, j + 0.5);
                if (!(ray.direction.y < -1e-3)) {
                    EXPECT_EQ(image.objectId(i, j), 0u) << i << "," << j;
                    continue;
                }
                ++floor;
                const Vec3d p = ray.origin - (ray.origin.y / ray.direction.y) * ray.direction;
                const Vec3d expected = model.at(p, {0, 1, 0}, ray.origin);
                const Vec4f got = image.rgba(i, j);
                ASSERT_EQ(image.objectId(i, j), 1u) << i << "," << j;
                EXPECT_NEAR(got.x, expected.x, 2e-5) << i << "," << j;
                EXPECT_NEAR(got.y, expected.y, 2e-5) << i << "," << j;
                EXPECT_NEAR(got.z, expected.z, 2e-5) << i << "," << j;
            }
        }
        EXPECT_GE(floor, std::size_t(0.4 * scene.width * scene.height));
        ++cases;
    }
    EXPECT_EQ(cases, 2);
}

// ---- Gouraud and Phong on a fan of four triangles facing the eye ----

class HsrShadingFan : public test::TempDirTest {
protected:
    // A square in the plane z = 0 (seen from z = −3, so screen-linear and perspective-correct
    // interpolation agree), split into four triangles around its centre vertex, each vertex
    // with its own normal; the centre projects to the centre of pixel (32, 32).
    Scene fanScene() const {
        const std::filesystem::path obj = dir() / "fan.obj";
        std::ofstream(obj) << "v 0 0 0\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                              "vn 0.3 0.2 -1\nvn -0.5 -0.4 -1\nvn 0.6 -0.3 -1\nvn 0.2 0.7 -1\n"
                              "vn -0.4 0.5 -1\n"
                              "f 1//1 3//3 2//2\nf 1//1 4//4 3//3\nf 1//1 5//5 4//4\n"
                              "f 1//1 2//2 5//5\n";
        const std::string text = R"({
          "format": "sightline-scene/1",
          "image": { "width": 65, "height": 65 },
          "camera": { "eye": [0, 0, -3], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45 },
          "ambient": [0.4, 0.4, 0.4],
          "lights": [ { "type": "point", "position": [1, 2, -4], "color": [1, 0.9, 0.8] } ],
          "materials": { "m": { "color": [0.3, 0.7, 0.5], "ka": 0.3, "kd": 0.6, "ks": 0.5,
                                "shininess": 8 } },
          "objects": [ { "type": "mesh", "file": ")" +
                                 obj.string() + R"(", "smooth": true, "material": "m" } ]
        })";
        return loadSceneFromText(text, dir() / "fan.json");
    }
    const Model m_model{Vec3d(0.4), {0.3, 0.7, 0.5}, {1, 2, -4}, {1, 0.9, 0.8}, 0.3, 0.6, 0.5, 8};
    const Vec3d m_eye{0, 0, -3};
    const Vec3d m_positions[5] = {{0, 0, 0}, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    const Vec3d m_normals[5] = {
        {0.3, 0.2, -1}, {-0.5, -0.4, -1}, {0.6, -0.3, -1}, {0.2, 0.7, -1}, {-0.4, 0.5, -1}};
    const int m_faces[4][3] = {{0, 2, 1}, {0, 3, 2}, {0, 4, 3}, {0, 1, 4}};
};

TEST_F(HsrShadingFan, GouraudIsTheScreenLinearMixOfTheVertexColours) {
    const Scene scene = fanScene();
    const Framebuffer image = renderZBuffer(scene, mode(ShadingMode::Gouraud));
    const Camera camera(scene.camera, scene.width, scene.height);
    Vec3d color[5];
    Vec3d raster[5];
    for (int v = 0; v < 5; ++v) {
        color[v] = m_model.at(m_positions[v], m_normals[v], m_eye);
        raster[v] = camera.toRaster(m_positions[v]);
    }
    std::size_t inside = 0;
    for (int j = 0; j < scene.height; ++j) {
        for (int i = 0; i < scene.width; ++i) {
            const Vec3d q(i + 0.5, j + 0.5, 0);
            for (const auto& f : m_faces) {
                const Vec3d& a = raster[f[0]];
                const Vec3d& b = raster[f[1]];
                const Vec3d& c = raster[f[2]];
                const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
                const double wb = ((q.x - a.x) * (c.y - a.y) - (q.y - a.y) * (c.x - a.x)) / area;
                const double wc = ((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) / area;
                const double wa = 1 - wb - wc;
                if (std::min({wa, wb, wc}) < 1e-3) {
                    continue; // outside, or on an edge (either triangle may own it)
                }
                ++inside;
                const Vec3d expected = wa * color[f[0]] + wb * color[f[1]] + wc * color[f[2]];
                const Vec4f got = image.rgba(i, j);
                EXPECT_NEAR(got.x, expected.x, 1e-4) << i << "," << j;
                EXPECT_NEAR(got.y, expected.y, 1e-4) << i << "," << j;
                EXPECT_NEAR(got.z, expected.z, 1e-4) << i << "," << j;
            }
        }
    }
    EXPECT_GE(inside, 1000u);
}

TEST_F(HsrShadingFan, PhongAtAVertexIsTheModelAtThatVertex) {
    const Scene scene = fanScene();
    const Camera camera(scene.camera, scene.width, scene.height);
    const Vec3d centre = camera.toRaster(m_positions[0]);
    ASSERT_NEAR(centre.x, 32.5, 1e-9);
    ASSERT_NEAR(centre.y, 32.5, 1e-9);
    const Vec3d expected = m_model.at(m_positions[0], m_normals[0], m_eye);
    const Vec4f phong = renderZBuffer(scene, mode(ShadingMode::Phong)).rgba(32, 32);
    EXPECT_NEAR(phong.x, expected.x, 1e-4);
    EXPECT_NEAR(phong.y, expected.y, 1e-4);
    EXPECT_NEAR(phong.z, expected.z, 1e-4);
    // The vertex normal matters there: the face normal gives another colour.
    const Vec4f flat = renderZBuffer(scene, mode(ShadingMode::Flat)).rgba(32, 32);
    EXPECT_GT(maxDifference(flat, Vec4f(Vec3f(expected), 1)), 0.02);
}

// ---- Shadows ----

// Möller–Trumbore in double: does the segment p + s·(q − p), s in (lo, hi), meet the triangle?
bool segmentHits(const Vec3d& p, const Vec3d& q, const Vec3d& a, const Vec3d& b, const Vec3d& c,
                 double lo, double hi) {
    const Vec3d d = q - p, e1 = b - a, e2 = c - a;
    const Vec3d h = glm::cross(d, e2);
    const double det = glm::dot(e1, h);
    if (std::abs(det) < 1e-300) {
        return false;
    }
    const Vec3d s = p - a;
    const double u = glm::dot(s, h) / det;
    if (u < 0 || u > 1) {
        return false;
    }
    const Vec3d qv = glm::cross(s, e1);
    const double v = glm::dot(d, qv) / det;
    if (v < 0 || u + v > 1) {
        return false;
    }
    const double t = glm::dot(e2, qv) / det;
    return t > lo && t < hi;
}

TEST(HsrShading, ShadowMapAgreesWithARayCastShadowMask) {
    const std::string text = R"({
      "format": "sightline-scene/1",
      "image": { "width": 160, "height": 120 },
      "camera": { "eye": [0, 4, -6], "look_at": [0, 0.5, 0], "up": [0, 1, 0], "fov_y": 45 },
      "ambient": [1, 1, 1],
      "lights": [ { "type": "point", "position": [0.8, 5, 0.4], "color": [1, 1, 1] } ],
      "materials": { "m": { "color": [0.8, 0.8, 0.8], "ka": 0.1, "kd": 0.8, "ks": 0 } },
      "objects": [
        { "type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "m" },
        { "type": "box", "min": [-0.5, 1, -0.5], "max": [0.5, 1.6, 0.5],
          "transform": [ { "rotate": { "axis": [0, 1, 0], "deg": 25 } } ], "material": "m" }
      ]
    })";
    const Scene scene = loadSceneFromText(text, "box-over-floor.json");
    FrameStats stats;
    const Framebuffer shadowed = renderZBuffer(scene, mode(ShadingMode::Flat, true), 1, 16, &stats);
    const Framebuffer lit = renderZBuffer(scene, mode(ShadingMode::Flat, false));
    EXPECT_GT(stats.count("shadow lookups"), 0u);
    EXPECT_EQ(stats.count("shadow map texels"), 6u * 1024u * 1024u);

    std::vector<Vec3d> corners; // every triangle of the scene, three corners each
    for (const ObjectPolygons& o : scenePolygons(scene, {})) {
        for (const auto& t : o.mesh.triangles) {
            for (int k = 0; k < 3; ++k) {
                corners.emplace_back(o.mesh.positions[t[std::size_t(k)]]);
            }
        }
    }
    ASSERT_EQ(corners.size(), 3u * 14u); // the floor's two triangles and the box's twelve

    const Camera camera(scene.camera, scene.width, scene.height);
    const Vec3d light = scene.lights[0].position;
    const double ambient = 0.1 * 0.8;
    std::size_t candidates = 0, agree = 0, rayShadowed = 0, mapShadowed = 0;
    for (int j = 0; j < scene.height; ++j) {
        for (int i = 0; i < scene.width; ++i) {
            if (lit.objectId(i, j) == 0 || double(lit.rgba(i, j).x) < ambient + 1e-4) {
                continue; // nothing there, or the light is behind the surface
            }
            ++candidates;
            const RayD ray = camera.generateRayD(i + 0.5, j + 0.5);
            const double z = double(lit.depth(i, j));
            const Vec3d p =
                ray.origin + (z / glm::dot(ray.direction, camera.forward())) * ray.direction;
            bool blocked = false;
            for (std::size_t c = 0; c < corners.size() && !blocked; c += 3) {
                blocked = segmentHits(p, light, corners[c], corners[c + 1], corners[c + 2], 1e-4,
                                      1 - 1e-4);
            }
            const bool map = std::abs(double(shadowed.rgba(i, j).x) - ambient) < 1e-5;
            rayShadowed += blocked ? 1 : 0;
            mapShadowed += map ? 1 : 0;
            agree += blocked == map ? 1 : 0;
        }
    }
    ASSERT_GE(candidates, std::size_t(0.5 * scene.width * scene.height));
    EXPECT_GE(double(rayShadowed), 0.02 * double(candidates));
    EXPECT_GE(double(agree), 0.98 * double(candidates));
    std::cout << "[ shadow map vs ray cast ] " << agree << " of " << candidates
              << " lit-side pixels agree (" << rayShadowed << " shadowed by the rays, "
              << mapShadowed << " by the map)\n";
}

// The cap on the maps' memory (hsr/ShadowMapCap.h): 12 lights at the default 1024 would take
// 12 x 24 MiB = 288 MiB. Oracles: the cap itself on the map's byte count and the frame's peak
// bytes; the largest resolution r with 72·r² <= 64 Mi written out (965); the image equal bit for
// bit to asking for 965 directly, with another thread count and tile size.
TEST(HsrShading, ShadowMapsOfManyLightsStayWithinTheCap) {
    std::string lights;
    const int lightCount = 12;
    for (int l = 0; l < lightCount; ++l) {
        lights += std::string(l ? ", " : "") + R"({ "type": "point", "position": [)" +
                  std::to_string(-2.2 + 0.4 * l) + R"(, 5, 0.4], "color": [0.1, 0.1, 0.1] })";
    }
    const std::string text = R"({
      "format": "sightline-scene/1",
      "image": { "width": 64, "height": 48 },
      "camera": { "eye": [0, 4, -6], "look_at": [0, 0.5, 0], "up": [0, 1, 0], "fov_y": 45 },
      "lights": [ )" + lights +
                             R"( ],
      "materials": { "m": { "color": [0.8, 0.8, 0.8], "ka": 0.1, "kd": 0.8, "ks": 0 } },
      "objects": [
        { "type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "m" },
        { "type": "box", "min": [-0.5, 1, -0.5], "max": [0.5, 1.6, 0.5], "material": "m" }
      ]
    })";
    const Scene scene = loadSceneFromText(text, "many-lights.json");
    ASSERT_EQ(scene.lights.size(), std::size_t(lightCount));
    const std::uint64_t capBytes = std::uint64_t(256) << 20;

    ShadowMap map;
    FrameStats mapStats;
    map.setScene(scene, {}, 1024);
    map.build(mapStats);
    EXPECT_LE(map.bytes(), capBytes);
    EXPECT_EQ(map.resolution(), 965); // 72·965² = 67 048 200 <= 2^26 < 72·966²
    EXPECT_EQ(mapStats.count("shadow map texels"), 72u * 965u * 965u);
    // Below the cap nothing changes; one light gets its 8192 (6·8192² = 384 Mi > 64 Mi: 3344).
    EXPECT_EQ(cappedShadowResolution(512, std::size_t(lightCount)), 512);
    EXPECT_EQ(cappedShadowResolution(8192, 1), 3344);
    EXPECT_EQ(cappedShadowResolution(1024, 100000000), 1);

    ShadingOptions asked = mode(ShadingMode::Flat, true);
    ShadingOptions lowered = asked;
    lowered.shadowResolution = 965;
    FrameStats stats;
    const Framebuffer capped = renderZBuffer(scene, asked, 1, 16, &stats);
    const Framebuffer direct = renderZBuffer(scene, lowered, 3, 7);
    EXPECT_LE(stats.peakBytes, capBytes + (std::uint64_t(16) << 20));
    EXPECT_GT(stats.count("shadow lookups blocked"), 0u);
    EXPECT_TRUE(capped.rgbaPlane() == direct.rgbaPlane());
}

TEST(HsrShading, SameImageForAnyThreadCountAndTileSize) {
    const Scene scene = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/whitted.json");
    Scene small = scene;
    small.width = 120;
    small.height = 90;
    int cases = 0;
    for (ShadingMode m : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong}) {
        const Framebuffer one = renderZBuffer(small, mode(m, true), 1, 16);
        const Framebuffer many = renderZBuffer(small, mode(m, true), 3, 7);
        EXPECT_TRUE(one.rgbaPlane() == many.rgbaPlane());
        for (const Vec4f& c : one.rgbaPlane()) {
            ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
        }
        ++cases;
    }
    EXPECT_EQ(cases, 3);
}

// ---- Transparency (#42) ----

// A transparent square (z = 0) in front of a larger opaque one (z = 1), both facing the eye
// at z = −3, lit from the side so the transparent one shadows nothing the eye sees.
class HsrShadingTransparency : public test::TempDirTest {
protected:
    Scene quads(double lookAtX = 0) const {
        const std::filesystem::path back = dir() / "back.obj";
        std::ofstream(back) << "v -1.5 -1.5 1\nv 1.5 -1.5 1\nv 1.5 1.5 1\nv -1.5 1.5 1\n"
                               "f 1 2 3\nf 1 3 4\n";
        const std::filesystem::path front = dir() / "front.obj";
        std::ofstream(front) << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";
        const std::string text = R"({
          "format": "sightline-scene/1",
          "image": { "width": 80, "height": 60 },
          "camera": { "eye": [0, 0, -3], "look_at": [)" +
                                 std::to_string(lookAtX) + R"(, 0, 0],
                      "up": [0, 1, 0], "fov_y": 60 },
          "background": [0.2, 0.3, 0.4], "ambient": [0.5, 0.5, 0.5], "max_depth": 2,
          "lights": [ { "type": "point", "position": [10, 1, -1], "color": [1, 1, 1] } ],
          "materials": {
            "glass": { "color": [0.2, 0.4, 0.9], "ka": 0.2, "kd": 0.3, "ks": 0, "transmit": 0.6,
                       "ior": 1 },
            "wall": { "color": [0.9, 0.5, 0.2], "ka": 0.3, "kd": 0.7, "ks": 0 } },
          "objects": [
            { "type": "mesh", "file": ")" +
                                 front.string() + R"(", "smooth": false,
              "material": "glass" },
            { "type": "mesh", "file": ")" +
                                 back.string() + R"(", "smooth": false,
              "material": "wall" } ]
        })";
        return loadSceneFromText(text, dir() / "quads.json");
    }

    // Every pixel against I = I_glass + t·I_behind, written out with the #37 model.
    void expectComposite(const Scene& scene, const ShadingOptions& options, double t) const {
        const Camera camera(scene.camera, scene.width, scene.height);
        const Model glass{Vec3d(0.5), {0.2, 0.4, 0.9}, {10, 1, -1}, Vec3d(1), 0.2, 0.3, 0, 1};
        const Model wall{Vec3d(0.5), {0.9, 0.5, 0.2}, {10, 1, -1}, Vec3d(1), 0.3, 0.7, 0, 1};
        const Vec3d background(0.2, 0.3, 0.4);
        FrameStats stats;
        const Framebuffer image = renderZBuffer(scene, options, 1, 16, &stats);
        std::size_t both = 0, glassOnly = 0, wallOnly = 0;
        for (int j = 0; j < scene.height; ++j) {
            for (int i = 0; i < scene.width; ++i) {
                const RayD ray = camera.generateRayD(i + 0.5, j + 0.5);
                const Vec3d p0 = ray.at(-ray.origin.z / ray.direction.z);
                const Vec3d p1 = ray.at((1 - ray.origin.z) / ray.direction.z);
                const auto inside = [](const Vec3d& p, double h, double margin) {
                    return std::abs(p.x) < h - margin && std::abs(p.y) < h - margin;
                };
                const auto outside = [](const Vec3d& p, double h, double margin) {
                    return std::abs(p.x) > h + margin || std::abs(p.y) > h + margin;
                };
                const double margin = 0.05;
                Vec3d behind;
                if (inside(p1, 1.5, margin)) {
                    behind = wall.at(p1, {0, 0, -1}, ray.origin);
                } else if (outside(p1, 1.5, margin)) {
                    behind = background;
                } else {
                    continue; // on an edge
                }
                Vec3d expected;
                if (inside(p0, 1.0, margin)) {
                    expected = glass.at(p0, {0, 0, -1}, ray.origin) + t * behind;
                    ++(inside(p1, 1.5, margin) ? both : glassOnly);
                    EXPECT_EQ(image.objectId(i, j), 1u);
                    EXPECT_NEAR(image.depth(i, j), camera.depth(p0), 1e-5);
                } else if (outside(p0, 1.0, margin)) {
                    expected = behind;
                    wallOnly += inside(p1, 1.5, margin) ? 1 : 0;
                } else {
                    continue;
                }
                const Vec4f got = image.rgba(i, j);
                EXPECT_NEAR(got.x, expected.x, 2e-5) << i << "," << j;
                EXPECT_NEAR(got.y, expected.y, 2e-5) << i << "," << j;
                EXPECT_NEAR(got.z, expected.z, 2e-5) << i << "," << j;
            }
        }
        EXPECT_GE(both, 500u);
        EXPECT_GE(wallOnly, 100u);
        EXPECT_EQ(glassOnly, 0u); // the wall is behind the whole glass square in these views
        EXPECT_GE(stats.count("transparent fragments"), both);
    }
};

TEST_F(HsrShadingTransparency, CompositedColourIsTheSurfacePlusTransmitTimesWhatIsBehind) {
    expectComposite(quads(), mode(ShadingMode::Flat), 0.6);
    expectComposite(quads(), mode(ShadingMode::Phong), 0.6);
}

TEST_F(HsrShadingTransparency, MatchesTheRayTracerWithIorOne) {
    const Scene scene = quads();
    const Framebuffer image = renderZBuffer(scene, mode(ShadingMode::Phong));
    WhittedRenderer tracer(TracePath::Fast);
    RenderSettings settings;
    settings.threads = 1;
    tracer.setScene(scene, settings);
    const Camera camera(scene.camera, scene.width, scene.height);
    Framebuffer traced(scene.width, scene.height);
    FrameStats stats;
    tracer.renderFrame(camera, traced, stats);
    ASSERT_GT(stats.refractionRays, 0u);
    const std::size_t pixels = traced.rgbaPlane().size();
    std::size_t equal = 0, glass = 0;
    for (std::size_t k = 0; k < pixels; ++k) {
        glass += traced.objectIdPlane()[k] == 1 ? 1 : 0;
        equal += maxDifference(image.rgbaPlane()[k], traced.rgbaPlane()[k]) <= 1.0 / 255 ? 1 : 0;
    }
    EXPECT_GE(double(glass), 0.2 * double(pixels));
    EXPECT_GE(double(equal), 0.99 * double(pixels));
}

TEST_F(HsrShadingTransparency, TheNotesCurveOfTheTransparencyCoefficient) {
    // Looking off-axis, the squares' normal makes |n_z| = 3 / |(0.8, 0, 3)| with the camera's
    // forward axis: t = t_min + (t_max − t_min)(1 − (1 − |n_z|)^p), t_max = transmit = 0.6.
    ShadingOptions curve = mode(ShadingMode::Flat);
    curve.transparencyPower = 0.5;
    curve.transparencyMin = 0.1;
    const double nz = 3.0 / std::sqrt(0.64 + 9.0);
    const double t = 0.1 + (0.6 - 0.1) * (1.0 - std::pow(1.0 - nz, 0.5));
    ASSERT_GT(std::abs(t - 0.6), 0.05); // the curve makes a difference here
    expectComposite(quads(0.8), curve, t);
    expectComposite(quads(0.8), mode(ShadingMode::Flat), 0.6); // off: transmit as is
}

// ---- CLI ----

class HsrShadingCli : public test::TempDirTest {};

TEST_F(HsrShadingCli, ShadingFlagsRenderAndBadValuesExitTwo) {
    const std::string scene =
        std::string(SIGHTLINE_SOURCE_DIR) + "/tests/scenes/interpenetrating.json";
    const std::string exr = (dir() / "out.exr").string();
    int cases = 0;
    for (const char* m : {"flat", "gouraud", "phong"}) {
        const test::CliResult r =
            test::runCli({"render", scene, "--method", "zbuffer", "--shading", m, "--shadows",
                          "--shadow-resolution", "256", "--transparency-power", "2", "-o", exr},
                         dir());
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_TRUE(std::filesystem::exists(exr));
        std::filesystem::remove(exr);
        ++cases;
    }
    for (const char* bad : {"smooth", "", "Phong"}) {
        test::expectBadInput(
            {"render", scene, "--method", "zbuffer", "--shading", std::string(bad), "-o", exr},
            "--shading", dir());
        ++cases;
    }
    test::expectBadInput(
        {"bench", scene, "--methods", "zbuffer", "--shading", "wire", "--frames", "1"}, "--shading",
        dir());
    ++cases;
    for (const char* bad : {"0", "-1", "nan", "x"}) {
        test::expectBadInput({"render", scene, "--method", "zbuffer", "--transparency-power",
                              std::string(bad), "-o", exr},
                             "--transparency-power", dir());
        ++cases;
    }
    for (const char* bad : {"-0.1", "1.5", "y"}) {
        test::expectBadInput({"render", scene, "--method", "zbuffer", "--transparency-power", "2",
                              "--transparency-min", std::string(bad), "-o", exr},
                             "--transparency-min", dir());
        ++cases;
    }
    EXPECT_EQ(cases, 14);
    EXPECT_FALSE(std::filesystem::exists(exr));
}

} // namespace
} // namespace sightline

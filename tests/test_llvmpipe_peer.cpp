// The llvmpipe peer (bench/LlvmpipePeer.h) must draw the scene our methods draw, through our
// camera: its read-back image is compared pixel by pixel with an independent brute-force
// Möller–Trumbore ray cast of the same triangles through the pixel centres (double precision).
// llvmpipe fixes its thread count per process, so every test here uses kThreads.
#include "bench/LlvmpipePeer.h"
#include "core/geometry/SceneTessellation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

namespace sightline {
namespace {

constexpr int kThreads = 2;
constexpr int kWidth = 160;
constexpr int kHeight = 120;

Material flatColour(const Vec3d& c) {
    Material m;
    m.color = c;
    m.ka = 1; // with kd = ks = 0 and ambient 1 the lit colour is exactly C: it names the object
    m.kd = 0;
    m.ks = 0;
    return m;
}

SceneObject boxObject(const Vec3d& lo, const Vec3d& hi, int material) {
    SceneObject o;
    o.shape = BoxShape{Box3d{lo, hi}};
    o.material = material;
    return o;
}

// A sphere partly in front of one of two boxes, and a flat tetrahedron mesh in the upper right,
// nothing symmetric about the image centre (a flipped or mirrored image cannot pass).
Scene testScene(bool flatColours) {
    Scene s;
    s.width = kWidth;
    s.height = kHeight;
    s.camera.eye = {0.3, 1.2, -5};
    s.camera.lookAt = {0, 0.3, 0};
    s.camera.fovY = 45;
    s.ambient = Vec3d(1);
    s.background = {0.1, 0.2, 0.3};
    s.lights.push_back({Vec3d(-3, 5, -4), Vec3d(1)});
    s.materials.push_back(Material{});
    const Vec3d colours[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}};
    for (const Vec3d& c : colours) {
        Material m = flatColours ? flatColour(c) : Material{};
        m.color = c;
        s.materials.push_back(m);
    }
    // The sphere, nearest the eye, is drawn first: without a working depth test the box behind
    // it would paint over it. (Copies of named objects: moving a temporary SceneObject trips
    // g++ 12's -Wrestrict.)
    SceneObject sphere;
    sphere.shape = SphereShape{Vec3d(0.3, 0.1, -0.2), 0.6};
    sphere.material = 1;
    s.objects.push_back(sphere);
    const SceneObject left = boxObject({-1.6, -0.5, -0.5}, {-0.5, 0.6, 0.5}, 2);
    const SceneObject back = boxObject({0.2, -1.0, 0.5}, {1.4, 0.2, 1.6}, 3);
    s.objects.push_back(left);
    s.objects.push_back(back);
    auto tetra = std::make_shared<TriangleMesh>();
    tetra->positions = {
        {0.9f, 0.9f, -0.3f}, {1.8f, 1.0f, 0.0f}, {1.2f, 1.9f, 0.1f}, {1.3f, 1.2f, -0.9f}};
    tetra->triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    SceneObject mesh;
    mesh.shape = MeshShape{tetra, "tetra", false};
    mesh.material = 4;
    s.objects.push_back(mesh);
    return s;
}

// Möller–Trumbore in double: the ray parameter of the hit, or +inf.
double hitTriangle(const RayD& ray, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d e1 = b - a, e2 = c - a;
    const Vec3d p = glm::cross(ray.direction, e2);
    const double det = glm::dot(e1, p);
    const double inf = std::numeric_limits<double>::infinity();
    if (std::abs(det) < 1e-300) {
        return inf;
    }
    const Vec3d s = ray.origin - a;
    const double u = glm::dot(s, p) / det;
    if (u < 0 || u > 1) {
        return inf;
    }
    const Vec3d q = glm::cross(s, e1);
    const double v = glm::dot(ray.direction, q) / det;
    if (v < 0 || u + v > 1) {
        return inf;
    }
    const double t = glm::dot(e2, q) / det;
    return t > 0 ? t : inf;
}

// The polygons the hsr methods draw (core's tessellateScene), not the peer's own call of it.
std::vector<TriangleMesh> methodPolygons(const Scene& scene,
                                         const TessellationPolicy& policy = {}) {
    std::vector<TriangleMesh> meshes;
    for (const TessellatedObject& o : tessellateScene(scene, policy)) {
        meshes.push_back(o.mesh);
    }
    return meshes;
}

std::size_t triangleCount(const std::vector<TriangleMesh>& meshes) {
    std::size_t n = 0;
    for (const TriangleMesh& m : meshes) {
        n += m.triangleCount();
    }
    return n;
}

// Per pixel (row 0 at the top): 1 + the index of the nearest object, 0 for none.
std::vector<int> referenceIds(const Scene& scene) {
    const std::vector<TriangleMesh> meshes = methodPolygons(scene);
    const Camera camera(scene.camera, kWidth, kHeight);
    std::vector<int> ids(std::size_t(kWidth) * kHeight, 0);
    for (int j = 0; j < kHeight; ++j) {
        for (int i = 0; i < kWidth; ++i) {
            const RayD ray = camera.generateRayD(i + 0.5, j + 0.5);
            double best = std::numeric_limits<double>::infinity();
            for (std::size_t m = 0; m < meshes.size(); ++m) {
                const TriangleMesh& mesh = meshes[m];
                for (const auto& tri : mesh.triangles) {
                    const double t =
                        hitTriangle(ray, Vec3d(mesh.positions[tri[0]]),
                                    Vec3d(mesh.positions[tri[1]]), Vec3d(mesh.positions[tri[2]]));
                    if (t < best) {
                        best = t;
                        ids[std::size_t(j) * kWidth + std::size_t(i)] = int(m) + 1;
                    }
                }
            }
        }
    }
    return ids;
}

// The object a flat-coloured pixel shows: red 1, green 2, blue 3, yellow 4; 0 where alpha = 0.
int idOfPixel(const std::uint8_t* p) {
    if (p[3] == 0) {
        return 0;
    }
    const bool r = p[0] > 127, g = p[1] > 127, b = p[2] > 127;
    if (r && g && !b) {
        return 4;
    }
    if (r && !g && !b) {
        return 1;
    }
    if (!r && g && !b) {
        return 2;
    }
    if (!r && !g && b) {
        return 3;
    }
    return -1;
}

TEST(LlvmpipePeer, NearestObjectMatchesBruteForceRayCastForEveryUpload) {
    const Scene scene = testScene(true);
    const std::vector<int> reference = referenceIds(scene);
    // The scene must be a real test: every object visible, background too.
    std::vector<int> histogram(5, 0);
    for (int id : reference) {
        ++histogram[std::size_t(id)];
    }
    for (int id = 0; id < 5; ++id) {
        EXPECT_GE(histogram[std::size_t(id)], 200) << "object " << id;
    }

    int modes = 0;
    for (LlvmpipeUpload upload : {LlvmpipeUpload::ClientArrays, LlvmpipeUpload::VertexBuffer,
                                  LlvmpipeUpload::DisplayList}) {
        LlvmpipeOptions options;
        options.readBack = true;
        options.upload = upload;
        options.warmupFrames = 0;
        const LlvmpipeResult r = runLlvmpipe(scene, kWidth, kHeight, kThreads, 1, options);
        ASSERT_EQ(r.rgba.size(), std::size_t(kWidth) * kHeight * 4);
        int sameId = 0, sameCoverage = 0;
        for (std::size_t k = 0; k < reference.size(); ++k) {
            const int id = idOfPixel(r.rgba.data() + 4 * k);
            sameId += id == reference[k];
            sameCoverage += (id != 0) == (reference[k] != 0);
        }
        const double n = double(reference.size());
        EXPECT_GE(sameCoverage / n, 0.99) << llvmpipeUploadName(upload);
        EXPECT_GE(sameId / n, 0.99) << llvmpipeUploadName(upload);
        ++modes;
    }
    EXPECT_EQ(modes, 3);
}

TEST(LlvmpipePeer, LitImageCoversWhatTheRayCastSeesAndIsShaded) {
    const Scene scene = testScene(false);
    const std::vector<int> reference = referenceIds(scene);
    LlvmpipeOptions options;
    options.readBack = true;
    const LlvmpipeResult r = runLlvmpipe(scene, kWidth, kHeight, kThreads, 2, options);
    ASSERT_EQ(r.rgba.size(), std::size_t(kWidth) * kHeight * 4);
    int sameCoverage = 0;
    int darkest = 255, brightest = 0; // red channel over the (red) sphere's pixels
    int spherePixels = 0;
    for (std::size_t k = 0; k < reference.size(); ++k) {
        const std::uint8_t* p = r.rgba.data() + 4 * k;
        sameCoverage += (p[3] != 0) == (reference[k] != 0);
        if (reference[k] == 1 && p[3] != 0) {
            darkest = std::min(darkest, int(p[0]));
            brightest = std::max(brightest, int(p[0]));
            ++spherePixels;
        }
    }
    EXPECT_GE(sameCoverage / double(reference.size()), 0.99);
    ASSERT_GE(spherePixels, 200);
    // Diffuse light across a sphere: Gouraud shading varies, it is not one flat colour.
    EXPECT_GE(brightest - darkest, 60);
}

TEST(LlvmpipePeer, ReportsFramesRendererThreadsAndTriangles) {
    const Scene scene = testScene(false);
    const LlvmpipeResult r = runLlvmpipe(scene, kWidth, kHeight, kThreads, 7);
    ASSERT_EQ(r.frameMs.size(), 7u);
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (double ms : r.frameMs) {
        EXPECT_TRUE(std::isfinite(ms));
        EXPECT_GT(ms, 0);
        lo = std::min(lo, ms);
        hi = std::max(hi, ms);
    }
    EXPECT_GE(r.medianMs, lo);
    EXPECT_LE(r.medianMs, hi);
    EXPECT_EQ(r.renderer.rfind("llvmpipe", 0), 0u) << r.renderer;
    EXPECT_EQ(r.workerThreads, kThreads);
    EXPECT_EQ(r.lights, 1);
    EXPECT_TRUE(r.rgba.empty());
    const std::vector<TriangleMesh> polygons = methodPolygons(scene);
    EXPECT_EQ(r.triangles, triangleCount(polygons));
    EXPECT_EQ(r.triangles, 12u + 12u + 4u + polygons[0].triangleCount());
}

// `--chord-error` reaches the peer: it draws what the methods draw under the same policy, and
// a coarser bound gives fewer sphere triangles than the default (so the policy is not ignored).
TEST(LlvmpipePeer, DrawsThePolygonsOfTheGivenTessellationPolicy) {
    const Scene scene = testScene(false);
    LlvmpipeOptions options;
    options.tessellation.absoluteChordError = 0.05;
    const LlvmpipeResult coarse = runLlvmpipe(scene, 32, 24, kThreads, 1, options);
    EXPECT_EQ(coarse.triangles, triangleCount(methodPolygons(scene, options.tessellation)));
    EXPECT_LT(coarse.triangles, triangleCount(methodPolygons(scene)));
    const std::vector<TriangleMesh> peer = llvmpipeTriangles(scene, options.tessellation);
    const std::vector<TriangleMesh> methods = methodPolygons(scene, options.tessellation);
    ASSERT_EQ(peer.size(), 4u);
    ASSERT_EQ(methods.size(), peer.size());
    for (std::size_t i = 0; i < peer.size(); ++i) {
        EXPECT_EQ(peer[i].positions, methods[i].positions) << i;
        EXPECT_EQ(peer[i].triangles, methods[i].triangles) << i;
    }
}

TEST(LlvmpipePeer, AnotherThreadCountInTheSameProcessThrows) {
    const Scene scene = testScene(false);
    EXPECT_NO_THROW(runLlvmpipe(scene, 32, 24, kThreads, 1));
    EXPECT_THROW(runLlvmpipe(scene, 32, 24, kThreads + 1, 1), std::runtime_error);
    EXPECT_THROW(runLlvmpipe(scene, 32, 24, kThreads, 0), std::invalid_argument);
}

// Camera at height 1 looking along +z with a 90° field of view (aspect 1) over the floor y = 0:
// the lower frustum edge rays f ± r − u meet the floor at depth 1, so near = 0.5; the floor
// polygon reaches 1e3·|extent| beyond the extent's centre, so far = 1.01 × that depth.
TEST(LlvmpipePeer, ClipRangeFollowsTheFloorAndThePlaneExtent) {
    Scene s;
    s.width = 100;
    s.height = 100;
    s.camera.eye = {0, 1, 0};
    s.camera.lookAt = {0, 1, 1};
    s.camera.fovY = 90;
    s.materials.push_back(Material{});
    SceneObject floor;
    floor.shape = PlaneShape{Vec3d(0, 1, 0), 0};
    s.objects.push_back(floor);
    SceneObject sphere;
    sphere.shape = SphereShape{Vec3d(0, 1, 10), 1};
    s.objects.push_back(sphere);
    const Camera camera(s.camera, s.width, s.height);
    const auto meshes = llvmpipeTriangles(s);
    const ClipRange clip = llvmpipeClipRange(s, camera, meshes);
    EXPECT_NEAR(clip.nearPlane, 0.5, 1e-9);
    // Extent with the eye: [−1, 0, 0]..[1, 2, 11], |extent| = √129, centre z = 5.5.
    const double farthest = 5.5 + 1e3 * std::sqrt(129.0);
    EXPECT_NEAR(clip.farPlane, 1.01 * farthest, 1e-6 * farthest);

    // The eye inside a box: nothing bounds the near plane but the far × 1e-6 floor.
    const SceneObject around = boxObject({-2, 0.5, -2}, {2, 2, 2}, 0);
    s.objects.push_back(around);
    const ClipRange inside = llvmpipeClipRange(s, camera, llvmpipeTriangles(s));
    EXPECT_NEAR(inside.nearPlane, 1e-6 * inside.farPlane, 1e-12 * inside.farPlane);
}

} // namespace
} // namespace sightline

// The reference every polygon hidden-surface method is tested against (docs/hsr.md,
// "Coverage"): Intel Embree ray casts the very triangles the method draws (the export-mesh
// polygons) through every pixel centre, one ray per pixel, and reports the nearest hit's object
// and depth. It shares nothing with hsr/ but the triangles: no clipping, no projection, no
// coverage rule, no depth plane. The ray is Camera::generateRayD at the centre (double), then
// rounded to float for Embree; Z = t·(d·f) along the camera's forward axis.
//
// Ties: where two surfaces are at the same depth (coplanar faces, edges shared by two objects)
// or a ray grazes an edge, the two may pick different sides; that is why the tests ask for
// ≥ 99.5 % equal object ids, not all, and compare Z only where both see the same object.
#pragma once

#include "core/image/Framebuffer.h"
#include "core/math/Camera.h"
#include "core/render/Renderer.h"
#include "core/scene/SceneLoader.h"
#include "hsr/ScenePolygons.h"

#include <embree3/rtcore.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace sightline::test {

// One frame of a polygon method, with what the oracle tests look at.
struct MethodRun {
    Framebuffer image;
    FrameStats stats;
    double near = 0; // the pipeline's near distance (the oracle skips hits nearer than it)
};

// Sets up `method` on `scene` and renders one frame through the scene's camera.
template <typename Method>
MethodRun renderOneFrame(Method& method, const Scene& scene, int threads = 1, int tile = 16) {
    RenderSettings settings;
    settings.threads = threads;
    settings.tileSize = tile;
    method.setScene(scene, settings);
    const Camera camera(scene.camera, scene.width, scene.height);
    MethodRun run{Framebuffer(scene.width, scene.height), {}};
    method.renderFrame(camera, run.image, run.stats);
    run.near = method.pipeline().nearDistance();
    return run;
}

// A scene file of the repository at a small image size.
inline Scene loadSmall(const std::string& relative, int width, int height) {
    Scene scene = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/" + relative);
    scene.width = width;
    scene.height = height;
    return scene;
}

// The distinct objectIds of an image (0, the background, included).
inline std::set<std::uint32_t> visibleIds(const Framebuffer& image) {
    return {image.objectIdPlane().begin(), image.objectIdPlane().end()};
}

struct OracleImage {
    int width = 0, height = 0;
    std::vector<std::uint32_t> objectId; // 0: nothing hit
    std::vector<double> depth;           // +inf: nothing hit
    std::size_t hits() const {
        std::size_t n = 0;
        for (std::uint32_t id : objectId) {
            n += id != 0 ? 1 : 0;
        }
        return n;
    }
};

class RayCastOracle {
public:
    explicit RayCastOracle(const std::vector<ObjectPolygons>& objects) {
        m_device = rtcNewDevice("threads=1");
        m_scene = rtcNewScene(m_device);
        rtcSetSceneFlags(m_scene, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(m_scene, RTC_BUILD_QUALITY_HIGH);
        for (const ObjectPolygons& o : objects) {
            if (o.mesh.triangles.empty()) {
                continue;
            }
            RTCGeometry g = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                        3 * sizeof(float), o.mesh.positions.size()));
            for (std::size_t i = 0; i < o.mesh.positions.size(); ++i) {
                v[3 * i] = o.mesh.positions[i].x;
                v[3 * i + 1] = o.mesh.positions[i].y;
                v[3 * i + 2] = o.mesh.positions[i].z;
            }
            auto* idx = static_cast<unsigned*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                        3 * sizeof(unsigned), o.mesh.triangles.size()));
            for (std::size_t t = 0; t < o.mesh.triangles.size(); ++t) {
                for (int k = 0; k < 3; ++k) {
                    idx[3 * t + std::size_t(k)] = o.mesh.triangles[t][std::size_t(k)];
                }
            }
            rtcCommitGeometry(g);
            rtcAttachGeometryByID(m_scene, g, o.objectId); // geomID = objectId
            rtcReleaseGeometry(g);
        }
        rtcCommitScene(m_scene);
        if (rtcGetDeviceError(m_device) != RTC_ERROR_NONE) {
            throw std::runtime_error("Embree could not build the oracle scene");
        }
    }
    ~RayCastOracle() {
        rtcReleaseScene(m_scene);
        rtcReleaseDevice(m_device);
    }
    RayCastOracle(const RayCastOracle&) = delete;
    RayCastOracle& operator=(const RayCastOracle&) = delete;

    // With `section` (a, b, c, d): hits where a·x + b·y + c·z + d > 0 (in front of the plane)
    // are passed through, the ray going on to the next surface. Hits nearer than `nearDepth`
    // (Z, along the forward axis) are not seen: the near plane of the methods' clipping.
    OracleImage render(const Camera& camera,
                       const std::optional<std::array<double, 4>>& section = {},
                       double nearDepth = 0) const {
        OracleImage out;
        out.width = camera.width();
        out.height = camera.height();
        out.objectId.assign(std::size_t(out.width) * std::size_t(out.height), 0);
        out.depth.assign(out.objectId.size(), std::numeric_limits<double>::infinity());
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (int j = 0; j < out.height; ++j) {
            for (int i = 0; i < out.width; ++i) {
                const RayD r = camera.generateRayD(i + 0.5, j + 0.5);
                const Vec3f o(r.origin), d(r.direction);
                float tNear = float(nearDepth / glm::dot(r.direction, camera.forward()));
                for (int pass = 0; pass < 10000; ++pass) {
                    RTCRayHit rh{};
                    rh.ray.org_x = o.x;
                    rh.ray.org_y = o.y;
                    rh.ray.org_z = o.z;
                    rh.ray.dir_x = d.x;
                    rh.ray.dir_y = d.y;
                    rh.ray.dir_z = d.z;
                    rh.ray.tnear = tNear;
                    rh.ray.tfar = std::numeric_limits<float>::infinity();
                    rh.ray.mask = 0xFFFFFFFFu;
                    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                    rtcIntersect1(m_scene, &context, &rh);
                    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
                        break;
                    }
                    const double t = rh.ray.tfar;
                    if (section) {
                        const Vec3d p = Vec3d(o) + t * Vec3d(d);
                        const auto& s = *section;
                        if (s[0] * p.x + s[1] * p.y + s[2] * p.z + s[3] > 0) {
                            tNear =
                                std::nextafter(rh.ray.tfar, std::numeric_limits<float>::infinity());
                            continue;
                        }
                    }
                    const std::size_t k = std::size_t(j) * std::size_t(out.width) + i;
                    out.objectId[k] = rh.hit.geomID;
                    out.depth[k] = t * glm::dot(Vec3d(d), camera.forward());
                    break;
                }
            }
        }
        return out;
    }

private:
    RTCDevice m_device = nullptr;
    RTCScene m_scene = nullptr;
};

struct OracleComparison {
    std::size_t pixels = 0;
    std::size_t equalIds = 0;   // same objectId (0 = nothing on both counts)
    std::size_t sameObject = 0; // both hit the same object: Z compared there
    double maxRelativeZ = 0;    // over sameObject pixels
    bool finite = true;         // no NaN in the method's Z
    double idAgreement() const { return pixels ? double(equalIds) / double(pixels) : 0; }
};

inline OracleComparison compareWithOracle(const OracleImage& oracle, const Framebuffer& image) {
    OracleComparison c;
    for (int j = 0; j < oracle.height; ++j) {
        for (int i = 0; i < oracle.width; ++i) {
            const std::size_t k = std::size_t(j) * std::size_t(oracle.width) + i;
            const std::uint32_t id = image.objectId(i, j);
            const float z = image.depth(i, j);
            c.finite = c.finite && !std::isnan(z);
            ++c.pixels;
            if (id != oracle.objectId[k]) {
                continue;
            }
            ++c.equalIds;
            if (id != 0) {
                ++c.sameObject;
                const double rel = std::abs(double(z) - oracle.depth[k]) / oracle.depth[k];
                c.maxRelativeZ = std::max(c.maxRelativeZ, rel);
            }
        }
    }
    return c;
}

// The thresholds of every polygon method's oracle test.
inline void expectMatchesOracle(const OracleComparison& c, const char* what) {
    EXPECT_TRUE(c.finite) << what;
    EXPECT_GE(c.idAgreement(), 0.995) << what << ": " << c.equalIds << " of " << c.pixels;
    EXPECT_LE(c.maxRelativeZ, 1e-3) << what;
    ::testing::Test::RecordProperty("id_agreement", std::to_string(c.idAgreement()));
    ::testing::Test::RecordProperty("max_relative_z", std::to_string(c.maxRelativeZ));
}

} // namespace sightline::test

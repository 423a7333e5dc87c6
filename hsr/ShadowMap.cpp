// The cube shadow maps of #41: see ShadowMap.h.
#include "hsr/ShadowMap.h"

#include "core/math/Camera.h"
#include "hsr/Coverage.h"
#include "hsr/ShadowMapCap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sightline {

namespace {

// Face k looks along kAxes[k] with kUps[k] as the camera's up (never parallel to the axis).
constexpr std::array<std::array<double, 3>, 6> kAxes = {
    {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
constexpr std::array<std::array<double, 3>, 6> kUps = {
    {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {0, 1, 0}, {0, 1, 0}}};

Vec3d vec(const std::array<double, 3>& a) {
    return {a[0], a[1], a[2]};
}

// The face whose 90° frustum holds direction d: its dominant axis (ties to the lower index).
int faceOf(const Vec3d& d) {
    const Vec3d a = glm::abs(d);
    if (a.x >= a.y && a.x >= a.z) {
        return d.x >= 0 ? 0 : 1;
    }
    if (a.y >= a.z) {
        return d.y >= 0 ? 2 : 3;
    }
    return d.z >= 0 ? 4 : 5;
}

} // namespace

const ShadowMap::Face& ShadowMap::face(int index) {
    // The same right and up vectors Camera derives from (forward, up), so a lookup lands on
    // the texel the face's Z-buffer drew.
    static const std::array<Face, 6> faces = [] {
        std::array<Face, 6> f{};
        for (std::size_t k = 0; k < 6; ++k) {
            f[k].axis = vec(kAxes[k]);
            f[k].right = glm::normalize(glm::cross(f[k].axis, vec(kUps[k])));
            f[k].up = glm::cross(f[k].right, f[k].axis);
        }
        return f;
    }();
    return faces[std::size_t(index)];
}

void ShadowMap::setScene(const Scene& scene, const TessellationPolicy& policy, int resolution) {
    // The cap on all the maps' memory (hsr/ShadowMapCap.h).
    m_resolution = cappedShadowResolution(resolution, scene.lights.size());
    m_lights.clear();
    for (const PointLight& light : scene.lights) {
        m_lights.push_back(light.position);
    }
    m_pipeline.setScene(scene, policy);
    Box3d around = scene.boundedExtent();
    around.expand(scene.camera.eye);
    const double size = glm::length(around.extent());
    m_constantBias = 1e-4 * (size > 0 ? size : 1.0);
    m_stale = true;
}

void ShadowMap::build(FrameStats& stats) {
    if (!m_stale) {
        return;
    }
    StageTimer timer(stats, "shadow map");
    const int r = m_resolution;
    const std::size_t texels = std::size_t(r) * std::size_t(r);
    m_depth.assign(m_lights.size() * 6 * texels, std::numeric_limits<float>::infinity());
    FrameStats scratch; // the pipeline's own stages are not the frame's
    TriangleCoverage cover;
    for (std::size_t l = 0; l < m_lights.size(); ++l) {
        for (int k = 0; k < 6; ++k) {
            CameraDesc desc;
            desc.eye = m_lights[l];
            desc.lookAt = m_lights[l] + vec(kAxes[std::size_t(k)]);
            desc.up = vec(kUps[std::size_t(k)]);
            desc.fovY = 90;
            const Camera camera(desc, r, r);
            m_pipeline.run(camera, scratch);
            float* depth = m_depth.data() + (l * 6 + std::size_t(k)) * texels;
            // #32 over the face: the nearest depth at every covered texel centre.
            for (const ProjectedTriangle& tri : m_pipeline.triangles()) {
                if (!setupCoverage(tri, r, r, cover)) {
                    continue;
                }
                for (int j = cover.y0; j < cover.y1; ++j) {
                    for (int i = cover.x0; i < cover.x1; ++i) {
                        if (!cover.covers(i, j)) {
                            continue;
                        }
                        const double invZ = tri.invZ.at(i + 0.5, j + 0.5);
                        if (!(invZ > 0)) {
                            continue;
                        }
                        float& d = depth[std::size_t(j) * std::size_t(r) + std::size_t(i)];
                        d = std::min(d, float(1.0 / invZ));
                    }
                }
            }
        }
    }
    m_stale = false;
    stats.addCount("shadow map texels", m_depth.size());
}

bool ShadowMap::lit(std::size_t light, const Vec3d& p, double cosTheta) const {
    const Vec3d v = p - m_lights[light];
    const int k = faceOf(v);
    const Face& f = face(k);
    const double z = glm::dot(v, f.axis);
    if (!(z > 0)) {
        return true; // at the light itself
    }
    const double half = 0.5 * m_resolution;
    const double x = (glm::dot(v, f.right) / z + 1.0) * half;
    const double y = (1.0 - glm::dot(v, f.up) / z) * half;
    const int i = std::clamp(int(std::floor(x)), 0, m_resolution - 1);
    const int j = std::clamp(int(std::floor(y)), 0, m_resolution - 1);
    const std::size_t texels = std::size_t(m_resolution) * std::size_t(m_resolution);
    const float stored = m_depth[(light * 6 + std::size_t(k)) * texels +
                                 std::size_t(j) * std::size_t(m_resolution) + std::size_t(i)];
    const double c = std::clamp(cosTheta, 1e-3, 1.0);
    const double tanTheta = std::min(std::sqrt(1.0 - c * c) / c, 8.0);
    const double texel = 2.0 * z / m_resolution;
    const double bias = m_constantBias + 1.5 * texel * (1.0 + tanTheta);
    return z <= double(stored) + bias;
}

} // namespace sightline

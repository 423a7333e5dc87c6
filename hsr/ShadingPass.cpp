// The shared shading pass of the image-space methods: see ShadingPass.h.
#include "hsr/ShadingPass.h"

#include <cmath>

namespace sightline {

void ShadingPass::setScene(const Scene& scene, const RenderSettings& settings) {
    m_materials = scene.materials;
    m_lights = scene.lights;
    m_ambient = scene.ambient;
    m_background = Vec3f(scene.background);
    m_tiles = std::make_unique<TileScheduler>(settings.threads, settings.tileSize);
}

void ShadingPass::shade(const Camera& camera, const PolygonPipeline& pipeline,
                        const VisibilityBuffer& visible, Framebuffer& target, FrameStats& stats) {
    StageTimer timer(stats, "shading");
    (void)camera;
    target.resize(visible.width(), visible.height());
    const FilmMapping& film = pipeline.film();
    const std::vector<ProjectedTriangle>& projected = pipeline.triangles();
    const std::vector<SceneTriangle>& triangles = pipeline.sceneTriangles();
    m_tiles->run(visible.width(), visible.height(), [&](const Tile& tile) {
        for (int y = tile.y0; y < tile.y1; ++y) {
            for (int x = tile.x0; x < tile.x1; ++x) {
                const std::uint32_t t = visible.triangle(x, y);
                if (t == VisibilityBuffer::kNone) {
                    target.setMiss(x, y, m_background);
                    continue;
                }
                const SceneTriangle& tri = triangles[projected[t].source];
                const float z = visible.depth(x, y);
                const Vec3d p = film.worldPoint(x + 0.5, y + 0.5, double(z));
                const Vec3d toEye = glm::normalize(film.eye - p);
                // The facing rule: shade the side the eye sees.
                Vec3d n(tri.faceNormal);
                if (glm::dot(n, toEye) < 0) {
                    n = -n;
                }
                const Material& m = m_materials[std::size_t(tri.material)];
                const Vec3d c = m.colorAt(p, n);
                // #37: I = Ia·ka·C + Σ Il·(kd·C·(n·L) + ks·(R·V)^shininess).
                Vec3d rgb = m_ambient * (m.ka * c);
                for (const PointLight& light : m_lights) {
                    const Vec3d toLight = glm::normalize(light.position - p);
                    const double cosTheta = glm::dot(n, toLight);
                    if (cosTheta <= 0) {
                        continue;
                    }
                    Vec3d local = m.kd * cosTheta * c;
                    if (m.ks > 0) {
                        const Vec3d r = 2.0 * cosTheta * n - toLight; // #40: R = 2(n·L)n − L
                        const double cosAlpha = glm::dot(r, toEye);
                        if (cosAlpha > 0) {
                            local += Vec3d(m.ks * std::pow(cosAlpha, m.shininess));
                        }
                    }
                    rgb += light.color * local;
                }
                target.setHit(x, y, Vec3f(rgb), z, Vec3f(n), tri.objectId);
            }
        }
    });
}

} // namespace sightline

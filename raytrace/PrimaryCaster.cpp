#include "raytrace/PrimaryCaster.h"

#include <chrono>

namespace sightline {

void PrimaryCaster::setScene(const Scene& scene, const RenderSettings& settings) {
    m_scene = &scene;
    m_primitives.build(scene);
    m_tiles = std::make_unique<TileScheduler>(settings.threads, settings.tileSize);
    m_lights.clear();
    for (const PointLight& l : scene.lights) {
        m_lights.push_back({Vec3f(l.position), Vec3f(l.color)});
    }
    m_ambient = Vec3f(scene.ambient);
}

Vec3f PrimaryCaster::shade(const HitRecord& hit) const {
    const SceneObject& object = m_scene->objects[hit.object];
    const Material& m = m_scene->materials[std::size_t(object.material)];
    const Vec3f c(m.colorAt(Vec3d(hit.position), Vec3d(hit.normal)));
    // I = Ia·ka·C + Σ Il·kd·C·(n·L)  (#37, without the specular and shadow terms)
    Vec3f radiance = m_ambient * float(m.ka) * c;
    for (const LightF& l : m_lights) {
        const Vec3f toLight = glm::normalize(l.position - hit.position);
        const float cosTheta = glm::dot(hit.normal, toLight);
        if (cosTheta > 0.0f) {
            radiance += l.color * (float(m.kd) * cosTheta) * c;
        }
    }
    return radiance;
}

void PrimaryCaster::renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    target.clear(Vec3f(m_scene->background));
    const Vec3f forward(camera.forward());
    m_tiles->run(camera.width(), camera.height(), [&](const Tile& tile) {
        for (int y = tile.y0; y < tile.y1; ++y) {
            for (int x = tile.x0; x < tile.x1; ++x) {
                const Ray ray = camera.generateRay(x, y);
                NearestHit nearest;
                if (!m_primitives.intersect(ray, Interval::positive(), nearest)) {
                    continue;
                }
                const HitRecord hit = m_primitives.hitRecord(ray, nearest);
                target.setHit(x, y, shade(hit), hit.t * glm::dot(ray.direction, forward),
                              hit.normal, hit.object + 1);
            }
        }
    });
    stats.primaryRays = std::uint64_t(camera.width()) * std::uint64_t(camera.height());
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline

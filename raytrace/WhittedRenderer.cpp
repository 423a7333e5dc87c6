#include "raytrace/WhittedRenderer.h"

#include "raytrace/EmbreeIntersector.h"
#include "raytrace/FastIntersector.h"
#include "raytrace/Optics.h"
#include "raytrace/SeedIntersector.h"
#include "raytrace/SpawnOffset.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>

namespace sightline {

void WhittedRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_scene = &scene;
    m_geometry.build(scene);
    if (m_embree || settings.rtPath == "embree") {
        m_intersector = std::make_unique<EmbreeIntersector>();
    } else if (settings.rtPath == "fast") {
        m_intersector = std::make_unique<FastIntersector>();
    } else if (settings.rtPath == "seed") {
        m_intersector = std::make_unique<SeedIntersector>();
    } else {
        throw std::invalid_argument("unknown ray-tracing path '" + settings.rtPath +
                                    "' (expected fast, seed or embree)");
    }
    m_intersector->build(scene, m_geometry);
    m_tiles = std::make_unique<TileScheduler>(settings.threads, settings.tileSize);
    m_maxDepth = settings.maxDepth >= 0 ? settings.maxDepth : scene.maxDepth;

    m_materials.clear();
    for (const Material& m : scene.materials) {
        MaterialF f{Vec3f(m.color),
                    float(m.ka),
                    float(m.kd),
                    float(m.ks),
                    float(m.shininess),
                    float(m.reflect),
                    float(m.transmit),
                    float(m.ior),
                    bool(m.pattern),
                    {Vec3f(0), Vec3f(0)},
                    1.0f};
        if (m.pattern) {
            f.checkerColors[0] = Vec3f(m.pattern->colors[0]);
            f.checkerColors[1] = Vec3f(m.pattern->colors[1]);
            f.checkerSize = float(m.pattern->size);
        }
        m_materials.push_back(f);
    }
    m_objectMaterial.clear();
    for (const SceneObject& o : scene.objects) {
        m_objectMaterial.push_back(&m_materials[std::size_t(o.material)]);
    }
    m_lights.clear();
    for (const PointLight& l : scene.lights) {
        m_lights.push_back({Vec3f(l.position), Vec3f(l.color)});
    }
    m_ambient = Vec3f(scene.ambient);
    // Scenes smaller than about ten units get a proportionally smaller absolute spawn step.
    const Box3d extent = scene.boundedExtent();
    const Vec3d e = extent.extent();
    const double size = extent.empty() ? 10.0 : std::max({e.x, e.y, e.z});
    m_spawnScale = float(std::clamp(size / 10.0, 1e-20, 1.0));
    m_background = Vec3f(scene.background);
}

template <typename Path>
Vec3f WhittedRenderer::trace(const Path& path, const Ray& ray, int depth, float weight,
                             RayCounts& counts) const {
    NearestHit nearest;
    if (!path.intersect(ray, Interval::positive(), nearest)) {
        return m_background;
    }
    return shade(path, ray, m_geometry.hitRecord(ray, nearest), depth, weight, counts);
}

template <typename Path>
Vec3f WhittedRenderer::shade(const Path& path, const Ray& ray, const HitRecord& hit, int depth,
                             float weight, RayCounts& counts) const {
    const MaterialF& m = *m_objectMaterial[hit.object];
    const Vec3f& n = hit.normal;
    const Vec3f c = m.checker ? m.checkerColors[CheckerPattern::cell(
                                    hit.position, hit.geometricNormal, m.checkerSize)]
                              : m.color;
    // #37: I = Ia·ka·C + Σ Il·(kd·C·(n·L) + ks·(R·V)^n), each light only where visible.
    Vec3f radiance = m_ambient * (m.ka * c);
    const Vec3f view = -ray.direction;
    // Spawned rays start off the surface on the side they leave by (see SpawnOffset.h), beyond
    // any tolerance of the path's own geometry.
    const float margin = path.surfaceTolerance(hit.object);
    const auto spawnOrigin = [&](float side) {
        const Vec3f n = side * hit.geometricNormal;
        return offsetRayOrigin(hit.position + margin * n, n, m_spawnScale);
    };
    const Vec3f shadowOrigin = spawnOrigin(1.0f);
    for (const LightF& light : m_lights) {
        Vec3f toLight = light.position - shadowOrigin;
        const float distance = glm::length(toLight);
        toLight /= distance;
        const float cosTheta = glm::dot(n, toLight);
        // A light behind the surface (by either normal) cannot light it.
        if (cosTheta <= 0.0f || glm::dot(hit.geometricNormal, toLight) <= 0.0f) {
            continue;
        }
        ++counts.shadow;
        const float passed = path.visibility({shadowOrigin, toLight}, {0.0f, distance});
        if (passed == 0.0f) {
            continue;
        }
        Vec3f local = m.kd * cosTheta * c;
        if (m.ks > 0.0f) {
            const Vec3f r = 2.0f * cosTheta * n - toLight; // #40: R = 2(n·L)n − L
            const float cosAlpha = glm::dot(r, view);
            if (cosAlpha > 0.0f) {
                local += Vec3f(m.ks * std::pow(cosAlpha, m.shininess));
            }
        }
        radiance += passed * light.color * local;
    }
    if (depth >= m_maxDepth) {
        return radiance;
    }

    // Recursive terms (#36, #42). Total internal reflection sends the transmitted share into
    // the reflected ray.
    float reflectWeight = m.reflect;
    if (m.transmit > 0.0f && m.transmit * weight >= kMinRayWeight) {
        // Entering: from the outside medium (ior 1) into the object; leaving: back out.
        const float eta = hit.entering ? 1.0f / m.ior : m.ior;
        Vec3f dir;
        if (refract(ray.direction, n, eta, dir)) {
            ++counts.refraction;
            const Ray refracted{spawnOrigin(-1.0f), dir};
            radiance += m.transmit * trace(path, refracted, depth + 1, weight * m.transmit, counts);
        } else {
            reflectWeight += m.transmit;
        }
    }
    if (reflectWeight > 0.0f && reflectWeight * weight >= kMinRayWeight) {
        ++counts.reflection;
        const Ray reflected{spawnOrigin(1.0f), reflect(ray.direction, n)};
        radiance +=
            reflectWeight * trace(path, reflected, depth + 1, weight * reflectWeight, counts);
    }
    return radiance;
}

void WhittedRenderer::renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    if (const auto* fast = dynamic_cast<const FastIntersector*>(m_intersector.get())) {
        renderTiles(*fast, camera, target, stats);
    } else if (const auto* embree = dynamic_cast<const EmbreeIntersector*>(m_intersector.get())) {
        renderTiles(*embree, camera, target, stats);
    } else {
        renderTiles(dynamic_cast<const SeedIntersector&>(*m_intersector), camera, target, stats);
    }
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

template <typename Path>
void WhittedRenderer::renderTiles(const Path& path, const Camera& camera, Framebuffer& target,
                                  FrameStats& stats) {
    // Every pixel is written below, hit or miss: no clearing pass over the framebuffer.
    const Vec3f forward(camera.forward());
    std::atomic<std::uint64_t> shadow{0}, reflection{0}, refraction{0};
    m_tiles->run(camera.width(), camera.height(), [&](const Tile& tile) {
        RayCounts counts;
        for (int y = tile.y0; y < tile.y1; ++y) {
            for (int x = tile.x0; x < tile.x1; ++x) {
                const Ray ray = camera.generateRay(x, y);
                NearestHit nearest;
                if (!path.intersect(ray, Interval::positive(), nearest)) {
                    target.setMiss(x, y, m_background);
                    continue;
                }
                const HitRecord hit = m_geometry.hitRecord(ray, nearest);
                target.setHit(x, y, shade(path, ray, hit, 0, 1.0f, counts),
                              hit.t * glm::dot(ray.direction, forward), hit.normal, hit.object + 1);
            }
        }
        shadow += counts.shadow;
        reflection += counts.reflection;
        refraction += counts.refraction;
    });
    stats.primaryRays = std::uint64_t(camera.width()) * std::uint64_t(camera.height());
    stats.shadowRays = shadow;
    stats.reflectionRays = reflection;
    stats.refractionRays = refraction;
}

} // namespace sightline

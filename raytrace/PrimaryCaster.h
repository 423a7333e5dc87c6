// The first ray caster: one primary ray per pixel, nearest hit over every object, ambient +
// Lambert shading (#37) without shadows. The Whitted tracer of the ray-tracer issue replaces it
// as `raytrace`; it stays as the simplest reference renderer.
#pragma once

#include "core/Renderer.h"
#include "raytrace/Primitives.h"
#include "raytrace/TileScheduler.h"

#include <atomic>
#include <memory>

namespace sightline {

class PrimaryCaster final : public Renderer {
public:
    const char* name() const override { return "raytrace"; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;

private:
    Vec3f shade(const HitRecord& hit) const;

    const Scene* m_scene = nullptr;
    Primitives m_primitives;
    std::unique_ptr<TileScheduler> m_tiles;
    // Per-scene float copies of what shading reads per pixel.
    struct LightF {
        Vec3f position, color;
    };
    std::vector<LightF> m_lights;
    Vec3f m_ambient{0};
};

} // namespace sightline

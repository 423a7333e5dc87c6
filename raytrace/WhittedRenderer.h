// The Whitted ray tracer (#36 with #37, #40–#42): primary rays per pixel, shadow rays to every
// point light (transparent occluders pass `transmit`), recursive mirror reflection and Snell
// refraction up to max_depth, tiles in parallel. The intersection path (fast BVH or the notes'
// seed method) is chosen per scene; shading is the same for both.
#pragma once

#include "core/render/Renderer.h"
#include "core/render/TileScheduler.h"
#include "core/shading/Shading.h"
#include "raytrace/Intersector.h"
#include "raytrace/SecondaryLanes.h"

#include <tbb/enumerable_thread_specific.h>

#include <memory>
#include <string_view>
#include <vector>

namespace sightline {

// Which intersector answers the rays: the BVH fast path, the notes' #36 method step by step, or
// Intel Embree (the raytrace-embree method).
enum class TracePath { Fast, Seed, Embree };

// "fast", "seed" or "embree"; std::invalid_argument for anything else.
TracePath parseTracePath(std::string_view name);
const char* tracePathName(TracePath path);

class WhittedRenderer final : public Renderer {
public:
    explicit WhittedRenderer(TracePath path = TracePath::Fast);
    ~WhittedRenderer() override;
    const char* name() const override {
        return m_path == TracePath::Embree ? "raytrace-embree" : "raytrace";
    }
    TracePath path() const { return m_path; }
    // Scenes with at least this many lights (and at most 64) are shaded a block of hits at a
    // time (raytrace/PacketShading.h), with their shadow rays kept in SoA from the light terms
    // to the visibility packets; others hit by hit: the same model and ray tree (measured in
    // docs/performance.md, #12). Settable for tests and benchmarks (SIZE_MAX: always hit by
    // hit); applies from the next frame.
    static constexpr std::size_t kPacketShadingLights = 1;
    void setPacketShadingLights(std::size_t minLights) { m_packetLights = minLights; }
    void setScene(const Scene& scene, const RenderSettings& settings) override;
    void renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) override;
    // The adaptive supersampler's refinement (core/render/Supersampler.h): the same tile loop,
    // with primary rays only for the masked pixels; a tile without one costs only its scan.
    bool renderMasked(const Camera& camera, std::span<const std::uint8_t> mask, Framebuffer& target,
                      FrameStats& stats) override;

private:
    // Per-tile ray counts, added to the frame's totals once per tile.
    struct RayCounts {
        std::uint64_t primary = 0, shadow = 0, reflection = 0, refraction = 0;
    };
    // The ray tree is traced breadth first, one generation at a time, so that each
    // generation's rays can go through the intersector in packets. A ray carries the product
    // of the reflect/transmit factors along its path (its weight) and the tile pixel whose
    // radiance it adds to: every term of #37 reaches the pixel as weight × term.
    struct RayTask {
        Ray ray;
        float weight;
        std::uint32_t pixel; // index within the tile
        int depth;
    };
    // A shadow ray and the light it brings the pixel if nothing blocks it.
    struct ShadowTask {
        Ray ray;
        float distance;
        Vec3f light;
        std::uint32_t pixel;
    };
    struct TileScratch; // per-thread buffers, reused across tiles and frames

    // Local shading at one hit (#37, #40): the ambient term goes to `radiance`, each light
    // becomes a shadow task, and the reflected and refracted rays (#36, #42) go to `next`.
    template <typename Path>
    void shade(const Path& path, const RayTask& task, const HitRecord& hit, Vec3f& radiance,
               TileScratch& scratch, RayCounts& counts) const;
    // The recursive terms (#36, #42) of one hit on `object`, below max_depth: its refracted,
    // then its reflected ray (directions and origins in `next`) go to `emit` (at most two).
    template <typename Emit>
    void spawnSecondary(const RayTask& task, std::uint32_t object, const SecondaryRay& next,
                        RayCounts& counts, Emit&& emit) const;
    // A generation's hits shaded kShadeLanes at a time (PacketShading.h): the same terms as
    // `shade` hit by hit, the secondary rays in the same order, the shadow rays kept in SoA per
    // block and light (TileScratch::shadowLanes). Returns the number of blocks.
    template <typename Path>
    std::size_t shadePackets(const Path& path, const Vec3f& forward, TileScratch& scratch,
                             RayCounts& counts) const;
    // The shadow rays of `blocks` blocks through the visibility packets, straight from their
    // SoA lanes, and the passed light summed into the pixels in hit, then light order.
    template <typename Path>
    void traceShadowBlocks(const Path& path, std::size_t blocks, TileScratch& scratch) const;
    // A primary ray's hit fills its pixel's AOVs (depth along `forward`, N, object id).
    void recordPrimary(const RayTask& task, const HitRecord& hit, const Vec3f& forward,
                       TileScratch& scratch) const;
    // `mask` (row major over the image, nullptr: every pixel) picks the pixels traced and
    // written.
    template <typename Path>
    void renderTile(const Path& path, const Camera& camera, const Tile& tile, Framebuffer& target,
                    TileScratch& scratch, RayCounts& counts, const std::uint8_t* mask) const;
    template <typename Path>
    void renderTiles(const Path& path, const Camera& camera, Framebuffer& target, FrameStats& stats,
                     const std::uint8_t* mask);
    void dispatch(const Camera& camera, Framebuffer& target, FrameStats& stats,
                  const std::uint8_t* mask);

    TracePath m_path = TracePath::Fast;
    const Scene* m_scene = nullptr;
    SceneGeometry m_geometry;
    std::unique_ptr<Intersector> m_intersector;
    std::unique_ptr<TileScheduler> m_tiles;
    SceneShading m_shading;
    int m_maxDepth = 5;
    float m_spawnScale = 1; // see offsetRayOrigin
    std::size_t m_packetLights = kPacketShadingLights;
    std::unique_ptr<tbb::enumerable_thread_specific<TileScratch>> m_scratch;
};

} // namespace sightline

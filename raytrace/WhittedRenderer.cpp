#include "raytrace/WhittedRenderer.h"

#include "core/shading/Optics.h"
#include "raytrace/EmbreeIntersector.h"
#include "raytrace/FastIntersector.h"
#include "raytrace/PacketShading.h"
#include "raytrace/SecondaryLanes.h"
#include "raytrace/SeedIntersector.h"
#include "raytrace/SpawnOffset.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <new>
#include <stdexcept>
#include <string>

namespace sightline {

namespace {

// Shadow rays held at once per thread (ShadowTask is 48 bytes: 12 MB), see renderTiles.
constexpr std::size_t kShadowBatch = std::size_t(1) << 18;

// Up to this many lights a generation's hits may be shaded kShadeLanes at a time
// (PacketShading.h, from WhittedRenderer::kPacketShadingLights lights on), which keeps every
// light's lane results of every block of the generation (SoA shadow rays, about 36 bytes per
// hit and light, within kShadowBatch's budget); other scenes are shaded hit by hit. Either way
// a pixel's shadow rays are summed in the same order: hit by hit, light by light.
constexpr std::size_t kMaxPacketLights = 64;

// Whether any pixel of `tile` is set in the row-major `mask` of an image `width` wide.
bool anyMasked(const std::uint8_t* mask, int width, const Tile& tile) {
    for (int y = tile.y0; y < tile.y1; ++y) {
        const std::uint8_t* row = mask + std::size_t(y) * std::size_t(width);
        if (std::any_of(row + tile.x0, row + tile.x1, [](std::uint8_t m) { return m != 0; })) {
            return true;
        }
    }
    return false;
}

// One block of hits' shadow rays besides their per-light lanes: the origins, normals and the
// rest of the shading inputs (ShadeBlock), each lane's ambient term (weighted), ray weight and
// tile pixel.
struct ShadowBlock {
    ShadeBlock shade;
    alignas(64) float ar[kShadeLanes], ag[kShadeLanes], ab[kShadeLanes]; // weight × ambient term
    alignas(64) float weight[kShadeLanes];
    std::uint32_t pixel[kShadeLanes];
    int lanes;
};

} // namespace

struct WhittedRenderer::TileScratch {
    std::vector<RayTask> rays, next;
    std::vector<NearestHit> hits;
    std::vector<ShadowTask> shadows;
    std::vector<float> passed;
    // Packet shading: a generation's hits in blocks of kShadeLanes, and per block and light the
    // shadow rays in SoA (light-major: block b's light l is shadowLanes[b * lights + l]), which
    // feed the visibility packets as they are; passed likewise, kShadeLanes per block and light.
    std::vector<ShadowBlock> shadowBlocks;
    std::vector<LightLanes> shadowLanes;
    HitLanes hitLanes{};        // one block's hit records
    SecondaryLanes secondary{}; // and their secondary rays
    // Per tile pixel: the radiance summed so far, and what the primary hit leaves in the AOVs.
    std::vector<Vec3f> radiance;
    std::vector<float> depth;
    std::vector<Vec3f> normal;
    std::vector<std::uint32_t> objectId; // 0: the primary ray missed
};

TracePath parseTracePath(std::string_view name) {
    for (TracePath p : {TracePath::Fast, TracePath::Seed, TracePath::Embree}) {
        if (name == tracePathName(p)) {
            return p;
        }
    }
    throw std::invalid_argument("unknown ray-tracing path '" + std::string(name) +
                                "' (expected fast, seed or embree)");
}

const char* tracePathName(TracePath path) {
    switch (path) {
    case TracePath::Seed:
        return "seed";
    case TracePath::Embree:
        return "embree";
    case TracePath::Fast:
        break;
    }
    return "fast";
}

WhittedRenderer::WhittedRenderer(TracePath path)
    : m_path(path), m_scratch(std::make_unique<tbb::enumerable_thread_specific<TileScratch>>()) {}

WhittedRenderer::~WhittedRenderer() = default;

void WhittedRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_scene = &scene;
    m_geometry.build(scene);
    switch (m_path) {
    case TracePath::Embree:
        m_intersector = std::make_unique<EmbreeIntersector>();
        break;
    case TracePath::Seed:
        m_intersector = std::make_unique<SeedIntersector>();
        break;
    case TracePath::Fast:
        m_intersector = std::make_unique<FastIntersector>();
        break;
    }
    m_intersector->build(scene, m_geometry);
    m_tiles = std::make_unique<TileScheduler>(settings.threads, settings.tileSize);
    m_maxDepth = settings.maxDepth >= 0 ? settings.maxDepth : scene.maxDepth;

    m_shading = SceneShading(scene);
    // Scenes smaller than about ten units get a proportionally smaller absolute spawn step.
    const Box3d extent = scene.boundedExtent();
    const Vec3d e = extent.extent();
    const double size = extent.empty() ? 10.0 : std::max({e.x, e.y, e.z});
    m_spawnScale = float(std::clamp(size / 10.0, 1e-20, 1.0));
}

namespace {

// The packet queries, for paths that have them; others answer lane by lane.
template <typename Path>
void intersectPacket(const Path& path, const RayPacket& packet, unsigned lanes, float* tMax,
                     NearestHit* hits) {
    if constexpr (requires { path.intersectPacket(packet, lanes, tMax, hits); }) {
        path.intersectPacket(packet, lanes, tMax, hits);
    } else {
        for (unsigned m = lanes; m; m &= m - 1) {
            const int lane = __builtin_ctz(m);
            path.intersect(packet.ray(lane), {packet.tMin[lane], tMax[lane]}, hits[lane]);
        }
    }
}

template <typename Path>
void visibilityPacket(const Path& path, const RayPacket& packet, unsigned lanes, const float* tMax,
                      float* passed) {
    if constexpr (requires { path.visibilityPacket(packet, lanes, tMax, passed); }) {
        path.visibilityPacket(packet, lanes, tMax, passed);
    } else {
        for (unsigned m = lanes; m; m &= m - 1) {
            const int lane = __builtin_ctz(m);
            passed[lane] = path.visibility(packet.ray(lane), {packet.tMin[lane], tMax[lane]});
        }
    }
}

// Runs `query(packet, lanes, tMax, first)` over `count` rays, a packet of neighbours at a time;
// `ray(i)` gives ray i and its (0, tMax) extent.
template <typename RayOf, typename Query>
void forEachPacket(std::size_t count, RayOf&& ray, Query&& query) {
    RayPacket packet;
    alignas(RayPacket::kAlign) float tMax[RayPacket::kWidth];
    for (std::size_t first = 0; first < count; first += RayPacket::kWidth) {
        const int lanes = int(std::min<std::size_t>(RayPacket::kWidth, count - first));
        for (int lane = 0; lane < lanes; ++lane) {
            const auto [r, end] = ray(first + std::size_t(lane));
            // The packet queries of the fast path have no single-ray entry to check at.
            SIGHTLINE_ASSERT_TRACEABLE(r, (Interval{0.0f, end}));
            packet.set(lane, r, 0.0f);
            tMax[lane] = end;
        }
        packet.padFrom(lanes);
        for (int lane = lanes; lane < RayPacket::kWidth; ++lane) {
            tMax[lane] = tMax[0];
        }
        query(packet, (1u << lanes) - 1u, tMax, first);
    }
}

} // namespace

template <typename Path>
void WhittedRenderer::shade(const Path& path, const RayTask& task, const HitRecord& hit,
                            Vec3f& radiance, TileScratch& scratch, RayCounts& counts) const {
    const Ray& ray = task.ray;
    const ShadingMaterial& m = m_shading.objectMaterial(hit.object);
    const Vec3f& n = hit.normal;
    const Vec3f c = surfaceColor(m, hit.position, hit.geometricNormal);
    // #37: I = Ia·ka·C + Σ Il·(kd·C·(n·L) + ks·(R·V)^n), each light only where visible.
    radiance += task.weight * ambientTerm(m_shading.ambient(), m, c);
    const Vec3f view = -ray.direction;
    // Spawned rays start off the surface on the side they leave by (see SpawnOffset.h), beyond
    // any tolerance of the path's own geometry.
    const float margin = path.surfaceTolerance(hit.object);
    const auto spawnAt = [&](float side) {
        return spawnOrigin(hit.position, side * hit.geometricNormal, margin, m_spawnScale);
    };
    const Vec3f shadowOrigin = spawnAt(1.0f);
    for (const ShadingLight& light : m_shading.lights()) {
        Vec3f toLight = light.position - shadowOrigin;
        const float distance = glm::length(toLight);
        toLight *= 1.0f / distance; // one division, not three
        const std::optional<Vec3f> local = localTerm(m, c, n, hit.geometricNormal, toLight, view);
        if (!local) {
            continue;
        }
        ++counts.shadow;
        scratch.shadows.push_back(
            {{shadowOrigin, toLight}, distance, task.weight * light.color * *local, task.pixel});
    }
    if (task.depth < m_maxDepth) {
        spawnSecondary(task, hit.object,
                       secondaryRay(ray.direction, hit, margin, m.ior, m_spawnScale), counts,
                       [&](const RayTask& t) { scratch.next.push_back(t); });
    }
}

template <typename Emit>
__attribute__((always_inline)) inline void
WhittedRenderer::spawnSecondary(const RayTask& task, std::uint32_t object, const SecondaryRay& next,
                                RayCounts& counts, Emit&& emit) const {
    const ShadingMaterial& m = m_shading.objectMaterial(object);
    // Recursive terms (#36, #42). Total internal reflection sends the transmitted share into
    // the reflected ray. Spawned rays start off the surface on the side they leave by (see
    // SpawnOffset.h), beyond any tolerance of the path's own geometry.
    float reflectWeight = m.reflect;
    if (m.transmit > 0.0f && m.transmit * task.weight >= kMinRayWeight) {
        if (next.refracts) {
            ++counts.refraction;
            emit(RayTask{{next.inner, next.refracted},
                         task.weight * m.transmit,
                         task.pixel,
                         task.depth + 1});
        } else {
            reflectWeight += m.transmit;
        }
    }
    if (reflectWeight > 0.0f && reflectWeight * task.weight >= kMinRayWeight) {
        ++counts.reflection;
        emit(RayTask{
            {next.outer, next.reflected}, task.weight * reflectWeight, task.pixel, task.depth + 1});
    }
}

void WhittedRenderer::recordPrimary(const RayTask& task, const HitRecord& hit, const Vec3f& forward,
                                    TileScratch& s) const {
    if (task.depth == 0) {
        s.depth[task.pixel] = hit.t * glm::dot(task.ray.direction, forward);
        s.normal[task.pixel] = hit.normal;
        s.objectId[task.pixel] = hit.object + 1;
    }
}

template <typename Path>
std::size_t WhittedRenderer::shadePackets(const Path& path, const Vec3f& forward, TileScratch& s,
                                          RayCounts& counts) const {
    static_assert(kHitLanes == kShadeLanes, "a block of hit records is a block of shading");
    const std::vector<ShadingLight>& lights = m_shading.lights();
    const std::size_t lightCount = lights.size();
    // At most one block per kShadeLanes rays; the buffers keep their size across tiles.
    const std::size_t maxBlocks = (s.rays.size() + kShadeLanes - 1) / kShadeLanes;
    if (s.shadowBlocks.size() < maxBlocks) {
        s.shadowBlocks.resize(maxBlocks);
    }
    if (s.shadowLanes.size() < maxBlocks * lightCount) {
        s.shadowLanes.resize(maxBlocks * lightCount);
    }
    RayLanes rays{}; // lanes past a short block are computed too: keep them initialised
    NearestHit nearest[kShadeLanes];
    std::size_t rayOf[kShadeLanes];
    HitLanes& hits = s.hitLanes;
    std::size_t blocks = 0;
    int lanes = 0;
    // A full block: its hit records, surface colours, ambient terms and shadow origins, every
    // light's terms, then the lanes' secondary rays in hit order (the order of the hit-by-hit
    // shading).
    const auto finish = [&]() {
        m_geometry.hitRecordLanes(rays, nearest, lanes, hits);
        ShadowBlock& block = s.shadowBlocks[blocks];
        block.lanes = lanes;
        ShadeBlock& shade = block.shade;
        alignas(64) float margin[kShadeLanes] = {}, ior[kShadeLanes] = {};
        for (int k = 0; k < lanes; ++k) {
            const RayTask& task = s.rays[rayOf[k]];
            const std::uint32_t object = hits.object[k];
            recordPrimary(task, hits.record(k), forward, s);
            const ShadingMaterial& m = m_shading.objectMaterial(object);
            const Vec3f c = surfaceColor(m, Vec3f(hits.px[k], hits.py[k], hits.pz[k]),
                                         Vec3f(hits.gx[k], hits.gy[k], hits.gz[k]));
            const Vec3f ambient = task.weight * ambientTerm(m_shading.ambient(), m, c);
            block.ar[k] = ambient.x, block.ag[k] = ambient.y, block.ab[k] = ambient.z;
            shade.cr[k] = c.x, shade.cg[k] = c.y, shade.cb[k] = c.z;
            shade.kd[k] = m.kd, shade.ks[k] = m.ks, shade.shininess[k] = m.shininess;
            shade.specularZero[k] = m.specularZero;
            block.weight[k] = task.weight;
            block.pixel[k] = task.pixel;
            margin[k] = path.surfaceTolerance(object);
            ior[k] = m.ior;
        }
        // Lane-wise over the whole block (lanes past `lanes` are unused): the normals and view
        // as they lie, and the shadow rays' origins off the surface on the outer side (see
        // shade; spawnOrigin's operations, so the same origins bit for bit).
        const float scale = m_spawnScale;
#pragma GCC ivdep
        for (int k = 0; k < kShadeLanes; ++k) {
            shade.nx[k] = hits.nx[k], shade.ny[k] = hits.ny[k], shade.nz[k] = hits.nz[k];
            shade.gx[k] = hits.gx[k], shade.gy[k] = hits.gy[k], shade.gz[k] = hits.gz[k];
            shade.vx[k] = -rays.dx[k], shade.vy[k] = -rays.dy[k], shade.vz[k] = -rays.dz[k];
            shade.ox[k] =
                offsetCoordinate(std::fma(margin[k], hits.gx[k], hits.px[k]), hits.gx[k], scale);
            shade.oy[k] =
                offsetCoordinate(std::fma(margin[k], hits.gy[k], hits.py[k]), hits.gy[k], scale);
            shade.oz[k] =
                offsetCoordinate(std::fma(margin[k], hits.gz[k], hits.pz[k]), hits.gz[k], scale);
        }
        LightLanes* out = &s.shadowLanes[blocks * lightCount];
        for (std::size_t l = 0; l < lightCount; ++l) {
            lightTermsPacket(block.shade, lanes, lights[l].position, out[l]);
            counts.shadow += std::uint64_t(__builtin_popcount(out[l].lit));
        }
        // At most two secondary rays per hit, gathered here and appended once per block.
        if (s.rays[rayOf[0]].depth < m_maxDepth) {
            // Directions and origins for every lane at once (SecondaryLanes.h), then the
            // weights' decisions lane by lane.
            SecondaryLanes& secondary = s.secondary;
            secondaryLanes(rays, hits, margin, ior, scale, secondary);
            RayTask spawned[2 * kShadeLanes];
            int count = 0;
            for (int k = 0; k < lanes; ++k) {
                spawnSecondary(s.rays[rayOf[k]], hits.object[k], secondary.ray(k), counts,
                               [&](const RayTask& t) { spawned[count++] = t; });
            }
            s.next.insert(s.next.end(), spawned, spawned + count);
        }
        ++blocks;
        lanes = 0;
    };
    // Blocks of kShadeLanes hits (misses skipped).
    for (std::size_t i = 0; i < s.rays.size(); ++i) {
        if (s.hits[i].object < 0) {
            continue;
        }
        rays.set(lanes, s.rays[i].ray);
        nearest[lanes] = s.hits[i];
        rayOf[lanes] = i;
        if (++lanes == kShadeLanes) {
            finish();
        }
    }
    if (lanes > 0) {
        finish();
    }
    // The background of misses and the ambient terms of hits go to the pixels in ray order,
    // as in the hit-by-hit shading.
    std::size_t block = 0;
    int lane = 0;
    for (std::size_t i = 0; i < s.rays.size(); ++i) {
        const RayTask& task = s.rays[i];
        Vec3f& radiance = s.radiance[task.pixel];
        if (s.hits[i].object < 0) {
            radiance += task.weight * m_shading.background();
            continue;
        }
        const ShadowBlock& b = s.shadowBlocks[block];
        radiance += Vec3f(b.ar[lane], b.ag[lane], b.ab[lane]);
        if (++lane == kShadeLanes) {
            ++block;
            lane = 0;
        }
    }
    return blocks;
}

template <typename Path>
void WhittedRenderer::traceShadowBlocks(const Path& path, std::size_t blocks,
                                        TileScratch& s) const {
    const std::size_t lightCount = m_shading.lights().size();
    s.passed.resize(blocks * lightCount * kShadeLanes);
    RayPacket packet;
    alignas(RayPacket::kAlign) float tMax[RayPacket::kWidth];
    for (std::size_t b = 0; b < blocks; ++b) {
        const ShadeBlock& o = s.shadowBlocks[b].shade;
        for (std::size_t l = 0; l < lightCount; ++l) {
            const std::size_t slot = b * lightCount + l;
            const LightLanes& t = s.shadowLanes[slot];
            // A packet (16 lanes, or two of 8) per block and light: the lit lanes' shadow rays
            // as they lie; the unlit lanes repeat a lit one so their arithmetic stays finite.
            for (int first = 0; first < kShadeLanes; first += RayPacket::kWidth) {
                const unsigned lanes = (t.lit >> first) & RayPacket::kAllLanes;
                if (lanes == 0) {
                    continue;
                }
                const int lead = first + __builtin_ctz(lanes);
                const float lox = o.ox[lead], loy = o.oy[lead], loz = o.oz[lead];
                const float ldx = t.lx[lead], ldy = t.ly[lead], ldz = t.lz[lead];
                const float lend = t.distance[lead];
#pragma GCC ivdep
                for (int k = 0; k < RayPacket::kWidth; ++k) {
                    const int i = first + k;
                    const bool on = (lanes >> k & 1u) != 0;
                    packet.ox[k] = on ? o.ox[i] : lox, packet.oy[k] = on ? o.oy[i] : loy;
                    packet.oz[k] = on ? o.oz[i] : loz;
                    packet.dx[k] = on ? t.lx[i] : ldx, packet.dy[k] = on ? t.ly[i] : ldy;
                    packet.dz[k] = on ? t.lz[i] : ldz;
                    packet.tMin[k] = 0.0f;
                    tMax[k] = on ? t.distance[i] : lend;
                }
#ifndef NDEBUG
                for (unsigned m = lanes; m; m &= m - 1) {
                    const int k = __builtin_ctz(m);
                    SIGHTLINE_ASSERT_TRACEABLE(packet.ray(k), (Interval{0.0f, tMax[k]}));
                }
#endif
                visibilityPacket(path, packet, lanes, tMax, &s.passed[slot * kShadeLanes + first]);
            }
        }
    }
    // Hit by hit, light by light, as the tasks of the hit-by-hit shading are summed: a pixel's
    // sum order does not depend on how its rays fell into blocks.
    const std::vector<ShadingLight>& lights = m_shading.lights();
    for (std::size_t b = 0; b < blocks; ++b) {
        const ShadowBlock& block = s.shadowBlocks[b];
        for (int lane = 0; lane < block.lanes; ++lane) {
            Vec3f& radiance = s.radiance[block.pixel[lane]];
            for (std::size_t l = 0; l < lightCount; ++l) {
                const std::size_t slot = b * lightCount + l;
                const LightLanes& t = s.shadowLanes[slot];
                const float passed = s.passed[slot * kShadeLanes + std::size_t(lane)];
                if (!(t.lit >> lane & 1u) || passed == 0.0f) {
                    continue;
                }
                const Vec3f local(t.r[lane], t.g[lane], t.b[lane]);
                radiance += passed * (block.weight[lane] * lights[l].color * local);
            }
        }
    }
}

template <typename Path>
void WhittedRenderer::renderTile(const Path& path, const Camera& camera, const Tile& tile,
                                 Framebuffer& target, TileScratch& s, RayCounts& counts,
                                 const std::uint8_t* mask) const {
    const auto wanted = [&](int x, int y) { return !mask || mask[target.index(x, y)] != 0; };
    const int width = tile.x1 - tile.x0;
    const std::size_t pixels = std::size_t(width) * std::size_t(tile.y1 - tile.y0);
    s.radiance.assign(pixels, Vec3f(0.0f));
    s.objectId.assign(pixels, 0);
    s.depth.resize(pixels);
    s.normal.resize(pixels);
    // Generation 0: the primary rays, in scanline order within the tile.
    s.rays.clear();
    for (int y = tile.y0; y < tile.y1; ++y) {
        for (int x = tile.x0; x < tile.x1; ++x) {
            if (!wanted(x, y)) {
                continue;
            }
            s.rays.push_back({camera.generateRay(x, y), 1.0f,
                              std::uint32_t((y - tile.y0) * width + (x - tile.x0)), 0});
        }
    }
    counts.primary += s.rays.size(); // the rays cast, not the pixels asked for
    const Vec3f forward(camera.forward());
    // Each generation adds to a pixel in the same order (its rays in order, then their
    // shadow rays in order) whatever the tile's size: the sums are bit-identical.
    while (!s.rays.empty()) {
        s.hits.assign(s.rays.size(), NearestHit{});
        forEachPacket(
            s.rays.size(),
            [&](std::size_t i) {
                return std::pair{s.rays[i].ray, kInfinity};
            },
            [&](const RayPacket& packet, unsigned lanes, float* tMax, std::size_t first) {
                intersectPacket(path, packet, lanes, tMax, &s.hits[first]);
            });
        s.next.clear();
        const std::size_t lights = m_shading.lights().size();
        if (lights >= m_packetLights && lights <= kMaxPacketLights) {
            const std::size_t blocks = shadePackets(path, forward, s, counts);
            traceShadowBlocks(path, blocks, s);
            std::swap(s.rays, s.next);
            continue; // the next generation
        }
        // Hit by hit (no lights, or more than the blocks hold): shadow tasks in AoS.
        s.shadows.clear();
        for (std::size_t i = 0; i < s.rays.size(); ++i) {
            const RayTask& task = s.rays[i];
            Vec3f& radiance = s.radiance[task.pixel];
            if (s.hits[i].object < 0) {
                radiance += task.weight * m_shading.background();
                continue;
            }
            const HitRecord hit = m_geometry.hitRecord(task.ray, s.hits[i]);
            recordPrimary(task, hit, forward, s);
            shade(path, task, hit, radiance, s, counts);
        }
        s.passed.resize(s.shadows.size() + RayPacket::kWidth);
        forEachPacket(
            s.shadows.size(),
            [&](std::size_t i) {
                return std::pair{s.shadows[i].ray, s.shadows[i].distance};
            },
            [&](const RayPacket& packet, unsigned lanes, float* tMax, std::size_t first) {
                visibilityPacket(path, packet, lanes, tMax, &s.passed[first]);
            });
        for (std::size_t i = 0; i < s.shadows.size(); ++i) {
            if (s.passed[i] != 0.0f) {
                s.radiance[s.shadows[i].pixel] += s.passed[i] * s.shadows[i].light;
            }
        }
        std::swap(s.rays, s.next);
    }
    for (int y = tile.y0; y < tile.y1; ++y) {
        for (int x = tile.x0; x < tile.x1; ++x) {
            const std::size_t p = std::size_t((y - tile.y0) * width + (x - tile.x0));
            if (!wanted(x, y)) {
                continue;
            }
            if (s.objectId[p] == 0) {
                target.setMiss(x, y, m_shading.background());
            } else {
                target.setHit(x, y, s.radiance[p], s.depth[p], s.normal[p], s.objectId[p]);
            }
        }
    }
}

void WhittedRenderer::renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) {
    dispatch(camera, target, stats, nullptr);
}

bool WhittedRenderer::renderMasked(const Camera& camera, std::span<const std::uint8_t> mask,
                                   Framebuffer& target, FrameStats& stats) {
    if (mask.size() != target.pixelCount()) {
        throw std::invalid_argument("WhittedRenderer::renderMasked: mask size is not the image's");
    }
    dispatch(camera, target, stats, mask.data());
    return true;
}

void WhittedRenderer::dispatch(const Camera& camera, Framebuffer& target, FrameStats& stats,
                               const std::uint8_t* mask) {
    const auto start = std::chrono::steady_clock::now();
    if (const auto* fast = dynamic_cast<const FastIntersector*>(m_intersector.get())) {
        renderTiles(*fast, camera, target, stats, mask);
    } else if (const auto* embree = dynamic_cast<const EmbreeIntersector*>(m_intersector.get())) {
        renderTiles(*embree, camera, target, stats, mask);
    } else {
        renderTiles(dynamic_cast<const SeedIntersector&>(*m_intersector), camera, target, stats,
                    mask);
    }
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

template <typename Path>
void WhittedRenderer::renderTiles(const Path& path, const Camera& camera, Framebuffer& target,
                                  FrameStats& stats, const std::uint8_t* mask) {
    // Every pixel is written, hit or miss: no clearing pass over the framebuffer.
    std::atomic<std::uint64_t> primary{0}, shadow{0}, reflection{0}, refraction{0};
    {
        // One timer around the whole tile loop: per-ray timing would cost more than the rays.
        StageTimer trace(stats, "trace");
        // A tile's shadow rays of one generation are kept until traced: pixels x lights of
        // them. With many lights (10^5) that is gigabytes per thread, so a tile is rendered as
        // pieces of at most kShadowBatch / lights pixels. A pixel's sums see only its own rays,
        // so the image is the same bit for bit; with up to 1024 lights at the default tile
        // size of 16 a tile is one piece, as before.
        const std::size_t lights = std::max<std::size_t>(1, m_shading.lights().size());
        const std::size_t budget = std::max<std::size_t>(1, kShadowBatch / lights);
        m_tiles->run(camera.width(), camera.height(), [&](const Tile& tile) {
            if (mask && !anyMasked(mask, camera.width(), tile)) {
                return; // nothing of this tile is asked for
            }
            RayCounts counts;
            const int width = tile.x1 - tile.x0;
            const int cols = int(std::min<std::size_t>(std::size_t(width), budget));
            const int rows = cols < width
                                 ? 1
                                 : int(std::min<std::size_t>(std::size_t(tile.y1 - tile.y0),
                                                             budget / std::size_t(width)));
            for (int y = tile.y0; y < tile.y1; y += rows) {
                for (int x = tile.x0; x < tile.x1; x += cols) {
                    Tile piece = tile;
                    piece.x0 = x;
                    piece.y0 = y;
                    piece.x1 = std::min(x + cols, tile.x1);
                    piece.y1 = std::min(y + rows, tile.y1);
                    renderTile(path, camera, piece, target, m_scratch->local(), counts, mask);
                }
            }
            primary += counts.primary;
            shadow += counts.shadow;
            reflection += counts.reflection;
            refraction += counts.refraction;
        });
    }
    stats.primaryRays = primary;
    stats.shadowRays = shadow;
    stats.reflectionRays = reflection;
    stats.refractionRays = refraction;
    stats.addCount("primary_rays", stats.primaryRays);
    stats.addCount("shadow_rays", stats.shadowRays);
    stats.addCount("reflection_rays", stats.reflectionRays);
    stats.addCount("refraction_rays", stats.refractionRays);
    // The frame's own buffers: every thread's scratch, as reserved (the vectors keep their
    // capacity from tile to tile and frame to frame).
    std::uint64_t bytes = 0;
    for (const TileScratch& s : *m_scratch) {
        bytes +=
            s.rays.capacity() * sizeof(RayTask) + s.next.capacity() * sizeof(RayTask) +
            s.hits.capacity() * sizeof(NearestHit) + s.shadows.capacity() * sizeof(ShadowTask) +
            s.passed.capacity() * sizeof(float) + s.shadowBlocks.capacity() * sizeof(ShadowBlock) +
            s.shadowLanes.capacity() * sizeof(LightLanes) + s.radiance.capacity() * sizeof(Vec3f) +
            s.depth.capacity() * sizeof(float) + s.normal.capacity() * sizeof(Vec3f) +
            s.objectId.capacity() * sizeof(std::uint32_t);
    }
    stats.peakBytes = std::max(stats.peakBytes, bytes);
}

} // namespace sightline

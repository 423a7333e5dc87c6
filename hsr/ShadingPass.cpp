// The shared shading pass of the image-space methods: see ShadingPass.h.
#include "hsr/ShadingPass.h"

#include "hsr/RunStarts.h"
#include "hsr/SpatialOrder.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <functional>

#if defined(__AVX512BW__)
#include <immintrin.h>
#endif

namespace sightline {

constexpr int kMinShadingTile = 64;

void ShadingPass::setScene(const Scene& scene, const RenderSettings& settings,
                           const ShadingOptions& options, const TessellationPolicy& policy) {
    m_options = options;
    m_shading = SceneShading(scene);
    m_frames.clear();
    m_transparentTriangle.clear();
    m_transparentMaterial.clear();
    for (const ShadingMaterial& m : m_shading.materials()) {
        m_transparentMaterial.push_back(m.transmit > 0.0f ? 1 : 0);
    }
    if (m_options.shadows) {
        m_shadowMap.setScene(scene, policy, m_options.shadowResolution);
    }
    // Tiles of at least 64 pixels a side: a pixel's shading is independent of the tiling, and
    // smaller tiles cost more in scheduling and partial cache lines than they balance.
    m_tiles = std::make_unique<TileScheduler>(
        settings.threads, std::max(settings.tileSize, kMinShadingTile), m_sharedArena);
    m_vertexTiles = std::make_unique<TileScheduler>(settings.threads, 1024, m_sharedArena);
}

std::uint64_t ShadingPass::bytes() const {
    return m_frames.capacity() * sizeof(BarycentricFrame) +
           m_gouraud.capacity() * sizeof(GouraudTriangle) + m_transparentTriangle.capacity() +
           m_shown.capacity() + m_transparency.bytes() + m_sharedColors.bytes() +
           m_spatial.capacity() * sizeof(SceneTriangle) +
           (m_slotOf.capacity() + m_sceneOf.capacity()) * sizeof(std::uint32_t) +
           (m_options.shadows ? m_shadowMap.bytes() : 0);
}

void ShadingPass::prepareScene(const PolygonPipeline& pipeline) {
    // Per scene: the barycentric gradients of every triangle (zero for a degenerate one) and
    // which triangles are transparent.
    const std::vector<SceneTriangle>& triangles = pipeline.sceneTriangles();
    m_frames.resize(triangles.size());
    m_transparentTriangle.resize(triangles.size());
    m_anyTransparent = false;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        BarycentricFrame& f = m_frames[t];
        barycentricGradients(triangles[t], f.origin, f.g1, f.g2);
        for (int k = 0; k < 3; ++k) {
            f.color[k] = Vec3f(0);
            f.normal[k] = triangles[t].normal[k];
        }
        f.faceNormal = triangles[t].faceNormal;
        f.objectId = triangles[t].objectId;
        m_transparentTriangle[t] = m_transparentMaterial[std::size_t(triangles[t].material)];
        m_anyTransparent = m_anyTransparent || m_transparentTriangle[t] != 0;
    }
    // A copy of the scene triangles in a spatial storage order for the per-shown-triangle reads
    // (hsr/SpatialOrder.h; the shared vertices numbered in that order too): a tile's triangles,
    // met in draw order, then lie in a few short runs of memory, not all over the scene.
    m_sceneOf = spatialOrder(triangles);
    m_slotOf.resize(triangles.size());
    m_spatial.resize(triangles.size());
    for (std::size_t slot = 0; slot < triangles.size(); ++slot) {
        m_slotOf[m_sceneOf[slot]] = std::uint32_t(slot);
        m_spatial[slot] = triangles[m_sceneOf[slot]];
    }
    // The shadow map's bias takes each triangle's geometric normal: no sharing with shadows.
    m_sharedColors.prepare(m_spatial, m_shading,
                           m_options.mode == ShadingMode::Gouraud && !m_options.shadows &&
                               m_options.sharedVertexColors);
}

float ShadingPass::transmission(const ShadingMaterial& m, const Vec3f& normal,
                                const Vec3f& forward) const {
    if (!m_options.transparencyPower) {
        return m.transmit;
    }
    // #42: t = t_min + (t_max − t_min)(1 − (1 − |n_z|)^p).
    const float tMax = m.transmit;
    const float tMin = std::clamp(float(m_options.transparencyMin), 0.0f, tMax);
    const float nz = std::min(1.0f, std::abs(glm::dot(normal, forward)));
    return tMin + (tMax - tMin) * (1.0f - std::pow(1.0f - nz, float(*m_options.transparencyPower)));
}

Vec3f ShadingPass::illuminate(const ShadingMaterial& m, const Vec3d& p, const FacedNormals& n,
                              const Vec3f& view, std::uint64_t& lookups,
                              std::uint64_t& blocked) const {
    const Vec3f pf(p);
    const Vec3f c = surfaceColor(m, pf, n.geometricNormal);
    // #37: I = Ia·ka·C + Σ Il·(kd·C·(n·L) + ks·(R·V)^n), each light only where it is seen.
    Vec3f rgb = ambientTerm(m_shading.ambient(), m, c);
    const std::vector<ShadingLight>& lights = m_shading.lights();
    for (std::size_t l = 0; l < lights.size(); ++l) {
        const Vec3f toLight = normalizedOr(lights[l].position - pf, n.geometricNormal);
        const std::optional<Vec3f> local =
            localTerm(m, c, n.normal, n.geometricNormal, toLight, view);
        if (!local) {
            continue;
        }
        if (m_options.shadows) {
            ++lookups;
            // #41: the light's term only where its depth map sees the point.
            if (!m_shadowMap.lit(l, p, double(glm::dot(n.geometricNormal, toLight)))) {
                ++blocked;
                continue;
            }
        }
        rgb = addLight(rgb, lights[l].color, *local);
    }
    return rgb;
}

namespace {

// Marks, in `shown` (per scene triangle), the scene triangle of the first pixel of each run of
// pixels in ids[x0, x1) that shows one projected triangle; the rest of a run marks the same.
void markRow(const std::uint32_t* ids, int x0, int x1, const std::uint32_t* sources,
             std::uint8_t* shown) {
    forEachRunStart(ids, std::size_t(x0), std::size_t(x1), [&](std::uint32_t t) {
        // Several pixels may mark the same triangle: the same value, atomically.
        std::atomic_ref<std::uint8_t>(shown[sources[t]]).store(1, std::memory_order_relaxed);
    });
}

} // namespace

void ShadingPass::markShown(const PolygonPipeline& pipeline, const VisibilityBuffer& visible) {
    // The scene triangles some pixel shows (the nearest surface or a transparent piece in front
    // of it): only their vertex colours are ever read. Several pixels may mark the same
    // triangle: the same value, atomically.
    m_shown.assign(pipeline.sceneTriangles().size(), 0);
    const std::uint32_t* sources = pipeline.sources().data();
    const std::uint32_t* ids = visible.trianglePlane().data();
    std::uint8_t* shown = m_shown.data();
    const bool pieces = m_anyTransparent;
    const auto body = [&](const Tile& tile) {
        for (int y = tile.y0; y < tile.y1; ++y) {
            const std::size_t row = visible.index(0, y);
            markRow(ids + row, tile.x0, tile.x1, sources, shown);
            if (pieces) {
                for (int x = tile.x0; x < tile.x1; ++x) {
                    for (const TransparentFragment& piece : m_transparency.at(x, y)) {
                        markRow(&piece.triangle, 0, 1, sources, shown);
                    }
                }
            }
        }
    };
    m_tiles->run(visible.width(), visible.height(), std::cref(body));
}

namespace {

// f(t) for the triangles t in [begin, end) whose `shown` flag is set.
template <class F>
void forEachShown(const std::uint8_t* shown, int begin, int end, const F& f) {
    int t = begin;
#if defined(__AVX512BW__)
    // 64 flags at a time, then only the set ones: in a dense scene a shown triangle's
    // neighbours are shown or not at random, which a branch per triangle mispredicts.
    for (; t + 64 <= end; t += 64) {
        const __m512i flags = _mm512_loadu_si512(shown + t);
        for (__mmask64 set = _mm512_test_epi8_mask(flags, flags); set != 0; set &= set - 1) {
            f(t + __builtin_ctzll(set));
        }
    }
#endif
    for (; t < end; ++t) {
        if (shown[t] != 0) {
            f(t);
        }
    }
}

} // namespace

std::uint64_t ShadingPass::lightSharedVertices(const Vec3d& eye) {
    // Every shared vertex, in its (material, first corner) order: sequential, no marks, no claims
    // (hsr/SharedVertexColors.h).
    std::atomic<std::uint64_t> lit{0};
    const bool lanes = m_options.simdVertexColors;
    const auto light = [&](const Tile& tile) {
        lit += m_sharedColors.light(std::uint32_t(tile.x0), std::uint32_t(tile.x1), eye, m_shading,
                                    lanes);
    };
    // std::cref: a std::function holding a reference_wrapper does not allocate.
    m_vertexTiles->run(int(m_sharedColors.vertexCount()), 1, std::cref(light));
    return lit;
}

void ShadingPass::shadeVertices(const PolygonPipeline& pipeline, FrameStats& stats) {
    // #38: the model at each vertex of each triangle, with that vertex's normal, seen from the
    // eye; once per frame for the whole scene (a vertex's colour does not depend on the pixel),
    // and only for the triangles some pixel shows (markShown): in a dense scene most are hidden.
    const std::vector<SceneTriangle>& triangles = pipeline.sceneTriangles();
    const FilmMapping& film = pipeline.film();
    const Vec3d& eye = film.eye;
    m_gouraud.resize(triangles.size());
    std::atomic<std::uint64_t> lookups{0}, blocked{0};
    const int count = int(triangles.size());
    const std::uint8_t* shown = m_shown.data();
    const bool shared = m_sharedColors.active();
    if (shared) {
        stats.addCount("shared vertices lit", lightSharedVertices(eye));
    }
    const bool lanes = cornerLanes();
    std::atomic<std::uint64_t> inLanes{0};
    // std::cref: a std::function holding a reference_wrapper does not allocate.
    const auto body = [&](const Tile& tile) {
        CornerTally tally;
        std::uint64_t tileLanes = 0;
        CornerBatch batch;
        std::uint32_t chunk[kRecordChunk];
        Vec3f colors[kRecordChunk][3];
        GouraudTriangle made[kRecordChunk];
        std::uint8_t laneCorners[kRecordChunk];
        // The tile's shown triangles, listed first so that the scene triangles and the records
        // of the next chunk can be fetched while this one is lit: in a soup they are scattered
        // cache misses, which the lighting arithmetic cannot hide by itself.
        constexpr int kList = 1024;
        int list[kList];
        for (int x0 = tile.x0; x0 < tile.x1; x0 += kList) {
            int count = 0;
            forEachShown(shown, x0, std::min(x0 + kList, tile.x1),
                         [&](int t) { list[count++] = t; });
            for (int first = 0; first < count; first += kRecordChunk) {
                const int n = std::min(kRecordChunk, count - first);
                for (int i = first + kRecordChunk; i < std::min(first + 2 * kRecordChunk, count);
                     ++i) {
                    const char* tri =
                        reinterpret_cast<const char*>(&m_spatial[m_slotOf[std::size_t(list[i])]]);
                    __builtin_prefetch(tri); // every line of its 92 bytes (up to three)
                    __builtin_prefetch(tri + sizeof(SceneTriangle) / 2);
                    __builtin_prefetch(tri + sizeof(SceneTriangle) - 1);
                    const char* record =
                        reinterpret_cast<const char*>(&m_gouraud[std::size_t(list[i])]);
                    __builtin_prefetch(record, 1);
                    __builtin_prefetch(record + 64, 1);
                }
                for (int i = 0; i < n; ++i) {
                    chunk[i] = m_slotOf[std::size_t(list[first + i])];
                }
                chunkRecords(chunk, n, pipeline, batch, colors, made, laneCorners, tally);
                for (int i = 0; i < n; ++i) {
                    const std::uint32_t t = std::uint32_t(list[first + i]);
                    // The frame's colours are read only by the general path: pixels of kExact
                    // records and, with transparent pieces, every pixel.
                    if ((made[i].flags & GouraudTriangle::kExact) != 0 || m_anyTransparent) {
                        std::copy(colors[i], colors[i] + 3, m_frames[std::size_t(t)].color);
                    }
                    m_gouraud[std::size_t(t)] = made[i];
                    tileLanes += laneCorners[i];
                }
            }
        }
        lookups += tally.lookups;
        blocked += tally.blocked;
        inLanes += tileLanes;
    };
    // Tiles of 1024 triangles: the tile scheduler's own (pixel) tile size is too fine a grain
    // for a list of triangles most of which are skipped.
    m_vertexTiles->run(count, 1, std::cref(body));
    if (lanes) {
        stats.addCount("corners lit in lanes", inLanes);
    }
    if (m_options.shadows) {
        stats.addCount("shadow lookups", lookups);
        stats.addCount("shadow lookups blocked", blocked);
    }
}

void ShadingPass::chunkRecords(const std::uint32_t* chunk, int n, const PolygonPipeline& pipeline,
                               CornerBatch& batch, Vec3f (*colors)[3], GouraudTriangle* made,
                               std::uint8_t* laneCorners, CornerTally& tally) {
    const std::vector<SceneTriangle>& triangles = m_spatial;
    const FilmMapping& film = pipeline.film();
    const Vec3d& eye = film.eye;
    const bool shared = m_sharedColors.active();
    // Corners lit in SIMD lanes (hsr/CornerLighting.h): not with shadows (each light's term
    // needs its shadow look-up), not for checker materials (per corner below).
    const bool lanes = cornerLanes();
    const auto perCorner = [&](const SceneTriangle& tri, int k) {
        const ShadingMaterial& m = m_shading.materials()[std::size_t(tri.material)];
        const Vec3d p(tri.position[k]);
        const Vec3f dir = normalizedOr(Vec3f(p - eye), -tri.faceNormal);
        const FacedNormals n = faceNormals(tri.faceNormal, tri.normal[k], dir);
        return illuminate(m, p, n, -dir, tally.lookups, tally.blocked);
    };
    // First the corners' colours (shared, in lanes of one material, or per corner), then the
    // records.
    std::uint8_t laneCorner[CornerBatch::kLanes]; // chunk slot · 3 + corner
    int batchMaterial = -1;
    batch.count = 0;
    const auto lightBatch = [&]() {
        if (batch.count == 0) {
            return;
        }
        const ShadingMaterial& m = m_shading.materials()[std::size_t(batchMaterial)];
        const std::uint32_t left = lightCorners(batch, m, m_shading, eye);
        for (int lane = 0; lane < batch.count; ++lane) {
            const int slot = laneCorner[lane] / 3, k = laneCorner[lane] % 3;
            if ((left >> lane & 1) != 0) {
                colors[slot][k] = perCorner(triangles[std::size_t(chunk[slot])], k);
            } else {
                colors[slot][k] = batch.colorAt(lane);
                ++laneCorners[slot];
            }
        }
        batch.count = 0;
    };
    // No shared vertices and one lit material for the whole chunk (a soup's usual chunk): corner
    // k of every triangle in lane i of one batch, without the per-corner bookkeeping below (a
    // corner's colour does not depend on its lane or its batch).
    bool wholeBatches = !shared && lanes && n > 0;
    const int material = n > 0 ? triangles[std::size_t(chunk[0])].material : 0;
    if (wholeBatches) {
        wholeBatches = !m_shading.materials()[std::size_t(material)].checker;
        for (int i = 1; i < n; ++i) {
            wholeBatches = wholeBatches && triangles[std::size_t(chunk[i])].material == material;
        }
    }
    if (wholeBatches) {
        const ShadingMaterial& m = m_shading.materials()[std::size_t(material)];
        for (int i = 0; i < n; ++i) {
            laneCorners[i] = 0;
        }
        for (int k = 0; k < 3; ++k) {
            batch.count = 0;
            for (int i = 0; i < n; ++i) {
                const SceneTriangle& tri = triangles[std::size_t(chunk[i])];
                batch.add(tri.position[k], tri.faceNormal, tri.normal[k]);
            }
            const std::uint32_t left = lightCorners(batch, m, m_shading, eye);
            for (int i = 0; i < n; ++i) {
                if ((left >> i & 1) != 0) {
                    colors[i][k] = perCorner(triangles[std::size_t(chunk[i])], k);
                } else {
                    colors[i][k] = batch.colorAt(i);
                    ++laneCorners[i];
                }
            }
        }
        batch.count = 0;
    } else {
        // The shared corners of the whole chunk at once (in lanes where the build has AVX-512).
        std::uint16_t sharedDone[3] = {0, 0, 0};
        if (shared) {
            m_sharedColors.chunkColors(chunk, n, triangles.data(), m_shading, colors, sharedDone);
        }
        for (int i = 0; i < n; ++i) {
            laneCorners[i] = 0;
            const std::uint32_t t = chunk[i];
            const SceneTriangle& tri = triangles[std::size_t(t)];
            const bool laneMaterial =
                lanes && !m_shading.materials()[std::size_t(tri.material)].checker;
            const unsigned done = unsigned(sharedDone[0] >> i & 1) |
                                  unsigned(sharedDone[1] >> i & 1) << 1 |
                                  unsigned(sharedDone[2] >> i & 1) << 2;
            for (int k = 0; k < 3; ++k) {
                if ((done >> k & 1) != 0) {
                    continue;
                }
                if (!laneMaterial) {
                    colors[i][k] = perCorner(tri, k);
                    continue;
                }
                if (tri.material != batchMaterial) {
                    lightBatch();
                    batchMaterial = tri.material;
                }
                laneCorner[batch.count] = std::uint8_t(3 * i + k);
                batch.add(tri.position[k], tri.faceNormal, tri.normal[k]);
                if (batch.count == CornerBatch::kLanes) {
                    lightBatch();
                }
            }
        }
        lightBatch();
    }
    const SceneTriangle* chunkTriangles[kRecordChunk];
    for (int i = 0; i < n; ++i) {
        chunkTriangles[i] = &triangles[std::size_t(chunk[i])];
    }
    gouraudTriangles(chunkTriangles, colors, n, film, pipeline.nearDistance(), made);
}

void ShadingPass::shadeGouraudPixel(int x, int y, const BarycentricFrame& f, float z,
                                    const FilmMapping& film, Framebuffer& target) const {
    // The general form of #38 at one pixel, from its world point: for the records the row loop
    // cannot take (GouraudTriangle::kExact).
    const Vec3d p = film.worldPoint(x + 0.5, y + 0.5, double(z));
    const Vec3f dir = normalizedOr(Vec3f(p - film.eye), Vec3f(film.forward));
    const double b1 = glm::dot(f.g1, p - f.origin);
    const double b2 = glm::dot(f.g2, p - f.origin);
    const float w[3] = {float(1.0 - b1 - b2), float(b1), float(b2)};
    const Vec3f interpolated = w[0] * f.normal[0] + w[1] * f.normal[1] + w[2] * f.normal[2];
    const FacedNormals n = faceNormals(f.faceNormal, interpolated, dir);
    const Vec3f rgb = w[0] * f.color[0] + w[1] * f.color[1] + w[2] * f.color[2];
    if (f.objectId == 0) {
        target.setMiss(x, y, m_shading.background());
    } else {
        target.setHit(x, y, rgb, z, n.normal, f.objectId);
    }
}

void ShadingPass::shadeGouraudTile(const Tile& tile, const PolygonPipeline& pipeline,
                                   const VisibilityBuffer& visible, Framebuffer& target) const {
    // #38 without transparent pieces: per pixel only the mix of the three vertex colours with
    // the barycentrics of the frame's per-triangle records (hsr/GouraudPixels.h) and the
    // interpolated normal (the N channel), row by row.
    const std::uint32_t* sources = pipeline.sources().data();
    const std::uint32_t* ids = visible.trianglePlane().data();
    const float* depths = visible.depthPlane().data();
    const Vec3f background = m_shading.background();
    for (int y = tile.y0; y < tile.y1; ++y) {
        const std::size_t row = visible.index(0, y);
        int x = tile.x0;
        while (x < tile.x1) {
            x = shadeGouraudRow(y, x, tile.x1, ids + row, depths + row, sources, m_gouraud.data(),
                                background, target);
            if (x < tile.x1) {
                const std::uint32_t s = sources[ids[row + std::size_t(x)]];
                shadeGouraudPixel(x, y, m_frames[s], depths[row + std::size_t(x)], pipeline.film(),
                                  target);
                ++x;
            }
        }
    }
}

void ShadingPass::shade(const Camera& camera, const PolygonPipeline& pipeline,
                        const VisibilityBuffer& visible, Framebuffer& target, FrameStats& stats) {
    if (m_options.shadows) {
        m_shadowMap.build(stats); // once per scene
    }
    (void)camera;
    const std::vector<SceneTriangle>& triangles = pipeline.sceneTriangles();
    if (m_frames.size() != triangles.size()) {
        prepareScene(pipeline);
    }
    // "shading" includes collecting the transparent pieces: the #1 stages stay five.
    StageTimer timer(stats, "shading");
    if (m_anyTransparent) {
        m_transparency.collect(pipeline, m_transparentTriangle, visible, m_section, stats);
    }
    const FilmMapping& film = pipeline.film();
    if (m_options.mode == ShadingMode::Gouraud) {
        markShown(pipeline, visible);
        shadeVertices(pipeline, stats);
    }
    target.resize(visible.width(), visible.height());
    // Projected triangles only where transparent pieces are drawn (readsProjectedTriangles);
    // the visible triangle's scene triangle is in sources() either way.
    const std::vector<ProjectedTriangle>& projected = pipeline.triangles();
    const std::uint32_t* sources = pipeline.sources().data();
    const Vec3f forward(film.forward);
    // One surface at pixel (x, y): triangle `s` of the scene at depth z. Returns its colour,
    // sets its shading normal.
    const auto surface = [&](int x, int y, std::uint32_t s, float z, Vec3f& normal,
                             std::uint64_t& tileLookups, std::uint64_t& tileBlocked) {
        const SceneTriangle& tri = triangles[s];
        const ShadingMaterial& m = m_shading.materials()[std::size_t(tri.material)];
        const Vec3d p = film.worldPoint(x + 0.5, y + 0.5, double(z));
        const Vec3f dir = normalizedOr(Vec3f(p - film.eye), forward);
        if (m_options.mode == ShadingMode::Flat) {
            const FacedNormals n = faceNormals(tri.faceNormal, dir);
            normal = n.normal;
            return illuminate(m, p, n, -dir, tileLookups, tileBlocked);
        }
        const BarycentricFrame& f = m_frames[s];
        const double b1 = glm::dot(f.g1, p - f.origin);
        const double b2 = glm::dot(f.g2, p - f.origin);
        const float w[3] = {float(1.0 - b1 - b2), float(b1), float(b2)};
        const Vec3f interpolated =
            w[0] * tri.normal[0] + w[1] * tri.normal[1] + w[2] * tri.normal[2];
        const FacedNormals n = faceNormals(tri.faceNormal, interpolated, dir);
        normal = n.normal;
        if (m_options.mode == ShadingMode::Phong) {
            return illuminate(m, p, n, -dir, tileLookups, tileBlocked);
        }
        const Vec3f* c = f.color;
        return w[0] * c[0] + w[1] * c[1] + w[2] * c[2];
    };
    std::atomic<std::uint64_t> lookups{0}, blocked{0};
    const bool gouraudOnly = m_options.mode == ShadingMode::Gouraud && !m_anyTransparent;
    const auto pixels = [&](const Tile& tile) {
        if (gouraudOnly) {
            shadeGouraudTile(tile, pipeline, visible, target);
            return;
        }
        std::uint64_t tileLookups = 0, tileBlocked = 0;
        for (int y = tile.y0; y < tile.y1; ++y) {
            for (int x = tile.x0; x < tile.x1; ++x) {
                const std::uint32_t t = visible.triangle(x, y);
                Vec3f rgb = m_shading.background();
                Vec3f normal(0);
                float z = visible.depth(x, y);
                std::uint32_t id = 0;
                if (t != VisibilityBuffer::kNone) {
                    const std::uint32_t s = sources[t];
                    rgb = surface(x, y, s, z, normal, tileLookups, tileBlocked);
                    id = triangles[s].objectId;
                }
                if (m_anyTransparent) {
                    // #42: the transparent pieces in front, farthest first, each over what
                    // lies behind it: I = I_surface + t·I_behind.
                    const std::span<const TransparentFragment> pieces = m_transparency.at(x, y);
                    for (std::size_t k = pieces.size(); k-- > 0;) {
                        const std::uint32_t s = projected[pieces[k].triangle].source;
                        z = pieces[k].depth;
                        const Vec3f c = surface(x, y, s, z, normal, tileLookups, tileBlocked);
                        const ShadingMaterial& m =
                            m_shading.materials()[std::size_t(triangles[s].material)];
                        rgb = c + transmission(m, normal, forward) * rgb;
                        id = triangles[s].objectId;
                    }
                }
                if (id == 0) {
                    target.setMiss(x, y, m_shading.background());
                } else {
                    target.setHit(x, y, rgb, z, normal, id);
                }
            }
        }
        lookups += tileLookups;
        blocked += tileBlocked;
    };
    m_tiles->run(visible.width(), visible.height(), std::cref(pixels));
    if (m_options.shadows) {
        stats.addCount("shadow lookups", lookups);
        stats.addCount("shadow lookups blocked", blocked);
    }
}

} // namespace sightline

// The shading pass tile by tile, for the fast Z-buffer's fused path (hsr/ZBufferFast.h): #38
// with shade()'s very operations, in another order. shade() (Gouraud, no transparency, no
// shadows) marks the shown triangles over the whole visibility buffer, lights the vertices of
// all of them, writes one record per shown scene triangle into a per-scene array and then
// shades the pixels from it; here, after beginTiles has lit every shared vertex for the frame
// (SharedVertexColors::light, in parallel, before the tiles), a tile right after its
// visibility step, while its buffer is in cache:
//  1. its shown bin entries: the run starts of its ids flag their bin positions (as markRow);
//  2. those entries numbered in increasing bin position: a record slot each, its scene
//     triangle then replaced by that triangle's slot in the spatial storage (m_spatial);
//  3. their vertex colours and records into the tile's own record array, kRecordChunk at a
//     time through chunkRecords (the code shadeVertices runs);
//  4. the tile's pixels through shadeGouraudRow with the tile's buffers and the bin position →
//     slot map, and the general per-pixel path for kExact records, with the colours of the
//     tile's slot.
// A triangle shown in two tiles gets its record twice, the same bits. The counters are
// shade()'s: "shared vertices lit" counts every shared vertex (both paths light them all),
// "corners lit in lanes" is summed per scene triangle (m_laneCorners), so a triangle in two
// tiles or clipped into two projected triangles counts once.
#include "hsr/ShadingPass.h"

#include "hsr/RunStarts.h"

#include <algorithm>
#include <atomic>

namespace sightline {

namespace {

// Flags (≠ 0) in `slot` the bin position of the first pixel of each run of pixels in
// ids[0, count) that shows one; the rest of a run flags the same.
void flagShown(const std::uint32_t* ids, std::size_t count, std::uint32_t* slot) {
    forEachRunStart(ids, 0, count, [&](std::uint32_t k) { slot[k] = 1; });
}

} // namespace

void ShadingPass::prepareTiles(const PolygonPipeline& pipeline) {
    if (m_frames.size() != pipeline.sceneTriangles().size()) {
        prepareScene(pipeline);
    }
}

void ShadingPass::beginTiles(const PolygonPipeline& pipeline, int width, int height,
                             Framebuffer& target) {
    target.resize(width, height);
    m_sharedLit = 0;
    if (m_sharedColors.active()) {
        m_sharedLit = lightSharedVertices(pipeline.film().eye);
    }
    if (cornerLanes()) {
        m_laneCorners.assign(pipeline.sceneTriangles().size(), 0);
    }
}

void ShadingPass::shadeTile(const GouraudTile& tile, const PolygonPipeline& pipeline,
                            GouraudTileScratch& scratch, Framebuffer& target) {
    const int width = tile.x1 - tile.x0;
    const std::size_t pixels = std::size_t(width) * std::size_t(tile.y1 - tile.y0);
    const std::size_t entries = tile.list.size();
    // At most one slot per pixel and per entry.
    scratch.reserve(std::min(pixels, entries), entries);
    std::uint32_t* slot = scratch.slot.data();
    std::fill(slot, slot + entries, 0u);
    // Steps 1 and 2.
    flagShown(tile.ids, pixels, slot);
    const int count = numberShown(slot, entries, tile.list.data(), pipeline.sources().data(),
                                  scratch.scene.data());
    // Scene triangle → its slot in the spatial storage (hsr/SpatialOrder.h).
    for (int i = 0; i < count; ++i) {
        scratch.scene[std::size_t(i)] = m_slotOf[scratch.scene[std::size_t(i)]];
    }
    // Step 3, with the scene triangles of the next chunk fetched while this one is lit: in
    // screen order they are scattered cache misses, which the lighting arithmetic cannot hide
    // by itself.
    const std::vector<SceneTriangle>& triangles = m_spatial;
    const std::uint32_t* scene = scratch.scene.data();
    const bool lanes = cornerLanes();
    CornerTally tally;
    CornerBatch batch;
    // The shared vertices likewise: their corner entries two chunks ahead, then (once those
    // are in cache) their records one chunk ahead.
    const bool shared = m_sharedColors.active();
    if (shared) {
        for (int i = 0; i < std::min(count, 2 * kRecordChunk); ++i) {
            m_sharedColors.prefetchCorners(scene[i]);
        }
    }
    for (int first = 0; first < count; first += kRecordChunk) {
        const int n = std::min(kRecordChunk, count - first);
        for (int i = first + kRecordChunk; i < std::min(first + 2 * kRecordChunk, count); ++i) {
            const char* tri = reinterpret_cast<const char*>(&triangles[scene[i]]);
            // Every line of its 92 bytes (up to three: the face normal often lies in the
            // middle one).
            __builtin_prefetch(tri);
            __builtin_prefetch(tri + sizeof(SceneTriangle) / 2);
            __builtin_prefetch(tri + sizeof(SceneTriangle) - 1);
            if (shared) {
                m_sharedColors.prefetchVertices(scene[i]);
            }
        }
        if (shared) {
            for (int i = first + 2 * kRecordChunk; i < std::min(first + 3 * kRecordChunk, count);
                 ++i) {
                m_sharedColors.prefetchCorners(scene[i]);
            }
        }
        std::uint8_t* laneCorners = scratch.laneCorners.data() + first;
        chunkRecords(scene + first, n, pipeline, batch, scratch.colors.get() + first,
                     scratch.records.data() + first, laneCorners, tally);
        if (lanes) {
            for (int i = 0; i < n; ++i) {
                if (laneCorners[i] != 0) {
                    // Several tiles may store the same triangle's count: the same value.
                    std::atomic_ref<std::uint8_t>(m_laneCorners[scene[first + i]])
                        .store(laneCorners[i], std::memory_order_relaxed);
                }
            }
        }
    }
    // Step 4.
    const FilmMapping& film = pipeline.film();
    const Vec3f background = m_shading.background();
    const GouraudTriangle* records = scratch.records.data();
    for (int y = tile.y0; y < tile.y1; ++y) {
        const std::size_t row = std::size_t(y - tile.y0) * std::size_t(width);
        const std::uint32_t* ids = tile.ids + row;
        const float* depths = tile.depths + row;
        int x = tile.x0;
        while (x < tile.x1) {
            x = shadeGouraudRow(y, x, tile.x1, ids, depths, slot, records, background, target,
                                tile.x0);
            if (x < tile.x1) {
                // A kExact record: the general path, with this frame's colours from the tile.
                const std::uint32_t s = slot[ids[x - tile.x0]];
                BarycentricFrame f = m_frames[m_sceneOf[scene[s]]];
                std::copy(scratch.colors[s], scratch.colors[s] + 3, f.color);
                shadeGouraudPixel(x, y, f, depths[x - tile.x0], film, target);
                ++x;
            }
        }
    }
}

void ShadingPass::endTiles(FrameStats& stats) {
    if (m_sharedColors.active()) {
        stats.addCount("shared vertices lit", m_sharedLit);
    }
    if (cornerLanes()) {
        std::uint64_t inLanes = 0;
        for (const std::uint8_t c : m_laneCorners) {
            inLanes += c;
        }
        stats.addCount("corners lit in lanes", inLanes);
    }
}

} // namespace sightline

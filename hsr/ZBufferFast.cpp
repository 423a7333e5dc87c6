// The fast path of the #32 Z-buffer: see ZBufferFast.h.
#include "hsr/ZBufferFast.h"

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#if defined(SIGHTLINE_ZFAST_STAMP)
#include <immintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <limits>

namespace sightline {

ZBufferFastRenderer::ZBufferFastRenderer(ZBufferFastOptions options) : m_options(options) {
    m_options.binTileSize = std::max(8, m_options.binTileSize);
}

void ZBufferFastRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_threads = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
    m_arena = std::make_unique<tbb::task_arena>(m_threads);
    // One arena for the frame's every parallel loop, the pipeline's and the shading pass's
    // too: a frame that moves the threads between arenas pays for each move (the bunny's
    // binning 0.36 → 0.23 ms: docs/performance.md, "#10: one task arena for the fast
    // Z-buffer"). One thread: the pipeline inline, as before. (No arena of the pipeline's own:
    // the same triangles, in the same order, for any thread count.)
    m_pipeline.setThreads(1);
    m_pipeline.runIn(m_threads > 1 ? m_arena.get() : nullptr);
    m_shading.runIn(m_arena.get());
    m_pipeline.setScene(scene, m_options.tessellation);
    m_shading.setScene(scene, settings, m_options.shading, m_options.tessellation);
    // The bins take every triangle during "project", so the projected array is needed only by
    // the shading pass's transparent pieces: without them the pipeline does not write it
    // (peak_bytes: the 1M soup's frame 211 -> 99 MB).
    m_pipeline.setStoreTriangles(m_shading.readsProjectedTriangles());
    m_scratch.resize(std::size_t(m_threads));
}

TileTarget ZBufferFastRenderer::tileTarget(int tile, int width, int height) const {
    const int size = m_bins.tileSize();
    TileTarget target{nullptr, std::size_t(width), 0, 0, 0, 0};
    target.x0 = (tile % m_bins.tilesX()) * size;
    target.y0 = (tile / m_bins.tilesX()) * size;
    target.x1 = std::min(width, target.x0 + size);
    target.y1 = std::min(height, target.y0 + size);
    return target;
}

TileTarget ZBufferFastRenderer::localTarget(int tile, int width, int height) const {
    // The tile's own buffer: pixel (x0, y0) first, rows as wide as the tile.
    TileTarget target = tileTarget(tile, width, height);
    target.stride = std::size_t(target.x1 - target.x0);
    target.originX = target.x0;
    target.originY = target.y0;
    return target;
}

void ZBufferFastRenderer::drawBin(int tile, const TileTarget& target, bool simd, bool globalIds) {
    KernelCounts counts;
    std::uint64_t inOneTile = 0;
    const std::span<const std::uint32_t> list = m_bins.list(tile);
    const BinRecord* records = m_bins.binned(tile).data();
    auto tally = [&](std::size_t k) {
        const SnappedTriangle& s = records[k].snapped;
        if (s.x0 >= target.x0 && s.x1 <= target.x1 && s.y0 >= target.y0 && s.y1 <= target.y1) {
            ++inOneTile; // counted here only: no shared write per small triangle
        } else {
            // Several tiles may mark the same triangle: the same value, atomically.
            std::atomic_ref<std::uint8_t>(m_drawn[list[k]]).store(1, std::memory_order_relaxed);
        }
    };
#if defined(SIGHTLINE_ZFAST_STAMP)
    if (simd) {
        // Chunks of the bin grouped by stamp class (the order-free depth test makes the keys
        // those of bin order: hsr/ZBufferFastKernel.h); the tallies after each chunk from its
        // answers, 16 at a time: those inside the tile counted, the others marked.
        std::uint8_t covered[kStampChunk];
        for (std::size_t base = 0; base < list.size(); base += kStampChunk) {
            const int n = int(std::min<std::size_t>(kStampChunk, list.size() - base));
            drawStampChunk(records + base, n, int(list.size() - base) - n, std::uint32_t(base),
                           globalIds ? list.data() + base : nullptr, target, counts, covered);
            for (int k = 0; k < n; k += 16) {
                const __mmask16 live =
                    n - k >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (n - k)) - 1u);
                const __m128i answers = _mm_maskz_loadu_epi8(live, covered + k);
                inOneTile += unsigned(
                    std::popcount(unsigned(_mm_cmpeq_epi8_mask(answers, _mm_set1_epi8(1)))));
                for (unsigned leaves = _mm_cmpeq_epi8_mask(answers, _mm_set1_epi8(2)); leaves != 0;
                     leaves &= leaves - 1) {
                    // Several tiles may mark the same triangle: the same value, atomically.
                    const std::size_t at = base + std::size_t(k + std::countr_zero(leaves));
                    std::atomic_ref<std::uint8_t>(m_drawn[list[at]])
                        .store(1, std::memory_order_relaxed);
                }
            }
        }
    } else
#endif
    {
        for (std::size_t k = 0; k < list.size(); ++k) {
            // Small boxes pixel by pixel, larger ones row by row with SIMD: the same result
            // (hsr/ZBufferFastKernel.h).
            const std::uint32_t id = globalIds ? list[k] : std::uint32_t(k);
            if (drawTriangleFast(records[k].snapped, records[k].invZ, id, target, counts, simd)) {
                tally(k);
            }
        }
    }
    m_tileCounts[3 * std::size_t(tile)] = counts.tested;
    m_tileCounts[3 * std::size_t(tile) + 1] = counts.written;
    m_tileCounts[3 * std::size_t(tile) + 2] = inOneTile;
}

namespace {

// The frame's counters from the per-triangle and per-tile tallies.
void addDrawCounts(const std::vector<std::uint8_t>& drawnFlags,
                   const std::vector<std::uint64_t>& tileCounts, std::uint64_t entries,
                   FrameStats& stats) {
    std::uint64_t drawn = 0, tested = 0, written = 0;
    for (std::uint8_t d : drawnFlags) {
        drawn += d;
    }
    for (std::size_t tile = 0; 3 * tile < tileCounts.size(); ++tile) {
        tested += tileCounts[3 * tile];
        written += tileCounts[3 * tile + 1];
        drawn += tileCounts[3 * tile + 2];
    }
    stats.addCount("polygons drawn", drawn);
    stats.addCount("pixels tested", tested);
    stats.addCount("pixels written", written);
    stats.addCount("bin entries", entries);
}

double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

} // namespace

void ZBufferFastRenderer::rasterise(int width, int height, FrameStats& stats) {
    const std::size_t triangles = m_pipeline.triangleCount();
    m_visible.resize(width, height);
    StageTimer timer(stats, "visibility");
    m_drawn.assign(triangles, 0);
    const int tiles = m_bins.tileCount();
    m_tileCounts.assign(3 * std::size_t(tiles), 0);
    // The SIMD kernels are exact for images up to 2^16 pixels a side (ZBufferFastKernel.h).
    const bool simd = m_options.simd && zfastSimdAvailable() && width <= 65536 && height <= 65536;
    std::uint32_t* ids = m_visible.trianglePlane().data();
    float* depths = m_visible.depthPlane().data();
    const std::size_t tilePixels = std::size_t(m_bins.tileSize()) * std::size_t(m_bins.tileSize());
    for (TileScratch& scratch : m_scratch) {
        // Empty between tiles: each tile's split clears what it drew into.
        if (scratch.keys.size() < tilePixels) {
            scratch.keys.resize(tilePixels, kEmptyKey);
        }
    }
    m_arena->execute([&] {
        tbb::parallel_for(0, tiles, [&](int tile) {
            // The tile draws into a key buffer of its own (the thread's; #32 steps 1–2, nothing
            // visible and every depth the farthest, left there by the last tile's split), then
            // its rows are split into the frame's ids (the triangles) and depths.
            TileTarget target = localTarget(tile, width, height);
            target.key =
                m_scratch[std::size_t(tbb::this_task_arena::current_thread_index())].keys.data();
            drawBin(tile, target, simd, true);
            for (int j = target.y0; j < target.y1; ++j) {
                const std::size_t row =
                    std::size_t(j) * std::size_t(width) + std::size_t(target.x0);
                splitAndClearKeys(target.key + target.rowStart(j), target.stride, ids + row,
                                  depths + row);
            }
        });
    });
    addDrawCounts(m_drawn, m_tileCounts, m_bins.entries(), stats);
}

void ZBufferFastRenderer::rasteriseAndShade(int width, int height, Framebuffer& target,
                                            FrameStats& stats) {
    using Clock = std::chrono::steady_clock;
    m_shading.prepareTiles(m_pipeline); // per scene, untimed as in shade()
    const Clock::time_point begin = Clock::now();
    m_shading.beginTiles(m_pipeline, width, height, target);
    const double beginMs = msSince(begin);
    const Clock::time_point start = Clock::now();
    // The full-frame buffer is not written: empty, so visibility() cannot show a stale frame.
    if (m_visible.width() != 0) {
        m_visible = VisibilityBuffer();
    }
    m_drawn.assign(m_pipeline.triangleCount(), 0);
    const int tiles = m_bins.tileCount();
    m_tileCounts.assign(3 * std::size_t(tiles), 0);
    const bool simd = m_options.simd && zfastSimdAvailable() && width <= 65536 && height <= 65536;
    const std::size_t tilePixels = std::size_t(m_bins.tileSize()) * std::size_t(m_bins.tileSize());
    for (TileScratch& scratch : m_scratch) {
        if (scratch.ids.size() < tilePixels) {
            scratch.keys.resize(tilePixels, kEmptyKey); // empty between tiles, as above
            scratch.ids.resize(tilePixels);
            scratch.depths.resize(tilePixels);
        }
        scratch.visibilityMs = scratch.shadingMs = 0;
    }
    const double setUpMs = msSince(start);
    const Clock::time_point loop = Clock::now();
    m_arena->execute([&] {
        tbb::parallel_for(0, tiles, [&](int tile) {
            const Clock::time_point tileStart = Clock::now();
            TileScratch& scratch =
                m_scratch[std::size_t(tbb::this_task_arena::current_thread_index())];
            TileTarget local = localTarget(tile, width, height);
            local.key = scratch.keys.data();
            const std::size_t pixels = local.stride * std::size_t(local.y1 - local.y0);
            // #32 steps 1–2 for this tile (the keys left empty by the last tile's split), then
            // step 3 with the bin positions as ids; the keys split into the ids and depths the
            // shading reads, and cleared.
            drawBin(tile, local, simd, false);
            splitAndClearKeys(local.key, pixels, scratch.ids.data(), scratch.depths.data());
            const Clock::time_point drawn = Clock::now();
            const GouraudTile shaded{local.x0,         local.y0,           local.x1,
                                     local.y1,         scratch.ids.data(), scratch.depths.data(),
                                     m_bins.list(tile)};
            m_shading.shadeTile(shaded, m_pipeline, scratch.shading, target);
            const Clock::time_point done = Clock::now();
            scratch.visibilityMs +=
                std::chrono::duration<double, std::milli>(drawn - tileStart).count();
            scratch.shadingMs += std::chrono::duration<double, std::milli>(done - drawn).count();
        });
    });
    const double loopMs = msSince(loop);
    const Clock::time_point end = Clock::now();
    double visibilityCpu = 0, shadingCpu = 0;
    for (TileScratch& scratch : m_scratch) {
        visibilityCpu += scratch.visibilityMs;
        shadingCpu += scratch.shadingMs;
    }
    const double share =
        visibilityCpu + shadingCpu > 0 ? visibilityCpu / (visibilityCpu + shadingCpu) : 0.5;
    addDrawCounts(m_drawn, m_tileCounts, m_bins.entries(), stats);
    stats.addStageMs("visibility", setUpMs + loopMs * share + msSince(end));
    const Clock::time_point counters = Clock::now();
    m_shading.endTiles(stats);
    stats.addStageMs("shading", beginMs + loopMs * (1.0 - share) + msSince(counters));
}

void ZBufferFastRenderer::renderFrame(const Camera& camera, Framebuffer& target,
                                      FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    // The bins take the projected triangles inside "project" (hsr/TileBins.h, step 1).
    m_bins.configure(camera.width(), camera.height(), m_options.binTileSize, 2 * m_threads,
                     &m_shading);
    m_pipeline.run(camera, stats, &m_bins);
    {
        // The records were made in "project"; here the lists.
        StageTimer timer(stats, "binning");
        m_bins.bin(*m_arena);
    }
    if (m_options.fuse && m_shading.shadesTiles()) {
        rasteriseAndShade(camera.width(), camera.height(), target, stats);
    } else {
        rasterise(camera.width(), camera.height(), stats);
        m_shading.shade(camera, m_pipeline, m_visible, target, stats);
    }
    std::uint64_t scratchBytes = 0;
    for (const TileScratch& scratch : m_scratch) {
        scratchBytes += scratch.keys.capacity() * sizeof(std::uint64_t) +
                        scratch.ids.capacity() * sizeof(std::uint32_t) +
                        scratch.depths.capacity() * sizeof(float) + scratch.shading.bytes();
    }
    stats.peakBytes = std::max<std::uint64_t>(
        stats.peakBytes, m_pipeline.frameBytes() + m_visible.bytes() + m_bins.bytes() +
                             m_drawn.capacity() + m_tileCounts.capacity() * sizeof(std::uint64_t) +
                             scratchBytes);
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline

// The fast path of the #32 Z-buffer: see ZBufferFast.h.
#include "hsr/ZBufferFast.h"

#include "hsr/ZBufferFastKernel.h"

#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>

namespace sightline {

ZBufferFastRenderer::ZBufferFastRenderer(ZBufferFastOptions options) : m_options(options) {
    m_options.binTileSize = std::max(8, m_options.binTileSize);
}

void ZBufferFastRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_pipeline.setScene(scene, m_options.tessellation);
    m_pipeline.setThreads(settings.threads); // the same triangles, in the same order, for any
    m_shading.setScene(scene, settings, m_options.shading, m_options.tessellation);
    // The bins take every triangle during "project", so the projected array is needed only by
    // the shading pass's transparent pieces: without them the pipeline does not write it
    // (peak_bytes: the 1M soup's frame 211 -> 99 MB).
    m_pipeline.setStoreTriangles(m_shading.readsProjectedTriangles());
    m_threads = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
    m_arena = std::make_unique<tbb::task_arena>(m_threads);
}

void ZBufferFastRenderer::rasterise(int width, int height, FrameStats& stats) {
    const std::size_t triangles = m_pipeline.triangleCount();
    m_visible.resize(width, height);
    {
        // The records were made in "project" (renderFrame); here the lists.
        StageTimer timer(stats, "binning");
        m_bins.bin(*m_arena);
    }
    StageTimer timer(stats, "visibility");
    m_drawn.assign(triangles, 0);
    const int tiles = m_bins.tileCount();
    m_tileCounts.assign(3 * std::size_t(tiles), 0);
    // The SIMD kernels are exact for images up to 2^16 pixels a side (ZBufferFastKernel.h).
    const bool simd = m_options.simd && zfastSimdAvailable() && width <= 65536 && height <= 65536;
    std::uint32_t* ids = m_visible.trianglePlane().data();
    float* depths = m_visible.depthPlane().data();
    const int size = m_bins.tileSize();
    m_arena->execute([&] {
        tbb::parallel_for(0, tiles, [&](int tile) {
            TileTarget target{ids, depths, std::size_t(width), 0, 0, 0, 0};
            target.x0 = (tile % m_bins.tilesX()) * size;
            target.y0 = (tile / m_bins.tilesX()) * size;
            target.x1 = std::min(width, target.x0 + size);
            target.y1 = std::min(height, target.y0 + size);
            // #32 steps 1–2 for this tile: nothing visible, every depth the farthest.
            for (int j = target.y0; j < target.y1; ++j) {
                const std::size_t row = std::size_t(j) * std::size_t(width);
                std::fill(ids + row + target.x0, ids + row + target.x1, VisibilityBuffer::kNone);
                std::fill(depths + row + target.x0, depths + row + target.x1,
                          std::numeric_limits<float>::infinity());
            }
            KernelCounts counts;
            std::uint64_t inOneTile = 0;
            const std::span<const std::uint32_t> list = m_bins.list(tile);
            const BinRecord* records = m_bins.binned(tile).data();
            for (std::size_t k = 0; k < list.size(); ++k) {
                const std::uint32_t t = list[k];
                const BinRecord& b = records[k];
                const SnappedTriangle& s = b.snapped;
                // Small boxes pixel by pixel, larger ones row by row with SIMD: the same result
                // (hsr/ZBufferFastKernel.h).
                const bool covered = drawTriangleFast(s, b.invZ, t, target, counts, simd);
                if (!covered) {
                    continue;
                }
                if (s.x0 >= target.x0 && s.x1 <= target.x1 && s.y0 >= target.y0 &&
                    s.y1 <= target.y1) {
                    ++inOneTile; // counted here only: no shared write per small triangle
                } else {
                    // Several tiles may mark the same triangle: the same value, atomically.
                    std::atomic_ref<std::uint8_t>(m_drawn[t]).store(1, std::memory_order_relaxed);
                }
            }
            m_tileCounts[3 * std::size_t(tile)] = counts.tested;
            m_tileCounts[3 * std::size_t(tile) + 1] = counts.written;
            m_tileCounts[3 * std::size_t(tile) + 2] = inOneTile;
        });
    });
    std::uint64_t drawn = 0, tested = 0, written = 0;
    for (std::uint8_t d : m_drawn) {
        drawn += d;
    }
    for (int tile = 0; tile < tiles; ++tile) {
        tested += m_tileCounts[3 * std::size_t(tile)];
        written += m_tileCounts[3 * std::size_t(tile) + 1];
        drawn += m_tileCounts[3 * std::size_t(tile) + 2];
    }
    stats.addCount("polygons drawn", drawn);
    stats.addCount("pixels tested", tested);
    stats.addCount("pixels written", written);
    stats.addCount("bin entries", m_bins.entries());
}

void ZBufferFastRenderer::renderFrame(const Camera& camera, Framebuffer& target,
                                      FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    // The bins take the projected triangles inside "project" (hsr/TileBins.h, step 1).
    m_bins.configure(camera.width(), camera.height(), m_options.binTileSize, 2 * m_threads,
                     &m_shading);
    m_pipeline.run(camera, stats, &m_bins);
    rasterise(camera.width(), camera.height(), stats);
    m_shading.shade(camera, m_pipeline, m_visible, target, stats);
    stats.peakBytes = std::max<std::uint64_t>(
        stats.peakBytes, m_pipeline.frameBytes() + m_visible.bytes() + m_bins.bytes() +
                             m_drawn.capacity() + m_tileCounts.capacity() * sizeof(std::uint64_t));
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline

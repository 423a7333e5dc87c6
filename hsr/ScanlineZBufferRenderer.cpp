// The scanline Z-buffer of #34: see ScanlineZBufferRenderer.h.
#include "hsr/ScanlineZBufferRenderer.h"

#include "hsr/ScanlineSection.h"

#include <algorithm>
#include <chrono>
#include <limits>

namespace sightline {

ScanlineZBufferRenderer::ScanlineZBufferRenderer(ZBufferOptions options) : m_options(options) {
    m_options.section = ScanlineSection::normalised(m_options.section);
}

void ScanlineZBufferRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_pipeline.setScene(scene, m_options.tessellation);
    m_pipeline.setThreads(settings.threads); // the same triangles, in order, for any count
    m_shading.setScene(scene, settings, m_options.shading, m_options.tessellation);
    m_shading.setSection(m_options.section);
}

void ScanlineZBufferRenderer::scan(const Camera& camera, FrameStats& stats) {
    const int width = camera.width(), height = camera.height();
    const std::vector<ProjectedTriangle>& triangles = m_pipeline.triangles();
    {
        StageTimer timer(stats, "y-groups");
        m_tables.build(triangles, width, height, &m_shading); // step 1
    }
    StageTimer timer(stats, "visibility");
    m_visible.resize(width, height);
    m_visible.clear(); // the display's frame buffer: background everywhere
    m_lineDepth.resize(std::size_t(width));
    m_lineTriangle.resize(std::size_t(width));
    const ScanlineSection section = ScanlineSection::along(m_options.section, m_pipeline.film());
    std::vector<std::uint32_t>& frameTriangle = m_visible.trianglePlane();
    std::vector<float>& frameDepth = m_visible.depthPlane();

    m_active.begin(m_tables, width);
    std::uint64_t tested = 0, written = 0;
    for (int row = 0; row < height; ++row) {
        m_active.activate(row); // 2.2 (1–2)
        if (m_active.empty()) {
            continue; // the row keeps the background
        }
        // 2.2: the scanline's frame buffer and Z-buffer.
        std::fill(m_lineDepth.begin(), m_lineDepth.end(), std::numeric_limits<float>::infinity());
        std::fill(m_lineTriangle.begin(), m_lineTriangle.end(), VisibilityBuffer::kNone);
        const double y = row + 0.5;
        // 2.4: every pair's span, z stepped along it.
        for (const ActiveEdgePair& pair : m_active.pairs()) {
            double w = pair.w;
            for (int i = pair.xStart; i < pair.xEnd; ++i, w += pair.dwdx) {
                ++tested;
                if (!(w > 0)) {
                    continue; // a centre inside only through the vertex snapping, at the eye
                }
                const double z = 1.0 / w;
                const float zf = float(z);
                // Nearer than the buffer's (our z grows away); at equal depth the lower index.
                const float held = m_lineDepth[std::size_t(i)];
                if (!(zf < held ||
                      (zf == held && pair.triangle < m_lineTriangle[std::size_t(i)]))) {
                    continue;
                }
                if (section.cuts(i + 0.5, y, z)) {
                    continue;
                }
                m_lineDepth[std::size_t(i)] = zf;
                m_lineTriangle[std::size_t(i)] = pair.triangle;
                ++written;
            }
        }
        // 2.5: the scanline into the frame.
        const std::size_t base = m_visible.index(0, row);
        std::copy(m_lineTriangle.begin(), m_lineTriangle.end(), frameTriangle.begin() + base);
        std::copy(m_lineDepth.begin(), m_lineDepth.end(), frameDepth.begin() + base);
        m_active.advance(row); // 2.6–2.7
    }
    stats.addCount("polygons drawn", m_tables.polygons().size());
    stats.addCount("active polygons max", m_active.maxActive());
    stats.addCount("active edges max", 2 * m_active.maxActive());
    stats.addCount("pixels tested", tested);
    stats.addCount("pixels written", written);
}

void ScanlineZBufferRenderer::renderFrame(const Camera& camera, Framebuffer& target,
                                          FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    m_pipeline.run(camera, stats);
    scan(camera, stats);
    m_shading.shade(camera, m_pipeline, m_visible, target, stats);
    const std::uint64_t lines =
        m_lineDepth.capacity() * sizeof(float) + m_lineTriangle.capacity() * sizeof(std::uint32_t);
    stats.peakBytes =
        std::max<std::uint64_t>(stats.peakBytes, m_pipeline.frameBytes() + m_tables.bytes() +
                                                     m_active.bytes() + lines + m_visible.bytes());
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline

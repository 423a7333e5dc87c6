// The BSP painter: see BspRenderer.h.
#include "hsr/BspRenderer.h"

#include "hsr/Coverage.h"

#include <chrono>

namespace sightline {

void BspRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    // The scene's own triangles, exactly as every polygon method gets them.
    PolygonPipeline source;
    source.setScene(scene, m_options.tessellation);
    m_tree.build(source.sceneTriangles());
    m_pipeline.setTriangles(scene, m_tree.fragments());
    m_pipeline.setThreads(settings.threads); // the same triangles, in order, for any count
    m_shading.setScene(scene, settings, m_options.shading, m_options.tessellation);
    m_order.reserve(m_tree.nodes().size());
    m_stack.reserve(2 * std::size_t(m_tree.depth()) + 2);
    m_firstProjected.reserve(m_tree.fragments().size() + 1);
}

void BspRenderer::paint(const Camera& camera, FrameStats& stats) {
    StageTimer timer(stats, "visibility");
    const int width = camera.width(), height = camera.height();
    m_visible.resize(width, height);
    m_visible.clear();

    // Projected triangles come out in fragment order: fragment f owns
    // triangles()[m_firstProjected[f], m_firstProjected[f + 1]).
    const std::vector<ProjectedTriangle>& triangles = m_pipeline.triangles();
    const std::size_t fragmentCount = m_tree.fragments().size();
    m_firstProjected.resize(fragmentCount + 1);
    std::size_t t = 0;
    for (std::size_t f = 0; f <= fragmentCount; ++f) {
        while (t < triangles.size() && triangles[t].source < f) {
            ++t;
        }
        m_firstProjected[f] = std::uint32_t(t);
    }

    m_tree.backToFront(camera.eye(), m_order, m_stack);
    const std::vector<BspNode>& nodes = m_tree.nodes();
    std::uint64_t drawn = 0, written = 0;
    TriangleCoverage cover;
    for (const std::uint32_t n : m_order) {
        const BspNode& node = nodes[n];
        const std::uint32_t begin = m_firstProjected[node.first];
        const std::uint32_t end = m_firstProjected[node.first + node.count];
        for (std::uint32_t p = begin; p < end; ++p) {
            const ProjectedTriangle& tri = triangles[p];
            // Transparent polygons are the ShadingPass's (#42: the opaque ones first).
            if (m_shading.transparent(tri.material) || !setupCoverage(tri, width, height, cover)) {
                continue;
            }
            bool any = false;
            for (int j = cover.y0; j < cover.y1; ++j) {
                const double y = j + 0.5;
                for (int i = cover.x0; i < cover.x1; ++i) {
                    if (!cover.covers(i, j)) {
                        continue;
                    }
                    any = true;
                    const double invZ = tri.invZ.at(i + 0.5, y);
                    if (!(invZ > 0)) {
                        continue; // a centre only inside through the vertex snapping, at the eye
                    }
                    // No depth test: whatever is painted later lies nearer.
                    m_visible.set(m_visible.index(i, j), p, float(1.0 / invZ));
                    ++written;
                }
            }
            drawn += any ? 1 : 0;
        }
    }
    stats.addCount("polygons drawn", drawn);
    stats.addCount("pixels written", written);
}

void BspRenderer::renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    m_pipeline.run(camera, stats);
    stats.addCount("bsp nodes", m_tree.nodes().size());
    stats.addCount("bsp splits", m_tree.splits());
    stats.addCount("bsp depth", std::uint64_t(m_tree.depth()));
    paint(camera, stats);
    m_shading.shade(camera, m_pipeline, m_visible, target, stats);
    const std::uint64_t own =
        (m_order.capacity() + m_stack.capacity() + m_firstProjected.capacity()) *
        sizeof(std::uint32_t);
    stats.peakBytes =
        std::max<std::uint64_t>(stats.peakBytes, m_pipeline.frameBytes() + m_visible.bytes() + own);
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline

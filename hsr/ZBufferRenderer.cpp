// The Z-buffer of #32: see ZBufferRenderer.h.
#include "hsr/ZBufferRenderer.h"

#include "hsr/Coverage.h"
#include "hsr/ScanlineSection.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace sightline {

ZBufferRenderer::ZBufferRenderer(ZBufferOptions options) : m_options(options) {
    // Unit normal, so the plane test below is a distance.
    m_options.section = ScanlineSection::normalised(m_options.section);
}

void ZBufferRenderer::setScene(const Scene& scene, const RenderSettings& settings) {
    m_pipeline.setScene(scene, m_options.tessellation);
    m_pipeline.setThreads(settings.threads); // the same triangles, in order, for any count
    m_shading.setScene(scene, settings, m_options.shading, m_options.tessellation);
    m_shading.setSection(m_options.section);
}

void ZBufferRenderer::scanConvert(const Camera& camera, FrameStats& stats) {
    StageTimer timer(stats, "visibility");
    const int width = camera.width(), height = camera.height();
    m_visible.resize(width, height);
    m_visible.clear(); // #32 steps 1–2: nothing visible, every depth the farthest
    std::vector<float>& depth = m_visible.depthPlane();

    // The section plane along the pixel rays, per frame: at the point z·direction(x, y) from
    // the eye its value is s0 + z·(gx·x + gy·y + g0).
    const bool section = m_options.section.has_value();
    double s0 = 0, gx = 0, gy = 0, g0 = 0;
    if (section) {
        const auto& s = *m_options.section;
        const Vec3d n(s[0], s[1], s[2]);
        const FilmMapping& film = m_pipeline.film();
        s0 = glm::dot(n, film.eye) + s[3];
        const double nr = glm::dot(n, film.right), nu = glm::dot(n, film.up);
        gx = nr * film.kx;
        gy = nu * film.ky;
        g0 = glm::dot(n, film.forward) + nr * film.ox + nu * film.oy;
    }

    std::uint64_t drawn = 0, tested = 0, written = 0;
    const std::vector<ProjectedTriangle>& triangles = m_pipeline.triangles();
    TriangleCoverage cover;
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        const ProjectedTriangle& tri = triangles[t];
        // Transparent polygons are the ShadingPass's (#42: the opaque ones first).
        if (m_shading.transparent(tri.material) || !setupCoverage(tri, width, height, cover)) {
            continue;
        }
        // #32 step 3: every covered pixel centre of the polygon, in any order.
        bool any = false;
        for (int j = cover.y0; j < cover.y1; ++j) {
            const double y = j + 0.5;
            for (int i = cover.x0; i < cover.x1; ++i) {
                if (!cover.covers(i, j)) {
                    continue;
                }
                any = true;
                ++tested;
                const double x = i + 0.5;
                const double invZ = tri.invZ.at(x, y);
                if (!(invZ > 0)) {
                    continue; // a centre only inside through the vertex snapping, at the eye
                }
                const double z = 1.0 / invZ;
                const std::size_t p = m_visible.index(i, j);
                // 3a–3b: nearer than what the buffer holds (our z grows away from the eye).
                if (!(float(z) < depth[p])) {
                    continue;
                }
                // The cut-away: only what lies on or behind the section plane.
                if (section && s0 + z * (gx * x + gy * y + g0) > 0) {
                    continue;
                }
                m_visible.set(p, t, float(z));
                ++written;
            }
        }
        drawn += any ? 1 : 0;
    }
    stats.addCount("polygons drawn", drawn);
    stats.addCount("pixels tested", tested);
    stats.addCount("pixels written", written);
}

void ZBufferRenderer::renderFrame(const Camera& camera, Framebuffer& target, FrameStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    m_pipeline.run(camera, stats);
    scanConvert(camera, stats);
    m_shading.shade(camera, m_pipeline, m_visible, target, stats);
    stats.peakBytes = std::max<std::uint64_t>(
        stats.peakBytes, m_pipeline.frameBytes() + m_visible.bytes() + m_shading.bytes());
    stats.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace sightline

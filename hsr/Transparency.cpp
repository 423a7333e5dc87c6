// The transparency buffers of #42: see Transparency.h.
#include "hsr/Transparency.h"

#include "hsr/Coverage.h"

#include <algorithm>

namespace sightline {

template <typename Visit>
void TransparencyBuffer::scan(const PolygonPipeline& pipeline,
                              const std::vector<std::uint8_t>& transparent,
                              const VisibilityBuffer& opaque,
                              const std::optional<std::array<double, 4>>& section,
                              Visit&& visit) const {
    const std::vector<ProjectedTriangle>& triangles = pipeline.triangles();
    const FilmMapping& film = pipeline.film();
    TriangleCoverage cover;
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        const ProjectedTriangle& tri = triangles[t];
        if (!transparent[tri.source] ||
            !setupCoverage(tri, opaque.width(), opaque.height(), cover)) {
            continue;
        }
        for (int j = cover.y0; j < cover.y1; ++j) {
            for (int i = cover.x0; i < cover.x1; ++i) {
                if (!cover.covers(i, j)) {
                    continue;
                }
                const double invZ = tri.invZ.at(i + 0.5, j + 0.5);
                if (!(invZ > 0)) {
                    continue;
                }
                const float z = float(1.0 / invZ);
                // #42 step 2.1: only what lies in front of the opaque surface.
                if (!(z < opaque.depth(i, j))) {
                    continue;
                }
                if (section) {
                    const auto& s = *section;
                    const Vec3d p = film.worldPoint(i + 0.5, j + 0.5, 1.0 / invZ);
                    if (s[0] * p.x + s[1] * p.y + s[2] * p.z + s[3] > 0) {
                        continue; // cut away
                    }
                }
                visit(opaque.index(i, j), TransparentFragment{z, t});
            }
        }
    }
}

void TransparencyBuffer::collect(const PolygonPipeline& pipeline,
                                 const std::vector<std::uint8_t>& transparent,
                                 const VisibilityBuffer& opaque,
                                 const std::optional<std::array<double, 4>>& section,
                                 FrameStats& stats) {
    m_width = opaque.width();
    const std::size_t pixels = std::size_t(opaque.width()) * std::size_t(opaque.height());
    m_offset.assign(pixels + 1, 0);
    scan(pipeline, transparent, opaque, section,
         [&](std::size_t p, const TransparentFragment&) { ++m_offset[p + 1]; });
    for (std::size_t p = 0; p < pixels; ++p) {
        m_offset[p + 1] += m_offset[p];
    }
    m_fragments.resize(m_offset[pixels]);
    m_fill.assign(m_offset.begin(), m_offset.end() - 1);
    scan(pipeline, transparent, opaque, section,
         [&](std::size_t p, const TransparentFragment& f) { m_fragments[m_fill[p]++] = f; });
    for (std::size_t p = 0; p < pixels; ++p) {
        std::sort(m_fragments.begin() + m_offset[p], m_fragments.begin() + m_offset[p + 1],
                  [](const TransparentFragment& a, const TransparentFragment& b) {
                      return a.depth < b.depth || (a.depth == b.depth && a.triangle < b.triangle);
                  });
    }
    stats.addCount("transparent fragments", m_fragments.size());
}

} // namespace sightline

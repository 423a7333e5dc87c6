// Binning of the fast Z-buffer: see TileBins.h.
#include "hsr/TileBins.h"

#include "hsr/Coverage.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace sightline {

// std::llround (what snapToGrid uses: nearest, halves away from zero) without the library
// call: v − trunc(v) is exact, so comparing it with ±0.5 decides the rounding exactly.
std::int64_t roundToGrid(double raster) {
    const double v = raster * double(kCoverageSubpixels);
    double r = std::trunc(v);
    const double f = v - r;
    r += f >= 0.5 ? 1.0 : (f <= -0.5 ? -1.0 : 0.0);
    return std::int64_t(r);
}

bool snapTriangle(const ProjectedTriangle& t, int width, int height, SnappedTriangle& out) {
    std::int64_t x[3], y[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = roundToGrid(t.raster[k].x);
        y[k] = roundToGrid(t.raster[k].y);
        out.x[k] = std::int32_t(x[k]);
        out.y[k] = std::int32_t(y[k]);
    }
    const std::int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    if (area == 0) {
        return false;
    }
    // The candidate box of setupCoverage: pixels whose centre can lie in the vertices' box.
    auto firstCentreAtOrAbove = [](std::int64_t v) {
        const std::int64_t q = v - kCoverageSubpixels / 2;
        return q >= 0 ? (q + kCoverageSubpixels - 1) / kCoverageSubpixels
                      : -((-q) / kCoverageSubpixels);
    };
    const std::int64_t minX = std::min({x[0], x[1], x[2]}), maxX = std::max({x[0], x[1], x[2]});
    const std::int64_t minY = std::min({y[0], y[1], y[2]}), maxY = std::max({y[0], y[1], y[2]});
    out.x0 = std::int32_t(std::max<std::int64_t>(0, firstCentreAtOrAbove(minX)));
    out.y0 = std::int32_t(std::max<std::int64_t>(0, firstCentreAtOrAbove(minY)));
    out.x1 = std::int32_t(std::min<std::int64_t>(width, firstCentreAtOrAbove(maxX + 1)));
    out.y1 = std::int32_t(std::min<std::int64_t>(height, firstCentreAtOrAbove(maxY + 1)));
    return out.x0 < out.x1 && out.y0 < out.y1;
}

void TileBins::configure(int width, int height, int tileSize, int chunks) {
    m_width = width;
    m_height = height;
    m_tileSize = std::max(8, tileSize);
    m_tilesX = (width + m_tileSize - 1) / m_tileSize;
    m_tilesY = (height + m_tileSize - 1) / m_tileSize;
    m_chunks = std::max(1, chunks);
    // Bins are kept (with their capacity) while the layout stays the same.
    m_bins.resize(std::size_t(m_chunks) * std::size_t(tileCount()));
    m_chunkTriangles.resize(std::size_t(m_chunks));
}

void TileBins::bin(const std::vector<ProjectedTriangle>& triangles, tbb::task_arena& arena,
                   const ShadingPass* shading) {
    const auto count = std::uint32_t(triangles.size());
    const int tiles = tileCount();
    arena.execute([&] {
        tbb::parallel_for(0, m_chunks, [&](int c) {
            std::vector<BinnedTriangle>* bins = &m_bins[std::size_t(c) * std::size_t(tiles)];
            for (int i = 0; i < tiles; ++i) {
                bins[i].clear();
            }
            const auto first = std::uint32_t(std::uint64_t(count) * std::uint64_t(c) / m_chunks);
            const auto last = std::uint32_t(std::uint64_t(count) * std::uint64_t(c + 1) / m_chunks);
            std::uint64_t binned = 0;
            for (std::uint32_t t = first; t < last; ++t) {
                SnappedTriangle s;
                if ((shading && shading->transparent(triangles[t].material)) ||
                    !snapTriangle(triangles[t], m_width, m_height, s)) {
                    continue;
                }
                ++binned;
                const int tx0 = s.x0 / m_tileSize, tx1 = (s.x1 - 1) / m_tileSize;
                const int ty0 = s.y0 / m_tileSize, ty1 = (s.y1 - 1) / m_tileSize;
                for (int ty = ty0; ty <= ty1; ++ty) {
                    for (int tx = tx0; tx <= tx1; ++tx) {
                        bins[ty * m_tilesX + tx].push_back({s, triangles[t].invZ, t});
                    }
                }
            }
            m_chunkTriangles[std::size_t(c)] = binned;
        });
    });
}

std::uint64_t TileBins::entries() const {
    std::uint64_t n = 0;
    for (const auto& b : m_bins) {
        n += b.size();
    }
    return n;
}

std::uint64_t TileBins::triangles() const {
    std::uint64_t n = 0;
    for (std::uint64_t c : m_chunkTriangles) {
        n += c;
    }
    return n;
}

std::uint64_t TileBins::bytes() const {
    std::uint64_t n = m_bins.capacity() * sizeof(std::vector<BinnedTriangle>);
    for (const auto& b : m_bins) {
        n += b.capacity() * sizeof(BinnedTriangle);
    }
    return n;
}

} // namespace sightline

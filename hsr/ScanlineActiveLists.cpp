// The active polygon and edge lists of #34: see ScanlineActiveLists.h.
#include "hsr/ScanlineActiveLists.h"

#include <algorithm>

namespace sightline {

void ScanlineActiveLists::begin(const ScanlineTables& tables, int width) {
    m_tables = &tables;
    m_width = width;
    m_maxActive = 0;
    m_polygons.clear();
    m_pairs.clear();
}

void ScanlineActiveLists::clampSpan(ActiveEdgePair& pair) const {
    const std::int64_t w = m_width;
    pair.xStart = int(std::clamp<std::int64_t>(pair.edge[0].pixel, 0, w));
    pair.xEnd = int(std::clamp<std::int64_t>(pair.edge[1].pixel, pair.xStart, w));
}

std::size_t ScanlineActiveLists::activate(int row) {
    const std::vector<ScanlinePolygon>& polygons = m_tables->polygons();
    const std::uint32_t first = m_tables->groupBegin(row), end = m_tables->groupBegin(row + 1);
    for (std::uint32_t index = first; index < end; ++index) {
        const ScanlinePolygon& p = polygons[index];
        ActivePolygon active{index, p.triangle, p.bottom - row, {0, 0}};
        ActiveEdgePair pair;
        // The first edge of each chain still crossed at `row` (a polygon reaching above the
        // image starts part-way down its chains).
        for (int side = 0; side < 2; ++side) {
            std::uint8_t k = 0;
            while (p.chainEdge(side, k, pair.edge[side]) && pair.edge[side].endRow <= row) {
                ++k;
            }
            active.chain[side] = k;
            pair.edge[side].start(row);
        }
        clampSpan(pair);
        const InverseDepthPlane& plane = p.invZ;
        pair.dwdx = plane.a;
        pair.dwdy = plane.b;
        pair.w = plane.at(pair.xStart + 0.5, row + 0.5);
        pair.triangle = p.triangle;
        m_polygons.push_back(active);
        m_pairs.push_back(pair);
    }
    m_maxActive = std::max(m_maxActive, m_pairs.size());
    return end - first;
}

void ScanlineActiveLists::advance(int row, std::vector<std::uint32_t>* remap) {
    const std::vector<ScanlinePolygon>& polygons = m_tables->polygons();
    const int next = row + 1;
    if (remap) {
        remap->resize(m_pairs.size());
    }
    std::size_t kept = 0;
    for (std::size_t k = 0; k < m_pairs.size(); ++k) {
        ActivePolygon& active = m_polygons[k];
        ActiveEdgePair& pair = m_pairs[k];
        // 2.7: ΔY = ΔY − 1; at zero the polygon leaves САМ, its pair САР.
        if (--active.rowsLeft <= 0) {
            if (remap) {
                (*remap)[k] = kGone;
            }
            continue;
        }
        // 2.6: each edge steps to the next row, or is done and replaced by the next edge of its
        // chain (2.2 (3)); the polygon goes on, so its chain has one.
        for (int side = 0; side < 2; ++side) {
            ScanlineEdge& e = pair.edge[side];
            if (e.endRow > next) {
                e.advance();
            } else {
                const ScanlinePolygon& p = polygons[active.polygon];
                while (p.chainEdge(side, ++active.chain[side], e) && e.endRow <= next) {
                }
                e.start(next);
            }
        }
        // z_л = z_л + Δz_x·Δx + Δz_y, in w = 1/z.
        const int oldStart = pair.xStart;
        clampSpan(pair);
        pair.w += pair.dwdx * double(pair.xStart - oldStart) + pair.dwdy;
        if (remap) {
            (*remap)[k] = std::uint32_t(kept);
        }
        if (kept != k) {
            m_polygons[kept] = active;
            m_pairs[kept] = pair;
        }
        ++kept;
    }
    m_polygons.resize(kept);
    m_pairs.resize(kept);
}

} // namespace sightline

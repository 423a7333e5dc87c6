// Step 1 of #34: see ScanlineTables.h.
#include "hsr/ScanlineTables.h"

#include "hsr/Coverage.h"

#include <algorithm>
#include <utility>

namespace sightline {

bool ScanlinePolygon::chainEdge(int side, int k, ScanlineEdge& out) const {
    const bool longSide = (side == 0) == longEdgeLeft;
    int a = 0, b = 0;
    if (longSide) {
        if (k > 0) {
            return false;
        }
        a = 0;
        b = 2;
    } else {
        if (k > 1) {
            return false;
        }
        a = k;
        b = k + 1;
    }
    out.x0 = x[a];
    out.y0 = y[a];
    out.dx = std::int64_t(x[b]) - x[a];
    out.dy = std::int64_t(y[b]) - y[a];
    out.firstRow = int(firstCentreAtOrAfter(y[a]));
    out.endRow = int(firstCentreAtOrAfter(y[b]));
    return true;
}

void ScanlineTables::build(const std::vector<ProjectedTriangle>& triangles, int width, int height,
                           const ShadingPass* shading) {
    m_unsorted.clear();
    for (std::uint32_t t = 0; t < triangles.size(); ++t) {
        // Transparent polygons are the ShadingPass's (#42: the opaque ones first).
        if (shading && shading->transparent(triangles[t].material)) {
            continue;
        }
        ScanlinePolygon p{};
        p.triangle = t;
        p.invZ = triangles[t].invZ;
        std::int64_t gx[3], gy[3];
        for (int k = 0; k < 3; ++k) {
            gx[k] = snapToGrid(triangles[t].raster[k].x);
            gy[k] = snapToGrid(triangles[t].raster[k].y);
        }
        // Sort the three vertices by y (a three-element network).
        int order[3] = {0, 1, 2};
        if (gy[order[1]] < gy[order[0]]) {
            std::swap(order[0], order[1]);
        }
        if (gy[order[2]] < gy[order[1]]) {
            std::swap(order[1], order[2]);
        }
        if (gy[order[1]] < gy[order[0]]) {
            std::swap(order[0], order[1]);
        }
        for (int k = 0; k < 3; ++k) {
            p.x[k] = std::int32_t(gx[order[k]]);
            p.y[k] = std::int32_t(gy[order[k]]);
        }
        // (v2 − v0) × (v1 − v0) < 0: the middle vertex lies right of the long edge, which is
        // then the left bound of every row; zero: no area, nothing to draw.
        const std::int64_t cross =
            (std::int64_t(p.x[2]) - p.x[0]) * (std::int64_t(p.y[1]) - p.y[0]) -
            (std::int64_t(p.y[2]) - p.y[0]) * (std::int64_t(p.x[1]) - p.x[0]);
        if (cross == 0) {
            continue;
        }
        p.longEdgeLeft = cross < 0;
        p.top = int(std::max<std::int64_t>(0, firstCentreAtOrAfter(p.y[0])));
        p.bottom = int(std::min<std::int64_t>(height, firstCentreAtOrAfter(p.y[2])));
        // Wholly left or right of the image: no pixel centre in [0, width).
        const std::int32_t minX = std::min({p.x[0], p.x[1], p.x[2]});
        const std::int32_t maxX = std::max({p.x[0], p.x[1], p.x[2]});
        if (p.top >= p.bottom || maxX < 128 || minX > scanlineCentre(width - 1)) {
            continue;
        }
        m_unsorted.push_back(p);
    }
    // The y-groups by counting sort on the top row: stable, so each group is in triangle order.
    m_groupStart.assign(std::size_t(height) + 1, 0);
    for (const ScanlinePolygon& p : m_unsorted) {
        ++m_groupStart[std::size_t(p.top) + 1];
    }
    for (int row = 0; row < height; ++row) {
        m_groupStart[std::size_t(row) + 1] += m_groupStart[std::size_t(row)];
    }
    m_polygons.resize(m_unsorted.size());
    // Fill each group from its start; m_groupStart[row] walks to the next group's start and is
    // then shifted back.
    for (const ScanlinePolygon& p : m_unsorted) {
        m_polygons[m_groupStart[std::size_t(p.top)]++] = p;
    }
    for (int row = height; row > 0; --row) {
        m_groupStart[std::size_t(row)] = m_groupStart[std::size_t(row) - 1];
    }
    m_groupStart[0] = 0;
}

} // namespace sightline

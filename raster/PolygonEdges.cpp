// #6: the edge records (x_A, dx, dy) shared by the polygon fills, in exact fixed point.
#include "raster/PolygonEdges.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sightline::fill {

namespace {

constexpr std::int64_t kS = kFillSubpixels;

// Floor and ceiling of a / b for b > 0 (C++ division truncates towards zero).
std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}
std::int64_t ceilDiv(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && a > 0) ? q + 1 : q;
}

FixedPoint toFixed(const Vec2d& v, std::size_t contour, std::size_t vertex) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || std::abs(v.x) > kFillCoordinateLimit ||
        std::abs(v.y) > kFillCoordinateLimit) {
        throw std::invalid_argument("polygon " + std::to_string(contour) + ", vertex " +
                                    std::to_string(vertex) +
                                    ": coordinates must be finite and within +-1048576");
    }
    return {std::llround(v.x * double(kS)), std::llround(v.y * double(kS))};
}

} // namespace

EdgeCursor EdgeRecord::cursorAt(int y) const {
    const std::int64_t dyS = bottom.y - top.y;
    const std::int64_t dxS = bottom.x - top.x;
    const std::int64_t yc = std::int64_t(y) * kS + kS / 2;
    // M / den is the crossing measured so that px = ceil(M / den) is the first pixel whose
    // centre (px + 1/2) * S is at or right of the crossing top.x + (yc - top.y) * dxS / dyS.
    const std::int64_t m = (top.x - kS / 2) * dyS + (yc - top.y) * dxS;
    EdgeCursor c;
    c.px = ceilDiv(m, den);
    c.e = c.px * den - m;
    return c;
}

double EdgeRecord::crossingX(int y) const {
    const double yc = double(y) + 0.5;
    const double tx = double(top.x) / double(kS);
    const double ty = double(top.y) / double(kS);
    return tx + (yc - ty) * dxPerScanline();
}

double EdgeRecord::dxPerScanline() const {
    return double(bottom.x - top.x) / double(bottom.y - top.y);
}

void checkFillSize(int width, int height) {
    if (width < 1 || height < 1 || width > 16384 || height > 16384) {
        throw std::invalid_argument("image size must be in 1..16384 on each side");
    }
}

std::vector<EdgeRecord> buildEdgeRecords(const std::vector<Polygon2d>& contours) {
    std::vector<EdgeRecord> edges;
    int id = 0;
    for (std::size_t c = 0; c < contours.size(); ++c) {
        const Polygon2d& poly = contours[c];
        if (poly.size() < 3) {
            throw std::invalid_argument("polygon " + std::to_string(c) +
                                        ": needs at least 3 vertices");
        }
        std::vector<FixedPoint> fixed;
        fixed.reserve(poly.size());
        for (std::size_t i = 0; i < poly.size(); ++i) {
            fixed.push_back(toFixed(poly[i], c, i));
        }
        for (std::size_t i = 0; i < fixed.size(); ++i, ++id) {
            FixedPoint a = fixed[i];
            FixedPoint b = fixed[(i + 1) % fixed.size()];
            if (a.y == b.y) {
                continue; // horizontal: crosses no scanline (#8: its ends are the other edges')
            }
            if (a.y > b.y) {
                std::swap(a, b);
            }
            EdgeRecord r;
            r.id = id;
            r.top = a;
            r.bottom = b;
            const std::int64_t yStart = ceilDiv(a.y - kS / 2, kS);
            const std::int64_t yEnd = ceilDiv(b.y - kS / 2, kS);
            if (yEnd <= yStart) {
                continue; // between two scanline centres
            }
            r.yStart = static_cast<int>(yStart);
            r.dy = static_cast<int>(yEnd - yStart);
            r.den = kS * (b.y - a.y);
            const std::int64_t inc = kS * (b.x - a.x);
            r.stepPx = floorDiv(inc, r.den);
            r.stepRem = inc - r.stepPx * r.den;
            edges.push_back(r);
        }
    }
    return edges;
}

void emitSpan(std::vector<Pixel>& out, int y, std::int64_t x0, std::int64_t x1, int width,
              FillTrace* trace) {
    const int a = clampColumn(x0, width);
    const int b = clampColumn(x1, width);
    if (a >= b) {
        return;
    }
    if (trace != nullptr) {
        trace->spans.push_back({y, a, b});
    }
    for (int x = a; x < b; ++x) {
        out.push_back({x, y});
    }
}

FillBox fillBox(const std::vector<EdgeRecord>& edges, int width, int height) {
    FillBox box;
    if (edges.empty()) {
        return box;
    }
    std::int64_t xMin = edges[0].top.x;
    std::int64_t xMax = xMin;
    int yMin = edges[0].yStart;
    int yMax = edges[0].yEnd();
    for (const EdgeRecord& e : edges) {
        xMin = std::min({xMin, e.top.x, e.bottom.x});
        xMax = std::max({xMax, e.top.x, e.bottom.x});
        yMin = std::min(yMin, e.yStart);
        yMax = std::max(yMax, e.yEnd());
    }
    // First crossing pixel >= ceil(x_min - 1/2) >= floor(x_min); last <= floor(x_max) + 1.
    box.x0 = clampColumn(floorDiv(xMin, kS), width);
    box.x1 = clampColumn(floorDiv(xMax, kS) + 1, width);
    box.y0 = std::clamp(yMin, 0, height);
    box.y1 = std::clamp(yMax, 0, height);
    return box;
}

std::vector<Pixel> maskPixels(const std::vector<std::uint8_t>& mask, const FillBox& box) {
    std::vector<Pixel> out;
    std::size_t count = 0;
    for (const std::uint8_t m : mask) {
        count += m;
    }
    out.reserve(count);
    const std::size_t w = std::size_t(box.width());
    for (int y = box.y0; y < box.y1; ++y) {
        const std::uint8_t* row = mask.data() + std::size_t(y - box.y0) * w;
        for (int x = box.x0; x < box.x1; ++x) {
            if (row[x - box.x0] != 0) {
                out.push_back({x, y});
            }
        }
    }
    return out;
}

} // namespace sightline::fill

// #12: antialiased lines. See AntialiasedLine.h.
#include "raster/AntialiasedLine.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace sightline {

void bresenhamAaLine(Pixel from, Pixel to, std::vector<WeightedPixel>& out,
                     std::vector<AaStep>* trace) {
    // Reduce to the first octant: u along the longer axis, v along the other, both growing.
    long long du = std::llabs(static_cast<long long>(to.x) - from.x);
    long long dv = std::llabs(static_cast<long long>(to.y) - from.y);
    const int sx = to.x >= from.x ? 1 : -1;
    const int sy = to.y >= from.y ? 1 : -1;
    const bool exchange = dv > du;
    if (exchange) {
        std::swap(du, dv);
    }
    out.reserve(out.size() + static_cast<std::size_t>(du) + 1);
    if (trace != nullptr) {
        trace->reserve(trace->size() + static_cast<std::size_t>(du) + 1);
    }
    // #12 scaled by 2Δu: S̄ = 2Δu·S, m̄ = 2Δu·m = 2Δv, 1 -> 2Δu. S_0 = 1/2 -> S̄_0 = Δu.
    // A zero-length line is the one pixel, lit by half (the area below a line through its
    // centre, whatever the direction).
    const long long whole = du == 0 ? 2 : 2 * du;
    const long long m = 2 * dv;
    long long S = du == 0 ? 1 : du;
    const double scale = 1.0 / static_cast<double>(whole);
    long long u = 0;
    long long v = 0;
    for (long long i = 0; i <= du; ++i) {
        const int x = static_cast<int>(from.x + sx * (exchange ? v : u));
        const int y = static_cast<int>(from.y + sy * (exchange ? u : v));
        const double intensity = static_cast<double>(S) * scale;
        out.push_back({x, y, intensity});
        if (trace != nullptr) {
            trace->push_back({x, y, intensity, S});
        }
        if (S + m < whole) {
            S += m; // S_{i+1} = S_i + m
        } else {
            ++v;
            S -= whole - m; // S_{i+1} = S_i - (1 - m)
        }
        ++u;
    }
}

void supersampleLine(Pixel from, Pixel to, int n, std::vector<WeightedPixel>& out,
                     std::vector<SupersampleStep>* trace) {
    if (n < 1 || n > kMaxSupersample) {
        throw std::invalid_argument("the subsample count n must be in 1..64");
    }
    const long long dx = static_cast<long long>(to.x) - from.x;
    const long long dy = static_cast<long long>(to.y) - from.y;
    const double length = std::hypot(static_cast<double>(dx), static_cast<double>(dy));
    // Unit direction d and normal (-d.y, d.x); a zero-length line takes d = (1, 0), which
    // makes its rectangle the pixel itself.
    const double ux = length > 0 ? static_cast<double>(dx) / length : 1.0;
    const double uy = length > 0 ? static_cast<double>(dy) / length : 0.0;
    const bool xMajor = std::llabs(dx) >= std::llabs(dy);
    const long long major0 = xMajor ? from.x : from.y;
    const long long majorDelta = xMajor ? dx : dy;
    const long long minor0 = xMajor ? from.y : from.x;
    const long long minorDelta = xMajor ? dy : dx;
    const int step = majorDelta >= 0 ? 1 : -1;
    const long long steps = std::llabs(majorDelta);
    const double slope = steps == 0 ? 0.0 : static_cast<double>(minorDelta) / steps;
    const double inv = 1.0 / n;
    const double n2 = static_cast<double>(n) * n;
    out.reserve(out.size() + 3 * static_cast<std::size_t>(steps + 3));
    // Column by column along the major axis, one before the start to one past the end (the
    // square caps reach 1/2 beyond). Within a column the rectangle spans less than
    // 1/2·sqrt(2) + 1/2 either side of the centre line: the 5 rows around it cover it.
    for (long long k = -1; k <= steps + 1; ++k) {
        const long long major = major0 + step * k;
        const long long centre = minor0 + static_cast<long long>(std::llround(slope * k));
        for (long long minor = centre - 2; minor <= centre + 2; ++minor) {
            const long long px = xMajor ? major : minor;
            const long long py = xMajor ? minor : major;
            // Subsample (i, j) relative to the start pixel's centre.
            const double ox = static_cast<double>(px - from.x) - 0.5;
            const double oy = static_cast<double>(py - from.y) - 0.5;
            int hits = 0;
            for (int j = 0; j < n; ++j) {
                const double qy = oy + (j + 0.5) * inv;
                for (int i = 0; i < n; ++i) {
                    const double qx = ox + (i + 0.5) * inv;
                    const double along = qx * ux + qy * uy;
                    const double across = qy * ux - qx * uy;
                    hits +=
                        (along >= -0.5 && along <= length + 0.5 && std::abs(across) <= 0.5) ? 1 : 0;
                }
            }
            if (hits > 0) {
                out.push_back({static_cast<int>(px), static_cast<int>(py), hits / n2});
                if (trace != nullptr) {
                    trace->push_back({static_cast<int>(px), static_cast<int>(py), hits, n * n});
                }
            }
        }
    }
}

} // namespace sightline

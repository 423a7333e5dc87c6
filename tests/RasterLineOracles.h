// Independent references for the line family's tests (docs/raster-lines.md, #2-#5, #12): exact
// integer nearest-pixel lines, pixel-set properties (8-connectivity, symmetry) and exact areas of
// convex polygons in a pixel square. Nothing here calls raster/.
#pragma once

#include "raster/Raster.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace sightline::test {

inline long long floorDiv(long long a, long long b) {
    long long q = a / b;
    if ((a % b != 0) && ((a < 0) != (b < 0))) {
        --q;
    }
    return q;
}

inline long long floorMod(long long a, long long b) {
    return a - floorDiv(a, b) * b;
}

// One step of the exact nearest-pixel line: the pixel, and whether the line passes exactly
// midway between it and its neighbour one below on the minor axis (a tie).
struct ExactStep {
    Pixel pixel;
    bool tie = false;
};

// The exact nearest pixel in every column (|dx| >= |dy|) or row (otherwise) of the segment
// between the integer points from and to; ties go to the larger minor coordinate, i.e. the
// minor coordinate is floor(v + 1/2), computed in integers.
inline std::vector<ExactStep> exactLine(Pixel from, Pixel to) {
    const long long dx = static_cast<long long>(to.x) - from.x;
    const long long dy = static_cast<long long>(to.y) - from.y;
    const bool xMajor = std::llabs(dx) >= std::llabs(dy);
    const long long n = xMajor ? std::llabs(dx) : std::llabs(dy);
    std::vector<ExactStep> out;
    if (n == 0) {
        out.push_back({from, false});
        return out;
    }
    const long long majorSign = (xMajor ? dx : dy) > 0 ? 1 : -1;
    const long long minor0 = xMajor ? from.y : from.x;
    const long long minorDelta = xMajor ? dy : dx;
    for (long long k = 0; k <= n; ++k) {
        // minor = minor0 + minorDelta·k/n; floor(minor + 1/2) = floor((2·minor0·n +
        // 2·minorDelta·k + n) / 2n).
        const long long num = 2 * minor0 * n + 2 * minorDelta * k + n;
        const long long minor = floorDiv(num, 2 * n);
        const bool tie = floorMod(num, 2 * n) == 0;
        const long long major = (xMajor ? from.x : from.y) + majorSign * k;
        const Pixel p = xMajor ? Pixel{int(major), int(minor)} : Pixel{int(minor), int(major)};
        out.push_back({p, tie});
    }
    return out;
}

inline bool adjacent8(Pixel a, Pixel b) {
    const int ddx = std::abs(a.x - b.x);
    const int ddy = std::abs(a.y - b.y);
    return std::max(ddx, ddy) == 1;
}

// A sorted pixel list for fast membership tests (the circle tests hold up to ~10^5 pixels).
class PixelSet {
public:
    explicit PixelSet(std::vector<Pixel> pixels) : m_sorted(std::move(pixels)) {
        std::sort(m_sorted.begin(), m_sorted.end());
    }
    bool contains(Pixel p) const { return std::binary_search(m_sorted.begin(), m_sorted.end(), p); }
    std::size_t index(Pixel p) const {
        return static_cast<std::size_t>(std::lower_bound(m_sorted.begin(), m_sorted.end(), p) -
                                        m_sorted.begin());
    }
    bool hasDuplicates() const {
        return std::adjacent_find(m_sorted.begin(), m_sorted.end()) != m_sorted.end();
    }
    const std::vector<Pixel>& sorted() const { return m_sorted; }

private:
    std::vector<Pixel> m_sorted;
};

inline bool hasDuplicates(const std::vector<Pixel>& pixels) {
    return PixelSet(pixels).hasDuplicates();
}

// The pixel set is one 8-connected component (breadth-first search).
inline bool connected8(const std::vector<Pixel>& pixels) {
    if (pixels.empty()) {
        return true;
    }
    PixelSet set(pixels);
    std::vector<Pixel> unique = set.sorted();
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    const PixelSet all(unique);
    std::vector<char> seen(unique.size(), 0);
    std::vector<Pixel> stack{unique.front()};
    seen[0] = 1;
    std::size_t reached = 1;
    while (!stack.empty()) {
        const Pixel p = stack.back();
        stack.pop_back();
        for (int oy = -1; oy <= 1; ++oy) {
            for (int ox = -1; ox <= 1; ++ox) {
                const Pixel q{p.x + ox, p.y + oy};
                if (all.contains(q)) {
                    const std::size_t i = all.index(q);
                    if (seen[i] == 0) {
                        seen[i] = 1;
                        ++reached;
                        stack.push_back(q);
                    }
                }
            }
        }
    }
    return reached == unique.size();
}

// The set mapped by (x, y) -> f(x - c.x, y - c.y) + c is contained in itself.
template <class F>
bool symmetricUnder(const std::vector<Pixel>& pixels, Pixel c, F f) {
    const PixelSet all(pixels);
    for (const Pixel& p : pixels) {
        const Pixel r = f(Pixel{p.x - c.x, p.y - c.y});
        if (!all.contains(Pixel{r.x + c.x, r.y + c.y})) {
            return false;
        }
    }
    return true;
}

// Exact area of the box [x0, x1] x [y0, y1] inside the convex polygon `ccw` (counter-
// clockwise): the polygon clipped by the box's four half-planes, then the shoelace formula.
// (Boost.Geometry's intersection returned the whole box for a rectangle edge that passes
// exactly through a box corner, so the tests use this plain clip.)
struct Vec {
    double x = 0;
    double y = 0;
};

inline double convexBoxArea(const std::vector<Vec>& ccw, double x0, double y0, double x1,
                            double y1) {
    std::vector<Vec> poly = ccw, next;
    auto clip = [&](auto inside, auto cross) {
        next.clear();
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const Vec a = poly[i], b = poly[(i + 1) % poly.size()];
            const bool ia = inside(a), ib = inside(b);
            if (ia) {
                next.push_back(a);
            }
            if (ia != ib) {
                next.push_back(cross(a, b));
            }
        }
        poly.swap(next);
    };
    auto atX = [](double x) {
        return [x](Vec a, Vec b) { return Vec{x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)}; };
    };
    auto atY = [](double y) {
        return [y](Vec a, Vec b) { return Vec{a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y}; };
    };
    clip([x0](Vec p) { return p.x >= x0; }, atX(x0));
    clip([x1](Vec p) { return p.x <= x1; }, atX(x1));
    clip([y0](Vec p) { return p.y >= y0; }, atY(y0));
    clip([y1](Vec p) { return p.y <= y1; }, atY(y1));
    double twice = 0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec a = poly[i], b = poly[(i + 1) % poly.size()];
        twice += a.x * b.y - a.y * b.x;
    }
    return std::abs(twice) / 2;
}

} // namespace sightline::test

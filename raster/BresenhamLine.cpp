// #4: Bresenham's line algorithms. See BresenhamLine.h.
#include "raster/BresenhamLine.h"

#include <cstdlib>
#include <string>
#include <utility>

namespace sightline {

namespace {

void requireFirstOctant(Pixel from, Pixel to, const char* name) {
    if (!isFirstOctant(from, to)) {
        throw std::invalid_argument(std::string(name) +
                                    " draws the first octant only (0 <= dy <= dx)");
    }
}

} // namespace

void bresenhamFloatLine(Pixel from, Pixel to, std::vector<Pixel>& out,
                        std::vector<BresenhamFloatStep>* trace) {
    requireFirstOctant(from, to, "bresenham-float");
    const long long dx = static_cast<long long>(to.x) - from.x;
    const long long dy = static_cast<long long>(to.y) - from.y;
    out.reserve(out.size() + static_cast<std::size_t>(dx) + 1);
    if (trace != nullptr) {
        trace->reserve(trace->size() + static_cast<std::size_t>(dx) + 1);
    }
    // #4, the simple algorithm: e is the distance, along y, from the pixel row y_i to the true
    // line at the next column. e_0 = m (the line starts exactly at the start pixel).
    const double m = dx == 0 ? 0.0 : static_cast<double>(dy) / static_cast<double>(dx);
    double e = m;
    int x = from.x;
    int y = from.y;
    for (long long i = 0; i <= dx; ++i) {
        out.push_back({x, y});
        if (trace != nullptr) {
            trace->push_back({x, y, e});
        }
        if (e >= 0.5) {
            ++y;          // e_i >= 1/2: y_{i+1} = y_i + 1,
            e += m - 1.0; // e_{i+1} = e_i + m - 1
        } else {
            e += m; // e_i < 1/2: y_{i+1} = y_i, e_{i+1} = e_i + m
        }
        ++x;
    }
}

void bresenhamIntLine(Pixel from, Pixel to, std::vector<Pixel>& out,
                      std::vector<BresenhamIntStep>* trace) {
    requireFirstOctant(from, to, "bresenham-int");
    const long long dx = static_cast<long long>(to.x) - from.x;
    const long long dy = static_cast<long long>(to.y) - from.y;
    out.reserve(out.size() + static_cast<std::size_t>(dx) + 1);
    if (trace != nullptr) {
        trace->reserve(trace->size() + static_cast<std::size_t>(dx) + 1);
    }
    // #4, the integer algorithm: ē = 2Δx·(e - 1/2) turns the test e >= 1/2 into ē >= 0 and
    // the increments m, m - 1 into 2Δy, 2Δy - 2Δx; ē_0 = 2Δy - Δx.
    long long e = 2 * dy - dx;
    int x = from.x;
    int y = from.y;
    for (long long i = 0; i <= dx; ++i) {
        out.push_back({x, y});
        if (trace != nullptr) {
            trace->push_back({x, y, e});
        }
        if (e >= 0) {
            ++y;
            e -= 2 * dx;
        }
        ++x;
        e += 2 * dy;
    }
}

void bresenhamLine(Pixel from, Pixel to, std::vector<Pixel>& out,
                   std::vector<BresenhamIntStep>* trace) {
    // #4, the general algorithm: s1, s2 are the signs of Δx, Δy; when |Δy| > |Δx| the roles
    // of the axes swap (the "exchange" flag), and the integer error runs along the longer axis.
    long long dx = std::llabs(static_cast<long long>(to.x) - from.x);
    long long dy = std::llabs(static_cast<long long>(to.y) - from.y);
    const int s1 = to.x > from.x ? 1 : (to.x < from.x ? -1 : 0);
    const int s2 = to.y > from.y ? 1 : (to.y < from.y ? -1 : 0);
    const bool exchange = dy > dx;
    if (exchange) {
        std::swap(dx, dy);
    }
    out.reserve(out.size() + static_cast<std::size_t>(dx) + 1);
    if (trace != nullptr) {
        trace->reserve(trace->size() + static_cast<std::size_t>(dx) + 1);
    }
    // Ties (ē = 0) go to the larger minor coordinate: the notes' ē >= 0 when the minor
    // coordinate increases, ē > 0 when it decreases (see the header). Both are "ē >= tie".
    const int minorSign = exchange ? s1 : s2;
    const long long tie = minorSign < 0 ? 1 : 0;
    long long e = 2 * dy - dx;
    int x = from.x;
    int y = from.y;
    // The exchange flag is tested once, outside the loop: the two loops are the notes' one
    // with the roles of x and y fixed.
    if (!exchange) {
        for (long long i = 0; i <= dx; ++i) {
            out.push_back({x, y});
            if (trace != nullptr) {
                trace->push_back({x, y, e});
            }
            if (e >= tie) {
                y += s2;
                e -= 2 * dx;
            }
            x += s1;
            e += 2 * dy;
        }
        return;
    }
    for (long long i = 0; i <= dx; ++i) {
        out.push_back({x, y});
        if (trace != nullptr) {
            trace->push_back({x, y, e});
        }
        if (e >= tie) {
            x += s1;
            e -= 2 * dx;
        }
        y += s2;
        e += 2 * dy;
    }
}

} // namespace sightline

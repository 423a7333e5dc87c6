// #2: midpoint ellipse and circle. See MidpointEllipse.h.
#include "raster/MidpointEllipse.h"

#include "raster/BresenhamCircle.h"

#include <stdexcept>
#include <string>

namespace sightline {

namespace {

void plotQuadrants(Pixel c, int x, int y, std::vector<Pixel>& out) {
    if (x == 0 && y == 0) {
        out.push_back(c);
    } else if (x == 0) {
        out.insert(out.end(), {{c.x, c.y + y}, {c.x, c.y - y}});
    } else if (y == 0) {
        out.insert(out.end(), {{c.x + x, c.y}, {c.x - x, c.y}});
    } else {
        out.insert(
            out.end(),
            {{c.x + x, c.y + y}, {c.x + x, c.y - y}, {c.x - x, c.y - y}, {c.x - x, c.y + y}});
    }
}

void requireAxis(int v, const char* what) {
    if (v < 0 || v > kMaxEllipseAxis) {
        throw std::invalid_argument(std::string(what) + " must be in 0..16384");
    }
}

} // namespace

void midpointEllipse(Pixel center, int aIn, int bIn, std::vector<Pixel>& out,
                     std::vector<MidpointStep>* trace) {
    requireAxis(aIn, "the axis a");
    requireAxis(bIn, "the axis b");
    const long long a = aIn;
    const long long b = bIn;
    const long long a2 = a * a;
    const long long b2 = b * b;
    out.reserve(out.size() + 4 * static_cast<std::size_t>(a + b + 2));
    auto record = [&](long long x, long long y, int region, long long F, char step) {
        if (trace != nullptr) {
            trace->push_back({static_cast<int>(x), static_cast<int>(y), region,
                              static_cast<double>(F) / 4.0, step});
        }
    };
    long long x = 0;
    long long y = b;
    // #2, the first step: f_1 = b² + a²(b - 1/2)² - a²b² at the midpoint (1, b - 1/2); F = 4f.
    long long F = 4 * b2 + a2 * (2 * b - 1) * (2 * b - 1) - 4 * a2 * b2;
    // Region I: step x. The notes' boundary b²x = a²y (slope -1) is taken on the curve itself,
    // at the column about to be drawn: with y = b·sqrt(1 - x²/a²), b²x < a²y <=>
    // x²(a² + b²) < a⁴. Tested at the pixel or at the midpoint instead (off the curve) it
    // misplaces the switch: at the pixel, a tall ellipse (a = 1, b = 40) takes an x step at
    // the top where the curve is already steep ((1, 39) is a pixel off); at the midpoint
    // (x + 1, y - 1/2), a flat one (a = 15, b = 3) leaves region I a few columns early and
    // region II, one x step per row, cannot reach the tip ((14, 0) is off).
    // Region I also stops on the axis row y = 0, below which its midpoint has no meaning.
    const long long sumSquares = a2 + b2;
    const long long a4 = a2 * a2;
    while (y > 0 && (x + 1) * (x + 1) * sumSquares < a4) {
        plotQuadrants(center, static_cast<int>(x), static_cast<int>(y), out);
        const char step = F < 0 ? 'A' : 'B';
        record(x, y, 1, F, step);
        ++x;
        F += 4 * b2 * (2 * x + 1); // f_i = f_{i-1} + 2b²x_{i-1} + b²
        if (step == 'B') {
            --y;
            F -= 8 * a2 * y; // the correction for the lower pixel: -2a²y_{i-1}
        }
    }
    // I -> II: the midpoint moves from (x + 1, y - 1/2) to (x + 1/2, y - 1):
    // Δf = 3/4(a² - b²) - (b²x + a²y).
    F += 3 * (a2 - b2) - 4 * (b2 * x + a2 * y);
    // Region II: step y, down to the axis row.
    while (y > 0) {
        plotQuadrants(center, static_cast<int>(x), static_cast<int>(y), out);
        const char step = F < 0 ? 'B' : 'A';
        record(x, y, 2, F, step);
        --y;
        F += 4 * (a2 - 2 * a2 * y); // f_i = f_{i-1} - 2a²y_{i-1} + a²
        if (step == 'B') {
            ++x;
            F += 8 * b2 * x; // the correction for the outer pixel: +2b²x_{i-1}
        }
    }
    // The axis row y = 0. For a very flat ellipse (a = 40, b = 1) region I already reaches
    // y = 0 at x = 35, where the notes' loops stop, yet the curve runs on to (a, 0) within
    // that row (it crosses y = 1/2 at x = a·sqrt(3)/2 = 34.6). The row is finished with plain
    // x steps (our addition, not in the notes).
    plotQuadrants(center, static_cast<int>(x), 0, out);
    while (x < a) {
        record(x, 0, 0, 0, 'T');
        ++x;
        plotQuadrants(center, static_cast<int>(x), 0, out);
    }
    record(x, 0, 0, 0, 'E');
}

void midpointCircle(Pixel center, int radius, std::vector<Pixel>& out,
                    std::vector<MidpointStep>* trace) {
    if (radius < 0 || radius > kMaxEllipseAxis) {
        throw std::invalid_argument("the radius must be in 0..16384");
    }
    const long long r = radius;
    out.reserve(out.size() + 8 * (static_cast<std::size_t>(r) * 3 / 4 + 2));
    long long x = 0;
    long long y = r;
    // #2 with a = b = R, divided by R²: f = x² + y² - R² at (1, R - 1/2), F = 4f = 5 - 4R.
    long long F = 5 - 4 * r;
    // Region I of the circle ends at the diagonal x = y (b²x = a²y); the other seven octants
    // are reflections, as for bresenhamCircle.
    while (x <= y) {
        plotCircleOctants(center, static_cast<int>(x), static_cast<int>(y), out);
        const char step = F < 0 ? 'A' : 'B';
        if (trace != nullptr) {
            trace->push_back(
                {static_cast<int>(x), static_cast<int>(y), 1, static_cast<double>(F) / 4.0, step});
        }
        ++x;
        F += 4 * (2 * x + 1);
        if (step == 'B') {
            --y;
            F -= 8 * y;
        }
    }
}

} // namespace sightline

// #5: Bresenham's circle. See BresenhamCircle.h.
#include "raster/BresenhamCircle.h"

#include <stdexcept>

namespace sightline {

void plotCircleOctants(Pixel c, int x, int y, std::vector<Pixel>& out) {
    if (x == 0 && y == 0) {
        out.push_back(c);
        return;
    }
    if (x == 0) {
        out.insert(out.end(), {{c.x, c.y + y}, {c.x + y, c.y}, {c.x, c.y - y}, {c.x - y, c.y}});
        return;
    }
    if (x == y) {
        out.insert(
            out.end(),
            {{c.x + x, c.y + y}, {c.x + x, c.y - y}, {c.x - x, c.y - y}, {c.x - x, c.y + y}});
        return;
    }
    out.insert(out.end(), {{c.x + x, c.y + y},
                           {c.x + y, c.y + x},
                           {c.x + y, c.y - x},
                           {c.x + x, c.y - y},
                           {c.x - x, c.y - y},
                           {c.x - y, c.y - x},
                           {c.x - y, c.y + x},
                           {c.x - x, c.y + y}});
}

void bresenhamCircle(Pixel center, int radius, std::vector<Pixel>& out,
                     std::vector<BresenhamCircleStep>* trace) {
    if (radius < 0) {
        throw std::invalid_argument("the radius must be >= 0");
    }
    // An octant holds about R/sqrt(2) + 1 points, each plotted at most 8 times.
    out.reserve(out.size() + 8 * (static_cast<std::size_t>(radius) * 3 / 4 + 2));
    long long x = 0;
    long long y = radius;
    long long Delta = 2 * (1 - static_cast<long long>(radius)); // #5: Δ_1 = 2(1 - R)
    // The notes walk the whole quadrant (until y = 0); we stop at the diagonal x = y and
    // reflect, so that the 8-way symmetry holds exactly. The last kept point is (k, k) or
    // (k, k + 1), whose mirror image (k + 1, k) is 8-adjacent: the octants join.
    while (x <= y) {
        plotCircleOctants(center, static_cast<int>(x), static_cast<int>(y), out);
        BresenhamCircleStep s;
        s.x = static_cast<int>(x);
        s.y = static_cast<int>(y);
        s.Delta = Delta;
        CircleStepKind step = CircleStepKind::Diagonal; // case 5: Δ = 0
        if (Delta < 0) {
            // Cases 1 and 2: the diagonal pixel is inside; horizontal or diagonal.
            s.hasDelta = true;
            s.delta = 2 * (Delta + y) - 1;
            step = s.delta <= 0 ? CircleStepKind::Horizontal : CircleStepKind::Diagonal;
        } else if (Delta > 0) {
            // Cases 3 and 4: the diagonal pixel is outside; diagonal or vertical.
            s.hasDeltaPrime = true;
            s.deltaPrime = 2 * (Delta - x) - 1;
            step = s.deltaPrime <= 0 ? CircleStepKind::Diagonal : CircleStepKind::Vertical;
        }
        switch (step) {
        case CircleStepKind::Horizontal:
            ++x;
            Delta += 2 * x + 1;
            break;
        case CircleStepKind::Diagonal:
            ++x;
            --y;
            Delta += 2 * x - 2 * y + 2;
            break;
        default:
            --y;
            Delta += -2 * y + 1;
            break;
        }
        s.step = step; // the last one leads out of the octant and is not plotted
        if (trace != nullptr) {
            trace->push_back(s);
        }
    }
}

} // namespace sightline

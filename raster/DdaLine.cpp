// #3: DDA line. See DdaLine.h.
#include "raster/DdaLine.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace sightline {

namespace {

// Nearest integer, ties towards +infinity: the tie rule shared by every line algorithm here.
int roundHalfUp(double v) {
    return static_cast<int>(std::floor(v + 0.5));
}

} // namespace

void ddaLine(Pixel from, Pixel to, std::vector<Pixel>& out, std::vector<DdaStep>* trace) {
    const long long dx = static_cast<long long>(to.x) - from.x;
    const long long dy = static_cast<long long>(to.y) - from.y;
    // #3: the interval of the longer axis is the one the steps run over.
    const long long length = std::max(std::llabs(dx), std::llabs(dy));
    out.reserve(out.size() + static_cast<std::size_t>(length) + 1);
    if (trace != nullptr) {
        trace->reserve(trace->size() + static_cast<std::size_t>(length) + 1);
    }
    // Along the major axis the increment is exactly ±1; along the minor axis it is the float
    // slope, accumulated as the notes do (y_{i+1} = y_i + Δy), not recomputed from i.
    const double incX = length == 0 ? 0.0 : static_cast<double>(dx) / static_cast<double>(length);
    const double incY = length == 0 ? 0.0 : static_cast<double>(dy) / static_cast<double>(length);
    double x = from.x;
    double y = from.y;
    for (long long i = 0; i <= length; ++i) {
        const Pixel p{roundHalfUp(x), roundHalfUp(y)};
        out.push_back(p);
        if (trace != nullptr) {
            trace->push_back({p.x, p.y, x, y});
        }
        x += incX;
        y += incY;
    }
}

} // namespace sightline

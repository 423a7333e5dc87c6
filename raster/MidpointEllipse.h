// #2: the midpoint algorithm for the ellipse b²x² + a²y² - a²b² = 0 (and, with a = b = R, the
// circle). The test function f_np = b²x² + a²y² - a²b² is evaluated at the midpoint between
// the two candidate pixels: < 0 the midpoint is inside, > 0 outside.
//   region I  (step x, |dy/dx| < 1): midpoint (x + 1, y - 1/2); f < 0 -> A = (x + 1, y),
//             else B = (x + 1, y - 1); f += b²(2x_{i} + 1), and after B also f -= 2a²y_{i};
//   switch    where b²x = a²y (dy/dx = -1) on the curve: region I lasts while the next
//             column x + 1 is before that point, (x + 1)²(a² + b²) < a⁴ (and y > 0);
//             f += 3/4(a² - b²) - (b²x + a²y) moves the midpoint to (x + 1/2, y - 1);
//   region II (step y): midpoint (x + 1/2, y - 1); f < 0 -> B = (x + 1, y - 1), else
//             A = (x, y - 1); f += a² - 2a²y_{i}, and after B also f += 2b²x_{i}.
// (x_i, y_i is the pixel just chosen.) The first quadrant from (0, b) to (a, 0) is generated
// and plotted 4 ways (±x, ±y). f is kept as 4·f_np, an exact integer.
#pragma once

#include "raster/Raster.h"

#include <vector>

namespace sightline {

// One generated first-quadrant pixel (relative to the centre): its region (1 or 2; 0 for the
// tail on the axis row, see MidpointEllipse.cpp), the midpoint value f_np that chose the
// next pixel, and the step taken ('A' or 'B' as in the notes, 'T' for the tail, 'E' at the end).
struct MidpointStep {
    int x = 0;
    int y = 0;
    int region = 1;
    double f = 0;
    char step = 'E';
};

// Axes a, b in 0..16384 (so that 4a²b² stays exact in 64 bits); throws std::invalid_argument
// otherwise. Appends, per generated point, its distinct 4-way images.
void midpointEllipse(Pixel center, int a, int b, std::vector<Pixel>& out,
                     std::vector<MidpointStep>* trace = nullptr);

inline std::vector<Pixel> midpointEllipse(Pixel center, int a, int b) {
    std::vector<Pixel> out;
    midpointEllipse(center, a, b, out);
    return out;
}

// #2 applied to the circle (a = b = R): region I of the first octant only, from (0, R) while
// x <= y, plotted 8 ways like bresenhamCircle. Radius in 0..16384.
void midpointCircle(Pixel center, int radius, std::vector<Pixel>& out,
                    std::vector<MidpointStep>* trace = nullptr);

inline std::vector<Pixel> midpointCircle(Pixel center, int radius) {
    std::vector<Pixel> out;
    midpointCircle(center, radius, out);
    return out;
}

constexpr int kMaxEllipseAxis = 16384;

} // namespace sightline

// #5: Bresenham's circle. The first octant, from (0, R) clockwise while x <= y, is generated
// with the notes' decision variables; every generated point is then plotted 8 ways
// (±x, ±y and the swapped ±y, ±x), which makes the result 8-way symmetric by construction.
//   Δ_i = (x_i + 1)² + (y_i - 1)² - R²              (the diagonal pixel's residual)
//   Δ < 0: δ  = 2(Δ + y) - 1;  δ  <= 0 -> horizontal step, else diagonal
//   Δ > 0: δ' = 2(Δ - x) - 1;  δ' <= 0 -> diagonal step,   else vertical
//   Δ = 0: diagonal step
//   horizontal: Δ += 2x_{i+1} + 1;  diagonal: Δ += 2x_{i+1} - 2y_{i+1} + 2;
//   vertical:   Δ += -2y_{i+1} + 1;  Δ_0 = 2(1 - R).
// Pixels are relative to an integer centre; the radius is an integer (the notes' integer Δ).
#pragma once

#include "raster/Raster.h"

#include <vector>

namespace sightline {

enum class CircleStepKind : char { Horizontal = 'H', Diagonal = 'D', Vertical = 'V' };

// One generated first-octant point (relative to the centre) and the decision taken there.
// `hasDelta` / `hasDeltaPrime` say which of δ, δ' was evaluated (only one is, per the case).
struct BresenhamCircleStep {
    int x = 0;
    int y = 0;
    long long Delta = 0;
    bool hasDelta = false;
    long long delta = 0;
    bool hasDeltaPrime = false;
    long long deltaPrime = 0;
    CircleStepKind step = CircleStepKind::Diagonal;
};

// Appends the pixels of the circle (centre, radius >= 0) to `out`: per generated point its
// distinct 8-way images, in generation order. Throws std::invalid_argument for radius < 0.
void bresenhamCircle(Pixel center, int radius, std::vector<Pixel>& out,
                     std::vector<BresenhamCircleStep>* trace = nullptr);

inline std::vector<Pixel> bresenhamCircle(Pixel center, int radius) {
    std::vector<Pixel> out;
    bresenhamCircle(center, radius, out);
    return out;
}

// Appends the distinct images of (x, y) under the 8 symmetries of the square (0 <= x <= y),
// offset by `center`: 1 image for (0, 0), 4 for x = 0 or x = y, else 8.
void plotCircleOctants(Pixel center, int x, int y, std::vector<Pixel>& out);

} // namespace sightline

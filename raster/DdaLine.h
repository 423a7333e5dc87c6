// #3: the digital differential analyser. The longer of |Δx|, |Δy| is the step interval
// (step ±1 on that axis), the other coordinate advances by the float increment Δy/Δx (or
// Δx/Δy) per step, y_{i+1} = y_i + Δy, and every step plots the nearest pixel: round half up,
// floor(v + 0.5). Endpoints are pixel coordinates (docs/cli.md): the segment joins the
// centres of pixels `from` and `to`.
#pragma once

#include "raster/Raster.h"

#include <vector>

namespace sightline {

// One DDA step: the plotted pixel and the float coordinates before rounding.
struct DdaStep {
    int x = 0;
    int y = 0;
    double xf = 0;
    double yf = 0;
};

// Appends the pixels from `from` to `to` (both included) to `out`, in drawing order.
void ddaLine(Pixel from, Pixel to, std::vector<Pixel>& out, std::vector<DdaStep>* trace = nullptr);

inline std::vector<Pixel> ddaLine(Pixel from, Pixel to) {
    std::vector<Pixel> out;
    ddaLine(from, to, out);
    return out;
}

} // namespace sightline

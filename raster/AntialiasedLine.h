// #12: antialiased lines, two named methods.
//
// bresenhamAaLine, the notes' area method ("Bresenham with antialiasing"): in the first
// octant, one pixel per column, lit with S, the area of the pixel square that lies below the
// line. With m = Δy/Δx, S_0 = 1/2 (the line passes through the start pixel's centre) and
//   S_{i+1} = S_i + m        while S_i + m < 1 (same row),
//   S_{i+1} = S_i - (1 - m)  otherwise (next row up),
// so the rows are those of the Bresenham line (ties to the larger minor coordinate) and
// S = the notes' y_i + m/2 (y_i: the line's height above the pixel's lower edge at its left
// edge). S is kept scaled by 2Δx, an exact integer, so it does not drift over long lines.
// Other octants are reduced to the first by swapping/reflecting axes (pixel centres map to
// pixel centres, so areas are kept): S is the area on the side of the line opposite to the
// minor direction of travel ("below" in the reduced frame), and ties follow the reduced frame.
//
// supersampleLine: the line as a rectangle of width 1 around the segment, extended by 1/2 past
// each end (square caps, so a zero-length line is the one pixel); every pixel it touches gets
// the fraction of its n x n subsample points (at (x + (i + 1/2)/n, y + (j + 1/2)/n) in pixel
// units, pixel (x, y) = [x, x + 1) x [y, y + 1)) that fall inside. The segment joins the pixel
// centres (x0 + 1/2, y0 + 1/2) and (x1 + 1/2, y1 + 1/2), the same geometry as the other line
// algorithms.
#pragma once

#include "raster/Raster.h"

#include <vector>

namespace sightline {

struct AaStep {
    int x = 0;
    int y = 0;
    double S = 0;          // the intensity plotted (the notes' S_i)
    long long Sscaled = 0; // 2Δx·S, the exact integer the decision is made on
};

struct SupersampleStep {
    int x = 0;
    int y = 0;
    int hits = 0;    // subsamples inside the line
    int samples = 0; // n²
};

void bresenhamAaLine(Pixel from, Pixel to, std::vector<WeightedPixel>& out,
                     std::vector<AaStep>* trace = nullptr);

inline std::vector<WeightedPixel> bresenhamAaLine(Pixel from, Pixel to) {
    std::vector<WeightedPixel> out;
    bresenhamAaLine(from, to, out);
    return out;
}

constexpr int kMaxSupersample = 64;

// n in 1..64 (throws std::invalid_argument otherwise). Pixels with no subsample inside are
// left out. Order: along the longer axis from `from` to `to`, and within one step by
// increasing minor coordinate.
void supersampleLine(Pixel from, Pixel to, int n, std::vector<WeightedPixel>& out,
                     std::vector<SupersampleStep>* trace = nullptr);

inline std::vector<WeightedPixel> supersampleLine(Pixel from, Pixel to, int n = 4) {
    std::vector<WeightedPixel> out;
    supersampleLine(from, to, n, out);
    return out;
}

} // namespace sightline

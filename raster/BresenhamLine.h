// #4: Bresenham's line algorithms, three named variants, as the notes present them:
// - bresenhamFloatLine: the simple algorithm, first octant only (0 <= Δy <= Δx), float error
//   e: e_i >= 1/2 steps y, e_{i+1} = e_i + m or e_i + m - 1;
// - bresenhamIntLine: the same in integers (ē = 2Δx·e - Δx, so the test is ē >= 0), first
//   octant only;
// - bresenhamLine: the general algorithm, any of the eight octants, integer error.
// Tie rule (the error exactly 1/2, i.e. the line passes midway between two pixels): the pixel
// with the larger minor coordinate, in absolute coordinates. The general algorithm therefore
// tests ē > 0 instead of the notes' ē >= 0 when the minor coordinate decreases; this makes the
// pixel set of A->B identical to that of B->A (drawn in reverse order).
#pragma once

#include "raster/Raster.h"

#include <stdexcept>
#include <vector>

namespace sightline {

// One step: the plotted pixel and the error the next decision is made on.
struct BresenhamFloatStep {
    int x = 0;
    int y = 0;
    double e = 0;
};

struct BresenhamIntStep {
    int x = 0;
    int y = 0;
    long long e = 0;
};

// True when from->to lies in the first octant (0 <= Δy <= Δx), the domain of the simple
// algorithms of #4.
inline bool isFirstOctant(Pixel from, Pixel to) {
    const long long dx = static_cast<long long>(to.x) - from.x;
    const long long dy = static_cast<long long>(to.y) - from.y;
    return dy >= 0 && dy <= dx;
}

// First octant only: throws std::invalid_argument otherwise (no silent reduction).
void bresenhamFloatLine(Pixel from, Pixel to, std::vector<Pixel>& out,
                        std::vector<BresenhamFloatStep>* trace = nullptr);
void bresenhamIntLine(Pixel from, Pixel to, std::vector<Pixel>& out,
                      std::vector<BresenhamIntStep>* trace = nullptr);
// All eight octants.
void bresenhamLine(Pixel from, Pixel to, std::vector<Pixel>& out,
                   std::vector<BresenhamIntStep>* trace = nullptr);

inline std::vector<Pixel> bresenhamFloatLine(Pixel from, Pixel to) {
    std::vector<Pixel> out;
    bresenhamFloatLine(from, to, out);
    return out;
}
inline std::vector<Pixel> bresenhamIntLine(Pixel from, Pixel to) {
    std::vector<Pixel> out;
    bresenhamIntLine(from, to, out);
    return out;
}
inline std::vector<Pixel> bresenhamLine(Pixel from, Pixel to) {
    std::vector<Pixel> out;
    bresenhamLine(from, to, out);
    return out;
}

} // namespace sightline

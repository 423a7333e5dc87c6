// #11: the scanline seed fill. The stack holds one pixel per run ("continuous interval": a group
// of adjacent pixels, neither filled nor boundary, bounded by filled or boundary pixels), not one
// per pixel, which bounds the stack.
//  1. the data (region, seed); 2. push the seed;
//  3. while the stack is not empty: a) pop a seed pixel; b) fill the pixels left of the seed
//     along its row up to the boundary; c) fill the pixels right of it likewise; d) remember the
//     extreme filled pixels x_left and x_right; e) on the neighbouring rows y+1 and y-1 look for
//     seeds in x_left <= x <= x_right: for each run of unfilled, non-boundary pixels push its
//     rightmost pixel.
// For 8-connectivity the search in e) widens to x_left-1 .. x_right+1 (a diagonal neighbour
// continues the region). A popped seed already filled by another span is skipped.
#include "raster/SeedFill.h"

#include <algorithm>
#include <stdexcept>

namespace sightline {

SeedFillResult seedFillScanline(const Bitmap& image, Pixel seed, const SeedRegion& region,
                                SeedFillTrace* trace) {
    if (!image.contains(seed.x, seed.y)) {
        throw std::invalid_argument("seed outside the image");
    }
    FillMask mask(image);
    const auto fillable = [&](int x, int y) {
        return region.inside(image, x, y) && !mask.filled(x, y);
    };
    SeedFillResult result;
    std::vector<Pixel> stack;
    stack.reserve(std::size_t(image.width()));
    // Reserve for a typical region, not the whole image (a 16384^2 PNG is allowed).
    result.pixels.reserve(
        std::min<std::size_t>(std::size_t(image.width()) * std::size_t(image.height()), 1u << 16));
    const auto push = [&](int x, int y) {
        stack.push_back({x, y});
        ++result.pushes;
        result.maxStackDepth = std::max(result.maxStackDepth, stack.size());
        if (trace != nullptr) {
            trace->events.push_back({SeedFillTrace::Op::Push, x, y, 0, stack.size()});
        }
    };
    if (fillable(seed.x, seed.y)) {
        push(seed.x, seed.y);
    }
    const int widen = region.connectivity == SeedConnectivity::Eight ? 1 : 0;
    while (!stack.empty()) {
        const Pixel s = stack.back(); // a)
        stack.pop_back();
        ++result.pops;
        if (trace != nullptr) {
            trace->events.push_back({SeedFillTrace::Op::Pop, s.x, s.y, 0, stack.size()});
        }
        if (!fillable(s.x, s.y)) {
            continue;
        }
        const int y = s.y;
        mask.mark(s.x, y);
        result.pixels.push_back(s);
        int xLeft = s.x; // b)
        while (fillable(xLeft - 1, y)) {
            --xLeft;
            mask.mark(xLeft, y);
            result.pixels.push_back({xLeft, y});
        }
        int xRight = s.x; // c)
        while (fillable(xRight + 1, y)) {
            ++xRight;
            mask.mark(xRight, y);
            result.pixels.push_back({xRight, y});
        }
        if (trace != nullptr) { // d)
            trace->events.push_back({SeedFillTrace::Op::Span, xLeft, y, xRight + 1, stack.size()});
        }
        for (const int row : {y + 1, y - 1}) { // e)
            if (row < 0 || row >= image.height()) {
                continue;
            }
            const int from = std::max(xLeft - widen, 0);
            const int to = std::min(xRight + widen, image.width() - 1);
            int x = from;
            while (x <= to) {
                if (!fillable(x, row)) {
                    ++x;
                    continue;
                }
                // A run starts at x: find its rightmost pixel within the search range (the run
                // may go on past it; the span fill of its seed covers the rest).
                while (x + 1 <= to && fillable(x + 1, row)) {
                    ++x;
                }
                push(x, row);
                ++x;
            }
        }
    }
    return result;
}

} // namespace sightline

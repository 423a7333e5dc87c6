// #10: the simple seed fill.
//  1. the data: the region (raster/SeedFill.h) and the seed pixel;
//  2. push the seed;
//  3. while the stack is not empty: a) pop a pixel (x, y); b) if its colour is not the fill
//     colour, give it the fill colour; c) look at the neighbours (x-1, y), (x, y+1), (x+1, y),
//     (x, y-1) -- and for 8-connectivity the diagonals too -- and push each one whose colour is
//     neither the fill colour nor the boundary colour (here: inside the region, not filled).
// The notes' drawbacks are visible in maxStackDepth and pushes: the stack grows large and a
// pixel can be pushed more than once. A popped pixel that an earlier pop already filled is
// skipped without looking at its neighbours (they were looked at when it was filled), which
// bounds the pushes by 8 per filled pixel.
#include "raster/SeedFill.h"

#include <algorithm>
#include <stdexcept>

namespace sightline {

std::uint32_t darkestColour(const Bitmap& image) {
    bool any = false;
    std::uint32_t best = 0;
    std::uint64_t bestLuma = 0;
    for (const std::uint32_t c : image.values()) {
        const std::uint64_t luma =
            299u * ((c >> 24) & 255u) + 587u * ((c >> 16) & 255u) + 114u * ((c >> 8) & 255u);
        if (!any || luma < bestLuma || (luma == bestLuma && c < best)) {
            any = true;
            best = c;
            bestLuma = luma;
        }
    }
    return best;
}

SeedFillResult seedFillSimple(const Bitmap& image, Pixel seed, const SeedRegion& region,
                              SeedFillTrace* trace) {
    if (!image.contains(seed.x, seed.y)) {
        throw std::invalid_argument("seed outside the image");
    }
    static constexpr int kDx[8] = {-1, 0, 1, 0, -1, -1, 1, 1};
    static constexpr int kDy[8] = {0, 1, 0, -1, -1, 1, 1, -1};
    const int neighbours = region.connectivity == SeedConnectivity::Eight ? 8 : 4;

    FillMask mask(image);
    SeedFillResult result;
    std::vector<Pixel> stack;
    stack.reserve(std::size_t(image.width()) * 2u);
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
    if (region.inside(image, seed.x, seed.y)) {
        push(seed.x, seed.y);
    }
    while (!stack.empty()) {
        const Pixel p = stack.back(); // a)
        stack.pop_back();
        ++result.pops;
        if (trace != nullptr) {
            trace->events.push_back({SeedFillTrace::Op::Pop, p.x, p.y, 0, stack.size()});
        }
        if (mask.filled(p.x, p.y)) {
            continue;
        }
        mask.mark(p.x, p.y); // b)
        result.pixels.push_back(p);
        for (int k = 0; k < neighbours; ++k) { // c)
            const int x = p.x + kDx[k];
            const int y = p.y + kDy[k];
            if (region.inside(image, x, y) && !mask.filled(x, y)) {
                push(x, y);
            }
        }
    }
    return result;
}

} // namespace sightline

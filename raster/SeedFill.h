// Seed fills (#10, #11) on a Bitmap of packed RGBA colours (packRgba).
//
// The region is given by a colour (#10 distinguishes the two kinds of area):
//  - interior-defined: the region is the connected set of pixels whose colour equals the
//    interior colour (the CLI uses the seed pixel's colour);
//  - boundary-defined: the region is the connected set of pixels whose colour differs from the
//    boundary colour (the CLI takes --boundary-color, or else the darkest colour of the image).
// "Connected" is 4- or 8-connected (#10). The image border bounds every region: pixels outside
// the image are treated as boundary. The fill colour is kept apart from the image (a "filled"
// mask plays the frame buffer's fill colour), so a fill colour can never be mistaken for an
// interior or boundary colour.
#pragma once

#include "raster/Raster.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sightline {

enum class SeedConnectivity { Four = 4, Eight = 8 };
enum class SeedRegionKind { InteriorDefined, BoundaryDefined };

struct SeedRegion {
    SeedRegionKind kind = SeedRegionKind::InteriorDefined;
    std::uint32_t colour = 0; // the interior colour, or the boundary colour
    SeedConnectivity connectivity = SeedConnectivity::Four;

    bool inside(const Bitmap& image, int x, int y) const {
        if (!image.contains(x, y)) {
            return false;
        }
        const bool same = image.at(x, y) == colour;
        return kind == SeedRegionKind::InteriorDefined ? same : !same;
    }
};

inline constexpr std::uint32_t packRgba(std::uint32_t r, std::uint32_t g, std::uint32_t b,
                                        std::uint32_t a = 255) {
    return (r << 24) | (g << 16) | (b << 8) | a;
}

// The colour of least luma 299 R + 587 G + 114 B (ties: the smaller packed value); the default
// boundary colour of a boundary-defined fill. 0 for an empty image.
std::uint32_t darkestColour(const Bitmap& image);

// The stack operations, in order, as the notes' flow charts have them.
struct SeedFillTrace {
    enum class Op { Push, Pop, Span };
    struct Event {
        Op op = Op::Push;
        int x = 0; // pixel (push, pop) or first pixel of the span
        int y = 0;
        int x1 = 0;            // span: one past the last pixel
        std::size_t depth = 0; // stack depth after the operation
    };
    std::vector<Event> events;
};

struct SeedFillResult {
    std::vector<Pixel> pixels; // in the order they were filled; each pixel once
    std::size_t maxStackDepth = 0;
    std::size_t pushes = 0;
    std::size_t pops = 0;
};

// Which pixels a fill has set so far: the fill colour kept in its own mask, one byte per pixel,
// row-major, so the image itself is only read.
class FillMask {
public:
    explicit FillMask(const Bitmap& image)
        : m_stride(std::size_t(image.width())),
          m_filled(m_stride * std::size_t(image.height()), 0) {}
    bool filled(int x, int y) const { return m_filled[index(x, y)] != 0; }
    void mark(int x, int y) { m_filled[index(x, y)] = 1; }

private:
    std::size_t index(int x, int y) const { return std::size_t(y) * m_stride + std::size_t(x); }

    std::size_t m_stride;
    std::vector<std::uint8_t> m_filled;
};

// #10, the simple seed fill: a stack of pixels; pop a pixel, fill it, push each neighbour that
// is inside and not yet filled. A seed outside the region fills nothing. Throws
// std::invalid_argument when the seed lies outside the image.
SeedFillResult seedFillSimple(const Bitmap& image, Pixel seed, const SeedRegion& region,
                              SeedFillTrace* trace = nullptr);

// #11, the scanline seed fill: a stack of span seeds (one pixel per run of fillable pixels).
SeedFillResult seedFillScanline(const Bitmap& image, Pixel seed, const SeedRegion& region,
                                SeedFillTrace* trace = nullptr);

} // namespace sightline

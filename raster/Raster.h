// The types every 2D raster algorithm shares (docs/cli.md, `sightline raster`):
// - Pixel (x, y) is the unit square [x, x+1) x [y, y+1), centre (x + 0.5, y + 0.5);
// - a Polygon is a closed vertex list (last vertex joins the first), in pixel coordinates;
// - a Bitmap is a small row-major image of 32-bit values (colours or labels) for the fills.
#pragma once

#include "core/math/Math.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct Pixel {
    int x = 0;
    int y = 0;
    friend bool operator==(const Pixel&, const Pixel&) = default;
    friend auto operator<=>(const Pixel&, const Pixel&) = default;
};

// An antialiased pixel: coverage intensity in [0, 1].
struct WeightedPixel {
    int x = 0;
    int y = 0;
    double intensity = 0;
};

using Polygon2d = std::vector<Vec2d>;

class Bitmap {
public:
    Bitmap() = default;
    Bitmap(int width, int height, std::uint32_t fill = 0)
        : m_width(width), m_height(height),
          m_values(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill) {}

    int width() const { return m_width; }
    int height() const { return m_height; }
    bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < m_width && y < m_height; }

    std::uint32_t at(int x, int y) const { return m_values[index(x, y)]; }
    void set(int x, int y, std::uint32_t value) { m_values[index(x, y)] = value; }

    const std::vector<std::uint32_t>& values() const { return m_values; }
    std::vector<std::uint32_t>& values() { return m_values; }

    friend bool operator==(const Bitmap&, const Bitmap&) = default;

private:
    std::size_t index(int x, int y) const {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(m_width) +
               static_cast<std::size_t>(x);
    }

    int m_width = 0;
    int m_height = 0;
    std::vector<std::uint32_t> m_values;
};

} // namespace sightline

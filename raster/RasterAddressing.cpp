// #7: raster addressing, Address = K1 + K2 y + x, and its incremental forms.
#include "raster/RasterEncoding.h"

#include <stdexcept>

namespace sightline {

RasterAddressing::RasterAddressing(int xMin, int yMin, int xMax, int yMax, std::int64_t base)
    : m_xMin(xMin), m_yMin(yMin), m_xMax(xMax), m_yMax(yMax), m_base(base) {
    if (xMax <= xMin || yMax <= yMin) {
        throw std::invalid_argument("raster addressing needs x_max > x_min and y_max > y_min");
    }
    // #7: K2 = x_max - x_min (the row length), K1 = base - K2 y_min - x_min.
    m_k2 = std::int64_t(xMax) - xMin;
    m_k1 = base - m_k2 * yMin - xMin;
}

std::vector<std::uint32_t> storeAddressed(const Bitmap& image, const RasterAddressing& addressing,
                                          std::size_t* stepsUsed) {
    const int w = image.width();
    const int h = image.height();
    std::vector<std::uint32_t> memory(std::size_t(w) * std::size_t(h), 0);
    if (w == 0 || h == 0) {
        return memory;
    }
    std::size_t steps = 0;
    std::int64_t a = addressing.address(0, 0); // the one direct address
    const auto store = [&](int x, int y) {
        const std::int64_t index = a - addressing.base();
        if (index < 0 || std::size_t(index) >= memory.size()) {
            throw std::invalid_argument("the addressing does not map the image into its memory");
        }
        memory[std::size_t(index)] = image.at(x, y);
    };
    for (int y = 0; y < h; ++y) {
        const bool rightwards = (y % 2) == 0;
        if (y > 0) {
            a = addressing.step(a, 0, 1); // down: + K2
            ++steps;
        }
        for (int k = 0; k < w; ++k) {
            const int x = rightwards ? k : w - 1 - k;
            if (k > 0) {
                a = addressing.step(a, rightwards ? 1 : -1, 0); // along the row: +- 1
                ++steps;
            }
            store(x, y);
        }
    }
    if (stepsUsed != nullptr) {
        *stepsUsed = steps;
    }
    return memory;
}

Bitmap loadAddressed(const std::vector<std::uint32_t>& memory, int width, int height,
                     const RasterAddressing& addressing) {
    Bitmap image(width, height, 0);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::int64_t index = addressing.address(x, y) - addressing.base();
            if (index < 0 || std::size_t(index) >= memory.size()) {
                throw std::invalid_argument("address outside the memory");
            }
            image.set(x, y, memory[std::size_t(index)]);
        }
    }
    return image;
}

std::vector<AddressedPixel> addressPath(const std::vector<Pixel>& path,
                                        const RasterAddressing& addressing) {
    std::vector<AddressedPixel> out;
    out.reserve(path.size());
    for (std::size_t i = 0; i < path.size(); ++i) {
        const Pixel p = path[i];
        AddressedPixel a{p.x, p.y, 0, false};
        if (i > 0) {
            const int dx = p.x - path[i - 1].x;
            const int dy = p.y - path[i - 1].y;
            if (dx >= -1 && dx <= 1 && dy >= -1 && dy <= 1) {
                a.address = addressing.step(out.back().address, dx, dy);
                a.incremental = true;
            }
        }
        if (!a.incremental) {
            a.address = addressing.address(p.x, p.y);
        }
        out.push_back(a);
    }
    return out;
}

} // namespace sightline

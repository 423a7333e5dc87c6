// #7: cell encoding. The image is cut into n x n cells; a dictionary of distinct cell patterns
// (2^(n*n) are possible for two colours, far fewer occur) and one identifier per cell.
#include "raster/RasterEncoding.h"

#include <map>
#include <stdexcept>

namespace sightline {

EncodingSize CellImage::size() const {
    return {std::size_t(width) * std::size_t(height),
            grid.size() + patterns.size() * std::size_t(n) * std::size_t(n)};
}

CellImage encodeCells(const Bitmap& image, int n) {
    if (n < 1 || n > 64) {
        throw std::invalid_argument("cell size must be in 1..64");
    }
    CellImage out;
    out.width = image.width();
    out.height = image.height();
    out.n = n;
    out.columns = (image.width() + n - 1) / n;
    out.rows = (image.height() + n - 1) / n;
    out.grid.reserve(std::size_t(out.columns) * std::size_t(out.rows));
    std::map<std::vector<std::uint32_t>, int> known;
    std::vector<std::uint32_t> cell(std::size_t(n) * std::size_t(n));
    for (int r = 0; r < out.rows; ++r) {
        for (int c = 0; c < out.columns; ++c) {
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    const int x = c * n + i;
                    const int y = r * n + j;
                    cell[std::size_t(j * n + i)] = image.contains(x, y) ? image.at(x, y) : 0u;
                }
            }
            const auto [it, added] = known.try_emplace(cell, int(out.patterns.size()));
            if (added) {
                out.patterns.push_back(cell);
            }
            out.grid.push_back(it->second);
        }
    }
    return out;
}

Bitmap decodeCells(const CellImage& encoded) {
    Bitmap image(encoded.width, encoded.height, 0);
    const int n = encoded.n;
    if (encoded.grid.size() != std::size_t(encoded.columns) * std::size_t(encoded.rows)) {
        throw std::invalid_argument("cell grid does not match the image");
    }
    for (int r = 0; r < encoded.rows; ++r) {
        for (int c = 0; c < encoded.columns; ++c) {
            const int id = encoded.grid[std::size_t(r * encoded.columns + c)];
            if (id < 0 || std::size_t(id) >= encoded.patterns.size()) {
                throw std::invalid_argument("cell pattern identifier out of range");
            }
            const auto& pattern = encoded.patterns[std::size_t(id)];
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    const int x = c * n + i;
                    const int y = r * n + j;
                    if (image.contains(x, y)) {
                        image.set(x, y, pattern[std::size_t(j * n + i)]);
                    }
                }
            }
        }
    }
    return image;
}

} // namespace sightline

// #7: run-length (group) encoding with colour: every row as (colour, length) runs.
#include "raster/RasterEncoding.h"

#include <stdexcept>

namespace sightline {

EncodingSize RunLengthImage::size() const {
    return {std::size_t(width) * std::size_t(height), 2 * runs.size()};
}

RunLengthImage encodeRunLength(const Bitmap& image) {
    RunLengthImage out;
    out.width = image.width();
    out.height = image.height();
    for (int y = 0; y < image.height(); ++y) {
        int x = 0;
        while (x < image.width()) {
            const std::uint32_t colour = image.at(x, y);
            int end = x + 1;
            while (end < image.width() && image.at(end, y) == colour) {
                ++end;
            }
            out.runs.push_back({y, x, colour, end - x});
            x = end;
        }
    }
    return out;
}

Bitmap decodeRunLength(const RunLengthImage& encoded) {
    Bitmap image(encoded.width, encoded.height, 0);
    // Decoding uses only the stored cells (colour, length) and the row width: the x and y of a
    // run follow from the lengths before it.
    int x = 0;
    int y = 0;
    for (const ColourRun& run : encoded.runs) {
        if (run.length <= 0 || x + run.length > encoded.width || y >= encoded.height) {
            throw std::invalid_argument("run-length data does not fit the image");
        }
        for (int k = 0; k < run.length; ++k) {
            image.set(x + k, y, run.colour);
        }
        x += run.length;
        if (x == encoded.width) {
            x = 0;
            ++y;
        }
    }
    if (y != encoded.height || x != 0) {
        throw std::invalid_argument("run-length data does not cover the image");
    }
    return image;
}

} // namespace sightline

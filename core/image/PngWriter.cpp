#include "core/image/PngWriter.h"

#include "core/image/AtomicFile.h"

#include <stb_image_write.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sightline {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& why) {
    throw std::runtime_error("cannot write '" + path.string() + "': " + why);
}

void appendToVector(void* context, void* data, int size) {
    auto* bytes = static_cast<std::vector<unsigned char>*>(context);
    const auto* begin = static_cast<const unsigned char*>(data);
    bytes->insert(bytes->end(), begin, begin + size);
}

} // namespace

std::uint8_t linearToSrgb8(float linear) {
    if (!(linear > 0.0f)) { // also NaN
        return 0;
    }
    if (linear >= 1.0f) {
        return 255;
    }
    const double c = linear;
    const double encoded = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
    return std::uint8_t(std::clamp(std::lround(encoded * 255.0), 0L, 255L));
}

void writePng(const std::filesystem::path& path, const Framebuffer& image) {
    const int width = image.width();
    const int height = image.height();
    if (width <= 0 || height <= 0) {
        fail(path,
             "the image is empty (" + std::to_string(width) + "x" + std::to_string(height) + ")");
    }
    // stb_image_write sizes its buffers in int.
    if (width > INT_MAX / 3 / height - 1) {
        fail(path, "the image is too large for PNG output (" + std::to_string(width) + "x" +
                       std::to_string(height) + ")");
    }
    const std::size_t n = image.pixelCount();
    const std::vector<Vec4f>& rgba = image.rgbaPlane();
    if (rgba.size() != n) {
        fail(path, "the framebuffer's colour plane does not match its size");
    }

    std::vector<unsigned char> pixels(n * 3);
    for (std::size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) {
            pixels[i * 3 + std::size_t(c)] = linearToSrgb8(rgba[i][c]);
        }
    }
    std::vector<unsigned char> encoded;
    if (stbi_write_png_to_func(appendToVector, &encoded, width, height, 3, pixels.data(),
                               width * 3) == 0) {
        fail(path, "PNG encoding failed");
    }

    AtomicFile file(path);
    const std::string tempName = file.tempPath().string();
    errno = 0;
    std::ofstream out(file.tempPath(), std::ios::binary | std::ios::trunc);
    if (!out) {
        fail(path, "cannot create '" + tempName + "'" +
                       (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()));
    }
    out.write(reinterpret_cast<const char*>(encoded.data()), std::streamsize(encoded.size()));
    out.close();
    if (!out) {
        fail(path, "error writing '" + tempName + "'");
    }
    file.commit();
}

} // namespace sightline

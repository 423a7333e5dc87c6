// 8-bit sRGB PNG output of a Framebuffer's colour: R, G, B only (A is dropped; pixels where
// nothing was hit carry the background colour in RGB already). Row 0 is the top row.
#pragma once

#include "core/image/Framebuffer.h"

#include <cstdint>
#include <filesystem>

namespace sightline {

// One linear value to an 8-bit sRGB code value: clamped to [0, 1], encoded with the exact
// sRGB transfer function (12.92 x up to 0.0031308, 1.055 x^(1/2.4) - 0.055 above; not a
// plain 2.2 gamma), then rounded to nearest. NaN maps to 0 (as elsewhere, the renderers
// never produce NaN; this only keeps the output defined).
std::uint8_t linearToSrgb8(float linear);

// Writes `image` as an RGB 8-bit PNG through an AtomicFile: the destination is either
// replaced by the complete file or left untouched, and no temp file is left behind. Throws
// std::runtime_error with a message naming `path` on any failure, including an empty image.
void writePng(const std::filesystem::path& path, const Framebuffer& image);

} // namespace sightline

// The shading flags of the image methods, shared by `render` and `bench` (docs/hsr.md,
// "Shading"): `--shading flat|gouraud|phong`, `--shadows`, `--shadow-resolution N`,
// `--transparency-power P` and `--transparency-min T`.
#pragma once

#include "cli/Methods.h"

#include <CLI/CLI.hpp>

#include <string>

namespace sightline {

struct ShadingFlags {
    std::string mode = "phong";
    bool shadows = false;
    int shadowResolution = 1024;
    std::string transparencyPower; // empty: off (transmit as is)
    std::string transparencyMin;   // empty: 0
};

// Registers the flags on `cmd`; `flags` must outlive the parse.
void addShadingFlags(CLI::App& cmd, ShadingFlags& flags);

// Fills `options.shading`; throws InputError naming the flag for a bad value: a mode other
// than flat, gouraud or phong, a power that is not a finite number > 0, a minimum outside
// [0, 1].
void parseShadingFlags(const ShadingFlags& flags, MethodOptions& options);

} // namespace sightline

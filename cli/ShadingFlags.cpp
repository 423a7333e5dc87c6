// The image methods' shading flags: see ShadingFlags.h.
#include "cli/ShadingFlags.h"

#include "core/scene/SceneError.h"

#include <cmath>
#include <cstdlib>
#include <optional>

namespace sightline {

void addShadingFlags(CLI::App& cmd, ShadingFlags& flags) {
    cmd.add_option("--shading", flags.mode,
                   "image methods: flat (#37, face normal), gouraud (#38) or phong (#39, the "
                   "default)");
    cmd.add_flag("--shadows", flags.shadows, "image methods: #41 shadow Z-buffers (cube maps)");
    cmd.add_option("--shadow-resolution", flags.shadowResolution,
                   "texels along each shadow cube face's edge (default 1024)")
        ->check(CLI::Range(16, 8192));
    cmd.add_option("--transparency-power", flags.transparencyPower,
                   "image methods: #42's transparency t = tmin + (transmit - tmin)(1 - (1 - "
                   "|nz|)^P) (default off: t = transmit)");
    cmd.add_option("--transparency-min", flags.transparencyMin,
                   "tmin of --transparency-power, in [0, 1] (default 0)");
}

namespace {

std::optional<double> number(const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v)) {
        return std::nullopt;
    }
    return v;
}

} // namespace

void parseShadingFlags(const ShadingFlags& flags, MethodOptions& options) {
    const std::optional<ShadingMode> mode = shadingModeFromName(flags.mode);
    if (!mode) {
        throw InputError("--shading: '" + flags.mode + "' is not flat, gouraud or phong");
    }
    options.shading.mode = *mode;
    options.shading.shadows = flags.shadows;
    options.shading.shadowResolution = flags.shadowResolution;
    if (!flags.transparencyPower.empty()) {
        const std::optional<double> p = number(flags.transparencyPower);
        if (!p || !(*p > 0)) {
            throw InputError("--transparency-power: '" + flags.transparencyPower +
                             "' is not a finite number > 0");
        }
        options.shading.transparencyPower = *p;
    }
    if (!flags.transparencyMin.empty()) {
        const std::optional<double> t = number(flags.transparencyMin);
        if (!t || *t < 0 || *t > 1) {
            throw InputError("--transparency-min: '" + flags.transparencyMin +
                             "' is not a number in [0, 1]");
        }
        options.shading.transparencyMin = *t;
    }
}

} // namespace sightline

// The section plane of #32's "Замечание" (see ZBufferRenderer.h) for the scanline methods:
// a pixel's candidate is kept only where its world point p has n·p + d ≤ 0. Along the ray of
// raster (x, y) the point at depth z is eye + z·direction(x, y), so the plane's value there is
// s0 + z·(gx·x + gy·y + g0), set up once per frame.
#pragma once

#include "hsr/PolygonPipeline.h"

#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace sightline {

struct ScanlineSection {
    bool active = false;
    double s0 = 0, gx = 0, gy = 0, g0 = 0;

    // (a, b, c) must be finite and not zero; throws std::invalid_argument otherwise.
    static std::optional<std::array<double, 4>>
    normalised(const std::optional<std::array<double, 4>>& plane) {
        if (!plane) {
            return plane;
        }
        const auto& s = *plane;
        const double length = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        if (!(length > 0) || !std::isfinite(length) || !std::isfinite(s[3])) {
            throw std::invalid_argument("section plane: (a, b, c) must be finite and not zero");
        }
        return std::array<double, 4>{s[0] / length, s[1] / length, s[2] / length, s[3] / length};
    }

    static ScanlineSection along(const std::optional<std::array<double, 4>>& plane,
                                 const FilmMapping& film) {
        ScanlineSection out;
        if (!plane) {
            return out;
        }
        const auto& s = *plane;
        const Vec3d n(s[0], s[1], s[2]);
        out.active = true;
        out.s0 = glm::dot(n, film.eye) + s[3];
        const double nr = glm::dot(n, film.right), nu = glm::dot(n, film.up);
        out.gx = nr * film.kx;
        out.gy = nu * film.ky;
        out.g0 = glm::dot(n, film.forward) + nr * film.ox + nu * film.oy;
        return out;
    }
    // True where the point at depth z through (x, y) is cut away (in front of the plane).
    bool cuts(double x, double y, double z) const {
        return active && s0 + z * (gx * x + gy * y + g0) > 0;
    }
};

} // namespace sightline

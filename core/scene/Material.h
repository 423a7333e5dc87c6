// Surface description for the illumination model of #37 (and the recursive terms of #36/#42).
#pragma once

#include "core/math/Math.h"

#include <optional>
#include <string>

namespace sightline {

// A 3D checkerboard: cells of edge `size` in world space alternate between two colours.
struct CheckerPattern {
    Vec3d colors[2] = {Vec3d(0.9), Vec3d(0.1)};
    double size = 1;

    // `n` is the surface normal at p. A surface lying on a cell boundary (the floor y = 0 of
    // a checker with cells at integer y) would flip between two cells with every rounding
    // error of p; stepping a thousandth of a cell against the normal picks one side for good.
    const Vec3d& at(const Vec3d& p, const Vec3d& n) const { return colors[cell(p, n, size)]; }

    // Which of the two colours, 0 or 1; a template so the tracer's float hot path and double
    // references evaluate the very same formula.
    template <typename V>
    static int cell(const V& p, const V& n, typename V::value_type size) {
        using T = typename V::value_type;
        const V q = (p - n * (size * T(1e-3))) / size;
        // A tiny cell (size 1e-300) or a far point makes q huge or infinite, and converting
        // that to an integer is undefined behaviour: clamp first (NaN to the bound too). Past
        // 2^52 every double, and past 2^23 every float, is an even integer anyway.
        const auto index = [](T v) {
            constexpr T bound = T(1LL << 52);
            const T f = std::floor(v);
            return (long long)(!(f >= -bound) ? -bound : (f > bound ? bound : f));
        };
        const long long sum = index(q.x) + index(q.y) + index(q.z);
        return int(sum & 1);
    }
};

struct Material {
    std::string name;
    Vec3d color{1, 1, 1};
    double ka = 0.1;
    double kd = 0.7;
    double ks = 0;
    double shininess = 32;
    double reflect = 0;
    double transmit = 0;
    double ior = 1;
    std::optional<CheckerPattern> pattern; // replaces `color` where present

    Vec3d colorAt(const Vec3d& p, const Vec3d& n) const {
        return pattern ? pattern->at(p, n) : color;
    }
};

} // namespace sightline

// A ray o + t·d. Directions are unit length wherever the renderers create them, so t is a
// distance; the analytic intersectors do not rely on it.
#pragma once

#include "core/math/Interval.h"
#include "core/math/Math.h"

namespace sightline {

template <typename V>
struct RayT {
    V origin{0};
    V direction{0, 0, 1};

    V at(typename V::value_type t) const { return origin + t * direction; }
};

using Ray = RayT<Vec3f>;
using RayD = RayT<Vec3d>;

} // namespace sightline

// A closed range of ray parameters [min, max], as in Ray Tracing in One Weekend.
#pragma once

#include "core/math/Math.h"

namespace sightline {

template <typename T>
struct IntervalT {
    T min = std::numeric_limits<T>::infinity();
    T max = -std::numeric_limits<T>::infinity();

    constexpr IntervalT() = default;
    constexpr IntervalT(T lo, T hi) : min(lo), max(hi) {}

    constexpr bool empty() const { return !(min <= max); }
    constexpr bool contains(T t) const { return min <= t && t <= max; }
    // Strictly inside: used for ray extents, where the end points themselves are excluded.
    constexpr bool surrounds(T t) const { return min < t && t < max; }
    constexpr T size() const { return max - min; }
    constexpr IntervalT intersect(const IntervalT& o) const {
        return {min > o.min ? min : o.min, max < o.max ? max : o.max};
    }

    static constexpr IntervalT all() {
        return {-std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity()};
    }
    static constexpr IntervalT positive() { return {T(0), std::numeric_limits<T>::infinity()}; }
};

using Interval = IntervalT<float>;
using IntervalD = IntervalT<double>;

} // namespace sightline

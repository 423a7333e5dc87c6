// Real roots of a t² + b t + c = 0 without catastrophic cancellation: the root of larger
// magnitude from q = −(b + sign(b)·√disc)/2, the other as c/q (Numerical Recipes §5.6).
#pragma once

#include <cmath>
#include <utility>

namespace sightline {

// Returns false when there is no real root. Roots come back ordered, t0 ≤ t1; a linear
// equation (a = 0, b ≠ 0) gives its single root twice.
template <typename T>
bool solveQuadratic(T a, T b, T c, T& t0, T& t1) {
    if (a == T(0)) {
        if (b == T(0)) {
            return false;
        }
        t0 = t1 = -c / b;
        return true;
    }
    const T disc = b * b - T(4) * a * c;
    if (disc < T(0)) {
        return false;
    }
    const T root = std::sqrt(disc);
    const T q = b < T(0) ? T(-0.5) * (b - root) : T(-0.5) * (b + root);
    if (q == T(0)) {
        // b = 0 and disc = 0, so c = 0: the double root at the origin.
        t0 = t1 = T(0);
        return true;
    }
    t0 = q / a;
    t1 = c / q;
    if (t0 > t1) {
        std::swap(t0, t1);
    }
    return true;
}

} // namespace sightline

// #5, "choosing the step of the argument": curves drawn point by point with a step derived
// from the radius of curvature. Two consecutive points should subtend, from the centre of
// curvature, the angle θ = Δs/R with Δs = 1 pixel, i.e. θ = 1/R, where (notes)
//   y = f(x):          R = (1 + y'²)^{3/2} / |y''|
//   x = X(t), y = Y(t): R = (x'² + y'²)^{3/2} / |x'y'' - y'x''|
//   polar rho(phi):    R = (ρ² + ρ'²)^{3/2} / |ρ² + 2ρ'² - ρρ''|
// The tangent turns at the rate dψ/dt = (x'y'' - y'x'')/(x'² + y'²) = |r'|/R, so the
// parameter step that turns it by θ = 1/R is
//   Δt = θ / |dψ/dt| = (1/R)·(R/|r'|) = 1/|r'(t)|,
// the form used here: it needs no division by a curvature that vanishes at inflection points
// or on straight parts (R = ∞, θ = 0). |r'| is taken at the middle of the step (first guess
// Δt₀ = 1/|r'(t)|, then Δt = 1/|r'(t + Δt₀/2)|), so that a step's arc is 1 px to second order. A
// polar curve is converted to the parametric x = ρ(φ)cos φ, y = ρ(φ)sin φ, for which the parametric
// R equals the notes' polar R. Derivatives are central differences of the callbacks. Every sample
// is rounded to the nearest pixel (ties up, like the lines); when a step would leave a gap (the new
// pixel not 8-adjacent to the last one, e.g. where the derivative estimate is poor) it is halved,
// and a pixel equal to the last one is not plotted again.
#pragma once

#include "raster/Raster.h"

#include <functional>
#include <vector>

namespace sightline {

using CurveFunction = std::function<double(double)>;

// One sample: parameter, exact point, radius of curvature (+infinity where the curve is
// straight), θ = 1/R, and the parameter step Δt taken from here (0 at the last sample).
struct CurveSample {
    double t = 0;
    double x = 0;
    double y = 0;
    double R = 0;
    double theta = 0;
    double dt = 0;
};

constexpr std::size_t kMaxCurveSamples = 4'000'000;

// Draws (x(t), y(t)) for t from t0 to t1 (either order; t0 = t1 gives one pixel). Throws
// std::domain_error where a callback is not finite, or where the curve jumps (no step down to
// ~1e-12 of the parameter range keeps the pixels 8-adjacent), and std::length_error past
// kMaxCurveSamples samples.
void parametricCurve(const CurveFunction& x, const CurveFunction& y, double t0, double t1,
                     std::vector<Pixel>& out, std::vector<CurveSample>* trace = nullptr);

// Draws rho(phi), pole at the origin, for phi from phi0 to phi1 (radians).
void polarCurve(const CurveFunction& rho, double phi0, double phi1, std::vector<Pixel>& out,
                std::vector<CurveSample>* trace = nullptr);

inline std::vector<Pixel> parametricCurve(const CurveFunction& x, const CurveFunction& y, double t0,
                                          double t1) {
    std::vector<Pixel> out;
    parametricCurve(x, y, t0, t1, out);
    return out;
}

inline std::vector<Pixel> polarCurve(const CurveFunction& rho, double phi0, double phi1) {
    std::vector<Pixel> out;
    polarCurve(rho, phi0, phi1, out);
    return out;
}

} // namespace sightline

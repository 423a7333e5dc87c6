// Where one method overtakes another on a sweep (issue #14's crossover points): two ways, both
// reported because they answer different questions. The fitted crossing is where the two fitted
// power laws c₁·x^k₁ and c₂·x^k₂ meet, x* = (c₂/c₁)^(1/(k₁−k₂)): it smooths the noise of single
// points but is only as good as the fits (both must be trusted, r² >= 0.9). The measured
// crossings are where the sign of t₁ − t₂ changes between two neighbouring measured x, placed by
// linear interpolation of log t against log x between those two points: no model, but noisy.
#pragma once

#include "bench/Sweep.h"

#include <optional>
#include <vector>

namespace sightline {

// The x at which the fitted lines cross, or nullopt when either fit is not trusted or the
// exponents are equal (parallel lines on log-log axes).
std::optional<double> fittedCrossover(const PowerFit& a, const PowerFit& b);

// Every measured crossing of the series a and b over the same x (ascending, positive; times
// positive): for each i where (ta[i] − tb[i]) and (ta[i+1] − tb[i+1]) have opposite signs, the x
// where the log-log interpolants meet; where they are equal at a measured x, that x (once).
std::vector<double> measuredCrossovers(const std::vector<double>& x, const std::vector<double>& ta,
                                       const std::vector<double>& tb);

} // namespace sightline

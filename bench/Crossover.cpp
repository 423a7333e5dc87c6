#include "bench/Crossover.h"

#include <cmath>

namespace sightline {

std::optional<double> fittedCrossover(const PowerFit& a, const PowerFit& b) {
    if (!a.trusted() || !b.trusted() || a.k == b.k || !(a.c > 0) || !(b.c > 0)) {
        return std::nullopt;
    }
    // log c₁ + k₁·log x = log c₂ + k₂·log x.
    const double logX = (std::log(b.c) - std::log(a.c)) / (a.k - b.k);
    const double x = std::exp(logX);
    if (!std::isfinite(x) || !(x > 0)) {
        return std::nullopt;
    }
    return x;
}

std::vector<double> measuredCrossovers(const std::vector<double>& x, const std::vector<double>& ta,
                                       const std::vector<double>& tb) {
    std::vector<double> out;
    const std::size_t n = std::min(x.size(), std::min(ta.size(), tb.size()));
    // d = log ta − log tb: its sign says which method is faster.
    auto d = [&](std::size_t i) { return std::log(ta[i]) - std::log(tb[i]); };
    for (std::size_t i = 0; i < n; ++i) {
        if (!(x[i] > 0 && ta[i] > 0 && tb[i] > 0)) {
            return {};
        }
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const double d0 = d(i), d1 = d(i + 1);
        if (d0 == 0) {
            if (out.empty() || out.back() != x[i]) {
                out.push_back(x[i]);
            }
            continue;
        }
        if (d1 == 0) {
            out.push_back(x[i + 1]);
            continue;
        }
        if ((d0 < 0) != (d1 < 0)) {
            // d is linear in log x between the two points: its zero.
            const double u = d0 / (d0 - d1);
            const double lx = std::log(x[i]) + u * (std::log(x[i + 1]) - std::log(x[i]));
            out.push_back(std::exp(lx));
        }
    }
    if (n == 1 && d(0) == 0) {
        out.push_back(x[0]);
    }
    return out;
}

} // namespace sightline

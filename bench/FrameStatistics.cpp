#include "bench/FrameStatistics.h"

#include <algorithm>
#include <cmath>

namespace sightline {

double percentile(std::vector<double> values, double p) {
    if (values.empty()) {
        return 0;
    }
    std::sort(values.begin(), values.end());
    const double rank = p / 100.0 * double(values.size() - 1);
    const std::size_t lo = std::size_t(std::floor(rank));
    const std::size_t hi = std::min(values.size() - 1, lo + 1);
    const double frac = rank - double(lo);
    return values[lo] + (values[hi] - values[lo]) * frac;
}

FrameSummary summarize(const std::vector<double>& frameMs) {
    FrameSummary s;
    s.frames = int(frameMs.size());
    if (frameMs.empty()) {
        return s;
    }
    s.medianMs = percentile(frameMs, 50);
    s.p95Ms = percentile(frameMs, 95);
    s.p99Ms = percentile(frameMs, 99);
    s.maxMs = *std::max_element(frameMs.begin(), frameMs.end());
    s.fps = s.medianMs > 0 ? 1000.0 / s.medianMs : 0;
    const auto over = [&](double budget) {
        return double(std::count_if(frameMs.begin(), frameMs.end(),
                                    [&](double ms) { return ms > budget; })) /
               double(frameMs.size());
    };
    s.overBudget30 = over(kBudget30HzMs);
    s.overBudget25 = over(kBudget25HzMs);
    s.meets30 = s.medianMs <= kBudget30HzMs;
    s.meets25 = s.medianMs <= kBudget25HzMs;
    return s;
}

} // namespace sightline

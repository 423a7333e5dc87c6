#include "bench/FrameStatistics.h"

#include <algorithm>
#include <cmath>
#include <cstring>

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

namespace {

// The median over `frames` of what `value(frame, name)` gives for each name `names(frame)`
// lists, names in order of first appearance.
template <typename Names, typename Value>
std::vector<std::pair<std::string, double>> mediansByName(std::span<const FrameStats> frames,
                                                          Names&& names, Value&& value) {
    std::vector<std::pair<std::string, double>> out;
    std::vector<double> perFrame(frames.size());
    for (const FrameStats& f : frames) {
        for (const auto& item : names(f)) {
            const bool seen = std::any_of(out.begin(), out.end(),
                                          [&](const auto& o) { return o.first == item.name; });
            if (seen) {
                continue;
            }
            for (std::size_t i = 0; i < frames.size(); ++i) {
                perFrame[i] = value(frames[i], item.name);
            }
            out.emplace_back(item.name, percentile(perFrame, 50));
        }
    }
    return out;
}

} // namespace

MethodSummary summarizeMethod(std::span<const FrameStats> frames) {
    MethodSummary s;
    s.stageMs = mediansByName(
        frames, [](const FrameStats& f) { return f.stages(); },
        [](const FrameStats& f, const char* name) {
            for (const FrameStats::Stage& st : f.stages()) {
                if (std::strcmp(st.name, name) == 0) {
                    return st.ms;
                }
            }
            return 0.0;
        });
    s.counters = mediansByName(
        frames, [](const FrameStats& f) { return f.counters(); },
        [](const FrameStats& f, const char* name) { return double(f.count(name)); });
    for (const FrameStats& f : frames) {
        s.peakBytes = std::max(s.peakBytes, f.peakBytes);
    }
    return s;
}

} // namespace sightline

// Summary statistics of per-frame wall times against the 25–30 Hz budgets of #1.
#pragma once

#include "core/render/Renderer.h"

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace sightline {

constexpr double kBudget30HzMs = 1000.0 / 30.0; // 33.3 ms
constexpr double kBudget25HzMs = 1000.0 / 25.0; // 40 ms

struct FrameSummary {
    int frames = 0;
    double medianMs = 0;
    double p95Ms = 0;
    double p99Ms = 0;
    double maxMs = 0;
    double fps = 0;          // 1000 / median
    double overBudget30 = 0; // fraction of frames slower than 33.3 ms
    double overBudget25 = 0; // fraction of frames slower than 40 ms
    bool meets30 = false;    // median within 33.3 ms
    bool meets25 = false;    // median within 40 ms
};

// Percentile p in [0, 100] by linear interpolation between closest ranks (NumPy's default,
// "linear"): for sorted x of size n, rank r = p/100·(n − 1).
double percentile(std::vector<double> values, double p);

FrameSummary summarize(const std::vector<double>& frameMs);

// What a method reported about its frames (FrameStats): per stage and per counter the median
// over the frames (percentile 50 as above; a frame that did not report a name counts 0 for
// it), in the order the names first appear, and the largest peak bytes of any frame.
struct MethodSummary {
    std::vector<std::pair<std::string, double>> stageMs;
    std::vector<std::pair<std::string, double>> counters;
    std::uint64_t peakBytes = 0;
};
MethodSummary summarizeMethod(std::span<const FrameStats> frames);

} // namespace sightline

// Frame-time statistics, and the summary of what a method reported per frame, against values
// computed by hand.
#include "bench/FrameStatistics.h"

#include <gtest/gtest.h>

using namespace sightline;

TEST(FrameStatistics, PercentilesInterpolateBetweenClosestRanks) {
    // Sorted: 10 20 30 40 50. Rank p/100·(n−1): p50 → 2 → 30; p95 → 3.8 → 40 + 0.8·10 = 48;
    // p99 → 3.96 → 49.6; p0 and p100 are the extremes.
    const std::vector<double> v{50, 10, 40, 30, 20};
    EXPECT_DOUBLE_EQ(percentile(v, 50), 30);
    EXPECT_DOUBLE_EQ(percentile(v, 95), 48);
    EXPECT_DOUBLE_EQ(percentile(v, 99), 49.6);
    EXPECT_DOUBLE_EQ(percentile(v, 0), 10);
    EXPECT_DOUBLE_EQ(percentile(v, 100), 50);
    EXPECT_DOUBLE_EQ(percentile({7}, 95), 7);
    // Even count: the median is the mean of the middle two.
    EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 50), 2.5);
}

TEST(FrameStatistics, BudgetSharesAndVerdicts) {
    // Ten frames: four over 33.3 ms (34, 35, 41, 50), two of them over 40 ms.
    const std::vector<double> ms{20, 25, 30, 31, 32, 33, 34, 35, 41, 50};
    const FrameSummary s = summarize(ms);
    EXPECT_EQ(s.frames, 10);
    EXPECT_DOUBLE_EQ(s.medianMs, 32.5);
    EXPECT_DOUBLE_EQ(s.maxMs, 50);
    EXPECT_DOUBLE_EQ(s.overBudget30, 0.4);
    EXPECT_DOUBLE_EQ(s.overBudget25, 0.2);
    EXPECT_TRUE(s.meets30);
    EXPECT_TRUE(s.meets25);
    EXPECT_NEAR(s.fps, 1000.0 / 32.5, 1e-12);
    // A median of exactly 40 ms meets 25 Hz but not 30 Hz.
    const FrameSummary t = summarize({40, 40, 40});
    EXPECT_FALSE(t.meets30);
    EXPECT_TRUE(t.meets25);
    EXPECT_DOUBLE_EQ(t.overBudget25, 0.0);
}

TEST(FrameStatistics, MethodStagesAndCountersByMedianPeakByMaximum) {
    // Three frames, by hand: stage "clip" 3, 1, 2 ms (the third reported as 1.5 + 0.5) and
    // "shade" only in the second (4 ms: 0 elsewhere, median 0); counter "spans" 10, 30, 20,
    // "splits" only in the first (7: median 0); peak bytes 5, 9, 2.
    std::vector<FrameStats> frames(3);
    frames[0].addStageMs("clip", 3);
    frames[0].addCount("spans", 10);
    frames[0].addCount("splits", 7);
    frames[0].peakBytes = 5;
    frames[1].addStageMs("shade", 4);
    frames[1].addStageMs("clip", 1);
    frames[1].addCount("spans", 30);
    frames[1].peakBytes = 9;
    frames[2].addStageMs("clip", 1.5);
    frames[2].addStageMs("clip", 0.5);
    frames[2].addCount("spans", 20);
    frames[2].peakBytes = 2;
    const MethodSummary s = summarizeMethod(frames);
    ASSERT_EQ(s.stageMs.size(), 2u);
    EXPECT_EQ(s.stageMs[0].first, "clip"); // in order of first appearance
    EXPECT_DOUBLE_EQ(s.stageMs[0].second, 2);
    EXPECT_EQ(s.stageMs[1].first, "shade");
    EXPECT_DOUBLE_EQ(s.stageMs[1].second, 0);
    ASSERT_EQ(s.counters.size(), 2u);
    EXPECT_EQ(s.counters[0].first, "spans");
    EXPECT_DOUBLE_EQ(s.counters[0].second, 20);
    EXPECT_EQ(s.counters[1].first, "splits");
    EXPECT_DOUBLE_EQ(s.counters[1].second, 0);
    EXPECT_EQ(s.peakBytes, 9u);
    // Two frames: the median is the mean of the two.
    const MethodSummary two = summarizeMethod(std::span(frames).first(2));
    EXPECT_DOUBLE_EQ(two.stageMs[0].second, 2);   // (3 + 1) / 2
    EXPECT_DOUBLE_EQ(two.counters[0].second, 20); // (10 + 30) / 2
    EXPECT_DOUBLE_EQ(two.stageMs[1].second, 2);   // (0 + 4) / 2
    // No frames: nothing reported.
    const MethodSummary none = summarizeMethod({});
    EXPECT_TRUE(none.stageMs.empty());
    EXPECT_EQ(none.peakBytes, 0u);
}

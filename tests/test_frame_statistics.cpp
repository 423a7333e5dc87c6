// Frame-time statistics against values computed by hand.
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

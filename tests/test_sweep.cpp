// The complexity sweep (bench/Sweep.h): the power-law fit on synthetic timings t = c·N^k with
// seeded multiplicative noise must recover k; the budget search, the count series, the spec
// parser and the generated scenes against what their documentation promises.
#include "bench/Sweep.h"

#include "core/scene/SceneError.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sightline {
namespace {

TEST(Sweep, FitRecoversExactPowerLaws) {
    for (double k : {0.0, 0.33, 1.0, 1.5, 2.0}) {
        std::vector<double> n, t;
        for (double x : {100.0, 300.0, 1000.0, 3000.0, 10000.0}) {
            n.push_back(x);
            t.push_back(0.02 * std::pow(x, k));
        }
        const PowerFit fit = fitPowerLaw(n, t);
        EXPECT_EQ(fit.points, 5);
        EXPECT_NEAR(fit.k, k, 1e-12);
        EXPECT_NEAR(fit.c, 0.02, 1e-12);
        if (k > 0) {
            EXPECT_NEAR(fit.r2, 1, 1e-12);
            // The N where the fit reaches 33.3 ms: (33.3/0.02)^(1/k).
            EXPECT_NEAR(fit.countAt(1000.0 / 30), std::pow(1000.0 / 30 / 0.02, 1 / k),
                        1e-6 * std::pow(1000.0 / 30 / 0.02, 1 / k));
        }
    }
}

TEST(Sweep, FitRecoversExponentUnderNoise) {
    // t = c·N^k·e^ε with ε ~ N(0, 0.1²): over a wide range of N the slope's standard error is
    // about 0.1 / sqrt(Σ (log N − mean)²) ≈ 0.02 for 10 points over three decades; 0.1 is five
    // standard errors.
    std::mt19937 rng(1974);
    std::normal_distribution<double> noise(0, 0.1);
    std::uniform_real_distribution<double> kDist(0.2, 2.5), cDist(1e-4, 1.0);
    for (int trial = 0; trial < 2000; ++trial) {
        const double k = kDist(rng), c = cDist(rng);
        std::vector<double> n, t;
        for (int i = 0; i < 10; ++i) {
            const double x = 100 * std::pow(10.0, i / 3.0);
            n.push_back(x);
            t.push_back(c * std::pow(x, k) * std::exp(noise(rng)));
        }
        const PowerFit fit = fitPowerLaw(n, t);
        ASSERT_EQ(fit.points, 10);
        EXPECT_NEAR(fit.k, k, 0.1) << "trial " << trial;
        EXPECT_NEAR(std::log(fit.c), std::log(c), 0.5) << "trial " << trial;
        // Signal variance k²·var(log N) ≥ 0.04·4 against noise variance 0.01: r² well above ½.
        EXPECT_GT(fit.r2, 0.5);
        EXPECT_LE(fit.r2, 1.0);
    }
}

TEST(Sweep, FitHandPicked) {
    // Two points: the slope of the line through them, by hand: log(8/2)/log(400/100) = 1.
    const PowerFit two = fitPowerLaw({100, 400}, {2, 8});
    EXPECT_NEAR(two.k, 1, 1e-14);
    EXPECT_NEAR(two.c, 0.02, 1e-15);
    // Degenerate input: no fit.
    EXPECT_EQ(fitPowerLaw({100}, {2}).points, 0);
    EXPECT_EQ(fitPowerLaw({100, 100}, {2, 3}).points, 0);
    EXPECT_EQ(fitPowerLaw({100, 200}, {0, 3}).points, 0); // non-positive times are dropped
    EXPECT_EQ(PowerFit{}.countAt(10), 0);
}

TEST(Sweep, LargestWithinBudgetStopsAtTheFirstFailure) {
    EXPECT_EQ(largestWithin({100, 1000, 10000}, {5, 20, 50}, 1000.0 / 30), 1000);
    EXPECT_EQ(largestWithin({10000, 100, 1000}, {50, 5, 20}, 1000.0 / 30), 1000); // unsorted
    EXPECT_EQ(largestWithin({100, 1000, 10000}, {5, 40, 30}, 1000.0 / 30), 100);  // no comeback
    EXPECT_EQ(largestWithin({100, 1000}, {34, 1}, 1000.0 / 30), 0);
    EXPECT_EQ(largestWithin({100, 1000}, {1, 2}, 1000.0 / 30), 1000);
    EXPECT_EQ(largestWithin({}, {}, 1), 0);
}

TEST(Sweep, CountsAreGeometricAndEndAtHi) {
    const std::vector<long long> c = sweepCounts({100, 100000}, 3);
    const std::vector<long long> expected{100,  215,   464,   1000,  2154,
                                          4642, 10000, 21544, 46416, 100000};
    EXPECT_EQ(c, expected);
    EXPECT_EQ(sweepCounts({5, 5}, 3), std::vector<long long>{5});
    EXPECT_EQ(sweepCounts({1, 3}, 10), (std::vector<long long>{1, 2, 3}));
    for (const auto& n : sweepCounts({7, 123456}, 5)) {
        EXPECT_GE(n, 7);
        EXPECT_LE(n, 123456);
    }
}

TEST(Sweep, SpecParser) {
    const SweepRange r = parseSweepSpec("objects=100..100000");
    EXPECT_EQ(r.lo, 100);
    EXPECT_EQ(r.hi, 100000);
    for (const char* bad : {"objects=100", "objects=10..1", "objects=0..10", "triangles=1..2",
                            "objects=1..2x", "objects=1..100000000"}) {
        EXPECT_THROW(parseSweepSpec(bad), InputError) << bad;
    }
}

TEST(Sweep, GeneratedScenesHoldNObjectsInsideTheCube) {
    for (SweepGenerator g :
         {SweepGenerator::Spheres, SweepGenerator::Triangles, SweepGenerator::Polyhedra}) {
        const Scene s = generateSweepScene(g, 500, 64, 48);
        const std::size_t count =
            g == SweepGenerator::Triangles
                ? std::get<MeshShape>(s.objects.at(0).shape).mesh->triangleCount()
                : s.objects.size();
        EXPECT_EQ(count, 500u) << sweepGeneratorName(g);
        const Box3d extent = s.boundedExtent();
        // Centres in [−1, 1]³, sizes r = 0.6/∛500 ≈ 0.076 (triangles reach 1.5·r·√3).
        for (int a = 0; a < 3; ++a) {
            EXPECT_GE(extent.min[a], -1.0 - 0.2);
            EXPECT_LE(extent.max[a], 1.0 + 0.2);
        }
        // Deterministic for a seed.
        const Scene again = generateSweepScene(g, 500, 64, 48);
        EXPECT_EQ(again.boundedExtent().min, extent.min);
        EXPECT_EQ(parseSweepGenerator(sweepGeneratorName(g)), g);
    }
    const Scene spheres = generateSweepScene(SweepGenerator::Spheres, 1000, 64, 48);
    EXPECT_NEAR(std::get<SphereShape>(spheres.objects[0].shape).radius, 0.06, 1e-12);
    EXPECT_FALSE(parseSweepGenerator("cubes"));
}

} // namespace
} // namespace sightline

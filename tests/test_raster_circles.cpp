// #5 Bresenham circle, #2 midpoint circle and ellipse, against exact integer oracles:
// - circle: every pixel within 0.5 px of the circle, (R - 1/2)² <= x² + y² <= (R + 1/2)²
//   (times 4, in integers; for R = 0 just x² + y² <= 1/4), 8-connected, 8-way symmetric, no
//   pixel twice, and every column -R..R reached;
// - ellipse: the implicit-function error is at most half a pixel: the curve
//   b²x² + a²y² = a²b² passes through the pixel's square [x - 1/2, x + 1/2] x [y - 1/2, y + 1/2]
//   (the exact min and max of f over the square bracket 0, in integers); symmetric in both
//   axes, 8-connected, no pixel twice, every column -a..a and row -b..b reached.
#include "RasterLineOracles.h"

#include "raster/LineAlgorithms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace sightline {
namespace {

void expectCircle(const std::vector<Pixel>& pixels, Pixel c, int r, const char* name) {
    SCOPED_TRACE(testing::Message() << name << " R=" << r);
    ASSERT_FALSE(pixels.empty());
    const long long R = r;
    for (const Pixel& p : pixels) {
        const long long x = p.x - c.x, y = p.y - c.y;
        const long long d4 = 4 * (x * x + y * y);
        ASSERT_LE(d4, (2 * R + 1) * (2 * R + 1)) << "(" << x << "," << y << ") outside R+1/2";
        if (R > 0) {
            ASSERT_GE(d4, (2 * R - 1) * (2 * R - 1)) << "(" << x << "," << y << ") inside R-1/2";
        }
    }
    EXPECT_FALSE(test::hasDuplicates(pixels));
    EXPECT_TRUE(test::connected8(pixels));
    using P = Pixel;
    EXPECT_TRUE(test::symmetricUnder(pixels, c, [](P p) { return P{p.y, p.x}; }));
    EXPECT_TRUE(test::symmetricUnder(pixels, c, [](P p) { return P{-p.x, p.y}; }));
    EXPECT_TRUE(test::symmetricUnder(pixels, c, [](P p) { return P{p.x, -p.y}; }));
    std::set<int> columns;
    for (const Pixel& p : pixels) {
        columns.insert(p.x - c.x);
    }
    EXPECT_EQ(columns.size(), static_cast<std::size_t>(2 * r + 1));
}

TEST(RasterCircle, RadiusZeroAndOne) {
    for (const CircleAlgorithm a : allCircleAlgorithms()) {
        EXPECT_EQ(drawCircle(a, {5, -2}, 0), (std::vector<Pixel>{{5, -2}})) << algorithmName(a);
        const auto one = drawCircle(a, {5, -2}, 1);
        EXPECT_EQ(std::set<Pixel>(one.begin(), one.end()),
                  (std::set<Pixel>{{5, -1}, {6, -2}, {5, -3}, {4, -2}}))
            << algorithmName(a);
        expectCircle(one, {5, -2}, 1, "r1");
    }
    EXPECT_THROW(bresenhamCircle({0, 0}, -1), std::invalid_argument);
    EXPECT_THROW(midpointCircle({0, 0}, -1), std::invalid_argument);
}

TEST(RasterCircle, BresenhamTraceFollowsTheNotes) {
    // R = 3 by hand: Δ_1 = 2(1 - R) = -4 < 0, δ = 2(Δ + y) - 1 = -3 <= 0 -> horizontal;
    // Δ = -4 + 2·1 + 1 = -1, δ = 3 > 0 -> diagonal; Δ = -1 + 2·2 - 2·2 + 2 = 1 > 0,
    // δ' = 2(1 - 2) - 1 = -3 <= 0 -> diagonal (to (3, 1), past the octant).
    std::vector<Pixel> pixels;
    std::vector<BresenhamCircleStep> steps;
    bresenhamCircle({0, 0}, 3, pixels, &steps);
    ASSERT_EQ(steps.size(), 3u);
    EXPECT_EQ(steps[0].Delta, -4);
    EXPECT_TRUE(steps[0].hasDelta);
    EXPECT_EQ(steps[0].delta, -3);
    EXPECT_EQ(steps[0].step, CircleStepKind::Horizontal);
    EXPECT_EQ(steps[1].Delta, -1);
    EXPECT_EQ(steps[1].delta, 3);
    EXPECT_EQ(steps[1].step, CircleStepKind::Diagonal);
    EXPECT_EQ(steps[2].Delta, 1);
    EXPECT_FALSE(steps[2].hasDelta);
    EXPECT_TRUE(steps[2].hasDeltaPrime);
    EXPECT_EQ(steps[2].deltaPrime, -3);
    EXPECT_EQ((Pixel{steps[2].x, steps[2].y}), (Pixel{2, 2}));
    // Δ is the diagonal pixel's residual (x + 1)² + (y - 1)² - R² at every step.
    steps.clear();
    bresenhamCircle({0, 0}, 97, pixels, &steps);
    for (const auto& s : steps) {
        const long long x = s.x, y = s.y;
        ASSERT_EQ(s.Delta, (x + 1) * (x + 1) + (y - 1) * (y - 1) - 97 * 97);
    }
}

TEST(RasterCircle, MidpointTraceIsTheMidpointValue) {
    std::vector<Pixel> pixels;
    std::vector<MidpointStep> steps;
    midpointCircle({0, 0}, 53, pixels, &steps);
    for (const auto& s : steps) {
        const double x = s.x + 1, y = s.y - 0.5;
        ASSERT_DOUBLE_EQ(s.f, x * x + y * y - 53.0 * 53.0);
        ASSERT_EQ(s.step, s.f < 0 ? 'A' : 'B');
    }
}

TEST(RasterCircle, EveryRadiusUpTo400AndRandomCentres) {
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> coord(-1000, 1000);
    for (int r = 0; r <= 400; ++r) {
        const Pixel c{coord(rng), coord(rng)};
        expectCircle(bresenhamCircle(c, r), c, r, "bresenham");
        expectCircle(midpointCircle(c, r), c, r, "midpoint");
        if (::testing::Test::HasFailure()) {
            return;
        }
    }
}

TEST(RasterCircle, RandomCentresAndRadii) {
    std::mt19937 rng(21);
    std::uniform_int_distribution<int> coord(-100000, 100000), radius(0, 60);
    for (int i = 0; i < 3000; ++i) {
        const Pixel c{coord(rng), coord(rng)};
        const int r = radius(rng);
        expectCircle(bresenhamCircle(c, r), c, r, "bresenham");
        expectCircle(midpointCircle(c, r), c, r, "midpoint");
        if (::testing::Test::HasFailure()) {
            return;
        }
    }
}

TEST(RasterCircle, RandomLargeRadii) {
    std::mt19937 rng(8);
    std::uniform_int_distribution<int> radius(401, 16384);
    for (int i = 0; i < 8; ++i) {
        const int r = radius(rng);
        expectCircle(bresenhamCircle({0, 0}, r), {0, 0}, r, "bresenham");
        expectCircle(midpointCircle({0, 0}, r), {0, 0}, r, "midpoint");
    }
}

// The ellipse oracle (see the file comment), with the exact integer min and max of
// 4f = b²(2x)² + a²(2y)² - 4a²b² over the pixel's square.
void expectEllipse(const std::vector<Pixel>& pixels, Pixel c, int aIn, int bIn) {
    SCOPED_TRACE(testing::Message() << "a=" << aIn << " b=" << bIn);
    const long long a2 = static_cast<long long>(aIn) * aIn;
    const long long b2 = static_cast<long long>(bIn) * bIn;
    for (const Pixel& p : pixels) {
        const long long x = std::llabs(p.x - c.x), y = std::llabs(p.y - c.y);
        const long long minX = x == 0 ? 0 : (2 * x - 1) * (2 * x - 1);
        const long long minY = y == 0 ? 0 : (2 * y - 1) * (2 * y - 1);
        const long long maxX = (2 * x + 1) * (2 * x + 1), maxY = (2 * y + 1) * (2 * y + 1);
        const long long target = 4 * a2 * b2;
        ASSERT_LE(b2 * minX + a2 * minY, target) << "(" << x << "," << y << ") outside by > 1/2";
        ASSERT_GE(b2 * maxX + a2 * maxY, target) << "(" << x << "," << y << ") inside by > 1/2";
    }
    EXPECT_FALSE(test::hasDuplicates(pixels));
    EXPECT_TRUE(test::connected8(pixels));
    using P = Pixel;
    EXPECT_TRUE(test::symmetricUnder(pixels, c, [](P p) { return P{-p.x, p.y}; }));
    EXPECT_TRUE(test::symmetricUnder(pixels, c, [](P p) { return P{p.x, -p.y}; }));
    std::set<int> columns, rows;
    for (const Pixel& p : pixels) {
        columns.insert(p.x - c.x);
        rows.insert(p.y - c.y);
    }
    EXPECT_EQ(columns.size(), static_cast<std::size_t>(2 * aIn + 1));
    EXPECT_EQ(rows.size(), static_cast<std::size_t>(2 * bIn + 1));
}

TEST(RasterEllipse, VeryFlatAndVeryTall) {
    for (const auto& [a, b] : {std::pair{40, 1}, std::pair{1, 40}, std::pair{100, 2},
                               std::pair{2, 100}, std::pair{300, 1}, std::pair{1, 300}}) {
        const auto p = midpointEllipse({3, 4}, a, b);
        expectEllipse(p, {3, 4}, a, b);
    }
    // a = 40, b = 1: the tips (±40, 0) are reached on the axis row.
    const auto flat = midpointEllipse({0, 0}, 40, 1);
    const std::set<Pixel> s(flat.begin(), flat.end());
    EXPECT_EQ(s.count({40, 0}), 1u);
    EXPECT_EQ(s.count({-40, 0}), 1u);
    EXPECT_EQ(s.count({0, 1}), 1u);
}

TEST(RasterEllipse, Degenerate) {
    EXPECT_EQ(midpointEllipse({1, 1}, 0, 0), (std::vector<Pixel>{{1, 1}}));
    const auto h = midpointEllipse({0, 0}, 3, 0);
    EXPECT_EQ(std::set<Pixel>(h.begin(), h.end()),
              (std::set<Pixel>{{-3, 0}, {-2, 0}, {-1, 0}, {0, 0}, {1, 0}, {2, 0}, {3, 0}}));
    const auto v = midpointEllipse({0, 0}, 0, 2);
    EXPECT_EQ(std::set<Pixel>(v.begin(), v.end()),
              (std::set<Pixel>{{0, -2}, {0, -1}, {0, 0}, {0, 1}, {0, 2}}));
    EXPECT_THROW(midpointEllipse({0, 0}, -1, 2), std::invalid_argument);
    EXPECT_THROW(midpointEllipse({0, 0}, 2, kMaxEllipseAxis + 1), std::invalid_argument);
}

TEST(RasterEllipse, CircleCaseMeetsTheCircleOracle) {
    for (int r = 0; r <= 200; ++r) {
        expectCircle(midpointEllipse({0, 0}, r, r), {0, 0}, r, "ellipse a=b");
    }
}

TEST(RasterEllipse, TraceRegionsAndMidpointValues) {
    std::vector<Pixel> pixels;
    std::vector<MidpointStep> steps;
    const long long a = 30, b = 11;
    midpointEllipse({0, 0}, int(a), int(b), pixels, &steps);
    int region = 1;
    for (const auto& s : steps) {
        ASSERT_GE(s.region == 0 ? 3 : s.region, region) << "regions run I, II, tail";
        region = s.region == 0 ? 3 : s.region;
        const double x = s.x, y = s.y;
        if (s.region == 1) {
            // f at (x + 1, y - 1/2), and region I holds while the curve's slope at column
            // x + 1 is above -1: b²X < a²Y at the curve point (X, Y) = (x + 1, b·sqrt(...)).
            EXPECT_DOUBLE_EQ(s.f, b * b * (x + 1) * (x + 1) + a * a * (y - 0.5) * (y - 0.5) -
                                      a * a * b * b);
            const double X = x + 1, Y = double(b) * std::sqrt(1 - X * X / double(a * a));
            EXPECT_LT(b * b * X, a * a * Y);
        } else if (s.region == 2) {
            EXPECT_DOUBLE_EQ(s.f, b * b * (x + 0.5) * (x + 0.5) + a * a * (y - 1) * (y - 1) -
                                      a * a * b * b);
        }
    }
    EXPECT_EQ(steps.front().x, 0);
    EXPECT_EQ(steps.front().y, b);
    EXPECT_EQ(steps.back().x, a);
    EXPECT_EQ(steps.back().y, 0);
}

TEST(RasterEllipse, RandomAxes) {
    std::mt19937 rng(17);
    std::uniform_int_distribution<int> axis(0, 150);
    std::uniform_int_distribution<int> thin(0, 3);
    for (int i = 0; i < 3000; ++i) {
        int a = axis(rng), b = axis(rng);
        if (i % 4 == 1) {
            b = thin(rng);
        } else if (i % 4 == 2) {
            a = thin(rng);
        }
        expectEllipse(midpointEllipse({0, 0}, a, b), {0, 0}, a, b);
        if (::testing::Test::HasFailure()) {
            return;
        }
    }
}

} // namespace
} // namespace sightline

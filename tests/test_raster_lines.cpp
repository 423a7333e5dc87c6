// The line algorithms of #3 and #4 against the exact nearest pixel per step column/row
// (integer arithmetic in RasterLineOracles.h, ties to the larger minor coordinate), plus
// endpoints exact, 8-connected, no pixel twice, and the direction symmetry each one states.
// The float variants (DDA, simple Bresenham) may differ from the oracle only at exact ties,
// where the two candidate pixels are equally near and the accumulated float error of the
// increment decides; everywhere else the distance to the decision threshold is at least
// 1/(2·major span), far beyond that error.
#include "RasterLineOracles.h"

#include "raster/LineAlgorithms.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace sightline {
namespace {

using test::exactLine;

std::string describe(Pixel from, Pixel to) {
    return "(" + std::to_string(from.x) + "," + std::to_string(from.y) + ")->(" +
           std::to_string(to.x) + "," + std::to_string(to.y) + ")";
}

// The oracle's checks; `tiesFree` lets a tie column take the pixel one below on the minor axis.
void expectExactLine(const std::vector<Pixel>& pixels, Pixel from, Pixel to, bool tiesFree,
                     const std::string& name) {
    const auto exact = exactLine(from, to);
    SCOPED_TRACE(name + " " + describe(from, to));
    ASSERT_EQ(pixels.size(), exact.size());
    EXPECT_EQ(pixels.front(), from);
    EXPECT_EQ(pixels.back(), to);
    const bool xMajor = std::abs(to.x - from.x) >= std::abs(to.y - from.y);
    for (std::size_t k = 0; k < pixels.size(); ++k) {
        const Pixel want = exact[k].pixel;
        if (pixels[k] == want) {
            continue;
        }
        const Pixel below = xMajor ? Pixel{want.x, want.y - 1} : Pixel{want.x - 1, want.y};
        if (tiesFree && exact[k].tie && pixels[k] == below) {
            continue;
        }
        ADD_FAILURE() << "step " << k << ": got (" << pixels[k].x << "," << pixels[k].y
                      << "), exact nearest (" << want.x << "," << want.y << ")"
                      << (exact[k].tie ? " (tie)" : "");
        return;
    }
    for (std::size_t k = 1; k < pixels.size(); ++k) {
        ASSERT_TRUE(test::adjacent8(pixels[k - 1], pixels[k])) << "gap or repeat at step " << k;
    }
    EXPECT_FALSE(test::hasDuplicates(pixels));
}

void expectAllOctantAlgorithms(Pixel from, Pixel to) {
    expectExactLine(ddaLine(from, to), from, to, true, "dda");
    expectExactLine(bresenhamLine(from, to), from, to, false, "bresenham");
    if (isFirstOctant(from, to)) {
        expectExactLine(bresenhamFloatLine(from, to), from, to, true, "bresenham-float");
        expectExactLine(bresenhamIntLine(from, to), from, to, false, "bresenham-int");
    }
}

TEST(RasterLines, HandComputedFirstOctant) {
    // m = 2/5: y = 0, 0.4, 0.8, 1.2, 1.6, 2 -> 0, 0, 1, 1, 2, 2.
    const std::vector<Pixel> want{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}, {5, 2}};
    for (const LineAlgorithm a : allLineAlgorithms()) {
        EXPECT_EQ(drawLine(a, {0, 0}, {5, 2}), want) << algorithmName(a);
    }
    // m = 1/2: the middle column is a tie, which goes up.
    EXPECT_EQ(bresenhamLine({0, 0}, {2, 1}), (std::vector<Pixel>{{0, 0}, {1, 1}, {2, 1}}));
    EXPECT_EQ(bresenhamIntLine({0, 0}, {2, 1}), (std::vector<Pixel>{{0, 0}, {1, 1}, {2, 1}}));
}

TEST(RasterLines, TraceHoldsTheNotesErrors) {
    // #4: ē_0 = 2Δy - Δx = -1, then +2Δy = +4 or +2Δy - 2Δx = -6.
    std::vector<Pixel> pixels;
    std::vector<BresenhamIntStep> steps;
    bresenhamIntLine({0, 0}, {5, 2}, pixels, &steps);
    std::vector<long long> e;
    for (const auto& s : steps) {
        e.push_back(s.e);
    }
    EXPECT_EQ(e, (std::vector<long long>{-1, 3, -3, 1, -5, -1}));
    // The float error of the simple algorithm is ē/(2Δx) + 1/2: m, 2m, 3m - 1, ...
    std::vector<BresenhamFloatStep> fsteps;
    pixels.clear();
    bresenhamFloatLine({0, 0}, {5, 2}, pixels, &fsteps);
    const double want[] = {0.4, 0.8, 0.2, 0.6, 0.0, 0.4};
    ASSERT_EQ(fsteps.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_NEAR(fsteps[i].e, want[i], 1e-12) << i;
    }
    // DDA: the float coordinates before rounding.
    std::vector<DdaStep> dsteps;
    pixels.clear();
    ddaLine({0, 0}, {5, 2}, pixels, &dsteps);
    ASSERT_EQ(dsteps.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_DOUBLE_EQ(dsteps[i].xf, double(i));
        EXPECT_NEAR(dsteps[i].yf, 0.4 * double(i), 1e-12);
    }
}

TEST(RasterLines, ZeroLength) {
    for (const LineAlgorithm a : allLineAlgorithms()) {
        EXPECT_EQ(drawLine(a, {3, -4}, {3, -4}), (std::vector<Pixel>{{3, -4}})) << algorithmName(a);
    }
}

TEST(RasterLines, HorizontalVerticalDiagonal) {
    const Pixel c{10, -7};
    for (const int len : {1, 2, 9, 100}) {
        for (const Pixel d :
             {Pixel{len, 0}, Pixel{-len, 0}, Pixel{0, len}, Pixel{0, -len}, Pixel{len, len},
              Pixel{-len, len}, Pixel{len, -len}, Pixel{-len, -len}}) {
            const Pixel to{c.x + d.x, c.y + d.y};
            expectAllOctantAlgorithms(c, to);
            // Straight runs: every step moves by exactly (sign dx, sign dy).
            const auto p = bresenhamLine(c, to);
            for (std::size_t k = 0; k < p.size(); ++k) {
                EXPECT_EQ(p[k].x, c.x + int(k) * (d.x > 0 ? 1 : d.x < 0 ? -1 : 0));
                EXPECT_EQ(p[k].y, c.y + int(k) * (d.y > 0 ? 1 : d.y < 0 ? -1 : 0));
            }
        }
    }
}

TEST(RasterLines, AllEightOctants) {
    const Pixel c{-3, 5};
    for (const Pixel d :
         {Pixel{7, 3}, Pixel{3, 7}, Pixel{-3, 7}, Pixel{-7, 3}, Pixel{-7, -3}, Pixel{-3, -7},
          Pixel{3, -7}, Pixel{7, -3}, Pixel{8, 3}, Pixel{2, 9}, Pixel{-12, 5}, Pixel{6, -4}}) {
        expectAllOctantAlgorithms(c, {c.x + d.x, c.y + d.y});
    }
}

TEST(RasterLines, SimpleVariantsRejectOtherOctants) {
    for (const Pixel to : {Pixel{3, 7}, Pixel{-7, 3}, Pixel{7, -3}, Pixel{-1, 0}, Pixel{0, 1}}) {
        EXPECT_FALSE(isFirstOctant({0, 0}, to));
        EXPECT_THROW(bresenhamFloatLine({0, 0}, to), std::invalid_argument);
        EXPECT_THROW(bresenhamIntLine({0, 0}, to), std::invalid_argument);
        EXPECT_FALSE(lineAlgorithmAccepts(LineAlgorithm::BresenhamInt, {0, 0}, to));
        EXPECT_TRUE(lineAlgorithmAccepts(LineAlgorithm::Bresenham, {0, 0}, to));
    }
}

// The general algorithm's guarantee: B->A is A->B reversed, pixel for pixel, ties included
// (they go to the larger minor coordinate whichever way the line is drawn). The DDA rounds
// half up in absolute coordinates too, so it reverses exactly except at float-decided ties.
TEST(RasterLines, BothDirections) {
    std::mt19937 rng(41);
    std::uniform_int_distribution<int> coord(-60, 60);
    int ties = 0;
    for (int i = 0; i < 3000; ++i) {
        const Pixel a{coord(rng), coord(rng)};
        const Pixel b = i % 4 == 0 ? Pixel{a.x + 2 * (coord(rng) / 2), a.y + coord(rng) / 2 * 1}
                                   : Pixel{coord(rng), coord(rng)};
        auto forward = bresenhamLine(a, b);
        auto backward = bresenhamLine(b, a);
        std::reverse(backward.begin(), backward.end());
        ASSERT_EQ(forward, backward) << describe(a, b);
        for (const auto& s : exactLine(a, b)) {
            ties += s.tie ? 1 : 0;
        }
        auto ddaBack = ddaLine(b, a);
        std::reverse(ddaBack.begin(), ddaBack.end());
        expectExactLine(ddaBack, a, b, true, "dda reversed");
    }
    EXPECT_GT(ties, 100) << "the random set must exercise ties";
}

TEST(RasterLines, RandomAgainstExactNearestPixel) {
    std::mt19937 rng(2026);
    std::uniform_int_distribution<int> coord(-300, 300);
    std::uniform_int_distribution<int> far(-1000000, 1000000);
    std::uniform_int_distribution<int> shortSpan(-40, 40);
    for (int i = 0; i < 4000; ++i) {
        Pixel a{coord(rng), coord(rng)};
        Pixel b{coord(rng), coord(rng)};
        if (i % 5 == 0) { // far from the origin: the float variants accumulate on big values
            a = {far(rng), far(rng)};
            b = {a.x + shortSpan(rng), a.y + shortSpan(rng)};
        }
        expectExactLine(ddaLine(a, b), a, b, true, "dda");
        expectExactLine(bresenhamLine(a, b), a, b, false, "bresenham");
        if (::testing::Test::HasFailure()) {
            return;
        }
    }
}

TEST(RasterLines, RandomFirstOctantSimpleVariants) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> coord(-500, 500);
    std::uniform_int_distribution<int> span(0, 400);
    for (int i = 0; i < 4000; ++i) {
        const Pixel a{coord(rng), coord(rng)};
        const int dx = span(rng);
        const int dy = std::uniform_int_distribution<int>(0, dx)(rng);
        const Pixel b{a.x + dx, a.y + dy};
        expectExactLine(bresenhamFloatLine(a, b), a, b, true, "bresenham-float");
        expectExactLine(bresenhamIntLine(a, b), a, b, false, "bresenham-int");
        // The integer error is the float one scaled, ē = 2Δx(e - 1/2), relative to each one's
        // own row: y + e (the line's height at the next column) agrees, ties decided either way.
        std::vector<Pixel> p;
        std::vector<BresenhamFloatStep> fs;
        std::vector<BresenhamIntStep> is;
        bresenhamFloatLine(a, b, p, &fs);
        bresenhamIntLine(a, b, p, &is);
        ASSERT_EQ(fs.size(), is.size());
        for (std::size_t k = 0; k < fs.size(); ++k) {
            const double floatHeight = 2.0 * dx * (fs[k].e - 0.5 + fs[k].y);
            const double intHeight = double(is[k].e) + 2.0 * dx * is[k].y;
            ASSERT_NEAR(floatHeight, intHeight, 1e-9 * (dx + 1)) << k;
        }
        if (::testing::Test::HasFailure()) {
            return;
        }
    }
}

TEST(RasterLines, AppendsWithoutClearing) {
    std::vector<Pixel> out{{99, 99}};
    bresenhamLine({0, 0}, {2, 0}, out);
    EXPECT_EQ(out, (std::vector<Pixel>{{99, 99}, {0, 0}, {1, 0}, {2, 0}}));
}

TEST(RasterLines, NamesRoundTrip) {
    for (const LineAlgorithm a : allLineAlgorithms()) {
        EXPECT_EQ(parseLineAlgorithm(algorithmName(a)), a);
    }
    for (const AaLineAlgorithm a : allAaLineAlgorithms()) {
        EXPECT_EQ(parseAaLineAlgorithm(algorithmName(a)), a);
    }
    for (const CircleAlgorithm a : allCircleAlgorithms()) {
        EXPECT_EQ(parseCircleAlgorithm(algorithmName(a)), a);
    }
    EXPECT_FALSE(parseLineAlgorithm("wu").has_value());
    EXPECT_EQ(allLineAlgorithms().size(), 4u);
}

} // namespace
} // namespace sightline

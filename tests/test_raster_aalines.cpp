// #12, antialiased lines, against analytic area references.
// - bresenham-aa follows the notes' model: one pixel per step column, intensity S = the area
//   of the pixel square below the line counted as mean height over the column (S = y_i + m/2).
//   Reference 1, the same model in closed form with exact integers: in the first-octant frame
//   step k lights row v_k = floor(k·m + 1/2) with S_k = frac(k·m + 1/2) (tolerance 1e-12: one
//   division). Reference 2, the true area of the pixel square below the infinite line
//   (the same clip): the notes' model differs from it only by the triangle of the line beyond
//   the row's top or bottom edge inside the column, at most (m/2)²/(2m) = m/8 (tolerance).
// - supersample: reference = exact area of the pixel square inside the width-1 rectangle
//   (square caps), by clipping the rectangle to the pixel square (checked against Boost.Geometry).
//   Tolerance 3/n for n x n subsamples: per subsample column the rectangle ∩ pixel is one interval
//   whose count differs from its length by < 1 sample (≤ 1/n in all), and the midpoint rule across
//   columns errs by ≤ (1/n)·total variation of the interval length, ≤ 2/n for a convex region.
#include "RasterLineOracles.h"

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include "raster/LineAlgorithms.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace sightline {
namespace {

using test::Vec;

struct Frame {
    long long du, dv;
    int sx, sy;
    bool exchange;
};

Frame reducedFrame(Pixel from, Pixel to) {
    Frame f{std::llabs(static_cast<long long>(to.x) - from.x),
            std::llabs(static_cast<long long>(to.y) - from.y), to.x >= from.x ? 1 : -1,
            to.y >= from.y ? 1 : -1, false};
    if (f.dv > f.du) {
        std::swap(f.du, f.dv);
        f.exchange = true;
    }
    return f;
}

void expectNotesModel(Pixel from, Pixel to) {
    SCOPED_TRACE(testing::Message()
                 << "(" << from.x << "," << from.y << ")->(" << to.x << "," << to.y << ")");
    const auto got = bresenhamAaLine(from, to);
    const Frame f = reducedFrame(from, to);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(f.du + 1));
    if (f.du == 0) {
        EXPECT_EQ(got[0].x, from.x);
        EXPECT_EQ(got[0].y, from.y);
        EXPECT_DOUBLE_EQ(got[0].intensity, 0.5);
        return;
    }
    const double m = double(f.dv) / double(f.du);
    // The true area below the line v = m·u (reduced frame, start pixel centred on 0).
    const double big = 4.0 * double(f.du) + 8;
    const std::vector<Vec> below{
        {-big, -2 * big}, {big, -2 * big}, {big, m * big}, {-big, -m * big}};
    for (long long k = 0; k <= f.du; ++k) {
        const long long num = 2 * k * f.dv + f.du;
        const long long v = test::floorDiv(num, 2 * f.du);
        const double S = double(test::floorMod(num, 2 * f.du)) / double(2 * f.du);
        const long long u = k;
        const int x = int(from.x + f.sx * (f.exchange ? v : u));
        const int y = int(from.y + f.sy * (f.exchange ? u : v));
        const auto& p = got[static_cast<std::size_t>(k)];
        ASSERT_EQ(p.x, x) << "step " << k;
        ASSERT_EQ(p.y, y) << "step " << k;
        ASSERT_NEAR(p.intensity, S, 1e-12) << "step " << k;
        const double area = test::convexBoxArea(below, double(u) - 0.5, double(v) - 0.5,
                                                double(u) + 0.5, double(v) + 0.5);
        ASSERT_NEAR(p.intensity, area, m / 8 + 1e-9) << "step " << k << " (true area)";
    }
}

// The area oracle itself against Boost.Geometry on random rotated rectangles (generic
// positions: Boost mishandles edges through box corners, which the clip does not care about).
TEST(RasterAaLines, AreaOracleAgreesWithBoostGeometry) {
    namespace bg = boost::geometry;
    using P = bg::model::d2::point_xy<double>;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> pos(-2, 3), ang(0, 6.283185307179586), len(0, 4);
    for (int i = 0; i < 2000; ++i) {
        const double cx = pos(rng), cy = pos(rng), a = ang(rng), l = len(rng), w = 0.5;
        const double ux = std::cos(a), uy = std::sin(a);
        const std::vector<Vec> rect{{cx - w * ux + w * uy, cy - w * uy - w * ux},
                                    {cx + l * ux + w * uy, cy + l * uy - w * ux},
                                    {cx + l * ux - w * uy, cy + l * uy + w * ux},
                                    {cx - w * ux - w * uy, cy - w * uy + w * ux}};
        bg::model::polygon<P, false, true> poly;
        for (const Vec& v : rect) {
            bg::append(poly.outer(), P(v.x, v.y));
        }
        bg::append(poly.outer(), P(rect[0].x, rect[0].y));
        const bg::model::box<P> box(P(0, 0), P(1, 1));
        std::vector<bg::model::polygon<P, false, true>> parts;
        bg::intersection(box, poly, parts);
        double area = 0;
        for (const auto& part : parts) {
            area += bg::area(part);
        }
        ASSERT_NEAR(test::convexBoxArea(rect, 0, 0, 1, 1), area, 1e-9) << i;
    }
}

TEST(RasterAaLines, NotesRecurrenceByHand) {
    // m = 2/5: S_0 = 1/2, +m -> 0.9, 0.9 + 0.4 >= 1 -> 0.9 - 0.6 = 0.3, 0.7, 0.1, 0.5.
    const auto p = bresenhamAaLine({0, 0}, {5, 2});
    const double want[] = {0.5, 0.9, 0.3, 0.7, 0.1, 0.5};
    const int wantY[] = {0, 0, 1, 1, 2, 2};
    ASSERT_EQ(p.size(), 6u);
    for (int i = 0; i < 6; ++i) {
        EXPECT_EQ(p[i].x, i);
        EXPECT_EQ(p[i].y, wantY[i]);
        EXPECT_NEAR(p[i].intensity, want[i], 1e-15);
    }
}

TEST(RasterAaLines, EdgeCases) {
    for (const Pixel to :
         {Pixel{0, 0}, Pixel{9, 0}, Pixel{-9, 0}, Pixel{0, 9}, Pixel{0, -9}, Pixel{9, 9},
          Pixel{-9, 9}, Pixel{9, -9}, Pixel{-9, -9}, Pixel{7, 3}, Pixel{3, 7}, Pixel{-3, 7},
          Pixel{-7, 3}, Pixel{-7, -3}, Pixel{-3, -7}, Pixel{3, -7}, Pixel{7, -3}}) {
        expectNotesModel({2, 1}, {2 + to.x, 1 + to.y});
    }
    // Horizontal: the line halves every pixel.
    for (const auto& p : bresenhamAaLine({0, 0}, {6, 0})) {
        EXPECT_DOUBLE_EQ(p.intensity, 0.5);
    }
}

TEST(RasterAaLines, RowsAreBresenhamsInTheFirstOctant) {
    std::mt19937 rng(12);
    std::uniform_int_distribution<int> span(0, 200);
    for (int i = 0; i < 2000; ++i) {
        const int dx = span(rng);
        const int dy = std::uniform_int_distribution<int>(0, dx)(rng);
        const auto aa = bresenhamAaLine({1, 2}, {1 + dx, 2 + dy});
        const auto plain = bresenhamIntLine({1, 2}, {1 + dx, 2 + dy});
        ASSERT_EQ(aa.size(), plain.size());
        for (std::size_t k = 0; k < aa.size(); ++k) {
            ASSERT_EQ((Pixel{aa[k].x, aa[k].y}), plain[k]);
        }
    }
}

TEST(RasterAaLines, RandomAgainstNotesModelAndTrueArea) {
    std::mt19937 rng(99);
    std::uniform_int_distribution<int> coord(-40, 40);
    for (int i = 0; i < 2000; ++i) {
        expectNotesModel({coord(rng), coord(rng)}, {coord(rng), coord(rng)});
        if (::testing::Test::HasFailure()) {
            return;
        }
    }
}

// Every pixel the rectangle touches: output ones within 3/n of the exact area, the others with
// an exact area within 3/n of 0.
void expectSupersampled(Pixel from, Pixel to, int n) {
    SCOPED_TRACE(testing::Message()
                 << "(" << from.x << "," << from.y << ")->(" << to.x << "," << to.y << ") n=" << n);
    const auto got = supersampleLine(from, to, n);
    const double ax = from.x + 0.5, ay = from.y + 0.5;
    const double dx = to.x - from.x, dy = to.y - from.y;
    const double len = std::hypot(dx, dy);
    const double ux = len > 0 ? dx / len : 1, uy = len > 0 ? dy / len : 0;
    const double nx = -uy * 0.5, ny = ux * 0.5;          // half the width along the normal
    const double bx = ax - 0.5 * ux, by = ay - 0.5 * uy; // start, capped
    const double ex = ax + (len + 0.5) * ux, ey = ay + (len + 0.5) * uy; // end, capped
    const std::vector<Vec> rect{
        {bx - nx, by - ny}, {ex - nx, ey - ny}, {ex + nx, ey + ny}, {bx + nx, by + ny}};
    std::map<Pixel, double> byPixel;
    for (const auto& p : got) {
        ASSERT_TRUE(byPixel.emplace(Pixel{p.x, p.y}, p.intensity).second) << "pixel twice";
        ASSERT_GT(p.intensity, 0.0);
        ASSERT_LE(p.intensity, 1.0);
    }
    const double tol = 3.0 / n + 1e-12;
    const int x0 = std::min(from.x, to.x) - 2, x1 = std::max(from.x, to.x) + 2;
    const int y0 = std::min(from.y, to.y) - 2, y1 = std::max(from.y, to.y) + 2;
    // A pixel whose centre is farther than 1/2 + sqrt(2)/2 from the capped centre line cannot
    // meet the rectangle: those are only checked to be absent.
    const double cl = len + 1;
    auto farAway = [&](int x, int y) {
        const double px = x + 0.5 - bx, py = y + 0.5 - by;
        const double t = std::clamp(px * ux + py * uy, 0.0, cl);
        return std::hypot(px - t * ux, py - t * uy) > 1.25;
    };
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            if (farAway(x, y)) {
                ASSERT_EQ(byPixel.count(Pixel{x, y}), 0u) << "(" << x << "," << y << ")";
                continue;
            }
            const double area = test::convexBoxArea(rect, x, y, x + 1, y + 1);
            const auto it = byPixel.find(Pixel{x, y});
            const double value = it == byPixel.end() ? 0.0 : it->second;
            ASSERT_NEAR(value, area, tol) << "pixel (" << x << "," << y << ")";
        }
    }
}

TEST(RasterAaLines, SupersampleEdgeCases) {
    // Zero length: the capped rectangle is the pixel itself.
    const auto dot = supersampleLine({4, 4}, {4, 4}, 4);
    ASSERT_EQ(dot.size(), 1u);
    EXPECT_EQ(dot[0].x, 4);
    EXPECT_DOUBLE_EQ(dot[0].intensity, 1.0);
    // Horizontal and vertical: exactly the pixels of the segment, fully covered.
    for (const Pixel to : {Pixel{6, 0}, Pixel{-6, 0}, Pixel{0, 6}, Pixel{0, -6}}) {
        const auto p = supersampleLine({0, 0}, to, 4);
        ASSERT_EQ(p.size(), 7u);
        for (const auto& w : p) {
            EXPECT_DOUBLE_EQ(w.intensity, 1.0);
        }
    }
    for (const Pixel to : {Pixel{0, 0}, Pixel{9, 9}, Pixel{-9, 9}, Pixel{9, -9}, Pixel{-9, -9},
                           Pixel{7, 3}, Pixel{3, 7}, Pixel{-3, 7}, Pixel{-7, 3}, Pixel{-7, -3},
                           Pixel{-3, -7}, Pixel{3, -7}, Pixel{7, -3}}) {
        expectSupersampled({1, 1}, {1 + to.x, 1 + to.y}, 16);
        expectSupersampled({1, 1}, {1 + to.x, 1 + to.y}, 64);
    }
    EXPECT_THROW(supersampleLine({0, 0}, {1, 1}, 0), std::invalid_argument);
    EXPECT_THROW(supersampleLine({0, 0}, {1, 1}, 65), std::invalid_argument);
}

TEST(RasterAaLines, SupersampleRandomAgainstExactArea) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> coord(-12, 12);
    for (int i = 0; i < 2000; ++i) {
        const int n = i % 2 == 0 ? 16 : 32;
        expectSupersampled({coord(rng), coord(rng)}, {coord(rng), coord(rng)}, n);
        if (::testing::Test::HasFailure()) {
            return;
        }
    }
}

} // namespace
} // namespace sightline

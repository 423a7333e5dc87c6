// Line clipping (#13-#16), convex windows (#17) and outer line clipping (#17). Oracles: an exact
// rational brute force for integer coordinates (every candidate parameter t -- the ends and the
// crossings with each window edge line -- checked for being inside the window with __int128
// arithmetic, the visible part is [min t, max t]), the same brute force in long double for
// arbitrary doubles, agreement of all four clippers, and Boost.Geometry (is_convex, convex hull
// area, area, covered_by) for the convexity test and the convex split.
#include "CliRunner.h"
#include "RasterClipShapes.h"
#include "TempDirTest.h"
#include "raster/ClipAlgorithms.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <boost/geometry.hpp>
#include <boost/geometry/algorithms/is_convex.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

namespace sightline {
namespace {

namespace bg = boost::geometry;
using test::randomConvex;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint>; // clockwise, closed

__extension__ typedef __int128 i128;

// ---------------------------------------------------------------------------------------------
// Oracles

struct Fraction {
    i128 num = 0;
    i128 den = 1; // > 0
};

bool less(const Fraction& a, const Fraction& b) {
    // |num|, |den| stay below 2^62 here, so the products fit in 128 bits.
    return a.num * b.den < b.num * a.den;
}

// Exact visible parameter range of the integer segment p1 -> p2 against the convex integer
// window (either orientation): every candidate t is tested exactly.
struct ExactRange {
    bool visible = false;
    Fraction t0;
    Fraction t1;
};

ExactRange exactClip(const std::vector<std::array<long long, 2>>& window, long long x1,
                     long long y1, long long x2, long long y2) {
    i128 area = 0;
    const std::size_t n = window.size();
    for (std::size_t i = 0; i < n; ++i) {
        const auto& a = window[i];
        const auto& b = window[(i + 1) % n];
        area += i128(a[0]) * b[1] - i128(a[1]) * b[0];
    }
    const int orientation = area > 0 ? 1 : -1;
    const long long dx = x2 - x1, dy = y2 - y1;
    // Inside test of P(num/den): cross(e, P - C) * orientation >= 0 for every edge, times den.
    const auto inside = [&](const Fraction& t) {
        for (std::size_t i = 0; i < n; ++i) {
            const auto& c = window[i];
            const auto& d = window[(i + 1) % n];
            const i128 ex = d[0] - c[0], ey = d[1] - c[1];
            const i128 px = i128(x1 - c[0]) * t.den + i128(dx) * t.num;
            const i128 py = i128(y1 - c[1]) * t.den + i128(dy) * t.num;
            if ((ex * py - ey * px) * orientation < 0) {
                return false;
            }
        }
        return true;
    };
    std::vector<Fraction> candidates{{0, 1}, {1, 1}};
    for (std::size_t i = 0; i < n; ++i) {
        const auto& c = window[i];
        const auto& d = window[(i + 1) % n];
        const i128 ex = d[0] - c[0], ey = d[1] - c[1];
        // cross(e, P1 + t (P2 - P1) - C) = 0
        const i128 a = ex * (y1 - c[1]) - ey * (x1 - c[0]);
        const i128 b = ex * dy - ey * dx;
        if (b != 0) {
            Fraction t{-a, b};
            if (t.den < 0) {
                t.num = -t.num;
                t.den = -t.den;
            }
            if (t.num >= 0 && t.num <= t.den) {
                candidates.push_back(t);
            }
        }
    }
    ExactRange r;
    for (const Fraction& t : candidates) {
        if (!inside(t)) {
            continue;
        }
        if (!r.visible) {
            r.visible = true;
            r.t0 = r.t1 = t;
        } else {
            if (less(t, r.t0)) {
                r.t0 = t;
            }
            if (less(r.t1, t)) {
                r.t1 = t;
            }
        }
    }
    return r;
}

Vec2d pointAt(const Segment2d& s, const Fraction& t) {
    const long double u = static_cast<long double>(t.num) / static_cast<long double>(t.den);
    return Vec2d(double(s.p1.x + u * (s.p2.x - s.p1.x)), double(s.p1.y + u * (s.p2.y - s.p1.y)));
}

// The same brute force in long double for arbitrary doubles (tolerance on the inside test).
struct FloatRange {
    bool visible = false;
    long double t0 = 0;
    long double t1 = 0;
};

FloatRange floatClip(const Polygon2d& window, const Segment2d& s) {
    long double area = 0;
    for (std::size_t i = 0; i < window.size(); ++i) {
        const Vec2d& a = window[i];
        const Vec2d& b = window[(i + 1) % window.size()];
        area += (long double)a.x * b.y - (long double)a.y * b.x;
    }
    const long double o = area > 0 ? 1 : -1;
    const long double dx = (long double)s.p2.x - s.p1.x, dy = (long double)s.p2.y - s.p1.y;
    const auto inside = [&](long double t) {
        const long double px = s.p1.x + t * dx, py = s.p1.y + t * dy;
        for (std::size_t i = 0; i < window.size(); ++i) {
            const Vec2d& c = window[i];
            const Vec2d& d = window[(i + 1) % window.size()];
            const long double ex = (long double)d.x - c.x, ey = (long double)d.y - c.y;
            const long double len = std::sqrt(ex * ex + ey * ey);
            if ((ex * (py - c.y) - ey * (px - c.x)) * o / len < -1e-12L) {
                return false;
            }
        }
        return true;
    };
    std::vector<long double> candidates{0, 1};
    for (std::size_t i = 0; i < window.size(); ++i) {
        const Vec2d& c = window[i];
        const Vec2d& d = window[(i + 1) % window.size()];
        const long double ex = (long double)d.x - c.x, ey = (long double)d.y - c.y;
        const long double a = ex * (s.p1.y - c.y) - ey * (s.p1.x - c.x);
        const long double b = ex * dy - ey * dx;
        if (b != 0) {
            const long double t = -a / b;
            if (t >= 0 && t <= 1) {
                candidates.push_back(t);
            }
        }
    }
    FloatRange r;
    for (const long double t : candidates) {
        if (inside(t)) {
            if (!r.visible) {
                r.visible = true;
                r.t0 = r.t1 = t;
            }
            r.t0 = std::min(r.t0, t);
            r.t1 = std::max(r.t1, t);
        }
    }
    return r;
}

Polygon2d rectPolygon(const ClipRect& r) {
    return {{r.xmin, r.ymin}, {r.xmax, r.ymin}, {r.xmax, r.ymax}, {r.xmin, r.ymax}};
}

LineClipResult runAlgorithm(int algorithm, const ClipRect& rect, const Segment2d& s, double eps) {
    switch (algorithm) {
    case 0:
        return clipLineSimple(rect, s);
    case 1:
        return clipLineCohenSutherland(rect, s);
    case 2:
        return clipLineMidpoint(rect, s, eps);
    default:
        return clipLineCyrusBeck(ConvexWindow::fromRect(rect), s);
    }
}

const char* kNames[] = {"simple", "cohen-sutherland", "midpoint", "cyrus-beck"};

// The clipped result against an expected range: a range shorter than `slack` may be reported
// either way (a touch in one point, or within the midpoint tolerance).
void expectMatches(const LineClipResult& got, bool visible, const Vec2d& q0, const Vec2d& q1,
                   double tol, const std::string& what) {
    const double length = glm::length(q1 - q0);
    if (!visible) {
        EXPECT_TRUE(!got.visible || glm::length(got.segment.p2 - got.segment.p1) <= tol) << what;
        return;
    }
    if (!got.visible) {
        EXPECT_LE(length, tol) << what << ": reported invisible, exact part is " << q0.x << ","
                               << q0.y << " " << q1.x << "," << q1.y;
        return;
    }
    EXPECT_LE(glm::length(got.segment.p1 - q0), tol) << what << " p1";
    EXPECT_LE(glm::length(got.segment.p2 - q1), tol) << what << " p2";
}

// ---------------------------------------------------------------------------------------------
// Hand-picked cases against the rectangle [0, 10] x [0, 5]

const ClipRect kRect{0, 0, 10, 5};

struct HandCase {
    const char* name;
    Segment2d line;
    bool visible;
    Segment2d expected;
};

const HandCase kHandCases[] = {
    {"inside", {{1, 1}, {9, 4}}, true, {{1, 1}, {9, 4}}},
    {"left of window", {{-5, 1}, {-1, 4}}, false, {}},
    {"above", {{1, 6}, {9, 7}}, false, {}},
    {"crosses left and right", {{-5, 2}, {15, 2}}, true, {{0, 2}, {10, 2}}},
    {"crosses right to left keeps direction", {{15, 2}, {-5, 2}}, true, {{10, 2}, {0, 2}}},
    {"vertical through", {{3, -2}, {3, 8}}, true, {{3, 0}, {3, 5}}},
    {"diagonal through two corners", {{-2, -1}, {12, 6}}, true, {{0, 0}, {10, 5}}},
    {"touches a corner from outside", {{-1, 1}, {1, -1}}, true, {{0, 0}, {0, 0}}},
    {"on the bottom edge", {{2, 0}, {8, 0}}, true, {{2, 0}, {8, 0}}},
    {"along the top edge, beyond both ends", {{-3, 5}, {13, 5}}, true, {{0, 5}, {10, 5}}},
    {"on the extension of an edge", {{11, 5}, {14, 5}}, false, {}},
    {"zero length inside", {{4, 4}, {4, 4}}, true, {{4, 4}, {4, 4}}},
    {"zero length outside", {{-4, 4}, {-4, 4}}, false, {}},
    {"zero length on an edge", {{10, 3}, {10, 3}}, true, {{10, 3}, {10, 3}}},
    {"passes outside a corner", {{-3, 4}, {2, 9}}, false, {}},
    {"one end inside", {{5, 2}, {5, 12}}, true, {{5, 2}, {5, 5}}},
    {"ends on the edges", {{0, 1}, {10, 4}}, true, {{0, 1}, {10, 4}}},
};

TEST(RasterClipLines, HandCasesAllAlgorithms) {
    for (const HandCase& c : kHandCases) {
        for (int a = 0; a < 4; ++a) {
            const LineClipResult r = runAlgorithm(a, kRect, c.line, 1e-9);
            const std::string what = std::string(kNames[a]) + ": " + c.name;
            ASSERT_EQ(r.visible, c.visible) << what;
            if (c.visible) {
                EXPECT_NEAR(r.segment.p1.x, c.expected.p1.x, 1e-9) << what;
                EXPECT_NEAR(r.segment.p1.y, c.expected.p1.y, 1e-9) << what;
                EXPECT_NEAR(r.segment.p2.x, c.expected.p2.x, 1e-9) << what;
                EXPECT_NEAR(r.segment.p2.y, c.expected.p2.y, 1e-9) << what;
            }
        }
    }
}

TEST(RasterClipLines, SimpleAlgorithmCodesSumsAndProduct) {
    ClipTrace trace;
    clipLineSimple(kRect, {{-1, 6}, {11, -1}}, &trace);
    ASSERT_FALSE(trace.empty());
    const TraceStep& codes = trace.front();
    EXPECT_EQ(codes.labels[0].second, "1001"); // top-left, as in the notes' table
    EXPECT_EQ(codes.labels[1].second, "0110"); // bottom-right
    EXPECT_EQ(codes.numbers[0].second, 2);     // S1
    EXPECT_EQ(codes.numbers[1].second, 2);     // S2
    EXPECT_EQ(codes.numbers[2].second, 0);     // P
    EXPECT_EQ(endCode(kRect, {-1, -1}), kCodeLeft | kCodeBottom);
    EXPECT_EQ(codeText(endCode(kRect, {-1, -1})), "0101");
    EXPECT_EQ(codeText(endCode(kRect, {11, 6})), "1010");
    EXPECT_EQ(codeText(endCode(kRect, {5, 2})), "0000");
}

TEST(RasterClipLines, CyrusBeckTraceGroups) {
    ClipTrace trace;
    const LineClipResult r =
        clipLineCyrusBeck(ConvexWindow::fromRect(kRect), {{-5, 2}, {15, 2}}, &trace);
    ASSERT_TRUE(r.visible);
    int lower = 0, upper = 0, parallel = 0;
    for (const TraceStep& s : trace) {
        for (const auto& [k, v] : s.labels) {
            lower += k == "group" && v == "lower";
            upper += k == "group" && v == "upper";
            parallel += k == "group" && v.rfind("parallel", 0) == 0;
        }
    }
    EXPECT_EQ(lower, 1);
    EXPECT_EQ(upper, 1);
    EXPECT_EQ(parallel, 2);
    EXPECT_NEAR(trace.back().numbers[0].second, 0.25, 1e-15); // t_lower
    EXPECT_NEAR(trace.back().numbers[1].second, 0.75, 1e-15); // t_upper
}

TEST(RasterClipLines, MidpointWithinEpsilon) {
    for (const double eps : {1.0, std::sqrt(2.0), 0.01, 1e-6}) {
        const Segment2d s{{-7.3, 1.1}, {13.9, 3.7}};
        const LineClipResult r = clipLineMidpoint(kRect, s, eps);
        const FloatRange f = floatClip(rectPolygon(kRect), s);
        ASSERT_TRUE(r.visible);
        const Vec2d d = s.p2 - s.p1;
        EXPECT_LE(glm::length(r.segment.p1 - (s.p1 + d * double(f.t0))), eps);
        EXPECT_LE(glm::length(r.segment.p2 - (s.p1 + d * double(f.t1))), eps);
    }
    EXPECT_THROW(clipLineMidpoint(kRect, {{0, 0}, {1, 1}}, 0), std::invalid_argument);
    // A tolerance below the spacing of doubles ends at adjacent doubles, exactly.
    const LineClipResult tiny = clipLineMidpoint(kRect, {{-7.3, 1.1}, {13.9, 3.7}}, 1e-300);
    ASSERT_TRUE(tiny.visible);
    EXPECT_NEAR(tiny.segment.p1.x, 0, 1e-14);
    EXPECT_NEAR(tiny.segment.p2.x, 10, 1e-14);
}

TEST(RasterClipLines, OuterClipping) {
    const Polygon2d corners{{0, 0}, {10, 5}};
    for (const LineClipAlgorithm a : {LineClipAlgorithm::Simple, LineClipAlgorithm::CohenSutherland,
                                      LineClipAlgorithm::Midpoint, LineClipAlgorithm::CyrusBeck}) {
        const auto crossing = clipLine(a, corners, {{-5, 2}, {15, 2}}, true);
        ASSERT_EQ(crossing.size(), 2u);
        EXPECT_NEAR(crossing[0].p1.x, -5, 1e-9);
        EXPECT_NEAR(crossing[0].p2.x, 0, 1e-9);
        EXPECT_NEAR(crossing[1].p1.x, 10, 1e-9);
        EXPECT_NEAR(crossing[1].p2.x, 15, 1e-9);
        EXPECT_TRUE(clipLine(a, corners, {{1, 1}, {2, 2}}, true).empty()); // inside
        EXPECT_TRUE(clipLine(a, corners, {{2, 0}, {8, 0}}, true).empty()); // on an edge
        const auto outside = clipLine(a, corners, {{-5, 1}, {-1, 4}}, true);
        ASSERT_EQ(outside.size(), 1u);
        EXPECT_EQ(outside[0].p1, Vec2d(-5, 1));
        const auto oneEnd = clipLine(a, corners, {{5, 2}, {5, 12}}, true);
        ASSERT_EQ(oneEnd.size(), 1u);
        EXPECT_NEAR(oneEnd[0].p1.y, 5, 1e-9);
        EXPECT_TRUE(clipLine(a, corners, {{-4, 4}, {-4, 4}}, true).empty()); // zero length
    }
}

TEST(RasterClipLines, CyrusBeckConvexWindowsEitherOrientation) {
    Polygon2d hexagon;
    for (int k = 0; k < 6; ++k) {
        hexagon.emplace_back(std::cos(k * kPi / 3) * 4, std::sin(k * kPi / 3) * 4);
    }
    Polygon2d reversed(hexagon.rbegin(), hexagon.rend());
    const Segment2d s{{-10, 0.5}, {10, 0.5}};
    const FloatRange f = floatClip(hexagon, s);
    ASSERT_TRUE(f.visible);
    for (const Polygon2d& w : {hexagon, reversed}) {
        const LineClipResult r = clipLineCyrusBeck(ConvexWindow(w), s);
        ASSERT_TRUE(r.visible);
        EXPECT_NEAR(r.segment.p1.x, double(-10 + 20 * f.t0), 1e-12);
        EXPECT_NEAR(r.segment.p2.x, double(-10 + 20 * f.t1), 1e-12);
    }
    // A triangle with a collinear vertex on one side: same result as without it.
    const Polygon2d tri{{0, 0}, {4, 0}, {8, 0}, {4, 6}};
    const Polygon2d tri3{{0, 0}, {8, 0}, {4, 6}};
    const Segment2d t{{-1, 2}, {9, 2}};
    const LineClipResult a = clipLineCyrusBeck(ConvexWindow(tri), t);
    const LineClipResult b = clipLineCyrusBeck(ConvexWindow(tri3), t);
    ASSERT_TRUE(a.visible && b.visible);
    EXPECT_NEAR(a.segment.p1.x, b.segment.p1.x, 1e-12);
    EXPECT_NEAR(a.segment.p2.x, b.segment.p2.x, 1e-12);
    EXPECT_NEAR(a.segment.p1.x, 4.0 / 3.0, 1e-12);
    EXPECT_THROW(ConvexWindow(Polygon2d{{0, 0}, {4, 0}, {1, 1}, {0, 4}}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Seeded random cases

TEST(RasterClipLines, RandomIntegerRectangleExact) {
    std::mt19937 rng(1301);
    std::uniform_int_distribution<int> coord(-30, 30);
    int partial = 0;
    for (int iter = 0; iter < 4000; ++iter) {
        int x0 = coord(rng), x1 = coord(rng), y0 = coord(rng), y1 = coord(rng);
        if (x0 == x1 || y0 == y1) {
            continue;
        }
        const ClipRect rect{double(std::min(x0, x1)), double(std::min(y0, y1)),
                            double(std::max(x0, x1)), double(std::max(y0, y1))};
        const long long a = coord(rng), b = coord(rng);
        const long long c = iter % 7 == 0 ? a : coord(rng), d = iter % 7 == 0 ? b : coord(rng);
        const Segment2d s{{double(a), double(b)}, {double(c), double(d)}};
        std::vector<std::array<long long, 2>> w{{(long long)rect.xmin, (long long)rect.ymin},
                                                {(long long)rect.xmax, (long long)rect.ymin},
                                                {(long long)rect.xmax, (long long)rect.ymax},
                                                {(long long)rect.xmin, (long long)rect.ymax}};
        const ExactRange ex = exactClip(w, a, b, c, d);
        const Vec2d q0 = ex.visible ? pointAt(s, ex.t0) : Vec2d(0.0);
        const Vec2d q1 = ex.visible ? pointAt(s, ex.t1) : Vec2d(0.0);
        partial += ex.visible && (ex.t0.num != 0 || ex.t1.num != ex.t1.den);
        for (int alg = 0; alg < 4; ++alg) {
            const double eps = 1e-7;
            const LineClipResult r = runAlgorithm(alg, rect, s, eps);
            expectMatches(r, ex.visible, q0, q1, alg == 2 ? 2 * eps : 1e-9,
                          std::string(kNames[alg]) + " case " + std::to_string(iter));
        }
    }
    EXPECT_GT(partial, 500); // the sample really exercises clipping
}

TEST(RasterClipLines, RandomDoubleRectangleAllAgree) {
    std::mt19937 rng(1302);
    std::uniform_real_distribution<double> u(-20, 20);
    for (int iter = 0; iter < 3000; ++iter) {
        const double x0 = u(rng), x1 = u(rng), y0 = u(rng), y1 = u(rng);
        const ClipRect rect{std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1)};
        const Segment2d s{{u(rng), u(rng)}, {u(rng), u(rng)}};
        const FloatRange f = floatClip(rectPolygon(rect), s);
        const Vec2d d = s.p2 - s.p1;
        const Vec2d q0 = s.p1 + d * double(f.t0), q1 = s.p1 + d * double(f.t1);
        LineClipResult results[4];
        for (int alg = 0; alg < 4; ++alg) {
            results[alg] = runAlgorithm(alg, rect, s, 1e-8);
            expectMatches(results[alg], f.visible, q0, q1, alg == 2 ? 2e-8 : 1e-9,
                          std::string(kNames[alg]) + " case " + std::to_string(iter));
        }
        // All clippers agree with each other (within the midpoint tolerance).
        for (int alg = 1; alg < 4; ++alg) {
            if (results[0].visible && results[alg].visible) {
                EXPECT_LE(glm::length(results[0].segment.p1 - results[alg].segment.p1), 2e-8);
                EXPECT_LE(glm::length(results[0].segment.p2 - results[alg].segment.p2), 2e-8);
            }
        }
    }
}

TEST(RasterClipLines, RandomConvexWindowCyrusBeckExact) {
    std::mt19937 rng(1601);
    std::uniform_int_distribution<int> coord(-40, 40);
    int tested = 0;
    for (int iter = 0; iter < 3000; ++iter) {
        const auto w = randomConvex(rng, 30);
        if (w.size() < 3) {
            continue;
        }
        Polygon2d poly;
        for (const auto& v : w) {
            poly.emplace_back(double(v[0]), double(v[1]));
        }
        if (analyzeConvexity(poly).shape != PolygonShape::Convex) {
            continue; // all hull points collinear
        }
        const long long a = coord(rng), b = coord(rng), c = coord(rng), d = coord(rng);
        const Segment2d s{{double(a), double(b)}, {double(c), double(d)}};
        const ExactRange ex = exactClip(w, a, b, c, d);
        const LineClipResult r = clipLineCyrusBeck(ConvexWindow(poly), s);
        expectMatches(r, ex.visible, ex.visible ? pointAt(s, ex.t0) : Vec2d(0.0),
                      ex.visible ? pointAt(s, ex.t1) : Vec2d(0.0), 1e-9,
                      "cyrus-beck case " + std::to_string(iter));
        // Outer parts plus the inner part cover the input exactly once.
        const auto outer = outerParts(s, r);
        double total = r.visible ? glm::length(r.segment.p2 - r.segment.p1) : 0;
        for (const Segment2d& o : outer) {
            total += glm::length(o.p2 - o.p1);
        }
        EXPECT_NEAR(total, glm::length(s.p2 - s.p1), 1e-9);
        ++tested;
    }
    EXPECT_GT(tested, 2500);
}

} // namespace
} // namespace sightline

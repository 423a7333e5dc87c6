// #5, curves drawn with the step θ = 1/R. Oracles:
// - gaps <= 1 px: consecutive pixels are 8-adjacent and distinct;
// - not more points than needed: the count is at most 1.02·L + 3, L the arc length by a fine
//   independent polyline (2·10^4+ chords): one pixel per pixel of arc (the steps are unit arcs
//   to second order), plus the two ends and the rare step halved where a near-axis unit
//   chord would round to a gap; and at least L/sqrt(2) - 1, since an 8-connected path moves
//   at most sqrt(2) per pixel, within the rounding of its ends;
// - on the curve: every pixel is within half a pixel (L∞, rounding) of a dense sample;
// - R in the trace equals the closed-form radius of curvature (circle: the radius; the spiral
//   ρ = cφ: the notes' polar formula (ρ² + ρ'²)^{3/2} / (ρ² + 2ρ'² - ρρ'')).
#include "RasterLineOracles.h"

#include "raster/CurveStep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace sightline {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Dense {
    std::vector<double> xs, ys;
    double length = 0;
};

Dense denseSamples(const CurveFunction& x, const CurveFunction& y, double t0, double t1, int n) {
    Dense d;
    for (int i = 0; i <= n; ++i) {
        const double t = t0 + (t1 - t0) * i / n;
        d.xs.push_back(x(t));
        d.ys.push_back(y(t));
        if (i > 0) {
            d.length += std::hypot(d.xs[i] - d.xs[i - 1], d.ys[i] - d.ys[i - 1]);
        }
    }
    return d;
}

void expectCurve(const CurveFunction& x, const CurveFunction& y, double t0, double t1,
                 const std::vector<Pixel>& pixels, const char* name, bool checkNear = true) {
    SCOPED_TRACE(name);
    Dense d = denseSamples(x, y, t0, t1, 20000);
    if (d.length > 400) { // keep the dense spacing below 0.02 px
        d = denseSamples(x, y, t0, t1, int(50 * d.length));
    }
    ASSERT_FALSE(pixels.empty());
    EXPECT_EQ(pixels.front(),
              (Pixel{int(std::floor(d.xs.front() + 0.5)), int(std::floor(d.ys.front() + 0.5))}));
    EXPECT_EQ(pixels.back(),
              (Pixel{int(std::floor(d.xs.back() + 0.5)), int(std::floor(d.ys.back() + 0.5))}));
    for (std::size_t k = 1; k < pixels.size(); ++k) {
        ASSERT_TRUE(test::adjacent8(pixels[k - 1], pixels[k])) << "gap at " << k;
    }
    EXPECT_LE(double(pixels.size()), 1.02 * d.length + 3) << "L = " << d.length;
    EXPECT_GE(double(pixels.size()), d.length / std::sqrt(2.0) - 1) << "L = " << d.length;
    if (!checkNear) {
        return;
    }
    // Within half a pixel of the curve: pixel p is near when some dense sample q (spacing far
    // below 0.05 px here) has |p - q| <= 1/2 + spacing in both coordinates.
    double spacing = 0;
    for (std::size_t i = 1; i < d.xs.size(); ++i) {
        spacing = std::max(spacing, std::hypot(d.xs[i] - d.xs[i - 1], d.ys[i] - d.ys[i - 1]));
    }
    ASSERT_LT(spacing, 0.05);
    std::set<Pixel> near;
    for (std::size_t i = 0; i < d.xs.size(); ++i) {
        const int x0 = int(std::ceil(d.xs[i] - 0.5 - spacing));
        const int x1 = int(std::floor(d.xs[i] + 0.5 + spacing));
        const int y0 = int(std::ceil(d.ys[i] - 0.5 - spacing));
        const int y1 = int(std::floor(d.ys[i] + 0.5 + spacing));
        for (int py = y0; py <= y1; ++py) {
            for (int px = x0; px <= x1; ++px) {
                near.insert({px, py});
            }
        }
    }
    for (const Pixel& p : pixels) {
        ASSERT_EQ(near.count(p), 1u) << "(" << p.x << "," << p.y << ") off the curve";
    }
}

TEST(RasterCurve, CircleStepIsOneOverR) {
    const CurveFunction x = [](double t) { return 100 + 50 * std::cos(t); };
    const CurveFunction y = [](double t) { return -20 + 50 * std::sin(t); };
    std::vector<Pixel> pixels;
    std::vector<CurveSample> trace;
    parametricCurve(x, y, 0, 2 * kPi, pixels, &trace);
    expectCurve(x, y, 0, 2 * kPi, pixels, "circle r=50");
    // All but the last two samples (the last step is cut to end exactly at t1).
    for (std::size_t i = 0; i + 2 < trace.size(); ++i) {
        ASSERT_NEAR(trace[i].R, 50, 1e-3);
        ASSERT_NEAR(trace[i].theta, 1.0 / 50, 1e-6);
        // θ = 1/R, and |r'| = 50: Δt = 1/|r'| = θ exactly for a circle.
        ASSERT_NEAR(trace[i].dt, 1.0 / 50, 1e-6);
    }
    EXPECT_EQ(trace.back().dt, 0);
    EXPECT_EQ(pixels.front(), pixels.back()); // closed
}

TEST(RasterCurve, StraightLineHasInfiniteRadius) {
    const CurveFunction x = [](double t) { return 2 * t; };
    const CurveFunction y = [](double t) { return t - 3; };
    std::vector<Pixel> pixels;
    std::vector<CurveSample> trace;
    parametricCurve(x, y, -10, 10, pixels, &trace);
    expectCurve(x, y, -10, 10, pixels, "line");
    for (const auto& s : trace) {
        EXPECT_TRUE(std::isinf(s.R) || s.R > 1e6) << s.R;
    }
}

TEST(RasterCurve, SinglePointAndReverse) {
    const CurveFunction x = [](double t) { return 3 * t; };
    const CurveFunction y = [](double t) { return t * t; };
    EXPECT_EQ(parametricCurve(x, y, 2, 2), (std::vector<Pixel>{{6, 4}}));
    const auto back = parametricCurve(x, y, 5, -5);
    expectCurve(x, y, 5, -5, back, "parabola backwards");
}

TEST(RasterCurve, PolarSpiralRadiusIsTheNotesFormula) {
    const double c = 10;
    const CurveFunction rho = [c](double phi) { return c * phi; };
    std::vector<Pixel> pixels;
    std::vector<CurveSample> trace;
    polarCurve(rho, 0.5, 6 * kPi, pixels, &trace);
    const CurveFunction x = [&](double p) { return rho(p) * std::cos(p); };
    const CurveFunction y = [&](double p) { return rho(p) * std::sin(p); };
    expectCurve(x, y, 0.5, 6 * kPi, pixels, "spiral");
    for (const auto& s : trace) {
        const double r = c * s.t, d1 = c, d2 = 0;
        const double notes =
            std::pow(r * r + d1 * d1, 1.5) / std::abs(r * r + 2 * d1 * d1 - r * d2);
        ASSERT_NEAR(s.R, notes, 1e-4 * notes) << "phi = " << s.t;
    }
}

TEST(RasterCurve, PolarRose) {
    const CurveFunction rho = [](double phi) { return 60 * std::cos(3 * phi); };
    const auto pixels = polarCurve(rho, 0, kPi);
    const CurveFunction x = [&](double p) { return rho(p) * std::cos(p); };
    const CurveFunction y = [&](double p) { return rho(p) * std::sin(p); };
    expectCurve(x, y, 0, kPi, pixels, "rose");
}

TEST(RasterCurve, Errors) {
    const CurveFunction zero = [](double) { return 0.0; };
    const CurveFunction bad = [](double t) { return t > 1 ? std::nan("") : t; };
    EXPECT_THROW(parametricCurve(bad, zero, 0, 2), std::domain_error);
    const CurveFunction jump = [](double t) { return t < 0.5 ? 0.0 : 100.0; };
    EXPECT_THROW(parametricCurve(jump, zero, 0, 1), std::domain_error);
    EXPECT_THROW(parametricCurve(zero, zero, 0, std::nan("")), std::domain_error);
    // A stationary curve is one pixel, found without stepping forever.
    EXPECT_EQ(parametricCurve(zero, zero, 0, 1e6), (std::vector<Pixel>{{0, 0}}));
}

TEST(RasterCurve, RandomLissajous) {
    std::mt19937 rng(77);
    std::uniform_real_distribution<double> amp(1, 40), freq(0.2, 3), phase(0, 2 * kPi),
        off(-500, 500);
    for (int i = 0; i < 2000; ++i) {
        const double A = amp(rng), B = amp(rng), fa = freq(rng), fb = freq(rng), ph = phase(rng);
        const double cx = off(rng), cy = off(rng);
        const CurveFunction x = [=](double t) { return cx + A * std::sin(fa * t + ph); };
        const CurveFunction y = [=](double t) { return cy + B * std::sin(fb * t); };
        const double t1 = std::uniform_real_distribution<double>(0.1, 6)(rng);
        // The half-pixel check (a set of ~10^5 pixels) on every 20th case, to keep it short.
        expectCurve(x, y, 0, t1, parametricCurve(x, y, 0, t1), "lissajous", i % 20 == 0);
        if (::testing::Test::HasFailure()) {
            ADD_FAILURE() << "case " << i << " A=" << A << " B=" << B << " fa=" << fa
                          << " fb=" << fb;
            return;
        }
    }
}

} // namespace
} // namespace sightline

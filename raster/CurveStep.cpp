// #5: curves with the step θ = 1/R. See CurveStep.h.
#include "raster/CurveStep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace sightline {

namespace {

struct Point {
    double x = 0;
    double y = 0;
};

class Curve {
public:
    Curve(const CurveFunction& x, const CurveFunction& y) : m_x(x), m_y(y) {}

    Point at(double t) const {
        const Point p{m_x(t), m_y(t)};
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
            throw std::domain_error("the curve is not finite at t = " + number(t));
        }
        return p;
    }

    // r' and r'' by central differences, falling back to one-sided ones where the curve is
    // not defined on one side (an end of the domain).
    void derivatives(double t, Point p, Point& d1, Point& d2) const {
        const double scale = std::max(1.0, std::abs(t));
        const double h = 1e-4 * scale; // ~eps^(1/4): balances the second difference's errors
        Point lo{}, hi{};
        const bool hasLo = tryAt(t - h, lo);
        const bool hasHi = tryAt(t + h, hi);
        if (hasLo && hasHi) {
            d1 = {(hi.x - lo.x) / (2 * h), (hi.y - lo.y) / (2 * h)};
            d2 = {(hi.x - 2 * p.x + lo.x) / (h * h), (hi.y - 2 * p.y + lo.y) / (h * h)};
            return;
        }
        const double s = hasHi ? h : -h;
        Point p1{}, p2{};
        if (!tryAt(t + s, p1) || !tryAt(t + 2 * s, p2)) {
            d1 = {0, 0};
            d2 = {0, 0};
            return;
        }
        d1 = {(-3 * p.x + 4 * p1.x - p2.x) / (2 * s), (-3 * p.y + 4 * p1.y - p2.y) / (2 * s)};
        d2 = {(p.x - 2 * p1.x + p2.x) / (s * s), (p.y - 2 * p1.y + p2.y) / (s * s)};
    }

    // |r'(t)| by a central difference (one-sided where the curve ends); 0 when unknown.
    double speed(double t) const {
        Point p{};
        if (!tryAt(t, p)) {
            return 0;
        }
        Point d1{}, d2{};
        derivatives(t, p, d1, d2);
        return std::hypot(d1.x, d1.y);
    }

    static std::string number(double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        return buf;
    }

private:
    bool tryAt(double t, Point& p) const {
        p = {m_x(t), m_y(t)};
        return std::isfinite(p.x) && std::isfinite(p.y);
    }

    const CurveFunction& m_x;
    const CurveFunction& m_y;
};

Pixel nearestPixel(Point p) {
    return {static_cast<int>(std::floor(p.x + 0.5)), static_cast<int>(std::floor(p.y + 0.5))};
}

bool adjacentOrSame(Pixel a, Pixel b) {
    return std::abs(static_cast<long long>(a.x) - b.x) <= 1 &&
           std::abs(static_cast<long long>(a.y) - b.y) <= 1;
}

constexpr double kPixelLimit = 1 << 24;

} // namespace

void parametricCurve(const CurveFunction& fx, const CurveFunction& fy, double t0, double t1,
                     std::vector<Pixel>& out, std::vector<CurveSample>* trace) {
    if (!std::isfinite(t0) || !std::isfinite(t1)) {
        throw std::domain_error("the parameter range must be finite");
    }
    const Curve curve(fx, fy);
    const double direction = t1 >= t0 ? 1.0 : -1.0;
    const double range = std::abs(t1 - t0);
    const double minStep = 1e-12 * std::max(1.0, std::max(std::abs(t0), std::abs(t1)));
    double t = t0;
    Point p = curve.at(t);
    auto toPixel = [](Point q) {
        if (std::abs(q.x) > kPixelLimit || std::abs(q.y) > kPixelLimit) {
            throw std::domain_error("the curve leaves +-16777216 pixels");
        }
        return nearestPixel(q);
    };
    Pixel last = toPixel(p);
    out.push_back(last);
    std::size_t samples = 1;
    while (true) {
        Point d1{}, d2{};
        curve.derivatives(t, p, d1, d2);
        const double speed = std::hypot(d1.x, d1.y);
        const double cross = d1.x * d2.y - d1.y * d2.x;
        CurveSample sample{t, p.x, p.y, std::numeric_limits<double>::infinity(), 0, 0};
        if (cross != 0) {
            sample.R = speed * speed * speed / std::abs(cross);
            sample.theta = 1 / sample.R;
        }
        const double remaining = direction * (t1 - t);
        if (remaining <= 0) {
            if (trace != nullptr) {
                trace->push_back(sample);
            }
            break;
        }
        // Δt = θ/|dψ/dt| = 1/|r'|, with |r'| taken at the middle of the step (a first guess
        // from |r'(t)|, then the speed half-way): the arc of a step is then 1 px to second
        // order, instead of drifting with the speed. At a stationary point (r' = 0) start from
        // the whole range and let the gap test halve it.
        double dt = speed > 0 ? 1 / speed : range;
        if (speed > 0 && dt < remaining) {
            const double mid = curve.speed(t + direction * dt / 2);
            if (mid > 0) {
                dt = 1 / mid;
            }
        }
        dt = std::min(dt, remaining);
        double tn = 0;
        Point pn{};
        Pixel next{};
        while (true) {
            tn = dt >= remaining ? t1 : t + direction * dt;
            pn = curve.at(tn);
            next = toPixel(pn);
            if (adjacentOrSame(next, last)) {
                break;
            }
            dt *= 0.5;
            if (dt < minStep) {
                throw std::domain_error("the curve jumps near t = " + Curve::number(t) +
                                        ": no step keeps its pixels 8-connected");
            }
        }
        sample.dt = direction * dt;
        if (trace != nullptr) {
            trace->push_back(sample);
        }
        if (++samples > kMaxCurveSamples) {
            throw std::length_error("the curve needs more than 4000000 samples");
        }
        t = tn;
        p = pn;
        if (!(next == last)) {
            out.push_back(next);
            last = next;
        }
    }
}

void polarCurve(const CurveFunction& rho, double phi0, double phi1, std::vector<Pixel>& out,
                std::vector<CurveSample>* trace) {
    const CurveFunction x = [&rho](double phi) { return rho(phi) * std::cos(phi); };
    const CurveFunction y = [&rho](double phi) { return rho(phi) * std::sin(phi); };
    parametricCurve(x, y, phi0, phi1, out, trace);
}

} // namespace sightline

// The upper and lower horizons of #25: see HorizonArrays.h.
#include "hsr/HorizonArrays.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sightline {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Where a point stands against the horizons: above the upper one or below the lower one is
// visible (the notes' "otherwise"), strictly between them hidden. No horizon: above.
enum class Side : std::uint8_t { Above, Below, Hidden };

Side sideOf(double y, double upper, double lower, bool defined) {
    if (!defined || y >= upper) {
        return Side::Above;
    }
    return y <= lower ? Side::Below : Side::Hidden;
}

// A decision point of a piece: its parameter, film position and the horizons there.
struct Sample {
    double s = 0;
    double x = 0;
    double y = 0;
    double upper = -kInf;
    double lower = kInf;
    bool defined = false;
    Side side = Side::Above;
};

// Appends [s0, s1] with `visible`, joined to the previous run of this split when it continues
// it with the same visibility; empty runs are dropped.
void pushRun(std::vector<HorizonRun>& runs, std::size_t first, double s0, double s1, bool visible) {
    if (!(s1 > s0)) {
        return;
    }
    if (runs.size() > first && runs.back().visible == visible && runs.back().s1 == s0) {
        runs.back().s1 = s1;
        return;
    }
    runs.push_back({s0, s1, visible});
}

} // namespace

HorizonCrossing horizonCrossing(double xn, double xk, double yPrevN, double yPrevK, double yCurN,
                                double yCurK) {
    const double dx = xk - xn;
    const double dyPrev = yPrevK - yPrevN;
    const double dyCur = yCurK - yCurN;
    const double denominator = dyPrev - dyCur;
    HorizonCrossing c;
    c.ratio = denominator != 0 ? (yCurN - yPrevN) / denominator : 0;
    c.x = xn + dx * c.ratio;
    c.y = yPrevN + c.ratio * dyPrev;
    return c;
}

void HorizonArrays::reset(int columns) {
    m_upper.assign(std::size_t(std::max(columns, 0)), -kInf);
    m_lower.assign(std::size_t(std::max(columns, 0)), kInf);
}

int HorizonArrays::split(const Vec2d& a, const Vec2d& b, std::vector<HorizonRun>& runs) const {
    const int width = columns();
    if (width == 0) {
        return 0;
    }
    const double lo = 0.5, hi = double(width) - 0.5;
    const double dx = b.x - a.x, dy = b.y - a.y;
    // The part of the segment over the column centres: [sIn, sOut].
    double sIn = 0, sOut = 1;
    double xIn = a.x, xOut = b.x;
    if (dx == 0) {
        if (!(a.x >= lo && a.x <= hi)) {
            return 0;
        }
    } else {
        const double sLo = (lo - a.x) / dx, sHi = (hi - a.x) / dx;
        const double enter = std::min(sLo, sHi), leave = std::max(sLo, sHi);
        if (enter > 0) {
            sIn = enter;
            xIn = dx > 0 ? lo : hi;
        }
        if (leave < 1) {
            sOut = leave;
            xOut = dx > 0 ? hi : lo;
        }
        if (!(sIn <= sOut)) {
            return 0;
        }
    }

    // The horizons at a film x: a column's own values on its centre, the line between two
    // centres inside their interval (only where both columns have a horizon).
    auto sample = [&](double s, double x, double y) {
        Sample p;
        p.s = s;
        p.x = x;
        p.y = y;
        const double u = x - 0.5;
        const double k = std::floor(u);
        const int c = std::clamp(int(k), 0, width - 1);
        if (u == k || c == width - 1) {
            p.defined = defined(c);
            p.upper = m_upper[std::size_t(c)];
            p.lower = m_lower[std::size_t(c)];
        } else if (defined(c) && defined(c + 1)) {
            const double t = u - k;
            p.defined = true;
            p.upper = m_upper[std::size_t(c)] +
                      t * (m_upper[std::size_t(c) + 1] - m_upper[std::size_t(c)]);
            p.lower = m_lower[std::size_t(c)] +
                      t * (m_lower[std::size_t(c) + 1] - m_lower[std::size_t(c)]);
        }
        p.side = sideOf(p.y, p.upper, p.lower, p.defined);
        return p;
    };

    const std::size_t first = runs.size();
    int crossings = 0;
    Sample p0 = sample(sIn, xIn, a.y + sIn * dy);
    double runStart = sIn;
    bool runVisible = p0.side != Side::Hidden;
    auto step = [&](const Sample& p1) {
        if (p1.side != p0.side) {
            // Up to two visibility changes between p0 and p1, as ratios of the interval.
            double ratio[2] = {0, 0};
            bool visibleAfter[2] = {false, false};
            int events = 0;
            if (p0.defined && p1.defined) {
                // Both horizons are straight over [p0, p1]: the notes' formula is exact.
                const bool upper = p0.side == Side::Above || p1.side == Side::Above;
                const bool lower = p0.side == Side::Below || p1.side == Side::Below;
                if (upper) {
                    ratio[events] =
                        horizonCrossing(p0.x, p1.x, p0.upper, p1.upper, p0.y, p1.y).ratio;
                    visibleAfter[events++] = p0.side != Side::Above;
                    ++crossings;
                }
                if (lower) {
                    ratio[events] =
                        horizonCrossing(p0.x, p1.x, p0.lower, p1.lower, p0.y, p1.y).ratio;
                    visibleAfter[events++] = p0.side != Side::Below;
                    ++crossings;
                }
                if (events == 2) {
                    // Above → below (or back): visible, hidden in the band, visible again.
                    if (ratio[0] > ratio[1]) {
                        std::swap(ratio[0], ratio[1]);
                    }
                    visibleAfter[0] = false;
                    visibleAfter[1] = true;
                }
            } else {
                // One end has no horizon: the hidden end is a single point, a column centre.
                ratio[0] = p0.side == Side::Hidden ? 0.0 : 1.0;
                visibleAfter[0] = p1.side != Side::Hidden;
                events = 1;
            }
            for (int e = 0; e < events; ++e) {
                const double s = p0.s + std::clamp(ratio[e], 0.0, 1.0) * (p1.s - p0.s);
                if (visibleAfter[e] != runVisible) {
                    pushRun(runs, first, runStart, std::max(s, runStart), runVisible);
                    runStart = std::max(s, runStart);
                    runVisible = visibleAfter[e];
                }
            }
        }
        p0 = p1;
    };

    // The column centres strictly between the ends, in the segment's direction.
    if (dx > 0) {
        for (int c = int(std::floor(xIn - 0.5)) + 1; c < width && c + 0.5 < xOut; ++c) {
            const double x = c + 0.5;
            const double s = (x - a.x) / dx;
            step(sample(s, x, a.y + s * dy));
        }
    } else if (dx < 0) {
        for (int c = int(std::ceil(xIn - 0.5)) - 1; c >= 0 && c + 0.5 > xOut; --c) {
            const double x = c + 0.5;
            const double s = (x - a.x) / dx;
            step(sample(s, x, a.y + s * dy));
        }
    }
    step(sample(sOut, xOut, a.y + sOut * dy));
    pushRun(runs, first, runStart, sOut, runVisible);
    return crossings;
}

void HorizonArrays::include(const Vec2d& a, const Vec2d& b) {
    const int width = columns();
    const double dx = b.x - a.x;
    auto raise = [&](int c, double y) {
        m_upper[std::size_t(c)] = std::max(m_upper[std::size_t(c)], y);
        m_lower[std::size_t(c)] = std::min(m_lower[std::size_t(c)], y);
    };
    if (dx == 0) {
        const double u = a.x - 0.5;
        if (u == std::floor(u) && u >= 0 && u < width) {
            raise(int(u), a.y);
            raise(int(u), b.y);
        }
        return;
    }
    // The centres in [x0, x1], the bounds clamped first (a point at the near plane can lie far
    // off the film, beyond int range).
    const double x0 = std::clamp(std::min(a.x, b.x) - 0.5, -1.0, double(width));
    const double x1 = std::clamp(std::max(a.x, b.x) - 0.5, -1.0, double(width));
    const int c0 = std::max(int(std::ceil(x0)), 0);
    const int c1 = std::min(int(std::floor(x1)), width - 1);
    const double dy = b.y - a.y;
    for (int c = c0; c <= c1; ++c) {
        const double s = std::clamp((c + 0.5 - a.x) / dx, 0.0, 1.0);
        raise(c, a.y + s * dy);
    }
}

} // namespace sightline

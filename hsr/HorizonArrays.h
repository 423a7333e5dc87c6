// The upper and lower horizons of the floating-horizon method (#25): per film column the highest
// and the lowest ordinate any curve drawn so far reached there (y_max and y_min of the notes),
// the test "y_min(x) < y(x) < y_max(x): the point is hidden, otherwise visible", and the
// crossing point where a curve's piece passes through a horizon.
//
// Coordinates are film pixels with the ordinate pointing UP (the notes' y): x as the camera's
// raster x, y = film height − raster y. Column c is represented by its centre x = c + 0.5; the
// horizon between two neighbouring centres is the straight line through their values, so
// between two consecutive decision points (a piece's ends and the column centres inside it) both
// the piece and the horizon are straight and the notes' crossing formula is exact. A column no
// curve has reached yet has no horizon (everything is visible there); an interval between two
// centres is horizon-free unless both of its columns have one.
#pragma once

#include "core/math/Math.h"

#include <cstdint>
#include <vector>

namespace sightline {

// The notes' crossing of the current curve with the previous horizon over [x_n, x_k] (#25):
//   x = x_n + Δx·(y_cur,n − y_prev,n) / (Δy_prev − Δy_cur),  y = y_prev,n + m_prev·(x − x_n).
// `ratio` is the fraction (x − x_n)/Δx of the interval; y is computed as y_prev,n + ratio·Δy_prev
// (the same value as the notes' m_prev·(x − x_n), and defined for Δx = 0, a vertical piece).
// Parallel lines (Δy_prev = Δy_cur) have no crossing: ratio 0, the interval's start.
struct HorizonCrossing {
    double x = 0;
    double y = 0;
    double ratio = 0;
};
HorizonCrossing horizonCrossing(double xn, double xk, double yPrevN, double yPrevK, double yCurN,
                                double yCurK);

// One part of a film segment with one visibility: segment parameters s0 < s1 in [0, 1].
struct HorizonRun {
    double s0 = 0;
    double s1 = 0;
    bool visible = true;
};

class HorizonArrays {
public:
    // `columns` film columns, none with a horizon yet.
    void reset(int columns);
    int columns() const { return int(m_upper.size()); }

    // The horizons at column c: upper ≥ lower once defined.
    bool defined(int c) const { return m_upper[std::size_t(c)] >= m_lower[std::size_t(c)]; }
    double upper(int c) const { return m_upper[std::size_t(c)]; }
    double lower(int c) const { return m_lower[std::size_t(c)]; }

    // Splits the film segment a → b (y up) into visible and hidden runs against the current
    // horizons, appended to `runs` in increasing s. Only the part over the column centres
    // [0.5, columns − 0.5] is decided (the film; what lies beyond is not appended). Returns
    // the number of crossing points computed.
    int split(const Vec2d& a, const Vec2d& b, std::vector<HorizonRun>& runs) const;

    // y_max = max(y_max, y), y_min = min(y_min, y) at every column centre the segment spans
    // (#25 step ж); a vertical segment on a centre gives both of its ends.
    void include(const Vec2d& a, const Vec2d& b);

private:
    std::vector<double> m_upper; // −∞ where undefined
    std::vector<double> m_lower; // +∞ where undefined
};

} // namespace sightline

// The list polygons and the tests a–e of #33: see PriorityListTests.h.
#include "hsr/PriorityListTests.h"

#include "hsr/ConvexSplit.h"
#include "hsr/Coverage.h"

#include <algorithm>
#include <cmath>

namespace sightline {

namespace {

// Relative tolerance of the test function: rounding of the planes, not geometry.
constexpr double kRelativeTolerance = 1e-9;

double vertexW(const ListPolygon& w, int k) {
    return w.plane.at(w.x[k], w.y[k]);
}

int sideOf(double f, double tolerance) {
    return f > tolerance ? 1 : (f < -tolerance ? -1 : 0);
}

// The interval of the projections of t's grid vertices on the axis (nx, ny).
void project(const ListPolygon& t, std::int64_t nx, std::int64_t ny, std::int64_t& lo,
             std::int64_t& hi) {
    lo = hi = nx * t.gx[0] + ny * t.gy[0];
    for (int k = 1; k < 3; ++k) {
        const std::int64_t v = nx * t.gx[k] + ny * t.gy[k];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
}

// Whether an edge of `t` is a separating axis of t and `other` (touching counts as apart).
bool edgeSeparates(const ListPolygon& t, const ListPolygon& other) {
    for (int k = 0; k < 3; ++k) {
        const int n = (k + 1) % 3;
        const std::int64_t nx = -(t.gy[n] - t.gy[k]), ny = t.gx[n] - t.gx[k];
        if (nx == 0 && ny == 0) {
            continue; // no axis
        }
        std::int64_t tLo = 0, tHi = 0, oLo = 0, oHi = 0;
        project(t, nx, ny, tLo, tHi);
        project(other, nx, ny, oLo, oHi);
        if (tHi <= oLo || oHi <= tLo) {
            return true;
        }
    }
    return false;
}

std::int64_t gridArea(const ListPolygon& t) {
    return (t.gx[1] - t.gx[0]) * (t.gy[2] - t.gy[0]) - (t.gy[1] - t.gy[0]) * (t.gx[2] - t.gx[0]);
}

} // namespace

ListPolygon makeListPolygon(const double x[3], const double y[3], const InverseDepthPlane& plane,
                            std::uint32_t triangle) {
    ListPolygon p;
    p.plane = plane;
    p.triangle = triangle;
    for (int k = 0; k < 3; ++k) {
        p.x[k] = x[k];
        p.y[k] = y[k];
        p.gx[k] = snapToGrid(x[k]);
        p.gy[k] = snapToGrid(y[k]);
    }
    // Raster coordinates lie in the pipeline's guard band (|x|, |y| <= 16386): the grid
    // coordinates fit in 32 bits.
    p.box.minX = std::int32_t(std::min({p.gx[0], p.gx[1], p.gx[2]}));
    p.box.maxX = std::int32_t(std::max({p.gx[0], p.gx[1], p.gx[2]}));
    p.box.minY = std::int32_t(std::min({p.gy[0], p.gy[1], p.gy[2]}));
    p.box.maxY = std::int32_t(std::max({p.gy[0], p.gy[1], p.gy[2]}));
    const double w0 = vertexW(p, 0), w1 = vertexW(p, 1), w2 = vertexW(p, 2);
    p.box.wMin = std::min({w0, w1, w2});
    p.box.wMax = std::max({w0, w1, w2});
    return p;
}

int vertexSide(const InverseDepthPlane& u, const ListPolygon& w, int k) {
    const double x = w.x[k], y = w.y[k], wk = vertexW(w, k);
    const double tolerance =
        kRelativeTolerance * (std::abs(u.a * x) + std::abs(u.b * y) + std::abs(u.c) + std::abs(wk));
    return sideOf(testFunction(u, x, y, wk), tolerance);
}

int polygonSide(const InverseDepthPlane& u, const ListPolygon& w) {
    int lo = 1, hi = -1;
    for (int k = 0; k < 3; ++k) {
        const int s = vertexSide(u, w, k);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
    }
    if (lo >= 0) {
        return 1; // all f ≥ 0 (all on the plane included): the far side
    }
    return hi <= 0 ? -1 : 0;
}

bool testC(const ListPolygon& p, const ListPolygon& q) {
    return polygonSide(q.plane, p) > 0;
}

bool testD(const ListPolygon& p, const ListPolygon& q) {
    int hi = -1;
    for (int k = 0; k < 3; ++k) {
        hi = std::max(hi, vertexSide(p.plane, q, k));
    }
    return hi <= 0; // every f ≤ 0: the near side (or on the plane)
}

bool testE(const ListPolygon& p, const ListPolygon& q) {
    return edgeSeparates(p, q) || edgeSeparates(q, p);
}

int firstPassingTest(const ListPolygon& p, const ListPolygon& q) {
    if (testA(p.box, q.box)) {
        return 0;
    }
    if (testB(p.box, q.box)) {
        return 1;
    }
    if (testC(p, q)) {
        return 2;
    }
    if (testD(p, q)) {
        return 3;
    }
    if (testE(p, q)) {
        return 4;
    }
    return -1;
}

bool splitListPolygon(const ListPolygon& w, const double f[3], const int side[3],
                      ListPolygon out[3], int& count) {
    const int lo = std::min({side[0], side[1], side[2]});
    const int hi = std::max({side[0], side[1], side[2]});
    if (lo >= 0 || hi <= 0) {
        return false;
    }
    struct Point {
        double x, y;
    };
    const Point vertices[3] = {{w.x[0], w.y[0]}, {w.x[1], w.y[1]}, {w.x[2], w.y[2]}};
    // f is affine on the screen, so it vanishes on edge (i, j) at the fraction f_i / (f_i − f_j).
    const auto cut = [&](int i, int j) {
        const double s = f[i] / (f[i] - f[j]);
        return Point{w.x[i] + s * (w.x[j] - w.x[i]), w.y[i] + s * (w.y[j] - w.y[i])};
    };
    Point front[4], back[4];
    int frontCount = 0, backCount = 0;
    splitConvexPolygon(vertices, side, 3, cut, front, frontCount, back, backCount);
    count = 0;
    int pieces[2] = {0, 0};
    for (int s = 0; s < 2; ++s) {
        const Point* piece = s == 0 ? front : back;
        const int n = s == 0 ? frontCount : backCount;
        for (int k = 2; k < n; ++k) {
            const double x[3] = {piece[0].x, piece[k - 1].x, piece[k].x};
            const double y[3] = {piece[0].y, piece[k - 1].y, piece[k].y};
            out[count] = makeListPolygon(x, y, w.plane, w.triangle);
            if (gridArea(out[count]) != 0) { // a sliver covers no pixel centre: dropped
                ++count;
                ++pieces[s];
            }
        }
    }
    if (pieces[0] == 0 || pieces[1] == 0) {
        count = 0;
        return false;
    }
    return true;
}

bool splitByPlane(const ListPolygon& w, const InverseDepthPlane& u, ListPolygon out[3],
                  int& count) {
    double f[3];
    int side[3];
    for (int k = 0; k < 3; ++k) {
        f[k] = testFunction(u, w.x[k], w.y[k], vertexW(w, k));
        side[k] = vertexSide(u, w, k);
    }
    return splitListPolygon(w, f, side, out, count);
}

bool splitInHalf(const ListPolygon& w, ListPolygon out[3], int& count) {
    const ListBox& b = w.box;
    const bool alongX = b.maxX - b.minX >= b.maxY - b.minY;
    const double middle =
        0.5 * (alongX ? double(b.minX) + double(b.maxX) : double(b.minY) + double(b.maxY)) /
        double(kCoverageSubpixels);
    double f[3];
    int side[3];
    for (int k = 0; k < 3; ++k) {
        f[k] = (alongX ? w.x[k] : w.y[k]) - middle;
        side[k] = sideOf(f[k], 0);
    }
    return splitListPolygon(w, f, side, out, count);
}

} // namespace sightline

// The #30 classification tests of a triangle against a Warnock window: see WarnockWindow.h.
#include "hsr/WarnockWindow.h"

#include "hsr/Coverage.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sightline {

GridTriangle gridTriangle(const std::int64_t (&x)[3], const std::int64_t (&y)[3]) {
    GridTriangle t;
    for (int k = 0; k < 3; ++k) {
        t.x[k] = x[k];
        t.y[k] = y[k];
    }
    t.minX = std::min({x[0], x[1], x[2]});
    t.maxX = std::max({x[0], x[1], x[2]});
    t.minY = std::min({y[0], y[1], y[2]});
    t.maxY = std::max({y[0], y[1], y[2]});
    return t;
}

GridTriangle gridTriangle(const ProjectedTriangle& t) {
    std::int64_t x[3], y[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = snapToGrid(t.raster[k].x); // the vertices Coverage.h decides with
        y[k] = snapToGrid(t.raster[k].y);
    }
    return gridTriangle(x, y);
}

GridRect windowCentres(int x0, int y0, int x1, int y1) {
    return {TriangleCoverage::centre(x0), TriangleCoverage::centre(y0),
            TriangleCoverage::centre(x1 - 1), TriangleCoverage::centre(y1 - 1)};
}

bool boxInsideWindow(const GridTriangle& t, const GridRect& w) {
    // #30: x_min >= x_left, x_max <= x_right, y_min >= y_bottom, y_max <= y_top.
    return t.minX >= w.x0 && t.maxX <= w.x1 && t.minY >= w.y0 && t.maxY <= w.y1;
}

bool boxOutsideWindow(const GridTriangle& t, const GridRect& w) {
    // #30: x_min > x_right or x_max < x_left or y_min > y_top or y_max < y_bottom.
    return t.minX > w.x1 || t.maxX < w.x0 || t.minY > w.y1 || t.maxY < w.y0;
}

bool edgeMeetsWindow(const GridTriangle& t, int k, const GridRect& w) {
    const int n = (k + 1) % 3;
    const std::int64_t ax = t.x[k], ay = t.y[k], bx = t.x[n], by = t.y[n];
    // The notes' "*": the crossing must lie on the edge, so the edge's box must meet the window.
    if (std::min(ax, bx) > w.x1 || std::max(ax, bx) < w.x0 || std::min(ay, by) > w.y1 ||
        std::max(ay, by) < w.y0) {
        return false;
    }
    // f(x, y) = A·x + B·y + C, zero on the line through the edge, at the four corners: one
    // sign at all of them puts the whole window on one side of the line.
    const std::int64_t A = -(by - ay), B = bx - ax, C = (by - ay) * ax - (bx - ax) * ay;
    const std::int64_t cx[4] = {w.x0, w.x1, w.x1, w.x0}, cy[4] = {w.y0, w.y0, w.y1, w.y1};
    int positive = 0, negative = 0;
    for (int c = 0; c < 4; ++c) {
        const std::int64_t f = A * cx[c] + B * cy[c] + C;
        positive += f > 0 ? 1 : 0;
        negative += f < 0 ? 1 : 0;
    }
    return positive < 4 && negative < 4;
}

bool insideByRay(const GridTriangle& t, std::int64_t px, std::int64_t py) {
    // #30 infinite-ray test: the horizontal ray from the corner to +x. An edge counts when its
    // endpoints lie on different sides of the ray's line, a vertex on the line counting as
    // below it (so a ray through a vertex counts the two edges there once, or not at all).
    int crossings = 0;
    for (int k = 0; k < 3; ++k) {
        const int n = (k + 1) % 3;
        const std::int64_t ax = t.x[k], ay = t.y[k], bx = t.x[n], by = t.y[n];
        if ((ay > py) == (by > py)) {
            continue;
        }
        // The crossing's x = ax + (py − ay)·(bx − ax)/(by − ay) lies right of px, exactly.
        const std::int64_t num = (ax - px) * (by - ay) + (py - ay) * (bx - ax);
        crossings += (by > ay ? num > 0 : num < 0) ? 1 : 0;
    }
    return crossings % 2 == 1;
}

bool insideByAngles(const GridTriangle& t, std::int64_t px, std::int64_t py) {
    // #30 angle-sum test: the signed angle from vertex k to vertex k+1 seen from the corner,
    // summed with direction; 0 outside, ±2π inside, so half of it separates the two.
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
        const int n = (k + 1) % 3;
        const double ux = double(t.x[k] - px), uy = double(t.y[k] - py);
        const double vx = double(t.x[n] - px), vy = double(t.y[n] - py);
        sum += std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
    }
    return std::abs(sum) > std::numbers::pi;
}

WindowClass classifyAgainstWindow(const GridTriangle& t, const GridRect& w, CornerTest corner) {
    // #29's recommended order: the cheap box test first, then the edges, then a corner.
    if (boxOutsideWindow(t, w)) {
        return WindowClass::Disjoint;
    }
    if (boxInsideWindow(t, w)) {
        return WindowClass::Contained;
    }
    for (int k = 0; k < 3; ++k) {
        if (edgeMeetsWindow(t, k, w)) {
            return WindowClass::Intersecting;
        }
    }
    // No edge meets the window: it lies wholly inside or wholly outside the triangle, and any
    // corner (not on an edge) tells which.
    const bool inside =
        corner == CornerTest::Ray ? insideByRay(t, w.x0, w.y0) : insideByAngles(t, w.x0, w.y0);
    return inside ? WindowClass::Surrounding : WindowClass::Disjoint;
}

} // namespace sightline

// The notes' classification of a polygon against a window for Warnock's subdivision (#30):
// disjoint ("внешний"), contained ("внутренний"), intersecting ("пересекающий") or
// surrounding ("охватывающий"), each found by the test the notes give, one function per test:
//  - the bounding-box (minimax) test: a box wholly inside the window means contained, a box
//    wholly on one side of it means disjoint (not every disjoint polygon is found this way);
//  - the edge test: the line through each edge, f = A·x + B·y + C, evaluated at the window's
//    four corners; differing signs mean the line crosses the window, and with the edge's own
//    box overlapping the window (the notes' "*": the crossing must lie on the edge) the
//    polygon is intersecting;
//  - with no edge meeting the window, a window corner decides between disjoint and
//    surrounding: the infinite-ray test (odd crossings: inside) or the angle-sum test (sum of
//    the signed angles the edges subtend: ±360° inside, 0 outside).
//
// Exactness: the triangle is the one hsr/Coverage.h covers, on the same 1/256-pixel grid, and
// every test but the angle sum is integer arithmetic, so the class agrees with the coverage
// rule. The window is taken as the closed box of its pixel centres (the only points a method
// samples): a disjoint triangle covers no centre of it, a surrounding one has every centre
// strictly inside, so covered whatever the top-left rule says; a triangle whose boundary only
// touches the window is intersecting (drawn by the coverage rule).
#pragma once

#include "hsr/PolygonPipeline.h"

#include <cstdint>

namespace sightline {

// A triangle on the coverage grid (snapToGrid of its raster vertices), with its box.
struct GridTriangle {
    std::int64_t x[3] = {}, y[3] = {};
    std::int64_t minX = 0, maxX = 0, minY = 0, maxY = 0;
};

// A closed axis-aligned box on the coverage grid, x0 <= x1, y0 <= y1.
struct GridRect {
    std::int64_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

enum class WindowClass : std::uint8_t { Disjoint, Contained, Intersecting, Surrounding };
inline constexpr int kWindowClassCount = 4;

GridTriangle gridTriangle(const ProjectedTriangle& t);
GridTriangle gridTriangle(const std::int64_t (&x)[3], const std::int64_t (&y)[3]);

// The box of the pixel centres of pixels [x0, x1) × [y0, y1) (x1 > x0, y1 > y0).
GridRect windowCentres(int x0, int y0, int x1, int y1);

// Minimax test: the triangle's box lies wholly inside the window (then it is contained).
bool boxInsideWindow(const GridTriangle& t, const GridRect& w);
// Minimax test: the triangle's box lies wholly beyond one side of the window (then disjoint).
bool boxOutsideWindow(const GridTriangle& t, const GridRect& w);
// Edge test: edge k (vertex k to vertex k+1) has a point in the closed window.
bool edgeMeetsWindow(const GridTriangle& t, int k, const GridRect& w);
// Infinite-ray test: the ray from (px, py) towards +x crosses an odd number of edges. The
// point must not lie on an edge (then no edge meets a window having it as a corner).
bool insideByRay(const GridTriangle& t, std::int64_t px, std::int64_t py);
// Angle-sum test: the signed angles at (px, py) between successive vertices add up to ±360°
// (not 0). The same precondition as insideByRay.
bool insideByAngles(const GridTriangle& t, std::int64_t px, std::int64_t py);

// Which corner test decides between disjoint and surrounding.
enum class CornerTest : std::uint8_t { Ray, Angles };

// The notes' recommended order (#29): minimax test, edge test, then the corner test.
WindowClass classifyAgainstWindow(const GridTriangle& t, const GridRect& w,
                                  CornerTest corner = CornerTest::Ray);

} // namespace sightline

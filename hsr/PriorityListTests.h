// The polygons of the priority list (#33) and the notes' five tests a–e that decide whether a
// polygon P, painted now, could wrongly hide a polygon Q painted later.
//
// Depth. The notes' Z grows towards the viewer (#33 step 1 sorts by increasing Z_min and paints
// the farthest first). Here that Z is w = 1/z, z the camera depth: every camera-space plane not
// through the eye is a plane of (x, y, w) space too (x, y the raster position), the plane of
// 1/z the pipeline already gives each polygon (w = a·x + b·y + c), and the eye is at w = +∞, so
// "the side of a plane facing the viewer" is its side of larger w, as in the notes' parallel
// view. The tests are exact for the perspective image: the projection to (x, y, w) keeps
// planes, sides and depth order.
//
// The tests, in the notes' order; each returns true when it proves that P does not hide Q:
//  a) the boxes of P and Q do not overlap in x;  b) nor in y (both on the subpixel grid the
//     coverage rule uses, so "touching" counts as apart: no pixel centre lies in both);
//  c) P lies wholly on the far side of the plane carrying Q;
//  d) Q lies wholly on the near side of the plane carrying P;
//  e) the projections of P and Q do not overlap (separating axes, exact on the same grid).
// c) and d) use the notes' test function f(x, y, w) = a·x + b·y + c − w of a plane U,
// evaluated at the vertices of a polygon W: all f ≥ 0 means W is on the far (hidden) side of U,
// all f ≤ 0 on the near (visible) side ("≥ 0" and "≤ 0" up to a relative 1e-9, so polygons
// sharing an edge or a vertex are not taken for crossing each other's planes).
#pragma once

#include "hsr/PolygonPipeline.h"

#include <cstdint>

namespace sightline {

// What the scan over the list reads of every polygon, first: the depth extent and the box,
// 32 bytes, so that the list's boxes stay in cache (the renderer keeps them in an array of
// their own).
struct ListBox {
    double wMin = 0, wMax = 0;                           // depth extent as w: Z_min, Z_max
    std::int32_t minX = 0, maxX = 0, minY = 0, maxY = 0; // box of the grid points
};

// One entry of the list: a triangle on the screen (a projected triangle, or a piece of one cut
// by a plane), with what the tests need precomputed.
struct ListPolygon {
    ListBox box;
    double x[3] = {}, y[3] = {};         // raster coordinates
    std::int64_t gx[3] = {}, gy[3] = {}; // the same on the coverage grid (hsr/Coverage.h)
    InverseDepthPlane plane;             // w = 1/z over the screen (the source triangle's)
    std::uint32_t triangle = 0;          // PolygonPipeline::triangles() index it belongs to
    bool moved = false;                  // already moved to the front of the list once
};

// The polygon with these vertices on `plane`; w at each vertex is taken from the plane.
ListPolygon makeListPolygon(const double x[3], const double y[3], const InverseDepthPlane& plane,
                            std::uint32_t triangle);

// The notes' test function of plane `u` at the point (x, y, w): ≥ 0 on the far side.
inline double testFunction(const InverseDepthPlane& u, double x, double y, double w) {
    return u.at(x, y) - w;
}
// The side of `u` vertex k of `w` lies on: +1 far, −1 near, 0 on the plane (within tolerance).
int vertexSide(const InverseDepthPlane& u, const ListPolygon& w, int k);
// +1: all of `w` on the far side of `u` (or on it), −1: all on the near side, 0: it straddles
// (when it lies on `u`, +1).
int polygonSide(const InverseDepthPlane& u, const ListPolygon& w);

// a) and b) inline: they decide most pairs, in the renderer's innermost loop.
inline bool testA(const ListBox& p, const ListBox& q) { // x extents apart
    return p.maxX <= q.minX || q.maxX <= p.minX;
}
inline bool testB(const ListBox& p, const ListBox& q) { // y extents apart
    return p.maxY <= q.minY || q.maxY <= p.minY;
}
bool testC(const ListPolygon& p, const ListPolygon& q); // P beyond Q's plane
bool testD(const ListPolygon& p, const ListPolygon& q); // Q in front of P's plane
bool testE(const ListPolygon& p, const ListPolygon& q); // projections apart

// Which of the tests a–e first proves that P does not hide Q: 0..4, or −1 when all fail.
int firstPassingTest(const ListPolygon& p, const ListPolygon& q);

// Cuts `w` where the affine screen function whose values at w's vertices are `f` (sides
// `side`, as vertexSide) changes sign: into up to 3 triangles (a triangle and a quad fanned)
// in `out`, their count in `count`, each keeping w's plane and triangle index, unmarked. False,
// writing nothing, when w does not straddle the cut or one side would cover no area on the
// coverage grid (a cut that changes nothing).
bool splitListPolygon(const ListPolygon& w, const double f[3], const int side[3],
                      ListPolygon out[3], int& count);
// The cut of #33: `w` by the plane carrying `u` (f = u's test function along w's plane).
bool splitByPlane(const ListPolygon& w, const InverseDepthPlane& u, ListPolygon out[3], int& count);
// `w` halved across the longer side of its box (f = x − middle or y − middle): the last resort
// when a cycle of polygons that each lie on one side of the others' planes is met.
bool splitInHalf(const ListPolygon& w, ListPolygon out[3], int& count);

} // namespace sightline

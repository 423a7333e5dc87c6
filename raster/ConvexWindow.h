// Convex windows (#17): the convexity test by cross products of adjacent edges, inner normals,
// and the splitting of a non-convex polygon into convex pieces.
#pragma once

#include "raster/ClipTypes.h"

#include <string>
#include <vector>

namespace sightline {

enum class PolygonShape { Degenerate, Convex, NonConvex };

struct ConvexityReport {
    PolygonShape shape = PolygonShape::Degenerate;
    // +1: counter-clockwise (all cross products >= 0, inner normals to the left of the edge
    // vectors), -1: clockwise (all <= 0, normals to the right), 0: degenerate or non-convex.
    int orientation = 0;
    // crossProducts[i] = (V[i+1] - V[i]) x (V[i+2] - V[i+1]), on the polygon with consecutive
    // duplicate vertices removed (`vertices`).
    std::vector<double> crossProducts;
    Polygon2d vertices;
    std::string reason; // why it is degenerate or non-convex, empty when convex
};

// #17: "compute the cross products of all pairs of adjacent edges": all zero -> degenerate
// (a segment); both signs -> non-convex; all >= 0 -> convex, normals to the left; all <= 0 ->
// convex, normals to the right. Two cases the notes' rule misses are non-convex here: an edge
// that turns straight back (cross 0, dot < 0) and a polygon that winds more than once (a
// pentagram has cross products of one sign).
ConvexityReport analyzeConvexity(const Polygon2d& polygon);

// Consecutive duplicates (and a last vertex equal to the first) removed.
Polygon2d removeDuplicateVertices(const Polygon2d& polygon);

// Signed area (shoelace), > 0 for counter-clockwise.
double signedArea(const Polygon2d& polygon);

// #17 inner normal of each edge V[i] -> V[i+1] of a convex polygon of the given orientation.
// The notes take n_y = 1, n_x = -c_y / c_x (or n = (1, 0) when c_x = 0) and then the side;
// (-c_y, c_x) is that vector times c_x, without the division, oriented to the inside.
std::vector<Vec2d> innerNormals(const Polygon2d& convex, int orientation);

// A validated convex window for Cyrus-Beck and Sutherland-Hodgman: duplicate vertices removed,
// orientation and inner normals known. Throws std::invalid_argument when not convex.
class ConvexWindow {
public:
    explicit ConvexWindow(const Polygon2d& polygon);
    static ConvexWindow fromRect(const ClipRect& rect);

    const Polygon2d& vertices() const { return m_vertices; }
    const std::vector<Vec2d>& normals() const { return m_normals; }
    int orientation() const { return m_orientation; }
    std::size_t size() const { return m_vertices.size(); }

private:
    Polygon2d m_vertices;
    std::vector<Vec2d> m_normals;
    int m_orientation = 0;
};

// #17 splitting: for each vertex i, translate V[i] to the origin and rotate V[i+1] onto the
// positive x axis; a vertex V[i+2] with the wrong ordinate sign marks V[i+1] reflex, and the
// polygon is cut along the x axis (the line of edge i) from V[i+1] to the first boundary point
// it meets; both parts are processed again until every part is convex. The pieces keep the
// input's orientation; collinear vertices are dropped. Throws std::invalid_argument for a
// degenerate polygon (and std::runtime_error if the split does not converge, never a hang).
std::vector<Polygon2d> splitIntoConvex(const Polygon2d& polygon, ClipTrace* trace = nullptr);

} // namespace sightline

// One call per clipping algorithm, for the CLI and for anyone who wants to draw the results
// (e.g. a test card): windows and polygons as plain vertex lists, results as segments and
// polygons. Each function validates its input and throws std::invalid_argument with a short
// reason (the CLI turns it into a one-line message naming the flag).
#pragma once

#include "raster/ClipTypes.h"
#include "raster/ConvexWindow.h"
#include "raster/LineClipping.h"
#include "raster/PolygonClipping.h"
#include "raster/Transform2d.h"

#include <string_view>
#include <vector>

namespace sightline {

enum class LineClipAlgorithm { Simple, CohenSutherland, Midpoint, CyrusBeck };
enum class PolygonClipAlgorithm { SutherlandHodgman, WeilerAtherton };

// "simple", "cohen-sutherland", "midpoint", "cyrus-beck" (false when unknown).
bool parseLineClipAlgorithm(std::string_view name, LineClipAlgorithm& out);
// "sutherland-hodgman", "weiler-atherton".
bool parsePolygonClipAlgorithm(std::string_view name, PolygonClipAlgorithm& out);

// The rectangle "xmin,ymin xmax,ymax" as two points; throws std::invalid_argument unless
// exactly two points with xmin < xmax and ymin < ymax.
ClipRect rectFromCorners(const Polygon2d& corners);

// Default tolerance of the midpoint clipper (the notes' sqrt 2 is for pixel hardware).
constexpr double kMidpointEpsilon = 1e-9;

// Inner (outer = false) or outer clipping of one segment. Simple, Cohen-Sutherland and
// midpoint take the two-corner rectangle; Cyrus-Beck takes a convex polygon (or the two-corner
// rectangle). Results keep the input direction; an empty list when nothing is left.
std::vector<Segment2d> clipLine(LineClipAlgorithm algorithm, const Polygon2d& window,
                                const Segment2d& line, bool outer, ClipTrace* trace = nullptr,
                                double epsilon = kMidpointEpsilon);

// Inner or outer clipping of a subject region by a clip region. Sutherland-Hodgman needs a
// convex clip without holes and a subject without holes.
PolygonSet clipPolygon(PolygonClipAlgorithm algorithm, const PolygonWithHoles& subject,
                       const PolygonWithHoles& clip, bool outer, ClipTrace* trace = nullptr);

} // namespace sightline

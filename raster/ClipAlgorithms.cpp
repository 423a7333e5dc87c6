// The dispatch behind ClipAlgorithms.h: input checks, then the named implementation.
#include "raster/ClipAlgorithms.h"

#include <stdexcept>

namespace sightline {

bool parseLineClipAlgorithm(std::string_view name, LineClipAlgorithm& out) {
    if (name == "simple") {
        out = LineClipAlgorithm::Simple;
    } else if (name == "cohen-sutherland") {
        out = LineClipAlgorithm::CohenSutherland;
    } else if (name == "midpoint") {
        out = LineClipAlgorithm::Midpoint;
    } else if (name == "cyrus-beck") {
        out = LineClipAlgorithm::CyrusBeck;
    } else {
        return false;
    }
    return true;
}

bool parsePolygonClipAlgorithm(std::string_view name, PolygonClipAlgorithm& out) {
    if (name == "sutherland-hodgman") {
        out = PolygonClipAlgorithm::SutherlandHodgman;
    } else if (name == "weiler-atherton") {
        out = PolygonClipAlgorithm::WeilerAtherton;
    } else {
        return false;
    }
    return true;
}

ClipRect rectFromCorners(const Polygon2d& corners) {
    if (corners.size() != 2) {
        throw std::invalid_argument("expected a rectangle 'xmin,ymin xmax,ymax' (2 points)");
    }
    const ClipRect r{corners[0].x, corners[0].y, corners[1].x, corners[1].y};
    if (!(r.xmin < r.xmax) || !(r.ymin < r.ymax)) {
        throw std::invalid_argument("rectangle needs xmin < xmax and ymin < ymax");
    }
    return r;
}

namespace {

ConvexWindow convexWindowOf(const Polygon2d& window) {
    if (window.size() == 2) {
        return ConvexWindow::fromRect(rectFromCorners(window));
    }
    const ConvexityReport report = analyzeConvexity(window);
    if (report.shape != PolygonShape::Convex) {
        throw std::invalid_argument("window must be convex: " + report.reason);
    }
    return ConvexWindow(window);
}

} // namespace

std::vector<Segment2d> clipLine(LineClipAlgorithm algorithm, const Polygon2d& window,
                                const Segment2d& line, bool outer, ClipTrace* trace,
                                double epsilon) {
    LineClipResult inner;
    switch (algorithm) {
    case LineClipAlgorithm::Simple:
        inner = clipLineSimple(rectFromCorners(window), line, trace);
        break;
    case LineClipAlgorithm::CohenSutherland:
        inner = clipLineCohenSutherland(rectFromCorners(window), line, trace);
        break;
    case LineClipAlgorithm::Midpoint:
        inner = clipLineMidpoint(rectFromCorners(window), line, epsilon, trace);
        break;
    case LineClipAlgorithm::CyrusBeck:
        inner = clipLineCyrusBeck(convexWindowOf(window), line, trace);
        break;
    }
    if (outer) {
        return outerParts(line, inner);
    }
    std::vector<Segment2d> result;
    if (inner.visible) {
        result.push_back(inner.segment);
    }
    return result;
}

PolygonSet clipPolygon(PolygonClipAlgorithm algorithm, const PolygonWithHoles& subject,
                       const PolygonWithHoles& clip, bool outer, ClipTrace* trace) {
    if (algorithm == PolygonClipAlgorithm::WeilerAtherton) {
        return weilerAtherton(subject, clip, outer, trace);
    }
    if (!subject.holes.empty() || !clip.holes.empty()) {
        throw std::invalid_argument("sutherland-hodgman takes polygons without holes");
    }
    if (removeDuplicateVertices(subject.outer).size() < 3) {
        throw std::invalid_argument("subject needs at least 3 distinct vertices");
    }
    const ConvexWindow window = convexWindowOf(clip.outer);
    if (outer) {
        return sutherlandHodgmanOuter(subject.outer, window, trace);
    }
    PolygonSet result;
    Polygon2d ring = sutherlandHodgman(subject.outer, window, trace);
    if (!ring.empty()) {
        result.push_back({std::move(ring), {}});
    }
    return result;
}

} // namespace sightline

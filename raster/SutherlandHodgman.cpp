// #18: Sutherland-Hodgman polygon clipping against a convex window of either orientation.
#include "raster/PolygonClipping.h"

#include <algorithm>
#include <cmath>

namespace sightline {

namespace {

// One pass: the ring against the line through f with inner normal n (visible: n . (R - f) >= 0,
// the notes' test (b); on the line counts as visible). The notes' four cases for a subject edge
// S -> A (A is written P here): (1) both invisible: add nothing; (2) S invisible, A visible:
// add I and A; (3) both visible: add A; (4) S visible, A invisible: add I.
void clipAgainstLine(const Polygon2d& in, const Vec2d& f, const Vec2d& n, Polygon2d& out,
                     ClipTrace* trace, std::size_t edge) {
    out.clear();
    if (in.empty()) {
        return;
    }
    Vec2d s = in.back();
    double ws = glm::dot(s - f, n);
    for (const Vec2d& p : in) {
        const double wp = glm::dot(p - f, n);
        const bool sVisible = ws >= 0;
        const bool pVisible = wp >= 0;
        // Intersection with the window edge's line: t = W_S / (W_S - W_P) along S -> P (the
        // notes' system with the clip edge's parameter s unbounded, solved through the normal).
        const auto crossing = [&] { return s + (p - s) * (ws / (ws - wp)); };
        const char* caseName = "";
        if (sVisible && pVisible) {
            out.push_back(p);
            caseName = "3: both visible, add P";
        } else if (sVisible) {
            out.push_back(crossing());
            caseName = "4: leaves, add I";
        } else if (pVisible) {
            out.push_back(crossing());
            out.push_back(p);
            caseName = "2: enters, add I and P";
        } else {
            caseName = "1: both invisible, add nothing";
        }
        if (trace != nullptr) {
            traceStep(trace, "edge")
                .num("window_edge", double(edge))
                .num("sx", s.x)
                .num("sy", s.y)
                .num("px", p.x)
                .num("py", p.y)
                .num("W_S", ws)
                .num("W_P", wp)
                .label("case", caseName);
        }
        s = p;
        ws = wp;
    }
}

// Clockwise output (#19's convention), or empty if nothing with area is left. An intersection
// that lands (within rounding) on a vertex would repeat it: points closer than 1e-12 of the
// coordinates' magnitude to the previous one are merged.
Polygon2d finish(const Polygon2d& ring) {
    double largest = 0;
    for (const Vec2d& v : ring) {
        largest = std::max({largest, std::abs(v.x), std::abs(v.y)});
    }
    const double tol = 1e-12 * largest;
    Polygon2d r;
    r.reserve(ring.size());
    for (const Vec2d& v : ring) {
        if (r.empty() || glm::length(v - r.back()) > tol) {
            r.push_back(v);
        }
    }
    while (r.size() > 1 && glm::length(r.back() - r.front()) <= tol) {
        r.pop_back();
    }
    const double area = signedArea(r);
    if (r.size() < 3 || area == 0 || !std::isfinite(area)) {
        return {};
    }
    if (area > 0) {
        std::reverse(r.begin(), r.end());
    }
    return r;
}

} // namespace

Polygon2d sutherlandHodgman(const Polygon2d& subject, const ConvexWindow& window,
                            ClipTrace* trace) {
    Polygon2d current = removeDuplicateVertices(subject);
    Polygon2d next;
    next.reserve(current.size() * 2 + window.size());
    current.reserve(current.size() * 2 + window.size());
    const Polygon2d& c = window.vertices();
    for (std::size_t i = 0; i < c.size() && !current.empty(); ++i) {
        clipAgainstLine(current, c[i], window.normals()[i], next, trace, i);
        std::swap(current, next);
    }
    return finish(current);
}

PolygonSet sutherlandHodgmanOuter(const Polygon2d& subject, const ConvexWindow& window,
                                  ClipTrace* trace) {
    PolygonSet pieces;
    Polygon2d inside = removeDuplicateVertices(subject); // P & H1 & ... & H(i-1)
    Polygon2d piece;
    Polygon2d next;
    const Polygon2d& c = window.vertices();
    for (std::size_t i = 0; i < c.size() && !inside.empty(); ++i) {
        traceStep(trace, "outer piece").num("window_edge", double(i));
        clipAgainstLine(inside, c[i], -window.normals()[i], piece, trace, i);
        Polygon2d ring = finish(piece);
        if (!ring.empty()) {
            pieces.push_back({std::move(ring), {}});
        }
        clipAgainstLine(inside, c[i], window.normals()[i], next, nullptr, i);
        std::swap(inside, next);
    }
    return pieces;
}

} // namespace sightline

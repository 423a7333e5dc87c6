// #16: Cyrus-Beck line clipping against a convex window.
#include "raster/LineClipping.h"

#include <algorithm>

namespace sightline {

LineClipResult clipLineCyrusBeck(const ConvexWindow& window, const Segment2d& line,
                                 ClipTrace* trace) {
    // P(t) = P1 + (P2 - P1) t; for edge i with a point f_i on it and inner normal n_i:
    // W_i = (P1 - f_i) . n_i, D_i = (P2 - P1) . n_i, t_i = -W_i / D_i.
    const Vec2d d = line.p2 - line.p1;
    double tLower = 0; // the notes' t_n: max over the lower group (D > 0), and 0
    double tUpper = 1; // the notes' t_b: min over the upper group (D < 0), and 1
    LineClipResult result;
    const Polygon2d& c = window.vertices();
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec2d& f = c[i];
        const Vec2d& n = window.normals()[i];
        const double wi = glm::dot(line.p1 - f, n);
        const double di = glm::dot(d, n);
        TraceStep& t = traceStep(trace, "edge");
        t.num("i", double(i)).num("nx", n.x).num("ny", n.y).num("W", wi).num("D", di);
        if (di == 0) {
            // Parallel to the edge: W < 0 puts the whole line outside it.
            t.label("group", wi < 0 ? "parallel, outside" : "parallel, inside");
            if (wi < 0) {
                return result;
            }
            continue;
        }
        const double ti = -wi / di;
        t.num("t", ti);
        if (di > 0) {
            tLower = std::max(tLower, ti);
            t.label("group", "lower");
        } else {
            tUpper = std::min(tUpper, ti);
            t.label("group", "upper");
        }
    }
    traceStep(trace, "result").num("t_lower", tLower).num("t_upper", tUpper);
    if (tLower > tUpper) {
        return result;
    }
    result.visible = true;
    // t = 0 and t = 1 give the ends exactly, not P1 + d * 1 with its rounding.
    result.segment.p1 = tLower == 0 ? line.p1 : line.p1 + d * tLower;
    result.segment.p2 = tUpper == 1 ? line.p2 : line.p1 + d * tUpper;
    return result;
}

} // namespace sightline

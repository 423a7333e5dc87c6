// #14: Cohen-Sutherland line clipping ("Sutherland-Cohen" in the notes).
#include "raster/LineClipping.h"

namespace sightline {

LineClipResult clipLineCohenSutherland(const ClipRect& w, const Segment2d& line, ClipTrace* trace) {
    Segment2d s = line;
    LineClipResult result;
    // Every step clears one bit of one end's code for good (the cut point lies on that edge),
    // so 8 steps always end it; the bound only guards against a surprise.
    // An end cut at an edge only moves inwards afterwards, so that edge's bit stays clear for
    // it; masking it keeps a rounded corner point from bouncing between two edges.
    unsigned done1 = 0;
    unsigned done2 = 0;
    for (int step = 0; step < 9; ++step) {
        const unsigned c1 = endCode(w, s.p1) & ~done1;
        const unsigned c2 = endCode(w, s.p2) & ~done2;
        TraceStep& t = traceStep(trace, "step");
        if (trace != nullptr) {
            t.num("x1", s.p1.x).num("y1", s.p1.y).num("x2", s.p2.x).num("y2", s.p2.y);
            t.label("T1", codeText(c1)).label("T2", codeText(c2));
        }
        if ((c1 | c2) == 0) {
            t.label("result", "visible");
            result.visible = true;
            result.segment = s;
            return result;
        }
        if ((c1 & c2) != 0) {
            t.label("result", "invisible");
            return result;
        }
        // Cut at the edge of the lowest set bit of an invisible end; drop the part beyond it.
        const bool first = c1 != 0;
        const unsigned code = first ? c1 : c2;
        const unsigned bit = code & (~code + 1u);
        const Vec2d d = line.p2 - line.p1;
        Vec2d cut;
        if (bit == kCodeLeft || bit == kCodeRight) {
            const double x = bit == kCodeLeft ? w.xmin : w.xmax;
            cut = Vec2d(x, line.p1.y + d.y * ((x - line.p1.x) / d.x));
        } else {
            const double y = bit == kCodeBottom ? w.ymin : w.ymax;
            cut = Vec2d(line.p1.x + d.x * ((y - line.p1.y) / d.y), y);
        }
        if (trace != nullptr) {
            t.label("edge", codeText(bit)).num("cut_x", cut.x).num("cut_y", cut.y);
            t.label("replaced", first ? "P1" : "P2");
        }
        (first ? s.p1 : s.p2) = cut;
        (first ? done1 : done2) |= bit;
    }
    return result;
}

} // namespace sightline

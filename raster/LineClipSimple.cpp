// #13: the simple line clipping algorithm with 4-bit end codes.
#include "raster/LineClipping.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace sightline {

namespace {

// Intersection of the line through `line` with the window edge named by `bit`, if that point
// lies within the window's extent along the edge (#13: "the intersection is valid only when it
// lies on the window side, not on its extension").
// A line through a window corner meets both edges at the corner, but the rounded intersection
// may miss the edge's extent by an ulp; a point that close counts and is clamped onto the edge.
bool edgeIntersection(const ClipRect& w, const Segment2d& line, unsigned bit, Vec2d& out) {
    const Vec2d d = line.p2 - line.p1;
    const double slack = 4 * std::numeric_limits<double>::epsilon() *
                         std::max({std::abs(w.xmin), std::abs(w.xmax), std::abs(w.ymin),
                                   std::abs(w.ymax), std::abs(line.p1.x), std::abs(line.p1.y),
                                   std::abs(line.p2.x), std::abs(line.p2.y)});
    if (bit == kCodeLeft || bit == kCodeRight) {
        if (d.x == 0) {
            return false; // vertical: parallel to the edge
        }
        const double x = bit == kCodeLeft ? w.xmin : w.xmax;
        const double m = d.y / d.x; // the notes' slope m
        const double y = m * (x - line.p1.x) + line.p1.y;
        out = Vec2d(x, std::clamp(y, w.ymin, w.ymax));
        return y >= w.ymin - slack && y <= w.ymax + slack;
    }
    if (d.y == 0) {
        return false; // horizontal
    }
    const double y = bit == kCodeBottom ? w.ymin : w.ymax;
    // x = x1 + (y - y1) / m, written with d.x / d.y so a vertical line needs no special case.
    const double x = line.p1.x + (y - line.p1.y) * (d.x / d.y);
    out = Vec2d(std::clamp(x, w.xmin, w.xmax), y);
    return x >= w.xmin - slack && x <= w.xmax + slack;
}

} // namespace

LineClipResult clipLineSimple(const ClipRect& w, const Segment2d& line, ClipTrace* trace) {
    const unsigned t1 = endCode(w, line.p1);
    const unsigned t2 = endCode(w, line.p2);
    // S_j = sum of the code bits of end j; P = sum over bits of T1i * T2i (the logical product;
    // the OCR reads "T_i1 * T_i2").
    const int s1 = std::popcount(t1);
    const int s2 = std::popcount(t2);
    const int p = std::popcount(t1 & t2);
    if (trace != nullptr) {
        traceStep(trace, "codes")
            .label("T1", codeText(t1))
            .label("T2", codeText(t2))
            .num("S1", s1)
            .num("S2", s2)
            .num("P", p);
    }
    LineClipResult result;
    if (s1 == 0 && s2 == 0) {
        traceStep(trace, "decision").label("result", "visible");
        result.visible = true;
        result.segment = line;
        return result;
    }
    if (p != 0) {
        traceStep(trace, "decision").label("result", "invisible: both ends beyond one edge");
        return result;
    }
    Segment2d out = line;
    for (int end = 0; end < 2; ++end) {
        const unsigned code = end == 0 ? t1 : t2;
        if (code == 0) {
            continue;
        }
        bool found = false;
        for (const unsigned bit : {kCodeLeft, kCodeRight, kCodeBottom, kCodeTop}) {
            if ((code & bit) == 0) {
                continue;
            }
            Vec2d hit;
            const bool valid = edgeIntersection(w, line, bit, hit);
            if (trace != nullptr) {
                traceStep(trace, "intersection")
                    .num("end", end + 1)
                    .label("edge", codeText(bit))
                    .num("x", hit.x)
                    .num("y", hit.y)
                    .label("on_window", valid ? "yes" : "no");
            }
            if (valid) {
                (end == 0 ? out.p1 : out.p2) = hit;
                found = true;
                break;
            }
        }
        if (!found) {
            traceStep(trace, "decision").label("result", "invisible: misses the window");
            return result;
        }
    }
    traceStep(trace, "decision").label("result", "partially visible");
    result.visible = true;
    result.segment = out;
    return result;
}

} // namespace sightline

// Shared types of the 2D clipping family (#13-#19): the axis-aligned window of the simple,
// Cohen-Sutherland and midpoint clippers, the clipped segment, and the trace that records the
// decision variables of every step the way the notes tabulate them (end codes, t per edge, ...).
#pragma once

#include "raster/Raster.h"

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sightline {

// The rectangular window of #13: x_n (left) <= x <= x_pr (right), y_n (bottom) <= y <= y_b (top).
// The window is closed: points on its edges are visible.
struct ClipRect {
    double xmin = 0;
    double ymin = 0;
    double xmax = 0;
    double ymax = 0;
};

struct Segment2d {
    Vec2d p1{0.0};
    Vec2d p2{0.0};
};

// The visible part of one segment. `segment` keeps the direction of the input (p1 is the end
// nearer the input's P1), so the outer parts can be formed from it. A window touched in a single
// point gives a visible zero-length segment.
struct LineClipResult {
    bool visible = false;
    Segment2d segment;
};

// One step of a trace: a name, named numbers and named labels (codes as "1001", groups, ...).
struct TraceStep {
    std::string step;
    std::vector<std::pair<std::string, double>> numbers;
    std::vector<std::pair<std::string, std::string>> labels;
    bool active = true; // false for the sink used when tracing is off: nothing is stored

    TraceStep& num(const char* name, double value) {
        if (active) {
            numbers.emplace_back(name, value);
        }
        return *this;
    }
    TraceStep& label(const char* name, std::string_view value) {
        if (active) {
            labels.emplace_back(name, std::string(value));
        }
        return *this;
    }
};

using ClipTrace = std::vector<TraceStep>;

// Adds a step when tracing is on; otherwise returns an inactive sink so call sites stay simple
// and the untraced path allocates nothing. (Callers still guard costly labels with `if`.)
inline TraceStep& traceStep(ClipTrace* trace, const char* name) {
    if (trace == nullptr) {
        thread_local TraceStep sink{{}, {}, {}, false};
        return sink;
    }
    trace->push_back(TraceStep{name, {}, {}, true});
    return trace->back();
}

// The 4-bit end code of #13: T0 = x < x_n, T1 = x > x_pr, T2 = y < y_n, T3 = y > y_b; the notes'
// table writes it as T3 T2 T1 T0 (top-left is 1001).
enum : unsigned { kCodeLeft = 1u, kCodeRight = 2u, kCodeBottom = 4u, kCodeTop = 8u };

inline unsigned endCode(const ClipRect& w, const Vec2d& p) {
    unsigned code = 0;
    code |= p.x < w.xmin ? kCodeLeft : 0u;
    code |= p.x > w.xmax ? kCodeRight : 0u;
    code |= p.y < w.ymin ? kCodeBottom : 0u;
    code |= p.y > w.ymax ? kCodeTop : 0u;
    return code;
}

// "1001": T3 T2 T1 T0 as in the notes' table.
inline std::string codeText(unsigned code) {
    std::string text(4, '0');
    for (int bit = 0; bit < 4; ++bit) {
        if ((code >> bit) & 1u) {
            text[std::size_t(3 - bit)] = '1';
        }
    }
    return text;
}

// The outer parts (#17) of `input` given its inner (visible) part: up to two segments, input
// direction kept, zero-length pieces dropped.
std::vector<Segment2d> outerParts(const Segment2d& input, const LineClipResult& inner);

} // namespace sightline

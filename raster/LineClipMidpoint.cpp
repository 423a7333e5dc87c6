// #15: midpoint subdivision line clipping. The notes give only the tolerance (epsilon ~ sqrt 2
// for pixel hardware) and a lost block diagram; this is the classic subdivision: a piece whose
// end codes accept or reject it trivially is decided, any other piece is halved at its midpoint
// (a shift by one bit in hardware) until it is shorter than epsilon.
#include "raster/LineClipping.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace sightline {

LineClipResult clipLineMidpoint(const ClipRect& w, const Segment2d& line, double epsilon,
                                ClipTrace* trace) {
    if (!(epsilon > 0)) {
        throw std::invalid_argument("midpoint clipping: epsilon must be positive");
    }
    struct Piece {
        Vec2d a;
        Vec2d b;
        double ta;
        double tb;
    };
    // Depth-first with an explicit stack; at each depth only pieces crossing a window edge line
    // stay undecided, so the stack stays small. Pieces are taken nearest-P1 first.
    std::vector<Piece> stack;
    stack.reserve(128);
    stack.push_back({line.p1, line.p2, 0.0, 1.0});
    double tLow = std::numeric_limits<double>::infinity();
    double tHigh = -std::numeric_limits<double>::infinity();
    Vec2d low(0.0);
    Vec2d high(0.0);
    const double eps2 = epsilon * epsilon;
    std::size_t steps = 0;
    while (!stack.empty()) {
        if (++steps > 100000) {
            throw std::runtime_error("midpoint clipping: subdivision did not end");
        }
        const Piece piece = stack.back();
        stack.pop_back();
        const unsigned ca = endCode(w, piece.a);
        const unsigned cb = endCode(w, piece.b);
        const Vec2d d = piece.b - piece.a;
        // Also "small" when the midpoint rounds onto an end: adjacent doubles cannot be split,
        // whatever epsilon asks for (else a tiny epsilon would subdivide forever).
        const Vec2d mid = (piece.a + piece.b) * 0.5;
        const bool small = glm::dot(d, d) <= eps2 || mid == piece.a || mid == piece.b;
        bool accept = false;
        const char* decision = "";
        if ((ca | cb) == 0) {
            accept = true;
            decision = "visible";
        } else if ((ca & cb) != 0) {
            decision = "invisible";
        } else if (small) {
            // Shorter than epsilon and undecided: a visible end is within epsilon of the exact
            // boundary point; with both ends outside, less than epsilon of it can be visible.
            accept = ca == 0 || cb == 0;
            decision = accept ? "visible within epsilon" : "invisible within epsilon";
        } else {
            decision = "subdivide";
        }
        TraceStep& t = traceStep(trace, "piece");
        if (trace != nullptr) {
            t.num("x1", piece.a.x).num("y1", piece.a.y).num("x2", piece.b.x).num("y2", piece.b.y);
            t.label("T1", codeText(ca)).label("T2", codeText(cb)).label("decision", decision);
        }
        if (accept) {
            if (piece.ta < tLow) {
                tLow = piece.ta;
                low = piece.a;
            }
            if (piece.tb > tHigh) {
                tHigh = piece.tb;
                high = piece.b;
            }
            continue;
        }
        if (decision[0] != 's') {
            continue;
        }
        const Vec2d m = mid;
        const double tm = (piece.ta + piece.tb) * 0.5;
        t.num("xm", m.x).num("ym", m.y);
        stack.push_back({m, piece.b, tm, piece.tb});
        stack.push_back({piece.a, m, piece.ta, tm});
    }
    LineClipResult result;
    if (tLow <= tHigh) {
        result.visible = true;
        result.segment = {low, high};
    }
    return result;
}

} // namespace sightline

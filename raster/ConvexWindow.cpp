// #17: convexity test, inner normals, splitting non-convex polygons into convex pieces.
#include "raster/ConvexWindow.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sightline {

namespace {

double cross(const Vec2d& a, const Vec2d& b) {
    return a.x * b.y - a.y * b.x;
}

std::size_t next(std::size_t i, std::size_t n) {
    return i + 1 == n ? 0 : i + 1;
}

// Length scale of the split's rounding: cut points are rounded, so a vertex closer than this
// to the line of its neighbours counts as collinear (else rounding would make new "reflex"
// vertices to split again and again).
double splitTolerance(const Polygon2d& p) {
    double largest = 0;
    for (const Vec2d& v : p) {
        largest = std::max({largest, std::abs(v.x), std::abs(v.y)});
    }
    return 1e-12 * largest;
}

// Drops vertices where the polygon goes straight on (within `tol` of the line through its
// neighbours, going forwards); they change nothing.
Polygon2d removeCollinear(const Polygon2d& polygon, double tol) {
    Polygon2d p = removeDuplicateVertices(polygon);
    bool changed = true;
    while (changed && p.size() >= 3) {
        changed = false;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const Vec2d& a = p[(i + p.size() - 1) % p.size()];
            const Vec2d& b = p[i];
            const Vec2d& c = p[next(i, p.size())];
            const double ac = glm::length(c - a);
            if (ac > 0 && std::abs(cross(c - a, b - a)) <= tol * ac && glm::dot(b - a, c - b) > 0) {
                p.erase(p.begin() + std::ptrdiff_t(i));
                changed = true;
                break;
            }
        }
    }
    return p;
}

} // namespace

Polygon2d removeDuplicateVertices(const Polygon2d& polygon) {
    Polygon2d out;
    out.reserve(polygon.size());
    for (const Vec2d& v : polygon) {
        if (out.empty() || out.back() != v) {
            out.push_back(v);
        }
    }
    while (out.size() > 1 && out.back() == out.front()) {
        out.pop_back();
    }
    return out;
}

double signedArea(const Polygon2d& polygon) {
    double twice = 0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        twice += cross(polygon[i], polygon[next(i, polygon.size())]);
    }
    return twice / 2;
}

ConvexityReport analyzeConvexity(const Polygon2d& polygon) {
    ConvexityReport report;
    report.vertices = removeDuplicateVertices(polygon);
    const Polygon2d& v = report.vertices;
    const std::size_t n = v.size();
    if (n < 3) {
        report.reason = "fewer than 3 distinct vertices";
        return report;
    }
    bool positive = false;
    bool negative = false;
    bool reversal = false;
    double turning = 0; // total turning angle; +-2 pi for a polygon that winds once
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2d e1 = v[next(i, n)] - v[i];
        const Vec2d e2 = v[next(next(i, n), n)] - v[next(i, n)];
        const double c = cross(e1, e2);
        report.crossProducts.push_back(c);
        positive = positive || c > 0;
        negative = negative || c < 0;
        reversal = reversal || (c == 0 && glm::dot(e1, e2) < 0);
        turning += std::atan2(c, glm::dot(e1, e2));
    }
    if (!positive && !negative) {
        report.reason = "all cross products are zero: the polygon is a segment";
        return report;
    }
    report.shape = PolygonShape::NonConvex;
    if (positive && negative) {
        report.reason = "cross products of adjacent edges have both signs";
    } else if (reversal) {
        report.reason = "an edge turns straight back on the previous one";
    } else if (std::abs(turning) > 3 * kPi) {
        report.reason = "the boundary winds more than once (self-intersecting)";
    } else {
        report.shape = PolygonShape::Convex;
        report.orientation = positive ? 1 : -1;
    }
    return report;
}

std::vector<Vec2d> innerNormals(const Polygon2d& convex, int orientation) {
    std::vector<Vec2d> normals;
    normals.reserve(convex.size());
    for (std::size_t i = 0; i < convex.size(); ++i) {
        const Vec2d c = convex[next(i, convex.size())] - convex[i];
        const Vec2d left(-c.y, c.x);
        // + 0.0 turns a negative zero into zero (the normals are printed).
        normals.push_back((orientation > 0 ? left : -left) + Vec2d(0.0));
    }
    return normals;
}

ConvexWindow::ConvexWindow(const Polygon2d& polygon) {
    const ConvexityReport report = analyzeConvexity(polygon);
    if (report.shape != PolygonShape::Convex) {
        throw std::invalid_argument("window is not convex: " + report.reason);
    }
    m_vertices = report.vertices;
    m_orientation = report.orientation;
    m_normals = innerNormals(m_vertices, m_orientation);
}

ConvexWindow ConvexWindow::fromRect(const ClipRect& r) {
    return ConvexWindow(
        Polygon2d{{r.xmin, r.ymin}, {r.xmax, r.ymin}, {r.xmax, r.ymax}, {r.xmin, r.ymax}});
}

namespace {

// One split step of #17 on a counter-clockwise polygon without collinear vertices. Returns
// false when the polygon is convex; otherwise fills `a`, `b` with the two parts.
bool splitOnce(const Polygon2d& p, double tol, Polygon2d& a, Polygon2d& b, ClipTrace* trace) {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t i1 = next(i, n);
        const std::size_t i2 = next(i1, n);
        const Vec2d d = p[i1] - p[i];
        const double len = glm::length(d);
        // Ordinate of V[i+2] after V[i] moved to the origin and V[i+1] rotated onto +x.
        const double y2 = cross(d, p[i2] - p[i]) / len;
        if (y2 >= -tol) {
            continue;
        }
        // V[i+1] is reflex: cut along the x axis (the line of edge i) beyond V[i+1].
        double bestS = std::numeric_limits<double>::infinity();
        std::size_t bestJ = n;
        Vec2d hit(0.0);
        for (std::size_t j = 0; j < n; ++j) {
            const std::size_t j1 = next(j, n);
            if (j == i || j == i1) {
                continue; // the edges that meet at V[i+1]
            }
            const Vec2d e = p[j1] - p[j];
            const double den = cross(d, e);
            const Vec2d w = p[j] - p[i1];
            if (den == 0) {
                // Parallel: a collinear edge is met first at its nearer end.
                if (cross(d, w) == 0) {
                    for (const std::size_t k : {j, j1}) {
                        const double s = glm::dot(p[k] - p[i1], d) / (len * len);
                        if (s > 0 && s < bestS) {
                            bestS = s;
                            bestJ = j;
                            hit = p[k];
                        }
                    }
                }
                continue;
            }
            const double s = cross(w, e) / den; // along d from V[i+1]
            const double u = cross(w, d) / den; // along edge j
            if (s > 0 && u >= 0 && u <= 1 && s < bestS) {
                bestS = s;
                bestJ = j;
                hit = p[j] + u * e; // on the edge's line, exactly so for axis-parallel edges
                // A cut through (or within rounding of) a vertex ends exactly on it.
                if (u == 0 || glm::length(hit - p[j]) <= tol) {
                    hit = p[j];
                } else if (u == 1 || glm::length(hit - p[j1]) <= tol) {
                    hit = p[j1];
                }
            }
        }
        if (bestJ == n) {
            throw std::runtime_error("convex split: the cut from a reflex vertex met no edge");
        }
        if (trace != nullptr) {
            TraceStep& step = traceStep(trace, "split");
            step.num("i", double(i)).num("reflex_vertex", double(i1));
            step.num("x", p[i1].x).num("y", p[i1].y).num("y_next_rotated", y2);
            step.num("cut_x", hit.x).num("cut_y", hit.y).num("cut_edge", double(bestJ));
        }
        // a: V[i+1] .. V[j], X     b: X, V[j+1] .. V[i], V[i+1]
        a.clear();
        b.clear();
        for (std::size_t k = i1;; k = next(k, n)) {
            a.push_back(p[k]);
            if (k == bestJ) {
                break;
            }
        }
        a.push_back(hit);
        b.push_back(hit);
        for (std::size_t k = next(bestJ, n);; k = next(k, n)) {
            b.push_back(p[k]);
            if (k == i1) {
                break;
            }
        }
        return true;
    }
    return false;
}

} // namespace

std::vector<Polygon2d> splitIntoConvex(const Polygon2d& polygon, ClipTrace* trace) {
    const double tol = splitTolerance(polygon);
    Polygon2d start = removeCollinear(polygon, tol);
    const double area = signedArea(start);
    if (start.size() < 3 || area == 0) {
        throw std::invalid_argument("convex split: degenerate polygon");
    }
    const bool clockwise = area < 0;
    if (clockwise) {
        std::reverse(start.begin(), start.end());
    }
    std::vector<Polygon2d> pieces;
    std::vector<Polygon2d> work{start};
    // Each split removes one reflex vertex, so n splits always suffice; the bound turns a
    // numerical surprise into an error instead of a hang.
    std::size_t budget = 4 * start.size() + 8;
    Polygon2d a;
    Polygon2d b;
    while (!work.empty()) {
        if (budget-- == 0) {
            throw std::runtime_error("convex split: did not converge");
        }
        Polygon2d p = std::move(work.back());
        work.pop_back();
        if (splitOnce(p, tol, a, b, trace)) {
            for (Polygon2d* part : {&a, &b}) {
                Polygon2d q = removeCollinear(*part, tol);
                if (q.size() >= 3 && signedArea(q) > 0) {
                    work.push_back(std::move(q));
                }
            }
        } else {
            pieces.push_back(std::move(p));
        }
    }
    if (clockwise) {
        for (Polygon2d& piece : pieces) {
            std::reverse(piece.begin(), piece.end());
        }
    }
    return pieces;
}

} // namespace sightline

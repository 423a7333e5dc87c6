// #19: Weiler-Atherton clipping of polygons by non-convex regions, with holes; inner
// (intersection) and outer (difference) results.
//
// The notes' steps: (2) doubly linked cyclic vertex lists of subject and clip, (3) all
// intersections of their edges, (4) inserted into both lists, (5) split into entry and exit
// points, then the walk: from an entry point along the subject list to the next intersection,
// over to the clip list (forward for inner clipping, backward for outer clipping), back at the
// next intersection, until the start is reached.
//
// What makes it robust here: every decision is exact. Coordinates are put on an integer grid
// (scaled by a power of two so the largest magnitude is below 2^40; any coordinate with at most
// 40 significant bits relative to the largest, e.g. every integer and pixel coordinate, is kept
// exactly), all predicates are integer determinants (int128, int256 for ordering along an edge).
// Instead of alternating entry/exit flags, which break on touching vertices and shared edges,
// each piece of an edge between two list nodes is classified as inside, outside, on a shared
// edge of the same direction or of the opposite direction, from the exact local configuration
// at its start node; the walk follows exactly the pieces that belong to the result. Vertex
// intersections and coincident edges are then ordinary cases, and the walk is bounded by the
// number of pieces: it ends or throws, it never loops.
#include "raster/GridPredicates.h"
#include "raster/PolygonClipping.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace sightline {

namespace {

using namespace grid;

// A direction leaving a node along a boundary: along an edge that starts there (outgoing), or
// back along an edge that ends there (incoming).
struct Spoke {
    i64 dx = 0;
    i64 dy = 0;
    bool outgoing = false;
    friend bool operator==(const Spoke&, const Spoke&) = default;
};

struct Node {
    long double x = 0; // grid coordinates
    long double y = 0;
    bool vertex = false;          // an input vertex (grid point) rather than a crossing
    GridPoint grid;               // the vertex, when `vertex`
    std::vector<Spoke> spokes[2]; // boundary directions of the subject (0) and the clip (1)
};

struct Insert {
    int node = 0;
    i128 num = 0; // parameter along the edge, num / den, den > 0
    i128 den = 1;
};

struct EdgeRef {
    int ring = 0;
    GridPoint a;
    GridPoint b;
    int startNode = 0;
    int endNode = 0;
    std::vector<Insert> inserts;
};

enum class Side { Inside, Outside, SharedSame, SharedOpposite };

const char* sideName(Side s) {
    switch (s) {
    case Side::Inside:
        return "inside";
    case Side::Outside:
        return "outside";
    case Side::SharedSame:
        return "shared, same direction";
    case Side::SharedOpposite:
        return "shared, opposite direction";
    }
    return "";
}

struct Piece {
    int from = 0;
    int to = 0;
    i64 dx = 0; // direction of the original edge (grid vector)
    i64 dy = 0;
    Side side = Side::Outside;
    int edge = 0;
};

class Clipper {
public:
    Clipper(const PolygonWithHoles& subject, const PolygonWithHoles& clip, ClipTrace* trace)
        : m_trace(trace) {
        double largest = 0;
        for (const PolygonWithHoles* p : {&subject, &clip}) {
            for (const Polygon2d* ring : ringsOf(*p)) {
                for (const Vec2d& v : *ring) {
                    largest = std::max({largest, std::abs(v.x), std::abs(v.y)});
                }
            }
        }
        // Scale by 2^k so the largest magnitude lies in [2^39, 2^40).
        int exponent = 0;
        std::frexp(largest == 0 ? 1.0 : largest, &exponent);
        m_scale = std::ldexp(1.0, 40 - exponent);
        addPolygon(0, subject);
        addPolygon(1, clip);
    }

    PolygonSet run(bool outer) {
        findIntersections();
        buildPieces(0);
        buildPieces(1);
        classify(0);
        classify(1);
        return walk(outer);
    }

private:
    static std::vector<const Polygon2d*> ringsOf(const PolygonWithHoles& p) {
        std::vector<const Polygon2d*> rings{&p.outer};
        for (const Polygon2d& h : p.holes) {
            rings.push_back(&h);
        }
        return rings;
    }

    int nodeAt(const GridPoint& g) {
        const auto [it, added] = m_vertexNodes.try_emplace(g, int(m_nodes.size()));
        if (added) {
            Node n;
            n.x = static_cast<long double>(g.x);
            n.y = static_cast<long double>(g.y);
            n.vertex = true;
            n.grid = g;
            m_nodes.push_back(n);
        }
        return it->second;
    }

    void addSpoke(int node, int polygon, Spoke s) {
        auto& list = m_nodes[std::size_t(node)].spokes[polygon];
        if (std::find(list.begin(), list.end(), s) == list.end()) {
            list.push_back(s);
        }
    }

    // Rings on the grid, duplicates removed, oriented with the region on the left (outer
    // counter-clockwise, holes clockwise) whatever the input orientation.
    void addPolygon(int polygon, const PolygonWithHoles& p) {
        bool first = true;
        for (const Polygon2d* ring : ringsOf(p)) {
            std::vector<GridPoint> g;
            for (const Vec2d& v : *ring) {
                if (!std::isfinite(v.x) || !std::isfinite(v.y)) {
                    throw std::invalid_argument("weiler-atherton: coordinate is not finite");
                }
                const GridPoint q{i64(std::llround(v.x * m_scale)),
                                  i64(std::llround(v.y * m_scale))};
                if (g.empty() || !(g.back() == q)) {
                    g.push_back(q);
                }
            }
            while (g.size() > 1 && g.back() == g.front()) {
                g.pop_back();
            }
            i128 twiceArea = 0;
            for (std::size_t i = 0; i < g.size(); ++i) {
                const GridPoint& a = g[i];
                const GridPoint& b = g[(i + 1) % g.size()];
                twiceArea += cross(a.x, a.y, b.x, b.y);
            }
            if (g.size() < 3 || twiceArea == 0) {
                throw std::invalid_argument(std::string("weiler-atherton: ") +
                                            (polygon == 0 ? "subject" : "clip") +
                                            " ring with fewer than 3 vertices or zero area");
            }
            if ((twiceArea > 0) != first) {
                std::reverse(g.begin(), g.end());
            }
            first = false;
            const int ringIndex = int(m_rings[polygon].size());
            m_rings[polygon].push_back(g);
            for (std::size_t i = 0; i < g.size(); ++i) {
                const GridPoint& a = g[i];
                const GridPoint& b = g[(i + 1) % g.size()];
                const GridPoint& prev = g[(i + g.size() - 1) % g.size()];
                EdgeRef e;
                e.ring = ringIndex;
                e.a = a;
                e.b = b;
                e.startNode = nodeAt(a);
                e.endNode = nodeAt(b);
                addSpoke(e.startNode, polygon, {b.x - a.x, b.y - a.y, true});
                addSpoke(e.startNode, polygon, {prev.x - a.x, prev.y - a.y, false});
                m_edges[polygon].push_back(e);
            }
        }
    }

    // Vertex p (a node) lies inside edge e of `polygon`: list it there and give it e's spokes.
    void insertVertex(int polygon, EdgeRef& e, const GridPoint& p) {
        const int node = nodeAt(p);
        for (const Insert& in : e.inserts) {
            if (in.node == node) {
                return;
            }
        }
        const i64 dx = e.b.x - e.a.x;
        const i64 dy = e.b.y - e.a.y;
        e.inserts.push_back({node, dot(p.x - e.a.x, p.y - e.a.y, dx, dy), dot(dx, dy, dx, dy)});
        addSpoke(node, polygon, {dx, dy, true});
        addSpoke(node, polygon, {-dx, -dy, false});
        if (m_trace != nullptr) {
            traceStep(m_trace, "intersection")
                .label("type", "vertex on edge")
                .label("edge_of", polygon == 0 ? "subject" : "clip")
                .num("x", double(p.x) / m_scale)
                .num("y", double(p.y) / m_scale);
        }
    }

    // Rings of one region may touch in a point (a hole touching the outer boundary): that
    // vertex becomes a node of the other ring's edge too, so the walk can part there.
    void ringTouches(int polygon) {
        for (EdgeRef& e : m_edges[polygon]) {
            for (std::size_t r = 0; r < m_rings[polygon].size(); ++r) {
                if (int(r) == e.ring) {
                    continue;
                }
                for (const GridPoint& v : m_rings[polygon][r]) {
                    if (orient(e.a, e.b, v) == 0 && strictlyBetween(e.a, e.b, v)) {
                        insertVertex(polygon, e, v);
                    }
                }
            }
        }
    }

    // #19 step 3: all intersections of subject and clip edges, exactly.
    void findIntersections() {
        ringTouches(0);
        ringTouches(1);
        for (EdgeRef& e : m_edges[0]) {
            const i64 exMin = std::min(e.a.x, e.b.x), exMax = std::max(e.a.x, e.b.x);
            const i64 eyMin = std::min(e.a.y, e.b.y), eyMax = std::max(e.a.y, e.b.y);
            for (EdgeRef& f : m_edges[1]) {
                if (std::max(f.a.x, f.b.x) < exMin || std::min(f.a.x, f.b.x) > exMax ||
                    std::max(f.a.y, f.b.y) < eyMin || std::min(f.a.y, f.b.y) > eyMax) {
                    continue;
                }
                const int oa = orient(f.a, f.b, e.a);
                const int ob = orient(f.a, f.b, e.b);
                const int oc = orient(e.a, e.b, f.a);
                const int od = orient(e.a, e.b, f.b);
                if (oa * ob < 0 && oc * od < 0) {
                    addCrossing(e, f);
                    continue;
                }
                // Touching and overlapping: a vertex of one strictly inside the other's edge
                // (collinear overlaps are the case where all four orientations are zero).
                if (oa == 0 && strictlyBetween(f.a, f.b, e.a)) {
                    insertVertex(1, f, e.a);
                }
                if (ob == 0 && strictlyBetween(f.a, f.b, e.b)) {
                    insertVertex(1, f, e.b);
                }
                if (oc == 0 && strictlyBetween(e.a, e.b, f.a)) {
                    insertVertex(0, e, f.a);
                }
                if (od == 0 && strictlyBetween(e.a, e.b, f.b)) {
                    insertVertex(0, e, f.b);
                }
            }
        }
    }

    void addCrossing(EdgeRef& e, EdgeRef& f) {
        const i64 ex = e.b.x - e.a.x, ey = e.b.y - e.a.y;
        const i64 fx = f.b.x - f.a.x, fy = f.b.y - f.a.y;
        const i64 wx = f.a.x - e.a.x, wy = f.a.y - e.a.y;
        i128 den = cross(ex, ey, fx, fy);
        i128 te = cross(wx, wy, fx, fy); // along e: te / den
        i128 tf = cross(wx, wy, ex, ey); // along f: tf / den
        if (den < 0) {
            den = -den;
            te = -te;
            tf = -tf;
        }
        Node n;
        const long double t = static_cast<long double>(te) / static_cast<long double>(den);
        n.x = static_cast<long double>(e.a.x) + t * static_cast<long double>(ex);
        n.y = static_cast<long double>(e.a.y) + t * static_cast<long double>(ey);
        n.spokes[0] = {{ex, ey, true}, {-ex, -ey, false}};
        n.spokes[1] = {{fx, fy, true}, {-fx, -fy, false}};
        const int node = int(m_nodes.size());
        m_nodes.push_back(n);
        e.inserts.push_back({node, te, den});
        f.inserts.push_back({node, tf, den});
        if (m_trace != nullptr) {
            traceStep(m_trace, "intersection")
                .label("type", "crossing")
                .num("x", double(n.x) / m_scale)
                .num("y", double(n.y) / m_scale)
                .num("t_subject", double(t))
                .num("t_clip",
                     double(static_cast<long double>(tf) / static_cast<long double>(den)));
        }
    }

    // #19 step 4: the intersections in their places in the lists, as pieces between nodes.
    void buildPieces(int polygon) {
        std::vector<Piece>& pieces = m_pieces[polygon];
        for (std::size_t k = 0; k < m_edges[polygon].size(); ++k) {
            EdgeRef& e = m_edges[polygon][k];
            std::sort(e.inserts.begin(), e.inserts.end(), [](const Insert& p, const Insert& q) {
                return fractionLess(p.num, p.den, q.num, q.den);
            });
            int from = e.startNode;
            const i64 dx = e.b.x - e.a.x, dy = e.b.y - e.a.y;
            for (const Insert& in : e.inserts) {
                pieces.push_back({from, in.node, dx, dy, Side::Outside, int(k)});
                from = in.node;
            }
            pieces.push_back({from, e.endNode, dx, dy, Side::Outside, int(k)});
        }
    }

    // Even-odd point-in-region test of a grid vertex that is not on the other boundary.
    bool vertexInside(const GridPoint& p, int polygon) const {
        bool inside = false;
        for (const auto& ring : m_rings[polygon]) {
            for (std::size_t i = 0; i < ring.size(); ++i) {
                const GridPoint& a = ring[i];
                const GridPoint& b = ring[(i + 1) % ring.size()];
                if ((a.y > p.y) != (b.y > p.y)) {
                    const int o = orient(a, b, p);
                    if ((b.y > a.y) ? o > 0 : o < 0) {
                        inside = !inside;
                    }
                }
            }
        }
        return inside;
    }

    // #19 step 5, exactly: which side of the other region each piece runs on.
    void classify(int polygon) {
        const int other = 1 - polygon;
        for (Piece& piece : m_pieces[polygon]) {
            const Node& n = m_nodes[std::size_t(piece.from)];
            const auto& spokes = n.spokes[other];
            if (spokes.empty()) {
                // Off the other boundary: only input vertices (crossings lie on both).
                piece.side = vertexInside(n.grid, other) ? Side::Inside : Side::Outside;
                continue;
            }
            // On the other boundary at the start: a spoke along the piece makes it shared;
            // otherwise the first spoke clockwise from the piece decides (the region lies to the
            // left of the other's edges: counter-clockwise of an outgoing spoke is inside,
            // counter-clockwise of an incoming one is outside).
            const Spoke* nearest = nullptr;
            bool shared = false;
            for (const Spoke& s : spokes) {
                if (angleClass(piece.dx, piece.dy, s.dx, s.dy) == 0) {
                    piece.side = s.outgoing ? Side::SharedSame : Side::SharedOpposite;
                    shared = true;
                    break;
                }
                // clockwise from the piece = smallest counter-clockwise angle from the piece,
                // counted in (0, 2 pi): compare by the angle from the reversed piece.
                if (nearest == nullptr ||
                    cwLess(piece.dx, piece.dy, s.dx, s.dy, nearest->dx, nearest->dy)) {
                    nearest = &s;
                }
            }
            if (!shared) {
                piece.side = nearest->outgoing ? Side::Inside : Side::Outside;
            }
        }
    }

    struct Directed {
        int from = 0;
        int to = 0;
        i64 dx = 0;
        i64 dy = 0;
        int polygon = 0;
        bool used = false;
    };

    PolygonSet walk(bool outer) {
        // The result's pieces: inner = subject inside clip, clip inside subject, shared edges
        // of the same direction once; outer = subject outside clip, clip inside subject
        // walked backwards (#19: "the clip list is walked in reverse order"), shared edges of
        // opposite direction once.
        std::vector<Directed> edges;
        std::vector<int> firstOfSubject(m_pieces[0].size(), -1);
        for (std::size_t k = 0; k < m_pieces[0].size(); ++k) {
            const Piece& p = m_pieces[0][k];
            const bool take = outer ? (p.side == Side::Outside || p.side == Side::SharedOpposite)
                                    : (p.side == Side::Inside || p.side == Side::SharedSame);
            if (take) {
                firstOfSubject[k] = int(edges.size());
                edges.push_back({p.from, p.to, p.dx, p.dy, 0, false});
            }
        }
        for (const Piece& p : m_pieces[1]) {
            if (p.side == Side::Inside) {
                if (outer) {
                    edges.push_back({p.to, p.from, -p.dx, -p.dy, 1, false});
                } else {
                    edges.push_back({p.from, p.to, p.dx, p.dy, 1, false});
                }
            }
        }
        std::vector<std::vector<int>> out(m_nodes.size());
        for (std::size_t i = 0; i < edges.size(); ++i) {
            out[std::size_t(edges[i].from)].push_back(int(i));
        }
        // Start points: first the entry (inner) or exit (outer) points of the subject list, in
        // list order, then whatever is left (rings that meet no intersection).
        std::vector<int> starts;
        const auto& sp = m_pieces[0];
        for (std::size_t k = 0; k < sp.size(); ++k) {
            // The previous piece in the same cyclic ring list.
            const int ring = m_edges[0][std::size_t(sp[k].edge)].ring;
            std::size_t prev = k;
            if (k > 0 && m_edges[0][std::size_t(sp[k - 1].edge)].ring == ring) {
                prev = k - 1;
            } else {
                while (prev + 1 < sp.size() &&
                       m_edges[0][std::size_t(sp[prev + 1].edge)].ring == ring) {
                    ++prev;
                }
            }
            const bool onOther = !m_nodes[std::size_t(sp[k].from)].spokes[1].empty();
            if (firstOfSubject[k] >= 0 && onOther && firstOfSubject[prev] < 0) {
                starts.push_back(firstOfSubject[k]);
                if (m_trace != nullptr) {
                    traceStep(m_trace, outer ? "exit point" : "entry point")
                        .num("x", outX(sp[k].from))
                        .num("y", outY(sp[k].from))
                        .label("before", sideName(sp[prev].side))
                        .label("after", sideName(sp[k].side));
                }
            }
        }
        for (std::size_t i = 0; i < edges.size(); ++i) {
            starts.push_back(int(i));
        }

        std::vector<std::vector<int>> rings;
        std::size_t budget = edges.size() + 1; // each step uses one edge: the walk must end
        for (const int start : starts) {
            if (edges[std::size_t(start)].used) {
                continue;
            }
            std::vector<int> ring;
            int current = start;
            const int startNode = edges[std::size_t(start)].from;
            TraceStep* step = m_trace ? &traceStep(m_trace, "ring") : nullptr;
            std::string path;
            while (true) {
                if (budget-- == 0) {
                    throw std::runtime_error("weiler-atherton: walk exceeded its bound");
                }
                Directed& e = edges[std::size_t(current)];
                e.used = true;
                ring.push_back(e.from);
                if (step != nullptr) {
                    path += e.polygon == 0 ? 'S' : 'C';
                }
                if (e.to == startNode) {
                    break;
                }
                int best = -1;
                for (const int c : out[std::size_t(e.to)]) {
                    const Directed& cand = edges[std::size_t(c)];
                    if (cand.used) {
                        continue;
                    }
                    // At a node where the result touches itself, turn most to the left: the
                    // region is on the left, so touching parts become separate polygons.
                    if (best < 0 || angleLess(e.dx, e.dy, edges[std::size_t(best)].dx,
                                              edges[std::size_t(best)].dy, cand.dx, cand.dy)) {
                        best = c;
                    }
                }
                if (best < 0) {
                    throw std::runtime_error("weiler-atherton: the walk found no way on at (" +
                                             std::to_string(outX(e.to)) + ", " +
                                             std::to_string(outY(e.to)) + ")");
                }
                current = best;
            }
            if (step != nullptr) {
                step->num("vertices", double(ring.size())).label("lists", path);
            }
            rings.push_back(std::move(ring));
        }
        return assemble(rings);
    }

    double outX(int node) const { return double(m_nodes[std::size_t(node)].x / m_scale); }
    double outY(int node) const { return double(m_nodes[std::size_t(node)].y / m_scale); }

    long double ringArea(const std::vector<int>& ring) const {
        long double twice = 0;
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const Node& a = m_nodes[std::size_t(ring[i])];
            const Node& b = m_nodes[std::size_t(ring[(i + 1) % ring.size()])];
            twice += a.x * b.y - a.y * b.x;
        }
        return twice / 2;
    }

    bool pointInRing(const Node& p, const std::vector<int>& ring) const {
        bool inside = false;
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const Node& a = m_nodes[std::size_t(ring[i])];
            const Node& b = m_nodes[std::size_t(ring[(i + 1) % ring.size()])];
            if ((a.y > p.y) != (b.y > p.y)) {
                const long double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if (x > p.x) {
                    inside = !inside;
                }
            }
        }
        return inside;
    }

    // Outer rings (counter-clockwise here) with their holes (clockwise), each hole given to the
    // smallest outer ring that holds it; output in the notes' orientation.
    PolygonSet assemble(const std::vector<std::vector<int>>& rings) const {
        std::vector<std::size_t> outers;
        std::vector<std::size_t> holes;
        std::vector<long double> areas(rings.size());
        for (std::size_t i = 0; i < rings.size(); ++i) {
            areas[i] = ringArea(rings[i]);
            if (areas[i] > 0) {
                outers.push_back(i);
            } else if (areas[i] < 0) {
                holes.push_back(i);
            }
        }
        PolygonSet result(outers.size());
        const auto toPolygon = [&](const std::vector<int>& ring, bool reverse) {
            Polygon2d p;
            p.reserve(ring.size());
            for (const int n : ring) {
                p.emplace_back(outX(n), outY(n));
            }
            if (reverse) {
                std::reverse(p.begin(), p.end());
            }
            return p;
        };
        for (std::size_t k = 0; k < outers.size(); ++k) {
            result[k].outer = toPolygon(rings[outers[k]], true); // clockwise (#19)
        }
        for (const std::size_t h : holes) {
            std::size_t owner = outers.size();
            for (std::size_t k = 0; k < outers.size(); ++k) {
                const auto& o = rings[outers[k]];
                // A hole vertex that is not a node of the outer ring is strictly inside or
                // outside it (rings of the result meet only at shared nodes).
                for (const int n : rings[h]) {
                    if (std::find(o.begin(), o.end(), n) != o.end()) {
                        continue;
                    }
                    if (pointInRing(m_nodes[std::size_t(n)], o) &&
                        (owner == outers.size() || areas[outers[k]] < areas[outers[owner]])) {
                        owner = k;
                    }
                    break;
                }
            }
            if (owner == outers.size()) {
                throw std::runtime_error("weiler-atherton: a hole of the result has no outer ring");
            }
            result[owner].holes.push_back(toPolygon(rings[h], true)); // counter-clockwise
        }
        return result;
    }

    ClipTrace* m_trace = nullptr;
    double m_scale = 1;
    std::map<GridPoint, int> m_vertexNodes;
    std::vector<Node> m_nodes;
    std::vector<std::vector<GridPoint>> m_rings[2];
    std::vector<EdgeRef> m_edges[2];
    std::vector<Piece> m_pieces[2];
};

} // namespace

PolygonSet weilerAtherton(const PolygonWithHoles& subject, const PolygonWithHoles& clip, bool outer,
                          ClipTrace* trace) {
    Clipper clipper(subject, clip, trace);
    return clipper.run(outer);
}

} // namespace sightline

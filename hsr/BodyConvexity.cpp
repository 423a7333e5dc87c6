// #24: convexity of bodies and their splitting by planes.
#include "hsr/BodyConvexity.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sightline {

namespace {

double bodySize(const std::vector<Vec3d>& vertices) {
    Vec3d lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const Vec3d& v : vertices) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    return vertices.empty() ? 1.0 : std::max(1.0, glm::length(hi - lo));
}

// Twice the vector area of a loop (Newell's sum of cross products).
Vec3d loopArea2(const std::vector<Vec3d>& loop) {
    Vec3d sum(0.0);
    for (std::size_t k = 0; k < loop.size(); ++k) {
        sum += glm::cross(loop[k], loop[(k + 1) % loop.size()]);
    }
    return sum;
}

std::vector<Vec3d> facePoints(const SurfaceModel& body, std::size_t face) {
    std::vector<Vec3d> pts;
    for (int id : body.faces[face]) {
        pts.push_back(body.vertices[std::size_t(id)]);
    }
    return pts;
}

// Whether a planar loop turns the same way (about `normal`) at every vertex.
bool loopConvex(const std::vector<Vec3d>& loop, const Vec3d& normal, double tolerance) {
    const std::size_t n = loop.size();
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3d e1 = loop[(k + 1) % n] - loop[k];
        const Vec3d e2 = loop[(k + 2) % n] - loop[(k + 1) % n];
        if (glm::dot(glm::cross(e1, e2), normal) < -tolerance * tolerance) {
            return false;
        }
    }
    return true;
}

// Builds a part's vertex list, merging points closer than the tolerance.
class PartBuilder {
public:
    explicit PartBuilder(double tolerance) : m_tol(tolerance) {}

    void addFace(const std::vector<Vec3d>& loop) {
        std::vector<int> ids;
        for (const Vec3d& p : loop) {
            const int id = indexOf(p);
            if (ids.empty() || ids.back() != id) {
                ids.push_back(id);
            }
        }
        while (ids.size() > 1 && ids.front() == ids.back()) {
            ids.pop_back();
        }
        if (ids.size() >= 3) {
            m_model.faces.push_back(std::move(ids));
        }
    }
    SurfaceModel& model() { return m_model; }

private:
    int indexOf(const Vec3d& p) {
        for (std::size_t k = 0; k < m_model.vertices.size(); ++k) {
            if (glm::length(m_model.vertices[k] - p) <= m_tol) {
                return int(k);
            }
        }
        m_model.vertices.push_back(p);
        return int(m_model.vertices.size() - 1);
    }

    double m_tol;
    SurfaceModel m_model;
};

// The convex hull of points in the plane, counter-clockwise about `normal` (Andrew's monotone
// chain in a (u, v) frame with u × v = normal).
std::vector<Vec3d> planarHull(const std::vector<Vec3d>& pts, const Vec3d& normal,
                              double tolerance) {
    const Vec3d helper = std::abs(normal.x) < 0.6 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0);
    const Vec3d u = glm::normalize(glm::cross(helper, normal));
    const Vec3d v = glm::cross(normal, u);
    struct P {
        double x, y;
        std::size_t k;
    };
    if (pts.size() < 3) {
        return {};
    }
    // Each point once: the same crossing comes from both faces at an edge, rounded apart, and
    // near-duplicates confuse the chain's turn tests.
    std::vector<P> q;
    for (std::size_t k = 0; k < pts.size(); ++k) {
        const bool seen = std::any_of(q.begin(), q.end(), [&](const P& o) {
            return glm::length(pts[o.k] - pts[k]) <= tolerance;
        });
        if (!seen) {
            q.push_back({glm::dot(pts[k], u), glm::dot(pts[k], v), k});
        }
    }
    if (q.size() < 3) {
        return {};
    }
    std::sort(q.begin(), q.end(),
              [](const P& a, const P& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    auto cross = [](const P& o, const P& a, const P& b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    const double areaTol = tolerance * tolerance;
    std::vector<P> hull(2 * q.size() + 1);
    std::size_t h = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        while (h >= 2 && cross(hull[h - 2], hull[h - 1], q[i]) <= areaTol) {
            --h;
        }
        hull[h++] = q[i];
    }
    for (std::size_t i = q.size() - 1, lower = h + 1; i-- > 0;) {
        while (h >= lower && cross(hull[h - 2], hull[h - 1], q[i]) <= areaTol) {
            --h;
        }
        hull[h++] = q[i];
    }
    std::vector<Vec3d> out;
    for (std::size_t i = 0; i + 1 < h; ++i) {
        out.push_back(pts[hull[i].k]);
    }
    return out;
}

} // namespace

Plane3d facePlane(const SurfaceModel& body, std::size_t face) {
    const std::vector<Vec3d> pts = facePoints(body, face);
    const Vec3d n = loopArea2(pts);
    const double len = glm::length(n);
    if (!(len > 0)) {
        return {Vec3d(0.0), 0.0};
    }
    Vec3d centroid(0.0);
    for (const Vec3d& p : pts) {
        centroid += p;
    }
    centroid /= double(pts.size());
    const Vec3d unit = n / len;
    return {unit, -glm::dot(unit, centroid)};
}

BodyConvexity analyzeBodyConvexity(const SurfaceModel& body, double epsilon) {
    BodyConvexity r;
    const double tol = epsilon * bodySize(body.vertices);
    if (body.faces.size() < 4) {
        r.face = body.faces.empty() ? -1 : 0;
        return r;
    }
    for (std::size_t f = 0; f < body.faces.size(); ++f) {
        const Plane3d p = facePlane(body, f);
        if (p.n == Vec3d(0.0)) {
            r.face = int(f);
            return r;
        }
        int sign = 0;
        bool mixed = false;
        for (const Vec3d& v : body.vertices) {
            const double s = p.eval(v);
            const int vs = s > tol ? 1 : (s < -tol ? -1 : 0);
            if (vs != 0 && sign != 0 && vs != sign) {
                mixed = true;
            }
            sign = sign == 0 ? vs : sign;
        }
        if (sign == 0) {
            r.face = int(f); // every vertex on the face's plane: a flat body
            return r;
        }
        if (mixed) {
            r.shape = BodyShape::NonConvex;
            r.face = int(f);
            return r;
        }
    }
    r.shape = BodyShape::Convex;
    return r;
}

std::vector<Vec3d> innerNormals(const SurfaceModel& body, double epsilon) {
    std::vector<Vec3d> normals;
    if (analyzeBodyConvexity(body, epsilon).shape != BodyShape::Convex) {
        return normals;
    }
    const double tol = epsilon * bodySize(body.vertices);
    for (std::size_t f = 0; f < body.faces.size(); ++f) {
        const Plane3d p = facePlane(body, f);
        double off = 0; // the perpendicular coordinate of a vertex off the face
        for (const Vec3d& v : body.vertices) {
            const double s = p.eval(v);
            if (std::abs(s) > tol) {
                off = s;
                break;
            }
        }
        normals.push_back(off > 0 ? p.n : -p.n);
    }
    return normals;
}

PolygonSplit3d splitConvexPolygon(const std::vector<Vec3d>& polygon, const Plane3d& plane,
                                  double tolerance) {
    PolygonSplit3d out;
    const double len = glm::length(plane.n);
    if (!(len > 0) || polygon.empty()) {
        return out;
    }
    auto side = [&](double s) { return s > tolerance ? 1 : (s < -tolerance ? -1 : 0); };
    const std::size_t n = polygon.size();
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3d& a = polygon[k];
        const Vec3d& b = polygon[(k + 1) % n];
        const double sa = plane.eval(a) / len, sb = plane.eval(b) / len;
        const int ca = side(sa), cb = side(sb);
        if (ca <= 0) {
            out.back.push_back(a);
        }
        if (ca >= 0) {
            out.front.push_back(a);
        }
        if (ca * cb < 0) {
            // A strict crossing: the point is on both sides.
            const Vec3d x = a + (sa / (sa - sb)) * (b - a);
            out.back.push_back(x);
            out.front.push_back(x);
        }
    }
    return out;
}

BodySplit splitBody(const SurfaceModel& body, const Plane3d& plane, double epsilon) {
    BodySplit r;
    const double len = glm::length(plane.n);
    if (!(len > 0) || !isFinite(plane.n) || !std::isfinite(plane.d)) {
        r.error = "the cutting plane has a zero or non-finite normal";
        return r;
    }
    const Plane3d unit{plane.n / len, plane.d / len};
    const double tol = epsilon * bodySize(body.vertices);
    PartBuilder back(tol), front(tol);
    std::vector<Vec3d> backOnPlane, frontOnPlane;
    auto keep = [&](const std::vector<Vec3d>& loop, PartBuilder& part, std::vector<Vec3d>& on) {
        if (loop.size() < 3 || glm::length(loopArea2(loop)) <= tol * tol) {
            return; // the side only touches the plane in an edge or a vertex
        }
        part.addFace(loop);
        for (const Vec3d& p : loop) {
            if (std::abs(unit.eval(p)) <= tol) {
                on.push_back(p);
            }
        }
    };
    for (std::size_t f = 0; f < body.faces.size(); ++f) {
        const std::vector<Vec3d> pts = facePoints(body, f);
        const Vec3d area = loopArea2(pts);
        if (!loopConvex(pts, area, tol)) {
            r.error = "face " + std::to_string(f) + " is not convex";
            return r;
        }
        bool inPlane = true;
        for (const Vec3d& p : pts) {
            inPlane = inPlane && std::abs(unit.eval(p)) <= tol;
        }
        if (inPlane) {
            // Outward along the plane's normal: the material is behind it. The cap replaces it.
            std::vector<Vec3d>& on = glm::dot(area, unit.n) > 0 ? backOnPlane : frontOnPlane;
            on.insert(on.end(), pts.begin(), pts.end());
            continue;
        }
        const PolygonSplit3d s = splitConvexPolygon(pts, unit, tol);
        keep(s.back, back, backOnPlane);
        keep(s.front, front, frontOnPlane);
    }
    // The caps: outward +n for the back side, −n for the front side.
    auto close = [&](PartBuilder& part, const std::vector<Vec3d>& on, const Vec3d& normal) {
        if (part.model().faces.empty()) {
            return true; // the plane does not reach this side
        }
        const std::vector<Vec3d> cap = planarHull(on, normal, tol);
        if (cap.size() >= 3) {
            part.addFace(cap);
        }
        Vec3d sum(0.0);
        double total = 0;
        for (std::size_t f = 0; f < part.model().faces.size(); ++f) {
            const Vec3d a = loopArea2(facePoints(part.model(), f));
            sum += a;
            total += glm::length(a);
        }
        return glm::length(sum) <= 1e-7 * total;
    };
    if (!close(back, backOnPlane, unit.n) || !close(front, frontOnPlane, -unit.n)) {
        r.error = "a side's section by the plane is not one convex polygon";
        return r;
    }
    r.back = std::move(back.model());
    r.front = std::move(front.model());
    r.ok = true;
    return r;
}

ConvexParts splitIntoConvexParts(const SurfaceModel& body, double epsilon) {
    ConvexParts r;
    std::vector<SurfaceModel> work{body};
    while (!work.empty()) {
        SurfaceModel b = std::move(work.back());
        work.pop_back();
        const BodyConvexity c = analyzeBodyConvexity(b, epsilon);
        if (c.shape == BodyShape::Degenerate) {
            r.error = "a part is degenerate (flat, or a face without area)";
            return r;
        }
        if (c.shape == BodyShape::Convex) {
            r.parts.push_back(std::move(b));
            continue;
        }
        if (r.parts.size() + work.size() > 1000) {
            r.error = "more than 1000 parts";
            return r;
        }
        // The first face the body is not convex about whose plane gives sides that splitBody
        // can close (a face plane whose section is several polygons is passed over).
        const double tol = epsilon * bodySize(b.vertices);
        BodySplit s;
        for (std::size_t f = std::size_t(c.face); f < b.faces.size() && !s.ok; ++f) {
            const Plane3d p = facePlane(b, f);
            bool below = false, above = false;
            for (const Vec3d& v : b.vertices) {
                below = below || p.eval(v) < -tol;
                above = above || p.eval(v) > tol;
            }
            if (below && above) {
                s = splitBody(b, p, epsilon);
            }
        }
        if (!s.ok) {
            r.error = s.error.empty() ? "no face plane splits the body" : s.error;
            return r;
        }
        // Off-plane vertices on both sides: neither side is empty.
        work.push_back(std::move(s.back));
        work.push_back(std::move(s.front));
    }
    r.ok = true;
    return r;
}

} // namespace sightline

// #20: conversions between the solid, surface and wireframe models.
#include "hsr/ObjectModels.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

namespace sightline {

namespace {

// A face polygon on its plane's (u, v) frame while it is being cut. `label` is the plane that
// made the edge from this vertex to the next (−1: the initial square, i.e. no plane yet).
struct FaceVertex {
    Vec2d q;
    int label;
};

// The point common to three planes, or false when they are (nearly) dependent.
bool intersectPlanes(const Plane3d& a, const Plane3d& b, const Plane3d& c, Vec3d& out) {
    const Vec3d bc = glm::cross(b.n, c.n);
    const double det = glm::dot(a.n, bc);
    if (!(std::abs(det) > 1e-12)) {
        return false;
    }
    out = -(a.d * bc + b.d * glm::cross(c.n, a.n) + c.d * glm::cross(a.n, b.n)) / det;
    return isFinite(out);
}

// Any unit vector perpendicular to the unit vector n.
Vec3d perpendicular(const Vec3d& n) {
    const Vec3d helper = std::abs(n.x) < 0.6 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0);
    return glm::normalize(glm::cross(helper, n));
}

enum class FaceCut { Face, Empty, Unbounded, Flat };

// Face `i`: the square of half-size `radius` on plane i, cut by every other plane in turn.
FaceCut cutFace(const std::vector<Plane3d>& planes, const std::vector<bool>& skip, std::size_t i,
                double radius, std::vector<FaceVertex>& poly, Vec3d& origin, Vec3d& u, Vec3d& v) {
    const Plane3d& p = planes[i];
    origin = -p.d * p.n;
    u = perpendicular(p.n);
    v = glm::cross(p.n, u); // u × v = n: counter-clockwise in (u, v) is so seen from outside
    poly = {{{-radius, -radius}, -1},
            {{radius, -radius}, -1},
            {{radius, radius}, -1},
            {{-radius, radius}, -1}};
    std::vector<FaceVertex> next;
    for (std::size_t j = 0; j < planes.size() && !poly.empty(); ++j) {
        if (j == i || skip[j]) {
            continue;
        }
        const Plane3d& c = planes[j];
        // Plane j restricted to plane i: e(a, b) = e0 + a·eu + b·ev ≤ 0.
        const double e0 = c.eval(origin), eu = glm::dot(c.n, u), ev = glm::dot(c.n, v);
        if (std::abs(eu) < 1e-14 && std::abs(ev) < 1e-14) {
            if (glm::dot(c.n, p.n) < 0 && std::abs(e0) <= 1e-12 * (1 + std::abs(p.d))) {
                return FaceCut::Flat; // the opposite plane at the same place
            }
            if (e0 > 0) {
                return FaceCut::Empty;
            }
            continue;
        }
        next.clear();
        const std::size_t n = poly.size();
        for (std::size_t k = 0; k < n; ++k) {
            const FaceVertex& a = poly[k];
            const FaceVertex& b = poly[(k + 1) % n];
            const double ea = e0 + eu * a.q.x + ev * a.q.y;
            const double eb = e0 + eu * b.q.x + ev * b.q.y;
            const bool ina = ea <= 0, inb = eb <= 0;
            if (ina) {
                next.push_back(a);
            }
            if (ina != inb) {
                const double t = ea / (ea - eb);
                const Vec2d x = a.q + t * (b.q - a.q);
                // Leaving: the new edge runs along plane j; entering: along a's old edge.
                next.push_back({x, ina ? int(j) : a.label});
            }
        }
        poly.swap(next);
    }
    if (poly.size() < 3) {
        return FaceCut::Empty;
    }
    for (const FaceVertex& fv : poly) {
        if (fv.label < 0) {
            return FaceCut::Unbounded;
        }
    }
    return FaceCut::Face;
}

double signedVolume(const SurfaceModel& s) {
    double six = 0;
    for (const std::vector<int>& f : s.faces) {
        for (std::size_t k = 1; k + 1 < f.size(); ++k) {
            six += glm::dot(
                s.vertices[std::size_t(f[0])],
                glm::cross(s.vertices[std::size_t(f[k])], s.vertices[std::size_t(f[k + 1])]));
        }
    }
    return six / 6.0;
}

SolidResult failure(std::string message) {
    SolidResult r;
    r.error = std::move(message);
    return r;
}

} // namespace

SolidResult solidToSurface(const SolidModel& solid, double epsilon) {
    if (solid.planes.size() < 4) {
        return failure("a bounded body needs at least 4 planes");
    }
    // Unit normals: distances, tolerances and the clipping all work in lengths.
    std::vector<Plane3d> planes;
    planes.reserve(solid.planes.size());
    double reach = 1;
    for (const Plane3d& p : solid.planes) {
        const double len = glm::length(p.n);
        if (!std::isfinite(len) || !std::isfinite(p.d) || !(len > 0)) {
            return failure("plane " + std::to_string(planes.size()) +
                           " has a zero or non-finite normal");
        }
        planes.push_back({p.n / len, p.d / len});
        reach = std::max(reach, std::abs(p.d / len));
    }
    // A repeated plane carries its face once.
    std::vector<bool> skip(planes.size(), false);
    SolidResult result;
    SolidSurface& out = result.value;
    for (std::size_t j = 0; j < planes.size(); ++j) {
        for (std::size_t i = 0; i < j && !skip[j]; ++i) {
            if (!skip[i] && glm::length(planes[i].n - planes[j].n) < 1e-12 &&
                std::abs(planes[i].d - planes[j].d) <= 1e-12 * reach) {
                skip[j] = true;
                out.redundantPlanes.push_back(int(j));
            }
        }
    }

    // Each face as 3D points with the plane triple of each vertex.
    struct RawFace {
        std::size_t plane;
        std::vector<Vec3d> points;
    };
    std::vector<RawFace> raw;
    std::vector<FaceVertex> poly;
    Vec3d lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (std::size_t i = 0; i < planes.size(); ++i) {
        if (skip[i]) {
            continue;
        }
        // The square must hold the face; one that still reaches it at 1e12 is unbounded.
        FaceCut cut = FaceCut::Unbounded;
        Vec3d origin, u, v;
        for (double radius = 1e3 * reach; radius <= 1e12 * reach && cut == FaceCut::Unbounded;
             radius *= 1e3) {
            cut = cutFace(planes, skip, i, radius, poly, origin, u, v);
        }
        if (cut == FaceCut::Flat) {
            return failure("the body is flat (planes " + std::to_string(i) +
                           " and an opposite one coincide)");
        }
        if (cut == FaceCut::Unbounded) {
            return failure("the body is unbounded (the face of plane " + std::to_string(i) +
                           " has no end)");
        }
        if (cut == FaceCut::Empty) {
            out.redundantPlanes.push_back(int(i));
            continue;
        }
        RawFace face{i, {}};
        const std::size_t n = poly.size();
        for (std::size_t k = 0; k < n; ++k) {
            const int before = poly[(k + n - 1) % n].label, after = poly[k].label;
            Vec3d x;
            if (before == after || !intersectPlanes(planes[i], planes[std::size_t(before)],
                                                    planes[std::size_t(after)], x)) {
                x = origin + poly[k].q.x * u + poly[k].q.y * v; // rounding made a sliver
            }
            face.points.push_back(x);
            lo = glm::min(lo, x);
            hi = glm::max(hi, x);
        }
        raw.push_back(std::move(face));
    }
    if (raw.empty()) {
        return failure("the body is empty (the planes have no common inner point)");
    }

    // Merge what is closer than epsilon × size: within a face (zero-length edges where more
    // than three planes meet) and across faces (the shared vertex indices).
    const double tol = epsilon * std::max(1.0, glm::length(hi - lo));
    SurfaceModel& s = out.surface;
    auto indexOf = [&](const Vec3d& x) {
        for (std::size_t k = 0; k < s.vertices.size(); ++k) {
            if (glm::length(s.vertices[k] - x) <= tol) {
                return int(k);
            }
        }
        s.vertices.push_back(x);
        return int(s.vertices.size() - 1);
    };
    for (const RawFace& face : raw) {
        std::vector<int> loop;
        for (const Vec3d& x : face.points) {
            const int id = indexOf(x);
            if (loop.empty() || loop.back() != id) {
                loop.push_back(id);
            }
        }
        while (loop.size() > 1 && loop.front() == loop.back()) {
            loop.pop_back();
        }
        if (loop.size() < 3) {
            out.redundantPlanes.push_back(int(face.plane)); // touches in an edge or a vertex
            continue;
        }
        s.faces.push_back(std::move(loop));
        out.facePlane.push_back(int(face.plane));
    }
    std::sort(out.redundantPlanes.begin(), out.redundantPlanes.end());
    if (s.faces.size() < 4 || !(signedVolume(s) > tol * tol * tol)) {
        return failure("the body is flat or degenerate (no inner volume)");
    }
    result.ok = true;
    return result;
}

WireframeModel surfaceToWireframe(const SurfaceModel& surface) {
    WireframeModel w;
    w.vertices = surface.vertices;
    std::set<std::pair<int, int>> seen;
    for (const std::vector<int>& f : surface.faces) {
        for (std::size_t k = 0; k < f.size(); ++k) {
            const int a = f[k], b = f[(k + 1) % f.size()];
            const std::pair<int, int> e(std::min(a, b), std::max(a, b));
            if (a != b && seen.insert(e).second) {
                w.edges.push_back({e.first, e.second});
            }
        }
    }
    return w;
}

} // namespace sightline

// #35: the penetration lines of two convex bodies, by clipping the faces of one by the other.
#include "hsr/RobertsPenetration.h"

#include <utility>

namespace sightline {

namespace {

// A vertex of the face being clipped, and the plane of B that made the side from it to the
// next vertex (kOwnSide: a side of A's own face).
struct ClipVertex {
    Vec3d p;
    std::uint32_t label;
};
constexpr std::uint32_t kOwnSide = ~std::uint32_t(0);

bool boundsOverlap(const Box3d& x, const Box3d& y) {
    return x.min.x <= y.max.x && y.min.x <= x.max.x && x.min.y <= y.max.y && y.min.y <= x.max.y &&
           x.min.z <= y.max.z && y.min.z <= x.max.z;
}

// Keeps the part of `in` where [X]·column ≥ margin, into `out`.
void clipByPlane(const std::vector<ClipVertex>& in, const Vec4d& column, std::uint32_t label,
                 double margin, std::vector<ClipVertex>& out) {
    out.clear();
    const std::size_t n = in.size();
    for (std::size_t i = 0; i < n; ++i) {
        const ClipVertex& u = in[i];
        const ClipVertex& v = in[(i + 1) % n];
        const double hu = glm::dot(Vec4d(u.p, 1.0), column) - margin;
        const double hv = glm::dot(Vec4d(v.p, 1.0), column) - margin;
        if (hu >= 0) {
            out.push_back(u);
            if (hv < 0) {
                // Leaving B through this plane: the side from here on runs along it.
                out.push_back({u.p + (v.p - u.p) * (hu / (hu - hv)), label});
            }
        } else if (hv >= 0) {
            // Entering: the rest of the side u → v is still the side u's label says.
            out.push_back({u.p + (v.p - u.p) * (hu / (hu - hv)), u.label});
        }
    }
}

} // namespace

void penetrationSegments(const std::vector<RobertsBody>& bodies, std::uint32_t a, std::uint32_t b,
                         double margin, std::vector<PenetrationSegment>& out) {
    const RobertsBody& A = bodies[a];
    const RobertsBody& B = bodies[b];
    if (!boundsOverlap(A.bounds, B.bounds)) {
        return;
    }
    std::vector<ClipVertex> polygon, next;
    for (std::uint32_t f = 0; f < A.faces.size(); ++f) {
        polygon.clear();
        for (const std::uint32_t v : A.faces[f]) {
            polygon.push_back({A.vertices[v], kOwnSide});
        }
        for (std::uint32_t j = 0; j < B.matrix.size() && polygon.size() >= 3; ++j) {
            clipByPlane(polygon, B.matrix[j], j, margin, next);
            std::swap(polygon, next);
        }
        if (polygon.size() < 3) {
            continue;
        }
        for (std::size_t i = 0; i < polygon.size(); ++i) {
            const ClipVertex& u = polygon[i];
            const ClipVertex& v = polygon[(i + 1) % polygon.size()];
            if (u.label != kOwnSide && glm::length(v.p - u.p) > margin) {
                out.push_back({u.p, v.p, a, f, b, u.label});
            }
        }
    }
}

} // namespace sightline

// The Fuchs–Kedem–Naylor BSP tree: see BspTree.h.
#include "hsr/BspTree.h"

#include "hsr/ConvexSplit.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace sightline {

BspNode trianglePlane(const SceneTriangle& t) {
    const Vec3d p0(t.position[0]), p1(t.position[1]), p2(t.position[2]);
    const Vec3d n = glm::cross(p1 - p0, p2 - p0);
    const double length = glm::length(n);
    BspNode plane;
    if (!(length > 0) || !std::isfinite(length)) {
        return plane; // degenerate: no plane
    }
    plane.normal = n / length;
    // Through the centroid: the plane's error is spread over the three vertices.
    plane.offset = glm::dot(plane.normal, (p0 + p1 + p2) / 3.0);
    return plane;
}

int BspTree::side(const BspNode& plane, const Vec3f& p) const {
    const double d = plane.distance(Vec3d(p));
    return d > m_epsilon ? 1 : (d < -m_epsilon ? -1 : 0);
}

std::size_t BspTree::chooseSplitter(const std::vector<SceneTriangle>& list) const {
    const std::size_t n = list.size();
    const std::size_t stride = std::max<std::size_t>(1, n / kSampleSize);
    std::size_t best = n;
    std::int64_t bestScore = 0;
    for (int c = 0; c < kCandidates; ++c) {
        // Candidate c: the first non-degenerate triangle from c·n/K on.
        std::size_t k = std::size_t(c) * n / kCandidates;
        BspNode plane;
        for (; k < n; ++k) {
            plane = trianglePlane(list[k]);
            if (plane.normal != Vec3d(0)) {
                break;
            }
        }
        if (k == n || k == best) {
            continue;
        }
        std::int64_t splits = 0, front = 0, back = 0;
        for (std::size_t i = 0; i < n; i += stride) {
            int lo = 1, hi = -1;
            for (const Vec3f& p : list[i].position) {
                const int s = side(plane, p);
                lo = std::min(lo, s);
                hi = std::max(hi, s);
            }
            if (lo < 0 && hi > 0) {
                ++splits;
            } else if (hi > 0) {
                ++front;
            } else if (lo < 0) {
                ++back;
            }
        }
        const std::int64_t score = splits * kSplitWeight + std::abs(front - back);
        if (best == n || score < bestScore) {
            best = k;
            bestScore = score;
        }
    }
    return best;
}

namespace {

bool lexicographicLess(const Vec3d& a, const Vec3d& b) {
    if (a.x != b.x) {
        return a.x < b.x;
    }
    if (a.y != b.y) {
        return a.y < b.y;
    }
    return a.z < b.z;
}

struct PieceVertex {
    Vec3f position, normal;
};

// The convex piece (3 or 4 vertices) fanned into fragments of `source`.
void emitPiece(const SceneTriangle& source, const PieceVertex* v, int count,
               std::vector<SceneTriangle>& out) {
    for (int k = 2; k < count; ++k) {
        SceneTriangle f = source;
        const PieceVertex* corner[3] = {&v[0], &v[k - 1], &v[k]};
        for (int i = 0; i < 3; ++i) {
            f.position[i] = corner[i]->position;
            f.normal[i] = corner[i]->normal;
        }
        out.push_back(f);
    }
}

} // namespace

void BspTree::split(const SceneTriangle& t, const BspNode& plane, std::vector<SceneTriangle>& front,
                    std::vector<SceneTriangle>& back) const {
    const PieceVertex vertices[3] = {
        {t.position[0], t.normal[0]}, {t.position[1], t.normal[1]}, {t.position[2], t.normal[2]}};
    const int sides[3] = {side(plane, t.position[0]), side(plane, t.position[1]),
                          side(plane, t.position[2])};
    // The edge crosses the plane: from its endpoints in a fixed order, in double.
    const auto cut = [&](int i, int j) {
        const bool iFirst = lexicographicLess(Vec3d(t.position[i]), Vec3d(t.position[j]));
        const int a = iFirst ? i : j, b = iFirst ? j : i;
        const Vec3d pa(t.position[a]), pb(t.position[b]);
        const double da = plane.distance(pa), db = plane.distance(pb);
        const double s = da / (da - db);
        const Vec3d na(t.normal[a]), nb(t.normal[b]);
        const Vec3d n = na + s * (nb - na);
        const double length = glm::length(n);
        return PieceVertex{Vec3f(pa + s * (pb - pa)),
                           length > 0 ? Vec3f(n / length) : t.faceNormal};
    };
    PieceVertex frontPiece[4], backPiece[4];
    int frontCount = 0, backCount = 0;
    splitConvexPolygon(vertices, sides, 3, cut, frontPiece, frontCount, backPiece, backCount);
    emitPiece(t, frontPiece, frontCount, front);
    emitPiece(t, backPiece, backCount, back);
}

void BspTree::build(std::vector<SceneTriangle> triangles) {
    m_nodes.clear();
    m_fragments.clear();
    m_splits = 0;
    m_depth = 0;
    float largest = 0;
    for (const SceneTriangle& t : triangles) {
        for (const Vec3f& p : t.position) {
            largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
        }
    }
    m_epsilon = 1e-9 * std::max(1.0, double(largest));
    if (triangles.empty()) {
        return;
    }
    m_fragments.reserve(triangles.size());
    std::vector<Work> stack;
    m_nodes.emplace_back();
    stack.push_back(Work{0, 1, std::move(triangles)});
    while (!stack.empty()) {
        Work work = std::move(stack.back());
        stack.pop_back();
        m_depth = std::max(m_depth, work.depth);
        const std::vector<SceneTriangle>& list = work.list;
        const std::size_t splitter = chooseSplitter(list);
        BspNode node;
        if (splitter < list.size()) {
            node = trianglePlane(list[splitter]);
        }
        node.first = std::uint32_t(m_fragments.size());
        std::vector<SceneTriangle> front, back;
        for (std::size_t i = 0; i < list.size(); ++i) {
            int lo = 1, hi = -1;
            if (i != splitter && node.normal != Vec3d(0)) {
                for (const Vec3f& p : list[i].position) {
                    const int s = side(node, p);
                    lo = std::min(lo, s);
                    hi = std::max(hi, s);
                }
            } else {
                lo = hi = 0; // the splitter itself, or no plane at all: kept at the node
            }
            if (lo < 0 && hi > 0) {
                split(list[i], node, front, back);
                ++m_splits;
            } else if (hi > 0) {
                front.push_back(list[i]);
            } else if (lo < 0) {
                back.push_back(list[i]);
            } else {
                m_fragments.push_back(list[i]);
            }
        }
        node.count = std::uint32_t(m_fragments.size()) - node.first;
        work.list.clear();
        work.list.shrink_to_fit();
        const std::uint32_t index = work.node;
        for (int s = 0; s < 2; ++s) {
            std::vector<SceneTriangle>& child = s == 0 ? front : back;
            if (child.empty()) {
                continue;
            }
            const auto childIndex = std::int32_t(m_nodes.size());
            (s == 0 ? node.front : node.back) = childIndex;
            m_nodes.emplace_back();
            stack.push_back(Work{std::uint32_t(childIndex), work.depth + 1, std::move(child)});
        }
        m_nodes[index] = node;
    }
}

void BspTree::backToFront(const Vec3d& eye, std::vector<std::uint32_t>& order,
                          std::vector<std::uint32_t>& stack) const {
    order.clear();
    stack.clear();
    if (m_nodes.empty()) {
        return;
    }
    // Entries: 2·node to visit a subtree, 2·node + 1 to draw the node's own polygons.
    stack.push_back(0);
    while (!stack.empty()) {
        const std::uint32_t entry = stack.back();
        stack.pop_back();
        const std::uint32_t index = entry >> 1;
        if (entry & 1u) {
            order.push_back(index);
            continue;
        }
        const BspNode& node = m_nodes[index];
        // The eye on the front side: the back subtree is the far one. On the plane itself the
        // node's polygons are edge-on and the two sides do not overlap on screen: any order.
        const bool eyeInFront = node.distance(eye) >= 0;
        const std::int32_t farSide = eyeInFront ? node.back : node.front;
        const std::int32_t nearSide = eyeInFront ? node.front : node.back;
        // Popped in reverse: far subtree, the node, near subtree.
        if (nearSide >= 0) {
            stack.push_back(std::uint32_t(nearSide) << 1);
        }
        stack.push_back((index << 1) | 1u);
        if (farSide >= 0) {
            stack.push_back(std::uint32_t(farSide) << 1);
        }
    }
}

} // namespace sightline

// A bounding volume hierarchy over boxes, built with the binned surface-area heuristic and laid
// out depth first (left child next to its parent), 32 bytes a node. The same structure holds
// the scene's objects and each mesh's triangles; traversal is a template so the per-primitive
// test inlines.
#pragma once

#include "core/Interval.h"
#include "core/Ray.h"

#include <array>
#include <cstdint>
#include <vector>

namespace sightline {

struct BoxF {
    Vec3f min{kInfinity};
    Vec3f max{-kInfinity};

    void expand(const BoxF& b) {
        min = glm::min(min, b.min);
        max = glm::max(max, b.max);
    }
    void expand(const Vec3f& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    Vec3f center() const { return 0.5f * (min + max); }
    float halfArea() const {
        const Vec3f e = glm::max(max - min, Vec3f(0));
        return e.x * e.y + e.y * e.z + e.z * e.x;
    }
};

struct BvhNode {
    Vec3f min;
    std::uint32_t offset; // leaf: first primitive in order(); interior: the right child
    Vec3f max;
    std::uint32_t count; // leaf: number of primitives (> 0); interior: 0
};
static_assert(sizeof(BvhNode) == 32);

// Per-ray constants for the slab tests, computed once per ray, not per node.
struct RayTraversal {
    Vec3f origin;
    Vec3f invDirection;
    std::array<int, 3> negative; // direction component < 0

    explicit RayTraversal(const Ray& ray)
        : origin(ray.origin),
          invDirection(1.0f / ray.direction), negative{ray.direction.x < 0, ray.direction.y < 0,
                                                       ray.direction.z < 0} {}

    // Entry distance into the node's box within [tMin, tMax], or +inf on a miss. NaN from
    // 0·inf (origin on a slab plane, direction parallel) is dropped by the comparisons' order.
    float enter(const BvhNode& n, float tMin, float tMax) const {
        const float* lo = &n.min.x;
        const float* hi = &n.max.x;
        for (int a = 0; a < 3; ++a) {
            const float t0 = ((negative[a] ? hi[a] : lo[a]) - origin[a]) * invDirection[a];
            const float t1 = ((negative[a] ? lo[a] : hi[a]) - origin[a]) * invDirection[a];
            tMin = t0 > tMin ? t0 : tMin;
            // Robust slab test (Ize 2013): widen the far distance by 2 ulp-ish of float error.
            tMax = t1 * 1.0000004f < tMax ? t1 * 1.0000004f : tMax;
        }
        return tMin <= tMax ? tMin : kInfinity;
    }
};

class Bvh {
public:
    // Builds over the given primitive boxes; `maxLeafSize` primitives at most per leaf.
    void build(const std::vector<BoxF>& bounds, int maxLeafSize = 4);

    const std::vector<BvhNode>& nodes() const { return m_nodes; }
    // Leaf ranges index this permutation of the primitives.
    const std::vector<std::uint32_t>& order() const { return m_order; }
    bool empty() const { return m_nodes.empty(); }
    BoxF bounds() const { return empty() ? BoxF{} : BoxF{m_nodes[0].min, m_nodes[0].max}; }

    // Visits leaves front to back. `test(k, tMax)` returns true when it found a hit closer
    // than tMax and lowered tMax; k is the position in leaf order (order()[k] is the input
    // index). With `anyHit` the first hit ends the traversal.
    template <bool anyHit, typename Test>
    bool traverse(const Ray& ray, Interval range, Test&& test) const;

private:
    struct BuildItem {
        BoxF box;
        Vec3f centroid;
        std::uint32_t primitive;
    };
    std::uint32_t buildRange(std::vector<BuildItem>& items, std::uint32_t begin, std::uint32_t end,
                             int maxLeafSize, int depth);

    std::vector<BvhNode> m_nodes;
    std::vector<std::uint32_t> m_order;
};

template <bool anyHit, typename Test>
bool Bvh::traverse(const Ray& ray, Interval range, Test&& test) const {
    if (m_nodes.empty()) {
        return false;
    }
    const RayTraversal rt(ray);
    float tMax = range.max;
    bool found = false;
    std::uint32_t stack[64];
    int top = 0;
    std::uint32_t current = 0;
    if (rt.enter(m_nodes[0], range.min, tMax) == kInfinity) {
        return false;
    }
    for (;;) {
        const BvhNode& node = m_nodes[current];
        if (node.count > 0) {
            for (std::uint32_t i = 0; i < node.count; ++i) {
                if (test(node.offset + i, tMax)) {
                    found = true;
                    if constexpr (anyHit) {
                        return true;
                    }
                }
            }
        } else {
            const std::uint32_t left = current + 1, right = node.offset;
            const float tl = rt.enter(m_nodes[left], range.min, tMax);
            const float tr = rt.enter(m_nodes[right], range.min, tMax);
            if (tl != kInfinity && tr != kInfinity) {
                // Nearer child first; the farther waits on the stack.
                const bool leftFirst = tl <= tr;
                stack[top++] = leftFirst ? right : left;
                current = leftFirst ? left : right;
                continue;
            }
            if (tl != kInfinity) {
                current = left;
                continue;
            }
            if (tr != kInfinity) {
                current = right;
                continue;
            }
        }
        // Pop until a node is still in front of the current nearest hit.
        for (;;) {
            if (top == 0) {
                return found;
            }
            current = stack[--top];
            if (rt.enter(m_nodes[current], range.min, tMax) != kInfinity) {
                break;
            }
        }
    }
}

} // namespace sightline

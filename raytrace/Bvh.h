// A binary bounding volume hierarchy over boxes, built with the binned surface-area heuristic
// and laid out depth first (left child next to its parent), 32 bytes a node. WideBvh collapses
// it into the 8-wide tree that rays traverse.
#pragma once

#include "core/math/Interval.h"
#include "core/math/Ray.h"

#include <array>
#if defined(__SSE__)
#include <immintrin.h>
#endif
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
          invDirection(reciprocal(ray.direction)), negative{ray.direction.x < 0,
                                                            ray.direction.y < 0,
                                                            ray.direction.z < 0} {}

    // 1/d in one vector division instead of three scalar ones: it heads every traversal's
    // dependency chain. A zero component gives ±inf, as the slab tests expect.
    static Vec3f reciprocal(const Vec3f& d) {
#if defined(__SSE__)
        alignas(16) float out[4];
        _mm_store_ps(out, _mm_div_ps(_mm_set1_ps(1.0f), _mm_setr_ps(d.x, d.y, d.z, 1.0f)));
        return {out[0], out[1], out[2]};
#else
        return 1.0f / d;
#endif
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

} // namespace sightline

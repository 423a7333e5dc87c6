// The scene triangles' spatial storage order: see SpatialOrder.h.
#include "hsr/SpatialOrder.h"

#include <algorithm>
#include <cmath>

namespace sightline {

namespace {

// The 10 low bits of v spread to every third bit.
std::uint32_t spread(std::uint32_t v) {
    v &= 0x3FFu;
    v = (v | v << 16) & 0x030000FFu;
    v = (v | v << 8) & 0x0300F00Fu;
    v = (v | v << 4) & 0x030C30C3u;
    v = (v | v << 2) & 0x09249249u;
    return v;
}

std::uint32_t cell(float x, float lo, float size) {
    const float f = size > 0.0f ? (x - lo) / size * 1024.0f : 0.0f;
    // NaN and below-zero to cell 0, beyond the box to the last.
    return f >= 1023.0f ? 1023u : f > 0.0f ? std::uint32_t(f) : 0u;
}

Vec3f centroid(const SceneTriangle& tri) {
    return (tri.position[0] + tri.position[1] + tri.position[2]) / 3.0f;
}

} // namespace

std::uint32_t mortonCode(const Vec3f& p, const Vec3f& lo, const Vec3f& size) {
    return spread(cell(p.x, lo.x, size.x)) | spread(cell(p.y, lo.y, size.y)) << 1 |
           spread(cell(p.z, lo.z, size.z)) << 2;
}

std::vector<std::uint32_t> spatialOrder(const std::vector<SceneTriangle>& triangles) {
    // Per object: its rank (order of first triangle) and its centroids' bounding box, in an
    // array indexed by objectId (1-based, dense: the scene's object indices). This runs in
    // every setScene, so once per frame for an animated scene: no hash map, no comparison sort.
    struct Box {
        std::uint32_t rank = ~std::uint32_t(0);
        Vec3f lo{0}, hi{0};
    };
    std::uint32_t maxId = 0;
    for (const SceneTriangle& tri : triangles) {
        maxId = std::max(maxId, tri.objectId);
    }
    std::vector<Box> boxes(std::size_t(maxId) + 1);
    std::uint32_t objects = 0;
    for (const SceneTriangle& tri : triangles) {
        const Vec3f c = centroid(tri);
        Box& box = boxes[tri.objectId];
        if (box.rank == ~std::uint32_t(0)) {
            box = {objects++, c, c};
        } else {
            box.lo = glm::min(box.lo, c);
            box.hi = glm::max(box.hi, c);
        }
    }
    // Keys rank · 2^30 + Morton code, sorted by a stable LSD radix sort (11-bit digits, only as
    // many passes as the largest key needs), so equal keys keep the scene order.
    const std::size_t n = triangles.size();
    std::vector<std::uint64_t> key(n), keyNext(n);
    std::vector<std::uint32_t> order(n), orderNext(n);
    std::uint64_t largest = 0;
    for (std::size_t t = 0; t < n; ++t) {
        const Box& box = boxes[triangles[t].objectId];
        key[t] = std::uint64_t(box.rank) << 30 |
                 mortonCode(centroid(triangles[t]), box.lo, box.hi - box.lo);
        order[t] = std::uint32_t(t);
        largest = std::max(largest, key[t]);
    }
    constexpr int kDigitBits = 11;
    constexpr std::size_t kBuckets = std::size_t(1) << kDigitBits;
    std::vector<std::size_t> start(kBuckets);
    for (int shift = 0; shift < 64 && (largest >> shift) != 0; shift += kDigitBits) {
        std::fill(start.begin(), start.end(), 0);
        for (std::size_t i = 0; i < n; ++i) {
            ++start[(key[i] >> shift) & (kBuckets - 1)];
        }
        std::size_t sum = 0;
        for (std::size_t& b : start) {
            const std::size_t count = b;
            b = sum;
            sum += count;
        }
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t at = start[(key[i] >> shift) & (kBuckets - 1)]++;
            keyNext[at] = key[i];
            orderNext[at] = order[i];
        }
        key.swap(keyNext);
        order.swap(orderNext);
    }
    return order;
}

} // namespace sightline

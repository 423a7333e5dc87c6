// The scene triangles' spatial storage order: see SpatialOrder.h.
#include "hsr/SpatialOrder.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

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
    // Per object: its rank (order of first triangle) and its centroids' bounding box.
    struct Box {
        std::uint32_t rank;
        Vec3f lo, hi;
    };
    std::unordered_map<std::uint32_t, Box> boxes;
    for (const SceneTriangle& tri : triangles) {
        const Vec3f c = centroid(tri);
        const auto [at, added] =
            boxes.try_emplace(tri.objectId, Box{std::uint32_t(boxes.size()), c, c});
        if (!added) {
            at->second.lo = glm::min(at->second.lo, c);
            at->second.hi = glm::max(at->second.hi, c);
        }
    }
    // (object rank, Morton code, scene index), sorted.
    struct Key {
        std::uint32_t rank, code, t;
    };
    std::vector<Key> keys(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const Box& box = boxes.at(triangles[t].objectId);
        keys[t] = {box.rank, mortonCode(centroid(triangles[t]), box.lo, box.hi - box.lo),
                   std::uint32_t(t)};
    }
    std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
        return a.rank != b.rank ? a.rank < b.rank : a.code != b.code ? a.code < b.code : a.t < b.t;
    });
    std::vector<std::uint32_t> order(triangles.size());
    for (std::size_t slot = 0; slot < keys.size(); ++slot) {
        order[slot] = keys[slot].t;
    }
    return order;
}

} // namespace sightline

#include "raytrace/Bvh.h"

#include <algorithm>

namespace sightline {

namespace {

constexpr int kBins = 16;
constexpr int kMaxDepth = 60; // traversal keeps a stack of 64
// SAH costs relative to one primitive test.
constexpr float kTraversalCost = 1.0f;
constexpr float kPrimitiveCost = 1.0f;

} // namespace

void Bvh::build(const std::vector<BoxF>& bounds, int maxLeafSize) {
    m_nodes.clear();
    m_order.clear();
    if (bounds.empty()) {
        return;
    }
    std::vector<BuildItem> items(bounds.size());
    for (std::size_t i = 0; i < bounds.size(); ++i) {
        items[i] = {bounds[i], bounds[i].center(), std::uint32_t(i)};
    }
    m_nodes.reserve(2 * bounds.size());
    buildRange(items, 0, std::uint32_t(items.size()), maxLeafSize, 0);
    m_nodes.shrink_to_fit();
    // Leaves index the primitives in the order the partitioning left them.
    m_order.resize(items.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
        m_order[i] = items[i].primitive;
    }
}

std::uint32_t Bvh::buildRange(std::vector<BuildItem>& items, std::uint32_t begin, std::uint32_t end,
                              int maxLeafSize, int depth) {
    const std::uint32_t index = std::uint32_t(m_nodes.size());
    m_nodes.push_back({});
    BoxF box, centroids;
    for (std::uint32_t i = begin; i < end; ++i) {
        box.expand(items[i].box);
        centroids.expand(items[i].centroid);
    }
    const std::uint32_t count = end - begin;
    auto makeLeaf = [&] {
        m_nodes[index] = {box.min, begin, box.max, count};
        return index;
    };
    if (count <= 1 || depth >= kMaxDepth) {
        return makeLeaf();
    }

    // Binned SAH, trying all three axes.
    float bestCost = kInfinity;
    int bestAxis = -1, bestSplit = 0;
    const Vec3f extent = centroids.max - centroids.min;
    for (int axis = 0; axis < 3; ++axis) {
        if (!(extent[axis] > 0)) {
            continue;
        }
        BoxF binBox[kBins];
        std::uint32_t binCount[kBins] = {};
        const float scale = kBins / extent[axis];
        for (std::uint32_t i = begin; i < end; ++i) {
            const int b =
                std::min(kBins - 1, int((items[i].centroid[axis] - centroids.min[axis]) * scale));
            binBox[b].expand(items[i].box);
            ++binCount[b];
        }
        // Sweep from the right to get the area of every suffix, then from the left.
        float rightArea[kBins];
        std::uint32_t rightCount[kBins];
        BoxF acc;
        std::uint32_t n = 0;
        for (int b = kBins - 1; b > 0; --b) {
            acc.expand(binBox[b]);
            n += binCount[b];
            rightArea[b] = acc.halfArea();
            rightCount[b] = n;
        }
        acc = BoxF{};
        n = 0;
        for (int split = 1; split < kBins; ++split) {
            acc.expand(binBox[split - 1]);
            n += binCount[split - 1];
            if (n == 0 || rightCount[split] == 0) {
                continue;
            }
            const float cost =
                acc.halfArea() * float(n) + rightArea[split] * float(rightCount[split]);
            if (cost < bestCost) {
                bestCost = cost;
                bestAxis = axis;
                bestSplit = split;
            }
        }
    }

    const float leafCost = kPrimitiveCost * float(count);
    const float splitCost = kTraversalCost + kPrimitiveCost * bestCost / box.halfArea();
    if (bestAxis < 0 || (count <= std::uint32_t(maxLeafSize) && leafCost <= splitCost)) {
        if (bestAxis < 0 && count > std::uint32_t(maxLeafSize)) {
            // Every centroid coincides: split the range in half so leaves stay small.
            const std::uint32_t mid = begin + count / 2;
            buildRange(items, begin, mid, maxLeafSize, depth + 1);
            const std::uint32_t right = buildRange(items, mid, end, maxLeafSize, depth + 1);
            m_nodes[index] = {box.min, right, box.max, 0};
            return index;
        }
        return makeLeaf();
    }

    const float scale = kBins / extent[bestAxis];
    const auto mid =
        std::partition(items.begin() + begin, items.begin() + end, [&](const BuildItem& it) {
            return std::min(kBins - 1, int((it.centroid[bestAxis] - centroids.min[bestAxis]) *
                                           scale)) < bestSplit;
        });
    const std::uint32_t split = std::uint32_t(mid - items.begin());
    buildRange(items, begin, split, maxLeafSize, depth + 1);
    const std::uint32_t right = buildRange(items, split, end, maxLeafSize, depth + 1);
    m_nodes[index] = {box.min, right, box.max, 0};
    return index;
}

} // namespace sightline

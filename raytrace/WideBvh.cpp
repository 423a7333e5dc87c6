#include "raytrace/WideBvh.h"

namespace sightline {

namespace {

void setSlot(WideNode& node, int slot, const BvhNode& child, std::uint32_t childIndex,
             std::uint32_t count) {
    node.minX[slot] = child.min.x;
    node.minY[slot] = child.min.y;
    node.minZ[slot] = child.min.z;
    node.maxX[slot] = child.max.x;
    node.maxY[slot] = child.max.y;
    node.maxZ[slot] = child.max.z;
    node.child[slot] = childIndex;
    node.count[slot] = count;
}

float halfArea(const BvhNode& n) {
    const Vec3f e = glm::max(n.max - n.min, Vec3f(0));
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

} // namespace

void WideBvh::build(const std::vector<BoxF>& bounds, int maxLeafSize) {
    m_nodes.clear();
    m_order.clear();
    m_rootLeafCount = 0;
    Bvh binary;
    binary.build(bounds, maxLeafSize);
    m_order = binary.order();
    if (binary.empty()) {
        return;
    }
    const std::vector<BvhNode>& nodes = binary.nodes();
    if (nodes[0].count > 0) {
        m_rootLeafCount = nodes[0].count;
        return;
    }
    // Collapse: a wide node takes a binary node's children, then keeps opening its largest
    // interior child until it has eight (the surface-area order keeps big boxes shallow).
    struct Pending {
        std::uint32_t binary;
        std::uint32_t wide;
    };
    std::vector<Pending> work{{0, 0}};
    m_nodes.emplace_back();
    while (!work.empty()) {
        const Pending item = work.back();
        work.pop_back();
        std::vector<std::uint32_t> children{item.binary + 1, nodes[item.binary].offset};
        while (children.size() < 8) {
            int open = -1;
            float best = -1;
            for (std::size_t i = 0; i < children.size(); ++i) {
                const BvhNode& c = nodes[children[i]];
                if (c.count == 0 && halfArea(c) > best) {
                    best = halfArea(c);
                    open = int(i);
                }
            }
            if (open < 0) {
                break;
            }
            const std::uint32_t n = children[std::size_t(open)];
            children[std::size_t(open)] = n + 1;
            children.push_back(nodes[n].offset);
        }
        WideNode wide;
        for (int s = 0; s < 8; ++s) {
            wide.minX[s] = wide.minY[s] = wide.minZ[s] = kInfinity;
            wide.maxX[s] = wide.maxY[s] = wide.maxZ[s] = -kInfinity;
            wide.child[s] = 0;
            wide.count[s] = 0;
        }
        for (std::size_t s = 0; s < children.size(); ++s) {
            const BvhNode& c = nodes[children[s]];
            if (c.count > 0) {
                setSlot(wide, int(s), c, c.offset, c.count);
            } else {
                const std::uint32_t index = std::uint32_t(m_nodes.size());
                m_nodes.emplace_back();
                setSlot(wide, int(s), c, index, 0);
                work.push_back({children[s], index});
            }
        }
        m_nodes[item.wide] = wide;
    }
}

} // namespace sightline

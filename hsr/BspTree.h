// The binary space-partitioning tree of Fuchs, Kedem and Naylor (1980) over the scene's
// world-space triangles: beyond the notes, which stop at the list-priority methods (#33–#34,
// depth sort); the BSP tree is their answer to the cases depth sorting cannot order (cyclic
// overlap, interpenetration): those polygons are split until an order exists.
//
// Build (once per scene): pick a splitter among a few candidates of the list, partition the
// rest by its plane into a front list (positive side, the side its face normal points to) and
// a back list, recurse on both. A triangle that straddles the plane is cut along it into two
// convex pieces (triangle + triangle or triangle + quad, the quad fanned into two triangles),
// each a fragment keeping the source's objectId, material and face normal; a vertex made on an
// edge is computed in double from the edge's endpoints taken in a fixed order (so the
// neighbour sharing the edge makes the same point), then stored in float like every scene
// vertex; shading normals are interpolated along the edge. Triangles within `epsilon` of the
// plane at every vertex are coplanar and kept at the node. A vertex within epsilon of the plane
// counts on both sides, so a triangle touching the plane is not split.
//
// Splitter choice: up to kCandidates triangles spread evenly over the list (deterministic);
// the one with the least splits·kSplitWeight + |front − back| over (a sample of) the list,
// i.e. fewest splits first and balance to break near ties. Degenerate triangles (no plane)
// are never splitters; a list of only those becomes one node with no plane.
//
// Traversal (per frame): from the eye, at each node the subtree on the far side of its plane,
// then the node's own polygons, then the near side: painting in this order draws every
// polygon before all those that could hide it, so no depth test is needed.
// Both the build and the traversal use explicit stacks: a convex object yields a chain as deep
// as its polygon count.
#pragma once

#include "core/math/Math.h"
#include "hsr/PolygonPipeline.h"

#include <cstdint>
#include <vector>

namespace sightline {

struct BspNode {
    Vec3d normal{0};         // unit plane normal (zero: a node of degenerate triangles only)
    double offset = 0;       // the plane is normal·p = offset
    std::uint32_t first = 0; // the node's coplanar fragments: fragments()[first, first + count)
    std::uint32_t count = 0;
    std::int32_t front = -1; // child node indices, −1 where empty
    std::int32_t back = -1;

    double distance(const Vec3d& p) const { return glm::dot(normal, p) - offset; }
};

class BspTree {
public:
    static constexpr int kCandidates = 8;
    static constexpr std::int64_t kSplitWeight = 8;
    static constexpr std::size_t kSampleSize = 2048; // triangles scored per candidate at most

    // Builds the tree; `triangles` are consumed. Node 0 is the root (no nodes: empty input).
    void build(std::vector<SceneTriangle> triangles);

    const std::vector<BspNode>& nodes() const { return m_nodes; }
    const std::vector<SceneTriangle>& fragments() const { return m_fragments; }
    std::uint64_t splits() const { return m_splits; }
    int depth() const { return m_depth; } // nodes on the longest root-to-leaf path
    // Distances within this of a plane count as on it: 1e-9 × the largest coordinate magnitude.
    double epsilon() const { return m_epsilon; }

    // The nodes in back-to-front order seen from `eye` (far side, node, near side). `stack` is
    // scratch; neither allocates once they have grown to the tree's size.
    void backToFront(const Vec3d& eye, std::vector<std::uint32_t>& order,
                     std::vector<std::uint32_t>& stack) const;

private:
    struct Work {
        std::uint32_t node;
        int depth;
        std::vector<SceneTriangle> list;
    };
    std::size_t chooseSplitter(const std::vector<SceneTriangle>& list) const;
    void split(const SceneTriangle& t, const BspNode& plane, std::vector<SceneTriangle>& front,
               std::vector<SceneTriangle>& back) const;
    int side(const BspNode& plane, const Vec3f& p) const;

    std::vector<BspNode> m_nodes;
    std::vector<SceneTriangle> m_fragments;
    std::uint64_t m_splits = 0;
    int m_depth = 0;
    double m_epsilon = 0;
};

// The plane through a triangle in double (zero normal when degenerate).
BspNode trianglePlane(const SceneTriangle& t);

} // namespace sightline

// Cutting a convex polygon in two by a plane, shared by the methods that split polygons: the
// BSP tree's build (hsr/BspTree.h) and the priority list's cyclic overlaps (#33, the polygon P
// "cut by the plane carrying Q", hsr/PriorityListRenderer.h).
//
// The caller classifies the vertices (side +1, −1, or 0 for "on the plane", with its own
// tolerance) and makes the point where a crossing edge meets the plane (`cut(i, j)`), so each
// method keeps its own vertex type and its own rule for a reproducible cut point. A vertex on
// the plane goes to both pieces, and each crossing edge gives one new vertex to both; the
// pieces keep the polygon's winding. A convex polygon of n vertices gives pieces of at most
// n + 1 vertices each.
#pragma once

namespace sightline {

// `front` and `back` must hold count + 1 vertices each.
template <class Vertex, class Cut>
void splitConvexPolygon(const Vertex* vertices, const int* side, int count, const Cut& cut,
                        Vertex* front, int& frontCount, Vertex* back, int& backCount) {
    frontCount = 0;
    backCount = 0;
    for (int i = 0; i < count; ++i) {
        const int j = (i + 1) % count;
        if (side[i] >= 0) {
            front[frontCount++] = vertices[i];
        }
        if (side[i] <= 0) {
            back[backCount++] = vertices[i];
        }
        if (side[i] * side[j] < 0) {
            const Vertex c = cut(i, j);
            front[frontCount++] = c;
            back[backCount++] = c;
        }
    }
}

} // namespace sightline

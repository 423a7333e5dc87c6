// #6: real-time scan conversion with an active edge list (САР). The edges are first ordered by
// the scanline where they start (the notes, y up: by decreasing y of the upper vertex; here y
// grows downwards, so by increasing first scanline), edges starting on the same scanline by
// their second vertex. For each edge the list keeps x (crossing on the current scanline), dx
// (its change per scanline) and dy (scanlines left); on each scanline the edges whose group
// starts there join the active list, the list is ordered by x, the crossings are filled in
// pairs, then every edge steps x += dx, dy -= 1 and leaves the list when dy reaches 0.
//
// The notes draw three layouts of the edge table, all three are here (EdgeListLayout):
//  I   y-groups: one bucket per scanline holding the (x, dx, dy) records starting there (a
//      bucket sort of the edges by first scanline) -- "the inexpensive method";
//  II  one sequential list of records sorted by first scanline, the active edges being the
//      window between two pointers (begin, end): end moves on as groups start, finished edges
//      are removed by compacting the window;
//  III a y-table holding, per scanline, the index of the first record of its group in a record
//      pool, the records (x, dx, dy, link) chained by their link field; the active list is a
//      chain through the same link fields.
// x and dx are exact fixed-point rationals (raster/PolygonEdges.h), so the incremental x never
// drifts and the top-left rule is decided exactly.
#include "raster/PolygonEdges.h"

#include <algorithm>

namespace sightline {

namespace {

using fill::EdgeCursor;
using fill::EdgeRecord;

struct Active {
    int edge = 0; // index into the records
    EdgeCursor c;
    int dyLeft = 0;
};

// Edges that cross a scanline of the image, with their first visible scanline (an edge that
// starts above row 0 joins on row 0 with its crossing computed there directly: clipping).
int firstRow(const EdgeRecord& e) {
    return std::max(e.yStart, 0);
}
bool visible(const EdgeRecord& e, int height) {
    return e.yEnd() > 0 && e.yStart < height;
}

// The notes' order inside a group: by second (lower) vertex.
bool groupOrder(const std::vector<EdgeRecord>& edges, int a, int b) {
    const EdgeRecord& ea = edges[std::size_t(a)];
    const EdgeRecord& eb = edges[std::size_t(b)];
    return ea.bottom.y != eb.bottom.y ? ea.bottom.y < eb.bottom.y : a < b;
}

Active activate(const std::vector<EdgeRecord>& edges, int index, int y) {
    const EdgeRecord& e = edges[std::size_t(index)];
    return {index, e.cursorAt(y), e.yEnd() - y};
}

// x order of two active edges: by px (all the pairing needs), and for a tie in px by the exact
// fraction (crossing = px - e / den), compared in long double: that only orders the trace.
bool xBefore(const std::vector<EdgeRecord>& edges, const Active& a, const Active& b) {
    if (a.c.px != b.c.px) {
        return a.c.px < b.c.px;
    }
    const long double fa =
        static_cast<long double>(a.c.e) / static_cast<long double>(edges[std::size_t(a.edge)].den);
    const long double fb =
        static_cast<long double>(b.c.e) / static_cast<long double>(edges[std::size_t(b.edge)].den);
    return fa != fb ? fa > fb : a.edge < b.edge;
}

// Orders the active edges by x (insertion sort: the list is nearly sorted from the last
// scanline; only crossing edges of self-intersecting contours move).
template <class It>
void sortByX(const std::vector<EdgeRecord>& edges, It first, It last) {
    for (It i = first; i != last; ++i) {
        for (It j = i; j != first && xBefore(edges, *j, *(j - 1)); --j) {
            std::iter_swap(j - 1, j);
        }
    }
}

template <class It>
void traceActive(FillTrace* trace, const std::vector<EdgeRecord>& edges, int y, It first, It last) {
    if (trace == nullptr) {
        return;
    }
    for (It a = first; a != last; ++a) {
        const EdgeRecord& e = edges[std::size_t(a->edge)];
        trace->ael.push_back({y, e.id, e.crossingX(y), e.dxPerScanline(), a->dyLeft});
    }
}

template <class It>
void fillPairs(std::vector<Pixel>& out, int y, It first, It last, int width, FillTrace* trace) {
    for (It a = first; a != last && a + 1 != last; a += 2) {
        fill::emitSpan(out, y, a->c.px, (a + 1)->c.px, width, trace);
    }
}

// Layout I: y-groups.
void scanYGroups(const std::vector<EdgeRecord>& edges, int width, int height,
                 std::vector<Pixel>& out, FillTrace* trace) {
    std::vector<std::vector<int>> groups(static_cast<std::size_t>(height));
    for (int i = 0; i < int(edges.size()); ++i) {
        if (visible(edges[std::size_t(i)], height)) {
            groups[std::size_t(firstRow(edges[std::size_t(i)]))].push_back(i);
        }
    }
    for (int y = 0; y < height; ++y) {
        auto& g = groups[std::size_t(y)];
        std::sort(g.begin(), g.end(), [&](int a, int b) { return groupOrder(edges, a, b); });
        if (trace != nullptr && !g.empty()) {
            std::vector<int> row{y};
            for (const int i : g) {
                row.push_back(edges[std::size_t(i)].id);
            }
            trace->layoutTable.push_back(std::move(row));
        }
    }
    std::vector<Active> ael;
    ael.reserve(edges.size());
    for (int y = 0; y < height; ++y) {
        for (const int i : groups[std::size_t(y)]) {
            ael.push_back(activate(edges, i, y));
        }
        if (ael.empty()) {
            continue;
        }
        sortByX(edges, ael.begin(), ael.end());
        traceActive(trace, edges, y, ael.begin(), ael.end());
        fillPairs(out, y, ael.begin(), ael.end(), width, trace);
        for (Active& a : ael) {
            edges[std::size_t(a.edge)].step(a.c);
            --a.dyLeft;
        }
        std::erase_if(ael, [](const Active& a) { return a.dyLeft == 0; });
    }
}

// Layout II: one sorted sequential list, the active edges a window [begin, end) of it.
void scanSortedList(const std::vector<EdgeRecord>& edges, int width, int height,
                    std::vector<Pixel>& out, FillTrace* trace) {
    std::vector<int> order;
    order.reserve(edges.size());
    for (int i = 0; i < int(edges.size()); ++i) {
        if (visible(edges[std::size_t(i)], height)) {
            order.push_back(i);
        }
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        const int ya = firstRow(edges[std::size_t(a)]);
        const int yb = firstRow(edges[std::size_t(b)]);
        return ya != yb ? ya < yb : groupOrder(edges, a, b);
    });
    if (trace != nullptr) {
        std::vector<int> row;
        for (std::size_t k = 0; k < order.size(); ++k) {
            row.push_back(edges[std::size_t(order[k])].id);
            if (k + 1 == order.size() || firstRow(edges[std::size_t(order[k + 1])]) !=
                                             firstRow(edges[std::size_t(order[k])])) {
                row.push_back(-1);
            }
        }
        trace->layoutTable.push_back(std::move(row));
    }
    // The list itself: records in list order; the window's records are the active ones.
    std::vector<Active> list(order.size());
    std::size_t begin = 0;
    std::size_t end = 0;
    for (int y = 0; y < height && begin < list.size(); ++y) {
        while (end < order.size() && firstRow(edges[std::size_t(order[end])]) == y) {
            list[end] = activate(edges, order[end], y);
            ++end;
        }
        if (begin == end) {
            continue;
        }
        const auto first = list.begin() + std::ptrdiff_t(begin);
        const auto last = list.begin() + std::ptrdiff_t(end);
        sortByX(edges, first, last);
        traceActive(trace, edges, y, first, last);
        fillPairs(out, y, first, last, width, trace);
        // Step, then remove the finished records by packing the rest at the window's end.
        std::size_t keep = end;
        for (std::size_t k = end; k-- > begin;) {
            Active a = list[k];
            edges[std::size_t(a.edge)].step(a.c);
            if (--a.dyLeft > 0) {
                list[--keep] = a;
            }
        }
        begin = keep;
    }
}

// Layout III: y-table of chain heads into a record pool, records linked by index.
void scanLinkedTable(const std::vector<EdgeRecord>& edges, int width, int height,
                     std::vector<Pixel>& out, FillTrace* trace) {
    struct Record {
        Active a;
        int link = -1;
    };
    std::vector<Record> pool;
    pool.reserve(edges.size());
    std::vector<int> head(std::size_t(height), -1);
    for (int i = 0; i < int(edges.size()); ++i) {
        const EdgeRecord& e = edges[std::size_t(i)];
        if (!visible(e, height)) {
            continue;
        }
        const int y = firstRow(e);
        const int r = int(pool.size());
        pool.push_back({activate(edges, i, y), -1});
        // Insert into the group's chain in the notes' order (by second vertex).
        int* at = &head[std::size_t(y)];
        while (*at != -1 && groupOrder(edges, pool[std::size_t(*at)].a.edge, i)) {
            at = &pool[std::size_t(*at)].link;
        }
        pool[std::size_t(r)].link = *at;
        *at = r;
    }
    if (trace != nullptr) {
        for (int y = 0; y < height; ++y) {
            if (head[std::size_t(y)] != -1) {
                trace->layoutTable.push_back({y, head[std::size_t(y)]});
            }
        }
        for (std::size_t r = 0; r < pool.size(); ++r) {
            trace->layoutPool.push_back(
                {int(r), edges[std::size_t(pool[r].a.edge)].id, pool[r].link});
        }
    }
    const auto before = [&](int r, int s) {
        return xBefore(edges, pool[std::size_t(r)].a, pool[std::size_t(s)].a);
    };
    // Inserts record r into the x-ordered active chain.
    int active = -1;
    const auto insert = [&](int r) {
        int* at = &active;
        while (*at != -1 && before(*at, r)) {
            at = &pool[std::size_t(*at)].link;
        }
        pool[std::size_t(r)].link = *at;
        *at = r;
    };
    std::vector<Active> row; // the chain copied out for the pairing (no allocation: reserved)
    row.reserve(edges.size());
    for (int y = 0; y < height; ++y) {
        for (int r = head[std::size_t(y)]; r != -1;) {
            const int next = pool[std::size_t(r)].link;
            insert(r);
            r = next;
        }
        if (active == -1) {
            continue;
        }
        row.clear();
        for (int r = active; r != -1; r = pool[std::size_t(r)].link) {
            row.push_back(pool[std::size_t(r)].a);
        }
        traceActive(trace, edges, y, row.begin(), row.end());
        fillPairs(out, y, row.begin(), row.end(), width, trace);
        // Step every record; the survivors are re-inserted in x order (crossing edges swap).
        int chain = active;
        active = -1;
        while (chain != -1) {
            const int next = pool[std::size_t(chain)].link;
            Active& a = pool[std::size_t(chain)].a;
            edges[std::size_t(a.edge)].step(a.c);
            if (--a.dyLeft > 0) {
                insert(chain);
            }
            chain = next;
        }
    }
}

} // namespace

std::vector<Pixel> fillActiveEdgeList(const std::vector<Polygon2d>& contours, int width, int height,
                                      EdgeListLayout layout, FillTrace* trace) {
    fill::checkFillSize(width, height);
    const std::vector<EdgeRecord> edges = fill::buildEdgeRecords(contours);
    std::vector<Pixel> out;
    out.reserve(fill::fillBox(edges, width, height).area());
    switch (layout) {
    case EdgeListLayout::YGroups:
        scanYGroups(edges, width, height, out, trace);
        break;
    case EdgeListLayout::SortedList:
        scanSortedList(edges, width, height, out, trace);
        break;
    case EdgeListLayout::LinkedTable:
        scanLinkedTable(edges, width, height, out, trace);
        break;
    }
    return out;
}

} // namespace sightline

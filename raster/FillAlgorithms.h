// The polygon scan-conversion and polygon-fill algorithms of the notes (#6, #8, #9), each a
// named, selectable implementation with one entry point, plus a dispatcher for callers (the CLI,
// the test card) that pick an algorithm by name.
//
// Pixel rules (docs/cli.md): pixel (x, y) is [x, x+1) x [y, y+1), centre (x + 0.5, y + 0.5),
// y grows downwards (row 0 is the top). A fill covers a pixel when its centre is inside the
// region by the even-odd rule; a centre exactly on an edge follows the top-left rule: an edge
// counts on scanline y when y_top <= y + 0.5 < y_bottom, and a crossing at x_c covers the centres
// with x + 0.5 >= x_c (left edges and top edges are inside, right and bottom edges are not).
// All contours passed together form ONE even-odd region, so a contour inside another is a hole.
//
// Every algorithm clips to the image [0, width) x [0, height) and decides every tie exactly:
// vertices are snapped to a 1/256-pixel grid (kFillSubpixels) and all crossings are computed in
// integer arithmetic, so all of them give identical pixel sets (docs/raster-fills.md: "all fills
// agree exactly"). Vertex coordinates must be finite with |v| <= kFillCoordinateLimit; a contour
// needs at least 3 vertices. Violations throw std::invalid_argument.
#pragma once

#include "raster/Raster.h"

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace sightline {

inline constexpr int kFillSubpixels = 256;              // vertex grid: 1/256 pixel
inline constexpr double kFillCoordinateLimit = 1 << 20; // keeps every product in int64

enum class PolygonFillAlgorithm {
    OrderedEdgeList, // #8: all crossings, sorted by y then x, filled in pairs
    ActiveEdgeList,  // #6: y-groups of edges, active edge list with x, dx, dy per edge
    EdgeFill,        // #9: complement everything right of each crossing
    FenceFill,       // #9: complement between each crossing and a vertical fence
    EdgeFlag,        // #9: outline flags, then one left-to-right pass per scanline
};

// The three layouts of the edge table that the notes (#6) draw for the active edge list.
enum class EdgeListLayout {
    YGroups,    // I: one bucket (list of x, dx, dy records) per scanline
    SortedList, // II: one sequential list sorted by first scanline, active edges = a window
    LinkedTable // III: a y-table of indices into a record pool, records chained by a link field
};

// The decision data the notes tabulate; an algorithm fills only the parts it has.
struct FillTrace {
    // One edge/scanline crossing: `x` the exact crossing abscissa (rounded to double for the
    // report), `px` the first pixel whose centre is at or right of it.
    struct Crossing {
        int y = 0;
        int edge = 0; // index in the concatenated edge list (contour by contour, vertex i -> i+1)
        double x = 0;
        std::int64_t px = 0;
    };
    // One active edge on scanline y, as the notes store it: x, dx, and dy (rows left).
    struct ActiveEdge {
        int y = 0;
        int edge = 0;
        double x = 0;
        double dx = 0;
        int dy = 0;
    };
    // A complement (XOR) of pixels [x0, x1) on row y, caused by `edge` (edge and fence fills).
    struct Complement {
        int y = 0;
        int edge = 0;
        int x0 = 0;
        int x1 = 0;
    };
    struct Span {
        int y = 0;
        int x0 = 0; // first pixel
        int x1 = 0; // one past the last pixel
    };
    std::vector<Crossing> crossings; // ordered-edge-list (sorted), edge-flag (outline order)
    std::vector<ActiveEdge> ael;     // active-edge-list: AEL contents on every scanline
    std::vector<Complement> complements;
    std::vector<Span> spans;  // filled spans, in filling order
    std::optional<int> fence; // fence-fill: the fence is the line x = fence
    // active-edge-list: the edge table as laid out (edge ids as in `crossings`):
    //  y-groups:    one row [y, edge, edge, ...] per non-empty bucket;
    //  sorted-list: one row, the edges in list order, -1 closing each y-group (the notes' "-");
    //  linked:      rows [y, head] of the y-table, and `layoutPool` rows [record, edge, link]
    //               (link -1 ends a chain).
    std::vector<std::vector<int>> layoutTable;
    std::vector<std::vector<int>> layoutPool;
};

// Each returns the covered pixels in drawing order: scanline by scanline from the top, left to
// right, for the span algorithms; for the XOR algorithms (edge, fence, edge-flag) the covered
// pixels of the final image in scan order (their trace keeps the order of the operations).
std::vector<Pixel> fillOrderedEdgeList(const std::vector<Polygon2d>& contours, int width,
                                       int height, FillTrace* trace = nullptr);
std::vector<Pixel> fillActiveEdgeList(const std::vector<Polygon2d>& contours, int width, int height,
                                      EdgeListLayout layout = EdgeListLayout::YGroups,
                                      FillTrace* trace = nullptr);
std::vector<Pixel> fillEdge(const std::vector<Polygon2d>& contours, int width, int height,
                            FillTrace* trace = nullptr);
std::vector<Pixel> fillFence(const std::vector<Polygon2d>& contours, int width, int height,
                             FillTrace* trace = nullptr);
std::vector<Pixel> fillEdgeFlag(const std::vector<Polygon2d>& contours, int width, int height,
                                FillTrace* trace = nullptr);

// Dispatch by enum; `layout` only matters for ActiveEdgeList.
std::vector<Pixel> fillPolygons(PolygonFillAlgorithm algorithm,
                                const std::vector<Polygon2d>& contours, int width, int height,
                                FillTrace* trace = nullptr,
                                EdgeListLayout layout = EdgeListLayout::YGroups);

// For a test card: fills the region into `target` with `value` (pixels outside stay as they are).
void drawPolygonFill(Bitmap& target, PolygonFillAlgorithm algorithm,
                     const std::vector<Polygon2d>& contours, std::uint32_t value,
                     EdgeListLayout layout = EdgeListLayout::YGroups);

// CLI names: "ordered-edge-list", "active-edge-list", "edge-fill", "fence-fill", "edge-flag";
// layouts "y-groups", "sorted-list", "linked". Unknown names give nullopt.
std::optional<PolygonFillAlgorithm> polygonFillAlgorithmFromName(std::string_view name);
std::string_view polygonFillAlgorithmName(PolygonFillAlgorithm algorithm);
std::optional<EdgeListLayout> edgeListLayoutFromName(std::string_view name);
std::string_view edgeListLayoutName(EdgeListLayout layout);
inline constexpr PolygonFillAlgorithm kAllPolygonFillAlgorithms[] = {
    PolygonFillAlgorithm::OrderedEdgeList, PolygonFillAlgorithm::ActiveEdgeList,
    PolygonFillAlgorithm::EdgeFill, PolygonFillAlgorithm::FenceFill,
    PolygonFillAlgorithm::EdgeFlag};

} // namespace sightline

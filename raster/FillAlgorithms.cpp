// The dispatcher and the names of the polygon fills (raster/FillAlgorithms.h).
#include "raster/FillAlgorithms.h"

namespace sightline {

std::vector<Pixel> fillPolygons(PolygonFillAlgorithm algorithm,
                                const std::vector<Polygon2d>& contours, int width, int height,
                                FillTrace* trace, EdgeListLayout layout) {
    switch (algorithm) {
    case PolygonFillAlgorithm::OrderedEdgeList:
        return fillOrderedEdgeList(contours, width, height, trace);
    case PolygonFillAlgorithm::ActiveEdgeList:
        return fillActiveEdgeList(contours, width, height, layout, trace);
    case PolygonFillAlgorithm::EdgeFill:
        return fillEdge(contours, width, height, trace);
    case PolygonFillAlgorithm::FenceFill:
        return fillFence(contours, width, height, trace);
    case PolygonFillAlgorithm::EdgeFlag:
        return fillEdgeFlag(contours, width, height, trace);
    }
    return {};
}

void drawPolygonFill(Bitmap& target, PolygonFillAlgorithm algorithm,
                     const std::vector<Polygon2d>& contours, std::uint32_t value,
                     EdgeListLayout layout) {
    for (const Pixel& p :
         fillPolygons(algorithm, contours, target.width(), target.height(), nullptr, layout)) {
        target.set(p.x, p.y, value);
    }
}

namespace {

struct AlgorithmName {
    PolygonFillAlgorithm algorithm;
    std::string_view name;
};
constexpr AlgorithmName kAlgorithmNames[] = {
    {PolygonFillAlgorithm::OrderedEdgeList, "ordered-edge-list"},
    {PolygonFillAlgorithm::ActiveEdgeList, "active-edge-list"},
    {PolygonFillAlgorithm::EdgeFill, "edge-fill"},
    {PolygonFillAlgorithm::FenceFill, "fence-fill"},
    {PolygonFillAlgorithm::EdgeFlag, "edge-flag"},
};

struct LayoutName {
    EdgeListLayout layout;
    std::string_view name;
};
constexpr LayoutName kLayoutNames[] = {
    {EdgeListLayout::YGroups, "y-groups"},
    {EdgeListLayout::SortedList, "sorted-list"},
    {EdgeListLayout::LinkedTable, "linked"},
};

} // namespace

std::optional<PolygonFillAlgorithm> polygonFillAlgorithmFromName(std::string_view name) {
    for (const auto& a : kAlgorithmNames) {
        if (a.name == name) {
            return a.algorithm;
        }
    }
    return std::nullopt;
}

std::string_view polygonFillAlgorithmName(PolygonFillAlgorithm algorithm) {
    for (const auto& a : kAlgorithmNames) {
        if (a.algorithm == algorithm) {
            return a.name;
        }
    }
    return "";
}

std::optional<EdgeListLayout> edgeListLayoutFromName(std::string_view name) {
    for (const auto& l : kLayoutNames) {
        if (l.name == name) {
            return l.layout;
        }
    }
    return std::nullopt;
}

std::string_view edgeListLayoutName(EdgeListLayout layout) {
    for (const auto& l : kLayoutNames) {
        if (l.layout == layout) {
            return l.name;
        }
    }
    return "";
}

} // namespace sightline

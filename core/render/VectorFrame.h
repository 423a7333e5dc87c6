// What a method can give beside the raster image: vectors. The hidden-line methods (roberts,
// floating-horizon) produce world-space line segments, Weiler–Atherton (#31) the exact visible
// polygons on the film. `sightline render --lines OUT.json` writes the segments and
// `--svg OUT.svg` either (docs/cli.md); a method without vectors returns nullptr from
// Renderer::vectors().
#pragma once

#include "core/math/Math.h"

#include <cstdint>
#include <vector>

namespace sightline {

enum class LineKind : std::uint8_t {
    Edge,        // an edge of a body (#26-#28)
    Penetration, // where two bodies intersect (#35)
    Horizon,     // a curve z = const of a heightfield (#25)
};

// The names of INTERFACES' `--lines` JSON: "edge", "penetration", "horizon".
constexpr const char* lineKindName(LineKind kind) {
    switch (kind) {
    case LineKind::Edge:
        return "edge";
    case LineKind::Penetration:
        return "penetration";
    case LineKind::Horizon:
        return "horizon";
    }
    return "edge";
}

// One piece of a line with one visibility: endpoints in world space.
struct LineSegment {
    std::uint32_t objectId = 0; // 1-based, as the objectId channel
    LineKind kind = LineKind::Edge;
    bool visible = true;
    Vec3d a{0};
    Vec3d b{0};
};

// One visible polygon on the film: continuous pixel coordinates (x right, y down, pixel (i, j)
// covering [i, i+1) x [j, j+1), as Camera::toRaster), with the colour it is drawn in. A
// polygon with holes is given as its outer loop plus the holes, each a loop of its own with
// `hole` set; loops of one polygon follow each other.
struct FilmPolygon {
    std::uint32_t objectId = 0;
    Vec3f rgb{0};
    bool hole = false;
    std::vector<Vec2d> points;
};

// The vectors of one frame, in the order the method found them.
struct VectorFrame {
    int width = 0; // the film the polygons are on
    int height = 0;
    std::vector<LineSegment> segments;
    std::vector<FilmPolygon> polygons;

    void clear(int filmWidth, int filmHeight) {
        width = filmWidth;
        height = filmHeight;
        segments.clear();
        polygons.clear();
    }
};

} // namespace sightline

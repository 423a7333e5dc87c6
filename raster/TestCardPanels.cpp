// The standard panels of the test card (TestCard.h): one per algorithm variant of the line
// family (#2-#5, #12), the polygon fills (#6, #8, #9), the seed fills (#10, #11) and the image
// encodings (#6, #7); the clipping family adds its own in TestCardClipPanels.cpp.
#include "raster/TestCard.h"

#include "raster/FillAlgorithms.h"
#include "raster/LineAlgorithms.h"
#include "raster/RasterEncoding.h"
#include "raster/SeedFill.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

namespace sightline {

namespace {

constexpr std::uint32_t kFillColour = cardRgb(40, 120, 200);
constexpr std::uint32_t kSeedFillColour = cardRgb(240, 140, 0);
constexpr std::uint32_t kSeedColour = cardRgb(220, 0, 0);

void drawFan(PanelCanvas& c, LineAlgorithm algorithm,
             const std::vector<std::pair<Pixel, Pixel>>& fan) {
    for (const auto& [from, to] : fan) {
        c.plot(drawLine(algorithm, from, to));
    }
}

void drawAaFan(PanelCanvas& c, AaLineAlgorithm algorithm) {
    for (const auto& [from, to] : cardFanAllOctants()) {
        c.plot(drawAaLine(algorithm, from, to, 4));
    }
}

Bitmap starImage() {
    Bitmap image(kStarWidth, kStarHeight, kPanelBackground);
    drawPolygonFill(image, PolygonFillAlgorithm::OrderedEdgeList, cardStarPolygon(), kFillColour);
    return image;
}

// The lighter shade of a colour, for alternating run bars and cell tints.
std::uint32_t lighter(std::uint32_t c, std::uint32_t amount) {
    const auto up = [&](int shift) {
        const std::uint32_t v = (c >> shift) & 255u;
        return v + (255u - v) * amount / 8u;
    };
    return cardRgb(up(24), up(16), up(8));
}

void addLinePanels(std::vector<CardPanel>& panels) {
    // #2: the DDA steps along the major axis in every direction.
    panels.push_back({"DDA", kFanWidth, kFanHeight,
                      [](PanelCanvas& c) { drawFan(c, LineAlgorithm::Dda, cardFanAllOctants()); }});
    // #3: the simple Bresenham variants are first-octant only.
    panels.push_back({"BRESENHAM-FLOAT", kFanWidth, kFanHeight, [](PanelCanvas& c) {
                          drawFan(c, LineAlgorithm::BresenhamFloat, cardFanFirstOctant());
                      }});
    panels.push_back({"BRESENHAM-INT", kFanWidth, kFanHeight, [](PanelCanvas& c) {
                          drawFan(c, LineAlgorithm::BresenhamInt, cardFanFirstOctant());
                      }});
    panels.push_back({"BRESENHAM GENERAL", kFanWidth, kFanHeight, [](PanelCanvas& c) {
                          drawFan(c, LineAlgorithm::Bresenham, cardFanAllOctants());
                      }});
    // #12: intensities as grey levels.
    panels.push_back({"BRESENHAM-AA", kFanWidth, kFanHeight,
                      [](PanelCanvas& c) { drawAaFan(c, AaLineAlgorithm::BresenhamAa); }});
    panels.push_back({"SUPERSAMPLE 4X4", kFanWidth, kFanHeight,
                      [](PanelCanvas& c) { drawAaFan(c, AaLineAlgorithm::Supersample); }});
    // #4: circles of three radii, the same centre.
    for (const CircleAlgorithm a : allCircleAlgorithms()) {
        const std::string name =
            a == CircleAlgorithm::Bresenham ? "CIRCLE BRESENHAM" : "CIRCLE MIDPOINT";
        panels.push_back({name, 40, 40, [a](PanelCanvas& c) {
                              for (const int r : {18, 11, 4}) {
                                  c.plot(drawCircle(a, {19, 19}, r));
                              }
                          }});
    }
    // #4: the midpoint ellipse, and the flat cases where region 1 or 2 is (almost) empty.
    panels.push_back({"ELLIPSE MIDPOINT", 48, 36, [](PanelCanvas& c) {
                          c.plot(drawEllipse({23, 17}, 22, 15));
                          c.plot(drawEllipse({23, 17}, 6, 14), cardRgb(160, 30, 120));
                      }});
    panels.push_back({"ELLIPSE A40 B1 + B3", 82, 12, [](PanelCanvas& c) {
                          c.plot(drawEllipse({40, 2}, 40, 1));
                          c.plot(drawEllipse({40, 7}, 40, 3), cardRgb(160, 30, 120));
                      }});
    // #5: the step of the argument from the radius of curvature.
    panels.push_back({"LISSAJOUS 3:2", 48, 36, [](PanelCanvas& c) {
                          c.plot(parametricCurve([](double t) { return 24 + 22 * std::sin(3 * t); },
                                                 [](double t) { return 18 + 16 * std::sin(2 * t); },
                                                 0, 2 * std::numbers::pi));
                      }});
    panels.push_back({"POLAR ROSE 3 PETALS", 40, 40, [](PanelCanvas& c) {
                          // The pole is the origin: shift the pixels (an integer shift keeps the
                          // rounding of every sample).
                          for (Pixel p : polarCurve([](double f) { return 17 * std::cos(3 * f); },
                                                    0, std::numbers::pi)) {
                              c.plot(Pixel{p.x + 20, p.y + 20});
                          }
                      }});
}

void addFillPanels(std::vector<CardPanel>& panels) {
    struct Variant {
        const char* title;
        PolygonFillAlgorithm algorithm;
        EdgeListLayout layout;
    };
    const std::array<Variant, 7> variants{{
        {"ORDERED EDGE LIST", PolygonFillAlgorithm::OrderedEdgeList, EdgeListLayout::YGroups},
        {"AEL Y-GROUPS", PolygonFillAlgorithm::ActiveEdgeList, EdgeListLayout::YGroups},
        {"AEL SORTED LIST", PolygonFillAlgorithm::ActiveEdgeList, EdgeListLayout::SortedList},
        {"AEL LINKED TABLE", PolygonFillAlgorithm::ActiveEdgeList, EdgeListLayout::LinkedTable},
        {"EDGE FILL", PolygonFillAlgorithm::EdgeFill, EdgeListLayout::YGroups},
        {"FENCE FILL", PolygonFillAlgorithm::FenceFill, EdgeListLayout::YGroups},
        {"EDGE FLAG", PolygonFillAlgorithm::EdgeFlag, EdgeListLayout::YGroups},
    }};
    for (const Variant& v : variants) {
        panels.push_back({v.title, kStarWidth, kStarHeight, [v](PanelCanvas& c) {
                              c.plot(fillPolygons(v.algorithm, cardStarPolygon(), c.width(),
                                                  c.height(), nullptr, v.layout),
                                     kFillColour);
                          }});
    }
}

void addSeedPanels(std::vector<CardPanel>& panels) {
    for (const bool scanline : {false, true}) {
        for (const SeedConnectivity k : {SeedConnectivity::Four, SeedConnectivity::Eight}) {
            const std::string title = std::string(scanline ? "SEED SCANLINE " : "SEED SIMPLE ") +
                                      (k == SeedConnectivity::Four ? "4" : "8");
            panels.push_back(
                {title, kMazeWidth, kMazeHeight, [scanline, k](PanelCanvas& c) {
                     const Bitmap maze = cardMaze();
                     const SeedRegion region{SeedRegionKind::InteriorDefined, kMazeFree, k};
                     c.blit(maze);
                     const SeedFillResult r = scanline ? seedFillScanline(maze, kMazeSeed, region)
                                                       : seedFillSimple(maze, kMazeSeed, region);
                     c.plot(r.pixels, kSeedFillColour);
                     c.plot(kMazeSeed, kSeedColour);
                 }});
        }
    }
}

void addEncodingPanels(std::vector<CardPanel>& panels) {
    // #7: the runs of every row as bars; the runs are numbered through the whole image and every
    // other one is drawn lighter, so that each run's two ends show.
    panels.push_back({"RUN-LENGTH RUNS", kStarWidth, kStarHeight, [](PanelCanvas& c) {
                          const RunLengthImage e = encodeRunLength(starImage());
                          std::size_t index = 0;
                          for (const ColourRun& run : e.runs) {
                              const std::uint32_t base = run.colour == kPanelBackground
                                                             ? cardRgb(190, 190, 190)
                                                             : run.colour;
                              const std::uint32_t colour = index++ % 2 ? lighter(base, 3) : base;
                              for (int x = run.x; x < run.x + run.length; ++x) {
                                  c.plot(Pixel{x, run.y}, colour);
                              }
                          }
                      }});
    // #7: decoded 4x4 cells; the background of each mixed cell tinted by its pattern id.
    panels.push_back({"CELL ENCODING 4X4", kStarWidth, kStarHeight, [](PanelCanvas& c) {
                          const CellImage e = encodeCells(starImage(), 4);
                          const Bitmap decoded = decodeCells(e);
                          constexpr std::array<std::uint32_t, 6> tints{
                              cardRgb(255, 220, 220), cardRgb(220, 255, 220),
                              cardRgb(220, 220, 255), cardRgb(255, 255, 200),
                              cardRgb(255, 220, 255), cardRgb(210, 245, 245)};
                          for (int y = 0; y < decoded.height(); ++y) {
                              for (int x = 0; x < decoded.width(); ++x) {
                                  const int id = e.grid[std::size_t((y / 4) * e.columns + x / 4)];
                                  const std::uint32_t v = decoded.at(x, y);
                                  const auto& pattern = e.patterns[std::size_t(id)];
                                  const bool uniform =
                                      std::all_of(pattern.begin(), pattern.end(),
                                                  [&](std::uint32_t p) { return p == pattern[0]; });
                                  c.plot(Pixel{x, y}, v == kPanelBackground && !uniform
                                                          ? tints[std::size_t(id) % tints.size()]
                                                          : v);
                              }
                          }
                      }});
    // #7: the maze stored by incremental addresses and read back by the direct formula, and the
    // pixel path of three Bresenham lines drawn one after the other: green where the address
    // came from the incremental form, red where the path jumps (each line's first pixel) and
    // the direct formula was needed.
    panels.push_back(
        {"RASTER ADDRESSING", kMazeWidth, kMazeHeight, [](PanelCanvas& c) {
             const Bitmap maze = cardMaze();
             const RasterAddressing a(0, 0, maze.width(), maze.height(), 1000);
             c.blit(loadAddressed(storeAddressed(maze, a), maze.width(), maze.height(), a));
             std::vector<Pixel> path;
             for (const auto& [from, to] :
                  {std::pair{Pixel{3, 3}, Pixel{36, 13}}, std::pair{Pixel{36, 17}, Pixel{3, 28}},
                   std::pair{Pixel{20, 2}, Pixel{24, 29}}}) {
                 const auto line = drawLine(LineAlgorithm::Bresenham, from, to);
                 path.insert(path.end(), line.begin(), line.end());
             }
             for (const AddressedPixel& p : addressPath(path, a)) {
                 c.plot(Pixel{p.x, p.y}, p.incremental ? cardRgb(0, 170, 60) : cardRgb(220, 0, 0));
             }
         }});
    // The label font itself: stb_easy_font's quads filled by the active edge list.
    panels.push_back({"FONT QUADS BY AEL", 44, 24, [](PanelCanvas& c) {
                          Bitmap text(c.width(), c.height(), kPanelBackground);
                          drawCardText(text, 1, 1, "AZ-09", 1, kCardInk);
                          drawCardText(text, 1, 12, "#6 OK", 1, cardRgb(160, 30, 120));
                          c.blit(text);
                      }});
}

} // namespace

std::vector<std::pair<Pixel, Pixel>> cardFanAllOctants() {
    // 16 spokes from the centre (up to 18 pixels across, 15 up or down): both sides of every octant
    // boundary, the axes and the diagonals.
    const Pixel c{19, 15};
    std::vector<std::pair<Pixel, Pixel>> fan;
    constexpr std::array<Pixel, 16> ends{{{18, 0},
                                          {18, 7},
                                          {14, 14},
                                          {6, 14},
                                          {0, 14},
                                          {-7, 14},
                                          {-14, 14},
                                          {-18, 5},
                                          {-18, 0},
                                          {-18, -9},
                                          {-13, -13},
                                          {-4, -14},
                                          {0, -14},
                                          {9, -14},
                                          {15, -15},
                                          {18, -3}}};
    for (const Pixel& d : ends) {
        fan.push_back({c, {c.x + d.x, c.y + d.y}});
    }
    return fan;
}

std::vector<std::pair<Pixel, Pixel>> cardFanFirstOctant() {
    // From the top-left corner, dx = 37 and dy = 0 .. 30 (y grows downwards: the first octant of
    // the notes' 0 <= dy <= dx).
    std::vector<std::pair<Pixel, Pixel>> fan;
    for (const int dy : {0, 3, 7, 12, 18, 24, 30}) {
        fan.push_back({{1, 1}, {38, 1 + dy}});
    }
    return fan;
}

std::vector<Polygon2d> cardStarPolygon() {
    // Five points (ten vertices, radii 20 and 8.5) around a centre off the pixel grid, and a
    // diamond hole: every kind of crossing (vertex on a scanline, horizontal-ish edges, a hole).
    const Vec2d centre{23.7, 22.4};
    Polygon2d star;
    for (int i = 0; i < 10; ++i) {
        const double angle = -std::numbers::pi / 2 + i * std::numbers::pi / 5;
        const double r = i % 2 == 0 ? 20.0 : 8.5;
        star.push_back(centre + r * Vec2d(std::cos(angle), std::sin(angle)));
    }
    const Polygon2d hole{centre + Vec2d(0, -5), centre + Vec2d(5, 0), centre + Vec2d(0, 5),
                         centre + Vec2d(-5, 0)};
    return {star, hole};
}

Bitmap cardMaze() {
    Bitmap m(kMazeWidth, kMazeHeight, kMazeFree);
    const auto wall = [&](int x, int y) { m.set(x, y, kMazeWall); };
    for (int x = 0; x < kMazeWidth; ++x) {
        wall(x, 0);
        wall(x, kMazeHeight - 1);
    }
    for (int y = 0; y < kMazeHeight; ++y) {
        wall(0, y);
        wall(kMazeWidth - 1, y);
    }
    for (int y = 0; y <= 22; ++y) {
        wall(13, y); // gap at the bottom
    }
    for (int y = 9; y < kMazeHeight; ++y) {
        wall(26, y); // gap at the top
    }
    for (int x = 26; x <= 32; ++x) {
        wall(x, 16);
    }
    // A 45-degree wall: its pixels are only 8-connected, so a 4-connected fill cannot pass it and
    // an 8-connected one leaks through every diagonal step into the bottom-left corner.
    for (int k = 0; k <= 11; ++k) {
        wall(1 + k, 20 + k);
    }
    // A closed room (4-connected outline): no fill reaches its inside.
    for (int x = 30; x <= 37; ++x) {
        wall(x, 20);
        wall(x, 28);
    }
    for (int y = 20; y <= 28; ++y) {
        wall(30, y);
        wall(37, y);
    }
    // Posts.
    for (const Pixel p : {Pixel{6, 10}, Pixel{7, 10}, Pixel{20, 5}, Pixel{20, 24}, Pixel{33, 5},
                          Pixel{33, 6}, Pixel{6, 15}}) {
        wall(p.x, p.y);
    }
    return m;
}

std::vector<CardPanel> standardCardPanels() {
    std::vector<CardPanel> panels;
    addLinePanels(panels);
    addFillPanels(panels);
    addSeedPanels(panels);
    addEncodingPanels(panels);
    addClipPanels(panels);
    return panels;
}

} // namespace sightline

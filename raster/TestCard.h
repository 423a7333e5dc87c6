// The raster test card (docs/cli.md, `sightline raster card`): every 2D algorithm of raster/
// drawn on one labelled image, each in its own panel, its pixels magnified (one raster pixel =
// a `scale` x `scale` block with a faint grid line on its right and bottom edge) so that every
// pixel decision of the algorithm can be seen and checked by eye against the notes.
//
// A panel is a title, a small logical raster (PanelCanvas) and a function that draws into it
// with the library's own algorithms; the card lays the panels out on a grid, magnifies them and
// writes the labels with stb_easy_font's segment font, whose quads are filled by the raster
// library's own active-edge-list polygon fill (#6).
//
// Extension: a family adds panels in its own file, as raster/TestCardClipPanels.cpp does for
// the clipping family (addClipPanels); a panel is a few lines:
//     panels.push_back({"MY ALGORITHM", 40, 32, [](PanelCanvas& c) { c.plot(myPixels(), ink); }});
#pragma once

#include "raster/Raster.h"

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace sightline {

// Colours are packed RGBA (packRgba of SeedFill.h: R in the top byte, A = 255).
inline constexpr std::uint32_t cardRgb(std::uint32_t r, std::uint32_t g, std::uint32_t b) {
    return (r << 24) | (g << 16) | (b << 8) | 255u;
}
inline constexpr std::uint32_t kCardBackground = cardRgb(236, 236, 232);  // between panels
inline constexpr std::uint32_t kPanelBackground = cardRgb(255, 255, 255); // an unset pixel
inline constexpr std::uint32_t kCardInk = cardRgb(20, 40, 140);           // default pixel colour
inline constexpr std::uint32_t kCardText = cardRgb(0, 0, 0);

// The logical raster of one panel: width x height pixels, all kPanelBackground at first.
class PanelCanvas {
public:
    PanelCanvas(int width, int height) : m_pixels(width, height, kPanelBackground) {}

    int width() const { return m_pixels.width(); }
    int height() const { return m_pixels.height(); }

    // Pixels outside the canvas are counted (clipped()) and not drawn.
    void plot(Pixel p, std::uint32_t colour = kCardInk);
    void plot(const std::vector<Pixel>& pixels, std::uint32_t colour = kCardInk);
    // An antialiased pixel: `intensity` in [0, 1] of `colour` over white; where pixels overlap
    // the stronger one wins (a fan's spokes share their centre pixel).
    void plot(const WeightedPixel& p, std::uint32_t colour = cardRgb(0, 0, 0));
    void plot(const std::vector<WeightedPixel>& pixels, std::uint32_t colour = cardRgb(0, 0, 0));
    // Copies an image (same size or smaller) to the top-left corner.
    void blit(const Bitmap& image);

    const Bitmap& pixels() const { return m_pixels; }
    std::size_t clipped() const { return m_clipped; }

private:
    Bitmap m_pixels;
    std::size_t m_clipped = 0;
};

struct CardPanel {
    std::string title; // uppercase letters, digits, spaces and - . / read best
    int width = 40;    // the logical raster
    int height = 32;
    std::function<void(PanelCanvas&)> draw;
};

// Where a panel landed on the card: its cell, and its magnified raster (logical pixel (x, y) is
// the block [rasterX + x * scale, rasterX + (x + 1) * scale) x [rasterY + y * scale, ...), whose
// last column and row are the grid line; its other pixels have the logical pixel's colour).
struct CardPanelPlacement {
    std::string title;
    int cellX = 0;
    int cellY = 0;
    int rasterX = 0;
    int rasterY = 0;
    int scale = 1;
    int width = 0; // logical size
    int height = 0;
    std::size_t clipped = 0; // pixels the panel drew outside its canvas
};

struct TestCard {
    Bitmap image; // packed RGBA, A = 255 everywhere
    std::vector<CardPanelPlacement> panels;
};

// Card geometry: `columns` panels per row, each cell kCardCellWidth x kCardCellHeight.
inline constexpr int kCardColumns = 7;
inline constexpr int kCardCellWidth = 260;
inline constexpr int kCardCellHeight = 222;
inline constexpr int kCardMargin = 8;
inline constexpr int kCardHeader = 44; // the card's title line
inline constexpr int kCardLabelHeight = 24;
inline constexpr int kCardMaxScale = 8;

// Lays out and draws `panels`. Throws std::invalid_argument for a panel of non-positive size or
// one too large to be drawn at least 2x magnified in a cell.
TestCard renderTestCard(const std::vector<CardPanel>& panels);

// Every panel of the line, fill and encoding families, then addClipPanels.
std::vector<CardPanel> standardCardPanels();

// The clipping family's panels (raster/TestCardClipPanels.cpp).
void addClipPanels(std::vector<CardPanel>& panels);

// Text with stb_easy_font: each segment quad (scaled by `scale`, top-left at (x, y)) filled with
// the active-edge-list fill into `target`. Returns the text's width in pixels.
int drawCardText(Bitmap& target, int x, int y, const std::string& text, int scale,
                 std::uint32_t colour);
int cardTextWidth(const std::string& text, int scale);

// The shapes the standard panels draw (tests recompute the panels' pixels from them).
// Line fans: spokes from one centre to 16 points around it (all octants), or from the top-left
// corner into the first octant (0 <= dy <= dx), for a canvas of kFanWidth x kFanHeight.
inline constexpr int kFanWidth = 40;
inline constexpr int kFanHeight = 32;
std::vector<std::pair<Pixel, Pixel>> cardFanAllOctants();
std::vector<std::pair<Pixel, Pixel>> cardFanFirstOctant();
// The polygon of every polygon-fill panel: a ten-pointed star outline with a square hole
// (two contours, one even-odd region), for a canvas of kStarWidth x kStarHeight.
inline constexpr int kStarWidth = 48;
inline constexpr int kStarHeight = 44;
std::vector<Polygon2d> cardStarPolygon();
// The seed-fill image: white corridors, dark walls, one diagonal wall only 8-connected fills
// cross, one closed room no fill reaches; kMazeSeed is in the big white region.
inline constexpr int kMazeWidth = 40;
inline constexpr int kMazeHeight = 32;
inline constexpr Pixel kMazeSeed{4, 4};
inline constexpr std::uint32_t kMazeWall = cardRgb(60, 60, 60);
inline constexpr std::uint32_t kMazeFree = cardRgb(255, 255, 255);
Bitmap cardMaze();

} // namespace sightline

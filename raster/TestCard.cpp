// The test card: panel canvases, the layout, the magnification and the labels (TestCard.h).
#include "raster/TestCard.h"

#include "raster/FillAlgorithms.h"

// stb_easy_font (Debian libstb-dev) is a header of static functions: no implementation macro.
#include <stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace sightline {

namespace {

std::uint32_t channel(std::uint32_t colour, int shift) {
    return (colour >> shift) & 255u;
}

// The grid line colour over a pixel of colour `c`: 1/8 darker, so the grid stays faint on white
// (255 -> 223) and still shows on filled areas.
std::uint32_t gridColour(std::uint32_t c) {
    const auto dark = [&](int shift) { return channel(c, shift) * 7u / 8u; };
    return cardRgb(dark(24), dark(16), dark(8));
}

void fillRect(Bitmap& image, int x0, int y0, int x1, int y1, std::uint32_t colour) {
    x0 = std::max(x0, 0);
    y0 = std::max(y0, 0);
    x1 = std::min(x1, image.width());
    y1 = std::min(y1, image.height());
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            image.set(x, y, colour);
        }
    }
}

// stb_easy_font indexes its tables by (character - 32): anything outside 32..126 becomes '?'.
std::string printable(const std::string& text) {
    std::string s = text;
    for (char& ch : s) {
        if (ch < 32 || ch > 126) {
            ch = '?';
        }
    }
    return s;
}

} // namespace

void PanelCanvas::plot(Pixel p, std::uint32_t colour) {
    if (!m_pixels.contains(p.x, p.y)) {
        ++m_clipped;
        return;
    }
    m_pixels.set(p.x, p.y, colour);
}

void PanelCanvas::plot(const std::vector<Pixel>& pixels, std::uint32_t colour) {
    for (const Pixel& p : pixels) {
        plot(p, colour);
    }
}

void PanelCanvas::plot(const WeightedPixel& p, std::uint32_t colour) {
    if (!m_pixels.contains(p.x, p.y)) {
        ++m_clipped;
        return;
    }
    const double a = std::clamp(p.intensity, 0.0, 1.0);
    const std::uint32_t old = m_pixels.at(p.x, p.y);
    // white * (1 - a) + colour * a per channel; the darker of old and new (stronger coverage).
    const auto mix = [&](int shift) {
        const double v = 255.0 * (1.0 - a) + double(channel(colour, shift)) * a;
        const auto nv = static_cast<std::uint32_t>(std::lround(v));
        return std::min(nv, channel(old, shift));
    };
    m_pixels.set(p.x, p.y, cardRgb(mix(24), mix(16), mix(8)));
}

void PanelCanvas::plot(const std::vector<WeightedPixel>& pixels, std::uint32_t colour) {
    for (const WeightedPixel& p : pixels) {
        plot(p, colour);
    }
}

void PanelCanvas::blit(const Bitmap& image) {
    for (int y = 0; y < std::min(image.height(), height()); ++y) {
        for (int x = 0; x < std::min(image.width(), width()); ++x) {
            m_pixels.set(x, y, image.at(x, y));
        }
    }
}

int cardTextWidth(const std::string& text, int scale) {
    std::string s = printable(text);
    return stb_easy_font_width(s.data()) * scale;
}

int drawCardText(Bitmap& target, int x, int y, const std::string& text, int scale,
                 std::uint32_t colour) {
    std::string s = printable(text);
    // Each quad is 4 vertices of 16 bytes (x, y, z floats and RGBA); a glyph has at most ~20.
    std::vector<char> buffer(s.size() * 20 * 64 + 64);
    const int quads = stb_easy_font_print(0, 0, s.data(), nullptr, buffer.data(),
                                          static_cast<int>(buffer.size()));
    std::vector<Polygon2d> quad(1);
    for (int q = 0; q < quads; ++q) {
        Polygon2d& contour = quad[0];
        contour.clear();
        for (int v = 0; v < 4; ++v) {
            float vx = 0;
            float vy = 0;
            const char* vertex = buffer.data() + (q * 4 + v) * 16;
            std::copy_n(vertex, sizeof vx, reinterpret_cast<char*>(&vx));
            std::copy_n(vertex + 4, sizeof vy, reinterpret_cast<char*>(&vy));
            contour.push_back({x + double(vx) * scale, y + double(vy) * scale});
        }
        // Segments overlap at the glyphs' corners, so each quad is its own region (one even-odd
        // region of all of them would cancel the overlaps).
        drawPolygonFill(target, PolygonFillAlgorithm::ActiveEdgeList, quad, colour);
    }
    return cardTextWidth(text, scale);
}

TestCard renderTestCard(const std::vector<CardPanel>& panels) {
    const int count = static_cast<int>(panels.size());
    const int rows = std::max(1, (count + kCardColumns - 1) / kCardColumns);
    const int width = 2 * kCardMargin + kCardColumns * kCardCellWidth;
    const int height = kCardHeader + rows * kCardCellHeight + kCardMargin;
    TestCard card;
    card.image = Bitmap(width, height, kCardBackground);

    const std::string heading =
        "SIGHTLINE RASTER TEST CARD - " + std::to_string(count) + " PANELS - ONE BLOCK = ONE PIXEL";
    drawCardText(card.image, kCardMargin + 4, 12, heading, 2, kCardText);

    // The room for a raster inside a cell: 4 px of padding, the label line on top.
    const int roomW = kCardCellWidth - 2 * 6;
    const int roomH = kCardCellHeight - kCardLabelHeight - 10;
    for (int i = 0; i < count; ++i) {
        const CardPanel& panel = panels[std::size_t(i)];
        if (panel.width <= 0 || panel.height <= 0) {
            throw std::invalid_argument("test card panel '" + panel.title + "' has size " +
                                        std::to_string(panel.width) + "x" +
                                        std::to_string(panel.height));
        }
        const int scale = std::min({kCardMaxScale, roomW / panel.width, roomH / panel.height});
        if (scale < 2) {
            throw std::invalid_argument("test card panel '" + panel.title + "' (" +
                                        std::to_string(panel.width) + "x" +
                                        std::to_string(panel.height) + ") does not fit a cell");
        }
        PanelCanvas canvas(panel.width, panel.height);
        if (panel.draw) {
            panel.draw(canvas);
        }

        CardPanelPlacement place;
        place.title = panel.title;
        place.cellX = kCardMargin + (i % kCardColumns) * kCardCellWidth;
        place.cellY = kCardHeader + (i / kCardColumns) * kCardCellHeight;
        place.scale = scale;
        place.width = panel.width;
        place.height = panel.height;
        place.clipped = canvas.clipped();
        place.rasterX = place.cellX + (kCardCellWidth - panel.width * scale) / 2;
        place.rasterY = place.cellY + kCardLabelHeight + (roomH - panel.height * scale) / 2 + 4;

        // The cell: a light box, the label, a dark frame around the raster.
        fillRect(card.image, place.cellX + 2, place.cellY + 2, place.cellX + kCardCellWidth - 2,
                 place.cellY + kCardCellHeight - 2, cardRgb(248, 248, 246));
        const int labelScale = cardTextWidth(panel.title, 2) <= kCardCellWidth - 12 ? 2 : 1;
        drawCardText(card.image, place.cellX + 6, place.cellY + 6, panel.title, labelScale,
                     kCardText);
        fillRect(card.image, place.rasterX - 1, place.rasterY - 1,
                 place.rasterX + panel.width * scale + 1, place.rasterY + panel.height * scale + 1,
                 cardRgb(120, 120, 120));

        // One logical pixel = a scale x scale block; its last column and row are the grid.
        const Bitmap& pixels = canvas.pixels();
        for (int py = 0; py < panel.height; ++py) {
            for (int px = 0; px < panel.width; ++px) {
                const std::uint32_t c = pixels.at(px, py);
                const std::uint32_t g = gridColour(c);
                const int bx = place.rasterX + px * scale;
                const int by = place.rasterY + py * scale;
                for (int dy = 0; dy < scale; ++dy) {
                    for (int dx = 0; dx < scale; ++dx) {
                        const bool grid = dx == scale - 1 || dy == scale - 1;
                        card.image.set(bx + dx, by + dy, grid ? g : c);
                    }
                }
            }
        }
        card.panels.push_back(std::move(place));
    }
    return card;
}

} // namespace sightline

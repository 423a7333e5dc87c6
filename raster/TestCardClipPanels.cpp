// The clipping family's panels on the test card (#13-#19, #43): every line clipper on the same
// window and segments, Sutherland-Hodgman and Weiler-Atherton (inner and outer) on the same
// star, the convex split and a composed 2D transform. Every pixel comes from the library: the
// clippers' results drawn with the general Bresenham line or the ordered-edge-list fill.
#include "raster/ClipAlgorithms.h"
#include "raster/FillAlgorithms.h"
#include "raster/LineAlgorithms.h"
#include "raster/TestCard.h"

#include <cmath>
#include <numbers>

namespace sightline {

namespace {

constexpr int kClipWidth = 56, kClipHeight = 44;
constexpr std::uint32_t kWindowColour = cardRgb(170, 170, 170);
constexpr std::uint32_t kOuterColour = cardRgb(230, 150, 60);
constexpr std::uint32_t kPieceColours[] = {cardRgb(20, 40, 140),  cardRgb(40, 140, 60),
                                           cardRgb(200, 60, 40),  cardRgb(150, 60, 170),
                                           cardRgb(30, 150, 170), cardRgb(190, 150, 20)};

Pixel pixelAt(const Vec2d& p) {
    return {int(std::floor(p.x)), int(std::floor(p.y))};
}

void drawSegment(PanelCanvas& c, const Segment2d& s, std::uint32_t colour) {
    c.plot(drawLine(LineAlgorithm::Bresenham, pixelAt(s.p1), pixelAt(s.p2)), colour);
}

void drawOutline(PanelCanvas& c, const Polygon2d& ring, std::uint32_t colour) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
        drawSegment(c, {ring[i], ring[(i + 1) % ring.size()]}, colour);
    }
}

void fillRegion(PanelCanvas& c, const PolygonWithHoles& region, std::uint32_t colour) {
    std::vector<Polygon2d> contours{region.outer};
    contours.insert(contours.end(), region.holes.begin(), region.holes.end());
    c.plot(fillPolygons(PolygonFillAlgorithm::OrderedEdgeList, contours, c.width(), c.height()),
           colour);
}

// The rectangle window of the four line clippers, and a convex hexagon for Cyrus-Beck.
const Polygon2d kRectWindow{{17.5, 12.5}, {39.5, 31.5}};

Polygon2d hexagon(Vec2d centre, double radius) {
    Polygon2d ring;
    for (int i = 0; i < 6; ++i) {
        const double a = i * std::numbers::pi / 3 + 0.2;
        ring.push_back(centre + radius * Vec2d(std::cos(a), std::sin(a)));
    }
    return ring;
}

// A fan of segments through, across, along and outside the window.
std::vector<Segment2d> testSegments() {
    std::vector<Segment2d> out;
    const Vec2d centre{28.3, 22.1};
    for (int i = 0; i < 12; ++i) {
        const double a = i * std::numbers::pi / 12;
        const Vec2d d{std::cos(a), std::sin(a)};
        const Vec2d offset = (i % 3 - 1) * 5.0 * Vec2d(-d.y, d.x);
        out.push_back({centre + offset - 15.0 * d, centre + offset + 15.0 * d});
    }
    out.push_back({{2.5, 40.5}, {9.5, 36.5}});   // entirely outside
    out.push_back({{20.5, 15.5}, {30.5, 25.5}}); // entirely inside
    return out;
}

void drawClippedFan(PanelCanvas& c, LineClipAlgorithm algorithm, const Polygon2d& window) {
    if (window.size() == 2) {
        drawOutline(c,
                    {window[0], {window[1].x, window[0].y}, window[1], {window[0].x, window[1].y}},
                    kWindowColour);
    } else {
        drawOutline(c, window, kWindowColour);
    }
    for (const Segment2d& s : testSegments()) {
        for (const Segment2d& part : clipLine(algorithm, window, s, true)) {
            drawSegment(c, part, kOuterColour);
        }
        for (const Segment2d& part : clipLine(algorithm, window, s, false)) {
            drawSegment(c, part, kCardInk);
        }
    }
}

// The subject of the polygon clippers: the card's star with its hole, scaled into the panel.
PolygonWithHoles clipSubject() {
    const std::vector<Polygon2d> star = cardStarPolygon();
    const auto fit = [](Polygon2d ring) {
        for (Vec2d& p : ring) {
            p = Vec2d(4.0, 1.0) + p * 0.95;
        }
        return ring;
    };
    PolygonWithHoles subject{fit(star[0]), {}};
    for (std::size_t i = 1; i < star.size(); ++i) {
        subject.holes.push_back(fit(star[i]));
    }
    return subject;
}

void drawPolygonClip(PanelCanvas& c, PolygonClipAlgorithm algorithm, const PolygonWithHoles& clip,
                     bool outer) {
    PolygonWithHoles subject = clipSubject();
    if (algorithm == PolygonClipAlgorithm::SutherlandHodgman) {
        subject.holes.clear(); // the notes' #18 clips one ring
    }
    for (const PolygonWithHoles& region : clipPolygon(algorithm, subject, clip, outer)) {
        fillRegion(c, region, outer ? kOuterColour : kCardInk);
    }
    drawOutline(c, clip.outer, kWindowColour);
    for (const Polygon2d& hole : clip.holes) {
        drawOutline(c, hole, kWindowColour);
    }
}

// A non-convex clip region for Weiler-Atherton: an L with a square hole.
PolygonWithHoles lClip() {
    return {{{4.5, 4.5}, {24.5, 4.5}, {24.5, 26.5}, {50.5, 26.5}, {50.5, 40.5}, {4.5, 40.5}},
            {{{10.5, 28.5}, {18.5, 28.5}, {18.5, 35.5}, {10.5, 35.5}}}};
}

} // namespace

void addClipPanels(std::vector<CardPanel>& panels) {
    const struct {
        const char* title;
        LineClipAlgorithm algorithm;
    } lineClippers[] = {{"CLIP SIMPLE", LineClipAlgorithm::Simple},
                        {"COHEN-SUTHERLAND", LineClipAlgorithm::CohenSutherland},
                        {"CLIP MIDPOINT", LineClipAlgorithm::Midpoint},
                        {"CYRUS-BECK RECT", LineClipAlgorithm::CyrusBeck}};
    for (const auto& clipper : lineClippers) {
        panels.push_back(
            {clipper.title, kClipWidth, kClipHeight,
             [a = clipper.algorithm](PanelCanvas& c) { drawClippedFan(c, a, kRectWindow); }});
    }
    panels.push_back(
        {"CYRUS-BECK HEXAGON", kClipWidth, kClipHeight, [](PanelCanvas& c) {
             drawClippedFan(c, LineClipAlgorithm::CyrusBeck, hexagon({28.3, 22.1}, 11.0));
         }});
    panels.push_back({"SUTHERLAND-HODGMAN", kClipWidth, kClipHeight, [](PanelCanvas& c) {
                          drawPolygonClip(c, PolygonClipAlgorithm::SutherlandHodgman,
                                          {hexagon({26.0, 23.0}, 15.0), {}}, false);
                      }});
    panels.push_back({"WEILER-ATHERTON IN", kClipWidth, kClipHeight, [](PanelCanvas& c) {
                          drawPolygonClip(c, PolygonClipAlgorithm::WeilerAtherton, lClip(), false);
                      }});
    panels.push_back({"WEILER-ATHERTON OUT", kClipWidth, kClipHeight, [](PanelCanvas& c) {
                          drawPolygonClip(c, PolygonClipAlgorithm::WeilerAtherton, lClip(), true);
                      }});
    panels.push_back({"CONVEX SPLIT", kClipWidth, kClipHeight, [](PanelCanvas& c) {
                          const Polygon2d ring = lClip().outer;
                          std::size_t k = 0;
                          for (const Polygon2d& piece : splitIntoConvex(ring)) {
                              fillRegion(c, {piece, {}}, kPieceColours[k++ % 6]);
                          }
                          drawOutline(c, ring, kWindowColour);
                      }});
    panels.push_back({"2D ROTATE + SCALE", kClipWidth, kClipHeight, [](PanelCanvas& c) {
                          // #43: an arrow turned about its tail in steps of 30 degrees, then
                          // scaled down about the same point.
                          const Vec2d pivot{28.5, 22.5};
                          const Polygon2d arrow{{28.5, 21.0}, {44.0, 21.0}, {44.0, 18.5},
                                                {50.5, 22.5}, {44.0, 26.5}, {44.0, 24.0},
                                                {28.5, 24.0}};
                          for (int step = 0; step < 12; ++step) {
                              const Transform2d m =
                                  Transform2d::rotate(step * std::numbers::pi / 6, pivot.x, pivot.y)
                                      .then(Transform2d::scale(1.0 - 0.04 * step, 1.0 - 0.04 * step,
                                                               pivot.x, pivot.y));
                              Polygon2d moved;
                              for (const Vec2d& p : arrow) {
                                  moved.push_back(m.apply(p));
                              }
                              drawOutline(c, moved, kPieceColours[step % 6]);
                          }
                      }});
}

} // namespace sightline

// EXTENSION POINT for the clipping family (#13-#19, #43): its panels on the test card.
//
// When raster/ClipAlgorithms.h lands (Cohen-Sutherland, Cyrus-Beck, midpoint and simple line
// clipping, Sutherland-Hodgman, Weiler-Atherton, convexity test and splitting, 2D transforms),
// add one panel per variant here, e.g.
//
//     panels.push_back({"COHEN-SUTHERLAND", 40, 32, [](PanelCanvas& c) {
//         // the window outline in grey, each test segment: the clipped part in kCardInk, the
//         // rejected parts light, drawn with drawLine(LineAlgorithm::Bresenham, ...)
//     }});
//
// Each panel's title should be short (about 20 characters at the label size), its canvas small
// enough for at least 4x magnification (<= 62 x 47 pixels), and its pixels come from the
// library's own algorithms, so that tests/test_raster_card.cpp can compare the card against
// them. Nothing else needs to change: standardCardPanels() calls addClipPanels last, and the
// layout grows by rows as needed (keep the card under about 1600 x 1200: 30 panels fit).
#include "raster/TestCard.h"

namespace sightline {

void addClipPanels(std::vector<CardPanel>& /*panels*/) {}

} // namespace sightline

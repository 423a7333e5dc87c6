// The line family (#2-#5, #12) behind one small interface, for the CLI and the test card:
// every algorithm by name, with plain inputs and a pixel list out. Traces and the exact
// decision variables are in the per-algorithm headers included here.
#pragma once

#include "raster/AntialiasedLine.h"
#include "raster/BresenhamCircle.h"
#include "raster/BresenhamLine.h"
#include "raster/CurveStep.h"
#include "raster/DdaLine.h"
#include "raster/MidpointEllipse.h"

#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace sightline {

enum class LineAlgorithm { Dda, BresenhamFloat, BresenhamInt, Bresenham };
enum class AaLineAlgorithm { BresenhamAa, Supersample };
enum class CircleAlgorithm { Bresenham, Midpoint };

// The CLI names (docs/cli.md): "dda", "bresenham-float", "bresenham-int", "bresenham";
// "bresenham-aa", "supersample"; "bresenham", "midpoint".
std::string_view algorithmName(LineAlgorithm algorithm);
std::string_view algorithmName(AaLineAlgorithm algorithm);
std::string_view algorithmName(CircleAlgorithm algorithm);
std::optional<LineAlgorithm> parseLineAlgorithm(std::string_view name);
std::optional<AaLineAlgorithm> parseAaLineAlgorithm(std::string_view name);
std::optional<CircleAlgorithm> parseCircleAlgorithm(std::string_view name);

// Every algorithm, in the order above.
std::span<const LineAlgorithm> allLineAlgorithms();
std::span<const AaLineAlgorithm> allAaLineAlgorithms();
std::span<const CircleAlgorithm> allCircleAlgorithms();

// True when `algorithm` can draw from->to: the simple Bresenham variants draw the first
// octant only (0 <= dy <= dx); drawLine throws std::invalid_argument otherwise.
bool lineAlgorithmAccepts(LineAlgorithm algorithm, Pixel from, Pixel to);

std::vector<Pixel> drawLine(LineAlgorithm algorithm, Pixel from, Pixel to);
// `samples` is the n of n x n supersampling (ignored by bresenham-aa).
std::vector<WeightedPixel> drawAaLine(AaLineAlgorithm algorithm, Pixel from, Pixel to,
                                      int samples = 4);
std::vector<Pixel> drawCircle(CircleAlgorithm algorithm, Pixel center, int radius);
inline std::vector<Pixel> drawEllipse(Pixel center, int a, int b) {
    return midpointEllipse(center, a, b);
}
// Parametric and polar curves: see CurveStep.h (parametricCurve, polarCurve).

} // namespace sightline

// The line family by name. See LineAlgorithms.h.
#include "raster/LineAlgorithms.h"

#include <array>

namespace sightline {

namespace {

constexpr std::array kLines{LineAlgorithm::Dda, LineAlgorithm::BresenhamFloat,
                            LineAlgorithm::BresenhamInt, LineAlgorithm::Bresenham};
constexpr std::array kAaLines{AaLineAlgorithm::BresenhamAa, AaLineAlgorithm::Supersample};
constexpr std::array kCircles{CircleAlgorithm::Bresenham, CircleAlgorithm::Midpoint};

template <class Algorithm, std::size_t N>
std::optional<Algorithm> parseName(const std::array<Algorithm, N>& all, std::string_view name) {
    for (const Algorithm a : all) {
        if (algorithmName(a) == name) {
            return a;
        }
    }
    return std::nullopt;
}

} // namespace

std::string_view algorithmName(LineAlgorithm algorithm) {
    switch (algorithm) {
    case LineAlgorithm::Dda:
        return "dda";
    case LineAlgorithm::BresenhamFloat:
        return "bresenham-float";
    case LineAlgorithm::BresenhamInt:
        return "bresenham-int";
    case LineAlgorithm::Bresenham:
        return "bresenham";
    }
    return "?";
}

std::string_view algorithmName(AaLineAlgorithm algorithm) {
    return algorithm == AaLineAlgorithm::BresenhamAa ? "bresenham-aa" : "supersample";
}

std::string_view algorithmName(CircleAlgorithm algorithm) {
    return algorithm == CircleAlgorithm::Bresenham ? "bresenham" : "midpoint";
}

std::optional<LineAlgorithm> parseLineAlgorithm(std::string_view name) {
    return parseName(kLines, name);
}
std::optional<AaLineAlgorithm> parseAaLineAlgorithm(std::string_view name) {
    return parseName(kAaLines, name);
}
std::optional<CircleAlgorithm> parseCircleAlgorithm(std::string_view name) {
    return parseName(kCircles, name);
}

std::span<const LineAlgorithm> allLineAlgorithms() {
    return kLines;
}
std::span<const AaLineAlgorithm> allAaLineAlgorithms() {
    return kAaLines;
}
std::span<const CircleAlgorithm> allCircleAlgorithms() {
    return kCircles;
}

bool lineAlgorithmAccepts(LineAlgorithm algorithm, Pixel from, Pixel to) {
    return (algorithm != LineAlgorithm::BresenhamFloat &&
            algorithm != LineAlgorithm::BresenhamInt) ||
           isFirstOctant(from, to);
}

std::vector<Pixel> drawLine(LineAlgorithm algorithm, Pixel from, Pixel to) {
    switch (algorithm) {
    case LineAlgorithm::Dda:
        return ddaLine(from, to);
    case LineAlgorithm::BresenhamFloat:
        return bresenhamFloatLine(from, to);
    case LineAlgorithm::BresenhamInt:
        return bresenhamIntLine(from, to);
    case LineAlgorithm::Bresenham:
        break;
    }
    return bresenhamLine(from, to);
}

std::vector<WeightedPixel> drawAaLine(AaLineAlgorithm algorithm, Pixel from, Pixel to,
                                      int samples) {
    if (algorithm == AaLineAlgorithm::BresenhamAa) {
        return bresenhamAaLine(from, to);
    }
    return supersampleLine(from, to, samples);
}

std::vector<Pixel> drawCircle(CircleAlgorithm algorithm, Pixel center, int radius) {
    if (algorithm == CircleAlgorithm::Bresenham) {
        return bresenhamCircle(center, radius);
    }
    return midpointCircle(center, radius);
}

} // namespace sightline

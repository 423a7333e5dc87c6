#include "cli/RasterArgs.h"

#include "core/scene/SceneError.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace sightline {

namespace {

[[noreturn]] void fail(std::string_view flag, std::string_view text, std::string_view why) {
    std::string message(flag);
    message.append(": '").append(text).append("': ").append(why);
    throw InputError(message);
}

// One finite number: the whole of `token`, nothing left over.
double parseNumber(std::string_view flag, std::string_view whole, std::string_view token) {
    double value = 0;
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, value);
    if (token.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
        std::string why(1, '\'');
        why.append(token).append("' is not a finite number");
        fail(flag, whole, why);
    }
    return value;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t at = text.find(separator, start);
        parts.push_back(text.substr(start, at == std::string_view::npos ? at : at - start));
        if (at == std::string_view::npos) {
            return parts;
        }
        start = at + 1;
    }
}

} // namespace

std::vector<double> parseRasterNumbers(std::string_view flag, std::string_view text,
                                       std::size_t count) {
    const auto parts = split(text, ',');
    if (parts.size() != count) {
        fail(flag, text, "expected " + std::to_string(count) + " comma-separated numbers");
    }
    std::vector<double> values;
    for (const auto part : parts) {
        values.push_back(parseNumber(flag, text, part));
    }
    return values;
}

RasterPoint parseRasterPoint(std::string_view flag, std::string_view text) {
    const auto v = parseRasterNumbers(flag, text, 2);
    return {v[0], v[1]};
}

void parseRasterIntPoint(std::string_view flag, std::string_view text, int& x, int& y) {
    const RasterPoint p = parseRasterPoint(flag, text);
    constexpr double kLimit = 1 << 24; // far beyond any image; keeps int arithmetic exact
    if (p.x != std::floor(p.x) || p.y != std::floor(p.y)) {
        fail(flag, text, "expected integer pixel coordinates");
    }
    if (std::abs(p.x) > kLimit || std::abs(p.y) > kLimit) {
        fail(flag, text, "coordinates beyond +-16777216");
    }
    x = static_cast<int>(p.x);
    y = static_cast<int>(p.y);
}

std::vector<RasterPoint> parseRasterPointList(std::string_view flag, std::string_view text,
                                              std::size_t minPoints) {
    std::vector<RasterPoint> points;
    for (const auto token : split(text, ' ')) {
        if (!token.empty()) {
            points.push_back(parseRasterPoint(flag, token));
        }
    }
    if (points.size() < minPoints) {
        fail(flag, text, "expected at least " + std::to_string(minPoints) + " points 'x,y'");
    }
    return points;
}

RasterSize parseRasterSize(std::string_view flag, std::string_view text) {
    const std::size_t x = text.find('x');
    if (x == std::string_view::npos) {
        fail(flag, text, "expected WxH");
    }
    const double w = parseNumber(flag, text, text.substr(0, x));
    const double h = parseNumber(flag, text, text.substr(x + 1));
    if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > 16384 || h > 16384) {
        fail(flag, text, "width and height must be integers in 1..16384");
    }
    return {static_cast<int>(w), static_cast<int>(h)};
}

void printRasterJson(const nlohmann::json& document) {
    std::cout << document.dump() << "\n";
}

} // namespace sightline

// Argument parsing shared by the `sightline raster` subcommands (docs/cli.md): points
// "X,Y", point lists "x,y x,y ...", sizes "WxH". Every parse error is an InputError naming the
// flag and the offending text, so the CLI prints one line and exits with status 2.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace sightline {

struct RasterPoint {
    double x = 0;
    double y = 0;
};

struct RasterSize {
    int width = 0;
    int height = 0;
};

// "X,Y" (integers or decimals). `flag` names the option in the message, e.g. "--from".
RasterPoint parseRasterPoint(std::string_view flag, std::string_view text);

// Integer "X,Y": for the pixel algorithms whose endpoints are pixel coordinates.
void parseRasterIntPoint(std::string_view flag, std::string_view text, int& x, int& y);

// "x,y x,y ..." separated by spaces; at least `minPoints` points.
std::vector<RasterPoint> parseRasterPointList(std::string_view flag, std::string_view text,
                                              std::size_t minPoints);

// Exactly `count` comma-separated numbers ("X0,Y0,X1,Y1" for --line).
std::vector<double> parseRasterNumbers(std::string_view flag, std::string_view text,
                                       std::size_t count);

// "WxH", each side in 1..16384.
RasterSize parseRasterSize(std::string_view flag, std::string_view text);

// Writes the JSON document to stdout with a trailing newline.
void printRasterJson(const nlohmann::json& document);

} // namespace sightline

#include "core/geometry/Heightfield.h"

#include <muParser.h>

#include <cmath>
#include <cstdio>

namespace sightline {
namespace {

std::string numberText(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

// The JSON loader's magnitude cap, so the heights stay inside float range.
constexpr double kMaxHeight = 1e30;

} // namespace

double Heightfield::x(int i) const {
    return std::lerp(xRange[0], xRange[1], double(i) / double(nx - 1));
}

double Heightfield::z(int j) const {
    return std::lerp(zRange[0], zRange[1], double(j) / double(nz - 1));
}

Vec3d Heightfield::normal(int i, int j) const {
    const int i0 = std::max(i - 1, 0), i1 = std::min(i + 1, nx - 1);
    const int j0 = std::max(j - 1, 0), j1 = std::min(j + 1, nz - 1);
    const double dfdx = (height(i1, j) - height(i0, j)) / (x(i1) - x(i0));
    const double dfdz = (height(i, j1) - height(i, j0)) / (z(j1) - z(j0));
    const Vec3d n(-dfdx, 1, -dfdz);
    const double len = glm::length(n);
    // A slope beyond double range (only from extreme grids) still faces +y.
    return std::isfinite(len) ? n / len : Vec3d(0, 1, 0);
}

HeightfieldShape makeHeightfield(const std::string& function, Vec2d xRange, Vec2d zRange, int nx,
                                 int nz) {
    using Place = HeightfieldError::Place;
    if (!isFinite(xRange) || !isFinite(zRange) || !(xRange[0] < xRange[1]) ||
        !(zRange[0] < zRange[1])) {
        throw std::invalid_argument("makeHeightfield: the ranges must be finite and increasing");
    }
    if (nx < 2 || nz < 2 || nx > kMaxHeightfieldSide || nz > kMaxHeightfieldSide) {
        throw HeightfieldError(Place::Samples, "each side of the grid needs 2 to " +
                                                   std::to_string(kMaxHeightfieldSide) +
                                                   " samples, got [" + std::to_string(nx) + ", " +
                                                   std::to_string(nz) + "]");
    }
    if (std::size_t(nx) * std::size_t(nz) > kMaxHeightfieldSamples) {
        throw HeightfieldError(Place::Samples,
                               "the grid has " + std::to_string(std::size_t(nx) * std::size_t(nz)) +
                                   " samples, more than the " +
                                   std::to_string(kMaxHeightfieldSamples) + " allowed");
    }
    Heightfield h;
    h.function = function;
    h.xRange = xRange;
    h.zRange = zRange;
    h.nx = nx;
    h.nz = nz;

    double x = 0, z = 0;
    mu::Parser parser;
    try {
        parser.DefineVar("x", &x);
        parser.DefineVar("z", &z);
        parser.DefineConst("pi", kPi);
        parser.SetExpr(function);
        (void)parser.Eval(); // syntax errors and unknown names surface here
    } catch (const mu::Parser::exception_type& e) {
        std::string problem = e.GetMsg();
        if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN) {
            problem = "unknown name '" + e.GetToken() + "' (the function may use x and z only)";
        }
        throw HeightfieldError(Place::Function, "'" + function + "' does not parse: " + problem);
    }
    if (parser.GetNumResults() != 1) {
        throw HeightfieldError(Place::Function,
                               "'" + function + "' is a list of several expressions; give one");
    }

    h.heights.resize(std::size_t(nx) * std::size_t(nz));
    for (int j = 0; j < nz; ++j) {
        z = h.z(j);
        for (int i = 0; i < nx; ++i) {
            x = h.x(i);
            double y;
            try {
                y = parser.Eval();
            } catch (const mu::Parser::exception_type& e) {
                throw HeightfieldError(Place::Function, "'" + function + "': " + e.GetMsg());
            }
            if (!(std::abs(y) <= kMaxHeight)) {
                throw HeightfieldError(
                    Place::Function,
                    "'" + function + "' is " +
                        (std::isfinite(y) ? "above 1e30 in magnitude"
                                          : std::string("not finite (") + numberText(y) + ")") +
                        " at sample [" + std::to_string(i) + ", " + std::to_string(j) +
                        "] (x = " + numberText(x) + ", z = " + numberText(z) + ")");
            }
            h.heights[std::size_t(j) * std::size_t(nx) + std::size_t(i)] = y;
            h.bounds.expand(Vec3d(Vec3f(Vec3d(x, y, z))));
        }
    }
    return {std::make_shared<const Heightfield>(std::move(h))};
}

} // namespace sightline

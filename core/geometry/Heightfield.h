// The heightfield object: the surface y = f(x, z) over a rectangle, f given as a muParser
// expression of x and z and sampled once, at load, on a regular grid. Every method draws the
// grid's triangles; floating-horizon (#25) draws its rows z = const.
#pragma once

#include "core/math/Bounds.h"
#include "core/math/Math.h"

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace sightline {

// Caps on the grid: each side at most 4096 samples and at most a million samples in all (so
// the 2(nx − 1)(nz − 1) triangles stay under kMaxTessellationTriangles).
constexpr int kMaxHeightfieldSide = 4096;
constexpr std::size_t kMaxHeightfieldSamples = 1'000'000;

struct Heightfield {
    std::string function;
    Vec2d xRange{0, 1}; // [x0, x1], x0 < x1
    Vec2d zRange{0, 1}; // [z0, z1], z0 < z1
    int nx = 2, nz = 2; // samples along x and z, each ≥ 2
    // f at sample (i, j), row by row: heights[j·nx + i] = f(x(i), z(j)).
    std::vector<double> heights;
    Box3d bounds; // of the float-rounded grid points (what the triangles are made of)

    // The sample positions: exactly x0 at i = 0 and x1 at i = nx − 1.
    double x(int i) const;
    double z(int j) const;
    double height(int i, int j) const {
        return heights[std::size_t(j) * std::size_t(nx) + std::size_t(i)];
    }
    // The surface normal at a sample from the grid's finite differences (central inside, one
    // sided on the border): normalize(−∂f/∂x, 1, −∂f/∂z), so its y is always positive.
    Vec3d normal(int i, int j) const;
};

// The scene object: the sampled surface, built once and shared (the grid can be large and
// scenes are copied; a single-pointer variant member also keeps GCC's -Wmaybe-uninitialized
// quiet about the other alternatives).
struct HeightfieldShape {
    std::shared_ptr<const Heightfield> field;
};

// What a sampled function can do wrong, for messages that point at the right member.
struct HeightfieldError : std::invalid_argument {
    enum class Place { Function, Samples };
    HeightfieldError(Place where, const std::string& problem)
        : std::invalid_argument(problem), place(where) {}
    Place place;
};

// Parses `function` (muParser syntax; the variables x and z, the constant pi) and samples it on
// the nx × nz grid. Throws HeightfieldError when it does not parse, names anything but x and z,
// is a list of several expressions, or is not finite (or above 1e30 in magnitude) at a sample
// (the message names the sample); and for a grid outside the caps (Place::Samples).
// The ranges must be finite with x0 < x1 and z0 < z1 (std::invalid_argument otherwise).
HeightfieldShape makeHeightfield(const std::string& function, Vec2d xRange, Vec2d zRange, int nx,
                                 int nz);

} // namespace sightline

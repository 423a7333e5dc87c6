// Random shapes shared by the raster clipping tests: convex integer windows (the hull of random
// points, either orientation, sometimes with collinear vertices added).
#pragma once

#include "raster/Raster.h"

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace sightline::test {

// A random star-shaped polygon around (cx, cy): n sorted random angles, integer radii in
// [rMin, rMax], vertices rounded to integers (consecutive repeats dropped).
inline Polygon2d randomStar(std::mt19937& rng, int n, double cx, double cy, int rMin, int rMax) {
    std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi);
    std::uniform_int_distribution<int> radius(rMin, rMax);
    std::vector<double> angles(static_cast<std::size_t>(n));
    for (double& a : angles) {
        a = angle(rng);
    }
    std::sort(angles.begin(), angles.end());
    Polygon2d p;
    for (const double a : angles) {
        const double r = radius(rng);
        const Vec2d v(std::round(cx + r * std::cos(a)), std::round(cy + r * std::sin(a)));
        if (p.empty() || p.back() != v) {
            p.push_back(v);
        }
    }
    return p;
}

namespace shapes {
namespace bg = boost::geometry;
using Point = bg::model::d2::point_xy<double>;
} // namespace shapes

// Random convex integer windows: the hull of random points, either orientation, sometimes with
// collinear vertices added.
inline std::vector<std::array<long long, 2>> randomConvex(std::mt19937& rng, int range) {
    std::uniform_int_distribution<int> coord(-range, range);
    boost::geometry::model::multi_point<shapes::Point> points;
    for (int i = 0; i < 8; ++i) {
        boost::geometry::append(points, shapes::Point(coord(rng), coord(rng)));
    }
    boost::geometry::model::polygon<shapes::Point> hull;
    boost::geometry::convex_hull(points, hull);
    std::vector<std::array<long long, 2>> w;
    const auto& ring = hull.outer();
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
        w.push_back({(long long)ring[i].x(), (long long)ring[i].y()});
        const auto& next = ring[i + 1];
        const long long mx = (long long)(ring[i].x() + next.x()),
                        my = (long long)(ring[i].y() + next.y());
        if (rng() % 3 == 0 && mx % 2 == 0 && my % 2 == 0) {
            w.push_back({mx / 2, my / 2}); // a collinear vertex
        }
    }
    if (rng() % 2 == 0) {
        std::reverse(w.begin(), w.end());
    }
    return w;
}

} // namespace sightline::test

// Convex windows (#17): the convexity test by cross products, inner normals and the split of
// non-convex polygons into convex pieces. Oracles: Boost.Geometry is_convex and, independently,
// convex hull area = polygon area; for the split: Boost's area and point sampling with
// bg::within (Boost 1.74's overlay is not reliable on pieces that share rounded edges).
#include "RasterClipShapes.h"
#include "raster/ClipAlgorithms.h"

#include <gtest/gtest.h>

#include <boost/geometry.hpp>
#include <boost/geometry/algorithms/is_convex.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace sightline {
namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint>; // clockwise, closed
using test::randomConvex;

// ---------------------------------------------------------------------------------------------
// #17 convex windows

BPolygon toBoost(const Polygon2d& p) {
    BPolygon b;
    for (const Vec2d& v : p) {
        bg::append(b.outer(), BPoint(v.x, v.y));
    }
    bg::correct(b);
    return b;
}

TEST(RasterConvexWindow, HandCases) {
    const Polygon2d ccw{{0, 0}, {4, 0}, {4, 3}, {0, 3}};
    const Polygon2d cw(ccw.rbegin(), ccw.rend());
    EXPECT_EQ(analyzeConvexity(ccw).shape, PolygonShape::Convex);
    EXPECT_EQ(analyzeConvexity(ccw).orientation, 1);
    EXPECT_EQ(analyzeConvexity(cw).orientation, -1);
    EXPECT_EQ(analyzeConvexity({{0, 0}, {2, 0}, {4, 0}, {4, 3}, {0, 3}, {0, 3}}).shape,
              PolygonShape::Convex); // collinear and duplicate vertices
    EXPECT_EQ(analyzeConvexity({{0, 0}, {2, 2}, {4, 4}}).shape, PolygonShape::Degenerate);
    EXPECT_EQ(analyzeConvexity({{0, 0}, {1, 1}}).shape, PolygonShape::Degenerate);
    EXPECT_EQ(analyzeConvexity({{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}}).shape,
              PolygonShape::NonConvex);
    EXPECT_EQ(analyzeConvexity({{0, 0}, {4, 0}, {2, 0}, {2, 3}}).shape, PolygonShape::NonConvex);
    Polygon2d star;
    for (int k = 0; k < 5; ++k) {
        star.emplace_back(std::cos(k * 4 * kPi / 5), std::sin(k * 4 * kPi / 5));
    }
    // A pentagram turns one way at every vertex; it still is not convex (its hull is larger).
    EXPECT_EQ(analyzeConvexity(star).shape, PolygonShape::NonConvex);
    BPolygon hull;
    bg::convex_hull(toBoost(star), hull);
    EXPECT_GT(std::abs(bg::area(hull)), std::abs(signedArea(star)) + 0.1);

    // Inner normals: perpendicular to their edge, towards the inside, for both orientations.
    for (const Polygon2d& p : {ccw, cw}) {
        const ConvexWindow w(p);
        for (std::size_t i = 0; i < w.size(); ++i) {
            const Vec2d a = w.vertices()[i], b = w.vertices()[(i + 1) % w.size()];
            EXPECT_EQ(glm::dot(w.normals()[i], b - a), 0);
            const Vec2d probe = (a + b) * 0.5 + glm::normalize(w.normals()[i]) * 0.01;
            EXPECT_TRUE(bg::within(BPoint(probe.x, probe.y), toBoost(p)));
            // The notes' form: n_y = 1, n_x = -c_y / c_x is parallel to it.
            const Vec2d c = b - a;
            const Vec2d notes = c.x != 0 ? Vec2d(-c.y / c.x, 1) : Vec2d(1, 0);
            EXPECT_NEAR(notes.x * w.normals()[i].y - notes.y * w.normals()[i].x, 0, 1e-12);
        }
    }
}

bool simpleRing(const Polygon2d& p) {
    const BPolygon b = toBoost(p);
    return bg::is_valid(b) && std::abs(bg::area(b)) > 0;
}

TEST(RasterConvexWindow, RandomAgainstBoost) {
    std::mt19937 rng(1701);
    int convex = 0, nonConvex = 0;
    for (int iter = 0; iter < 3000; ++iter) {
        Polygon2d p;
        if (iter % 2 == 0) {
            for (const auto& v : randomConvex(rng, 20)) {
                p.emplace_back(double(v[0]), double(v[1]));
            }
        } else {
            p = test::randomStar(rng, 3 + int(rng() % 8), 0, 0, 3, 20);
        }
        if (removeDuplicateVertices(p).size() < 3 || !simpleRing(p)) {
            continue;
        }
        if (rng() % 2 == 0) {
            std::reverse(p.begin(), p.end());
        }
        const ConvexityReport rep = analyzeConvexity(p);
        const BPolygon b = toBoost(p);
        BPolygon hull;
        bg::convex_hull(b, hull);
        const bool boostConvex = bg::is_convex(b.outer());
        const bool hullEqual = std::abs(bg::area(hull) - bg::area(b)) <= 1e-9 * bg::area(hull);
        ASSERT_EQ(boostConvex, hullEqual) << "the two oracles disagree, case " << iter;
        EXPECT_EQ(rep.shape == PolygonShape::Convex, boostConvex) << "case " << iter;
        if (rep.shape == PolygonShape::Convex) {
            EXPECT_EQ(rep.orientation, signedArea(p) > 0 ? 1 : -1);
            ++convex;
        } else {
            ++nonConvex;
        }
    }
    EXPECT_GT(convex, 800);
    EXPECT_GT(nonConvex, 800);
}

double distanceToRing(const Vec2d& q, const Polygon2d& ring) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const Vec2d a = ring[i], b = ring[(i + 1) % ring.size()];
        const double t = std::clamp(glm::dot(q - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
        best = std::min(best, glm::length(q - (a + (b - a) * t)));
    }
    return best;
}

// A partition into convex pieces. Boost's overlay (1.74) is not reliable on pieces that share
// rounded, nearly collinear edges, so the cover is checked by sampling instead: every sample
// point away from all boundaries lies in exactly one piece if Boost says it is within the
// polygon, in none otherwise; the areas add up to Boost's area; each piece is convex for Boost.
void expectPartition(const Polygon2d& p, const std::vector<Polygon2d>& pieces,
                     const std::string& what, std::mt19937& rng) {
    const BPolygon whole = toBoost(p);
    double sum = 0;
    const int orientation = signedArea(p) > 0 ? 1 : -1;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const BPolygon bi = toBoost(pieces[i]);
        EXPECT_TRUE(bg::is_convex(bi.outer())) << what << " piece " << i;
        EXPECT_EQ(analyzeConvexity(pieces[i]).shape, PolygonShape::Convex) << what;
        EXPECT_EQ(signedArea(pieces[i]) > 0 ? 1 : -1, orientation) << what << " orientation";
        sum += bg::area(bi);
    }
    EXPECT_NEAR(sum, bg::area(whole), 1e-9 * bg::area(whole)) << what;
    bg::model::box<BPoint> box;
    bg::envelope(whole, box);
    std::uniform_real_distribution<double> ux(box.min_corner().x(), box.max_corner().x());
    std::uniform_real_distribution<double> uy(box.min_corner().y(), box.max_corner().y());
    int checked = 0;
    for (int k = 0; k < 300; ++k) {
        const Vec2d q(ux(rng), uy(rng));
        bool nearBoundary = distanceToRing(q, p) < 1e-7;
        int inside = 0;
        for (const Polygon2d& piece : pieces) {
            nearBoundary = nearBoundary || distanceToRing(q, piece) < 1e-7;
            inside += bg::within(BPoint(q.x, q.y), toBoost(piece)) ? 1 : 0;
        }
        if (nearBoundary) {
            continue;
        }
        ++checked;
        EXPECT_EQ(inside, bg::within(BPoint(q.x, q.y), whole) ? 1 : 0)
            << what << " at " << q.x << "," << q.y;
    }
    EXPECT_GT(checked, 250) << what;
}

TEST(RasterConvexWindow, SplitHandCases) {
    const Polygon2d l{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
    const auto pieces = splitIntoConvex(l);
    EXPECT_EQ(pieces.size(), 2u);
    std::mt19937 rng(1703);
    expectPartition(l, pieces, "L", rng);
    const Polygon2d lcw(l.rbegin(), l.rend());
    expectPartition(lcw, splitIntoConvex(lcw), "L clockwise", rng);
    // The cut from the reflex vertex runs into a vertex; and a comb with three notches.
    const Polygon2d arrow{{0, 0}, {4, 2}, {0, 4}, {2, 2}};
    expectPartition(arrow, splitIntoConvex(arrow), "arrow", rng);
    const Polygon2d comb{{0, 0}, {7, 0}, {7, 3}, {6, 3}, {6, 1}, {5, 1}, {5, 3}, {4, 3},
                         {4, 1}, {3, 1}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
    expectPartition(comb, splitIntoConvex(comb), "comb", rng);
    const Polygon2d square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    EXPECT_EQ(splitIntoConvex(square).size(), 1u);
    ClipTrace trace;
    splitIntoConvex(l, &trace);
    ASSERT_EQ(trace.size(), 1u);
    EXPECT_EQ(trace[0].step, "split");
    EXPECT_THROW(splitIntoConvex({{0, 0}, {1, 1}, {2, 2}}), std::invalid_argument);
}

TEST(RasterConvexWindow, SplitRandomAgainstBoost) {
    std::mt19937 rng(1702);
    int tested = 0;
    for (int iter = 0; iter < 400; ++iter) {
        Polygon2d p = test::randomStar(rng, 4 + int(rng() % 9), 0, 0, 2, 25);
        if (removeDuplicateVertices(p).size() < 3 || !simpleRing(p)) {
            continue;
        }
        if (rng() % 2 == 0) {
            std::reverse(p.begin(), p.end());
        }
        expectPartition(p, splitIntoConvex(p), "case " + std::to_string(iter), rng);
        ++tested;
    }
    EXPECT_GT(tested, 300);
}

} // namespace
} // namespace sightline

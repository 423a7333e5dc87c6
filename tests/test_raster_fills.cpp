// Polygon scan conversion and fills (#6, #8, #9) against an independent oracle: a brute-force
// pixel-centre even-odd test over every edge, in exact integer arithmetic (all test
// coordinates lie on a dyadic grid, scaled here by 512 to integers), with the top-left rule:
// an edge counts for the centre (xc, yc) when y_top <= yc < y_bottom and its crossing is at or
// left of xc. Every fill (and every AEL layout) must give exactly the oracle's pixel set; plus
// hand-picked cases with known answers and a tiling check (shared edges covered exactly once).
#include "raster/FillAlgorithms.h"

#include "tests/CliRunner.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace sightline {
namespace {

constexpr double kOracleScale = 512; // coordinates * 512 must be integers

std::int64_t scaled(double v) {
    const double s = v * kOracleScale;
    EXPECT_EQ(s, std::floor(s)) << "test coordinate " << v << " is not on the 1/512 grid";
    return static_cast<std::int64_t>(s);
}

// The oracle: for every pixel centre, count the crossings at or left of it, even-odd.
std::vector<Pixel> oracleFill(const std::vector<Polygon2d>& contours, int width, int height) {
    struct E {
        std::int64_t x0, y0, x1, y1; // y0 < y1
    };
    std::vector<E> edges;
    for (const Polygon2d& p : contours) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            const Vec2d a = p[i];
            const Vec2d b = p[(i + 1) % p.size()];
            E e{scaled(a.x), scaled(a.y), scaled(b.x), scaled(b.y)};
            if (e.y0 == e.y1) {
                continue;
            }
            if (e.y0 > e.y1) {
                std::swap(e.x0, e.x1);
                std::swap(e.y0, e.y1);
            }
            edges.push_back(e);
        }
    }
    const auto half = static_cast<std::int64_t>(kOracleScale / 2);
    const auto unit = static_cast<std::int64_t>(kOracleScale);
    std::vector<Pixel> out;
    for (int y = 0; y < height; ++y) {
        const std::int64_t yc = y * unit + half;
        for (int x = 0; x < width; ++x) {
            const std::int64_t xc = x * unit + half;
            int count = 0;
            for (const E& e : edges) {
                if (yc < e.y0 || yc >= e.y1) {
                    continue;
                }
                // crossing <= xc  <=>  (x0 - xc)(y1 - y0) + (yc - y0)(x1 - x0) <= 0
                if ((e.x0 - xc) * (e.y1 - e.y0) + (yc - e.y0) * (e.x1 - e.x0) <= 0) {
                    ++count;
                }
            }
            if (count % 2 == 1) {
                out.push_back({x, y});
            }
        }
    }
    return out;
}

struct Variant {
    PolygonFillAlgorithm algorithm;
    EdgeListLayout layout;
    std::string name;
};

std::vector<Variant> allVariants() {
    std::vector<Variant> v;
    for (const PolygonFillAlgorithm a : kAllPolygonFillAlgorithms) {
        if (a == PolygonFillAlgorithm::ActiveEdgeList) {
            for (const EdgeListLayout l : {EdgeListLayout::YGroups, EdgeListLayout::SortedList,
                                           EdgeListLayout::LinkedTable}) {
                v.push_back({a, l, "active-edge-list/" + std::string(edgeListLayoutName(l))});
            }
        } else {
            v.push_back({a, EdgeListLayout::YGroups, std::string(polygonFillAlgorithmName(a))});
        }
    }
    return v;
}

std::vector<Pixel> sorted(std::vector<Pixel> p) {
    std::sort(p.begin(), p.end(),
              [](const Pixel& a, const Pixel& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
    return p;
}

std::string describe(const std::vector<Polygon2d>& contours) {
    std::string s;
    for (const Polygon2d& p : contours) {
        s += "--polygon \"";
        for (const Vec2d& v : p) {
            s += std::to_string(v.x) + "," + std::to_string(v.y) + " ";
        }
        s += "\" ";
    }
    return s;
}

// Every variant equals the oracle, and no variant emits a pixel twice.
void expectAllMatchOracle(const std::vector<Polygon2d>& contours, int width, int height) {
    const std::vector<Pixel> expected = oracleFill(contours, width, height);
    for (const Variant& v : allVariants()) {
        const std::vector<Pixel> got =
            sorted(fillPolygons(v.algorithm, contours, width, height, nullptr, v.layout));
        ASSERT_EQ(std::adjacent_find(got.begin(), got.end()), got.end())
            << v.name << " emits a pixel twice for " << describe(contours);
        ASSERT_EQ(got, expected) << v.name << " differs from the oracle for " << describe(contours)
                                 << " size " << width << "x" << height;
    }
}

std::set<Pixel> asSet(const std::vector<Pixel>& p) {
    return {p.begin(), p.end()};
}

TEST(RasterFills, AxisAlignedSquareOnPixelCornersCoversItsPixels) {
    const std::vector<Polygon2d> square{{{1, 1}, {5, 1}, {5, 4}, {1, 4}}};
    std::set<Pixel> expected;
    for (int y = 1; y < 4; ++y) {
        for (int x = 1; x < 5; ++x) {
            expected.insert({x, y});
        }
    }
    for (const Variant& v : allVariants()) {
        EXPECT_EQ(asSet(fillPolygons(v.algorithm, square, 8, 8, nullptr, v.layout)), expected)
            << v.name;
    }
}

TEST(RasterFills, EdgesThroughPixelCentresFollowTheTopLeftRule) {
    // Square with its sides exactly on the centre lines x = 1.5, 4.5 and y = 1.5, 3.5: the left
    // and top sides are inside, the right and bottom sides are not.
    const std::vector<Polygon2d> square{{{1.5, 1.5}, {4.5, 1.5}, {4.5, 3.5}, {1.5, 3.5}}};
    std::set<Pixel> expected;
    for (int y = 1; y < 3; ++y) {
        for (int x = 1; x < 4; ++x) {
            expected.insert({x, y});
        }
    }
    for (const Variant& v : allVariants()) {
        EXPECT_EQ(asSet(fillPolygons(v.algorithm, square, 8, 8, nullptr, v.layout)), expected)
            << v.name;
    }
    expectAllMatchOracle(square, 8, 8);
}

TEST(RasterFills, HandPickedEdgeCasesMatchTheOracle) {
    const std::vector<std::vector<Polygon2d>> cases = {
        // horizontal edges and vertices on pixel centres
        {{{0.5, 0.5}, {6.5, 0.5}, {6.5, 2.5}, {3.5, 2.5}, {3.5, 5.5}, {0.5, 5.5}}},
        // a vertex exactly on a scanline, local minimum and maximum (diamond on centres)
        {{{4.5, 0.5}, {8.5, 4.5}, {4.5, 8.5}, {0.5, 4.5}}},
        // self-intersecting bow tie and pentagram
        {{{0, 0}, {8, 6}, {8, 0}, {0, 6}}},
        {{{5, 0.5}, {8, 9.5}, {0.5, 3.5}, {9.5, 3.5}, {2, 9.5}}},
        // a hole: two contours form one even-odd region
        {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{3, 3}, {7, 3}, {7, 7}, {3, 7}}},
        // a hole whose sides lie on centre lines
        {{{0.5, 0.5}, {9.5, 0.5}, {9.5, 9.5}, {0.5, 9.5}}, {{2.5, 2.5}, {6.5, 2.5}, {6.5, 6.5}}},
        // collinear edges (several vertices along one side) and a repeated vertex
        {{{1, 1}, {3, 1}, {5, 1}, {5, 3}, {5, 3}, {5, 6}, {1, 6}, {1, 3.5}}},
        // spikes: a one-pixel-wide needle up, and a zero-width one
        {{{1, 8}, {4, 8}, {4.25, 0.5}, {4.5, 8}, {8, 8}, {8, 9}, {1, 9}}},
        {{{1, 8}, {5, 8}, {5.5, 1.5}, {5.5, 8}, {9, 8}, {9, 9}, {1, 9}}},
        // overlapping contours (XOR), partly outside the image, and entirely outside
        {{{-3, -2}, {6, -1}, {5, 12}}, {{2, 2}, {14, 3}, {9, 9}}},
        {{{20, 20}, {30, 20}, {25, 30}}},
        // thin slivers between scanlines and a degenerate (zero-area) triangle
        {{{0, 2.25}, {9, 2.375}, {0, 2.5}}},
        {{{1, 1}, {4, 4}, {7, 7}}},
        // an edge crossing exactly at pixel centres on every row (slope 1 through centres)
        {{{0.5, 0.5}, {7.5, 7.5}, {0.5, 7.5}}},
        // two contours sharing a whole edge (collinear, opposite and same direction): the
        // shared edge is crossed twice and cancels
        {{{1, 1}, {5, 1}, {5, 6}, {1, 6}}, {{5, 1}, {9, 1}, {9, 6}, {5, 6}}},
        {{{1.5, 1.5}, {5.5, 1.5}, {5.5, 6.5}, {1.5, 6.5}},
         {{5.5, 6.5}, {9, 6.5}, {9, 1.5}, {5.5, 1.5}}},
        // a contour that runs along an edge and back (zero-area fold) plus a tail
        {{{1, 1}, {8, 1}, {8, 8}, {4.5, 4.5}, {8, 8}, {1, 8}}},
        // wide far above the image, narrow inside it
        {{{-40, -30}, {-20, -30}, {10.5, 3.5}, {11.5, 8.5}}},
        // a spike far to the left between two scanlines: it crosses no pixel centre, so no
        // crossing lies near the fence it pulls to the left
        {{{2, 1}, {9, 1}, {9, 8}, {2, 8}, {1.875, 4.1875}, {-30, 4.125}, {1.875, 4.0625}}},
    };
    for (const auto& c : cases) {
        expectAllMatchOracle(c, 12, 11);
    }
}

// Coordinates on a grid of 1/denominator pixels, range [lo, hi].
double gridValue(std::mt19937& rng, double lo, double hi, int denominator) {
    std::uniform_int_distribution<int> d(int(lo * denominator), int(hi * denominator));
    return double(d(rng)) / denominator;
}

TEST(RasterFills, ThousandsOfRandomPolygonsMatchTheOracle) {
    std::mt19937 rng(20261215);
    const int denominators[] = {1, 2, 16, 256};
    int cases = 0;
    for (int iter = 0; iter < 3000; ++iter) {
        const int w = 1 + int(rng() % 24);
        const int h = 1 + int(rng() % 20);
        const int den = denominators[rng() % 4];
        const int contourCount = 1 + int(rng() % 3 == 0) + int(rng() % 6 == 0);
        std::vector<Polygon2d> contours;
        for (int c = 0; c < contourCount; ++c) {
            const int n = 3 + int(rng() % 9);
            Polygon2d p;
            for (int i = 0; i < n; ++i) {
                p.push_back({gridValue(rng, -3, w + 3, den), gridValue(rng, -3, h + 3, den)});
                // Now and then repeat a coordinate to force horizontal/vertical/collinear edges.
                if (i > 0 && rng() % 5 == 0) {
                    p.back().y = p[std::size_t(i - 1)].y;
                }
            }
            contours.push_back(std::move(p));
        }
        expectAllMatchOracle(contours, w, h);
        ++cases;
        if (::testing::Test::HasFatalFailure()) {
            return;
        }
    }
    EXPECT_EQ(cases, 3000);
}

// Shared edges: a region tiled by triangles and quads must have every pixel covered exactly
// once when each tile is filled on its own (the top-left rule's purpose).
TEST(RasterFills, TilesSharingEdgesCoverEveryPixelExactlyOnce) {
    std::mt19937 rng(7);
    for (int round = 0; round < 20; ++round) {
        const int cols = 2 + int(rng() % 5);
        const int rows = 2 + int(rng() % 5);
        const int cell = 4 + int(rng() % 4);
        const int w = cols * cell;
        const int h = rows * cell;
        // Grid vertices, interior ones jittered (on the 1/16 grid, some exactly on centres).
        std::vector<Vec2d> grid(std::size_t((cols + 1) * (rows + 1)));
        for (int j = 0; j <= rows; ++j) {
            for (int i = 0; i <= cols; ++i) {
                Vec2d v{double(i * cell), double(j * cell)};
                if (i > 0 && i < cols && j > 0 && j < rows) {
                    if (rng() % 3 == 0) {
                        v += Vec2d{0.5, 0.5}; // exactly on a pixel centre
                    } else {
                        v.x += gridValue(rng, -0.75, 0.75, 16);
                        v.y += gridValue(rng, -0.75, 0.75, 16);
                    }
                }
                grid[std::size_t(j * (cols + 1) + i)] = v;
            }
        }
        std::vector<std::vector<Polygon2d>> tiles;
        for (int j = 0; j < rows; ++j) {
            for (int i = 0; i < cols; ++i) {
                const Vec2d a = grid[std::size_t(j * (cols + 1) + i)];
                const Vec2d b = grid[std::size_t(j * (cols + 1) + i + 1)];
                const Vec2d c = grid[std::size_t((j + 1) * (cols + 1) + i + 1)];
                const Vec2d d = grid[std::size_t((j + 1) * (cols + 1) + i)];
                switch (rng() % 3) {
                case 0: // a quad, alternating orientation
                    tiles.push_back(rng() % 2 ? std::vector<Polygon2d>{{a, b, c, d}}
                                              : std::vector<Polygon2d>{{d, c, b, a}});
                    break;
                case 1:
                    tiles.push_back({{a, b, c}});
                    tiles.push_back({{a, c, d}});
                    break;
                default:
                    tiles.push_back({{a, b, d}});
                    tiles.push_back({{b, c, d}});
                    break;
                }
            }
        }
        for (const Variant& v : allVariants()) {
            std::vector<int> count(std::size_t(w * h), 0);
            for (const auto& t : tiles) {
                for (const Pixel& p : fillPolygons(v.algorithm, t, w, h, nullptr, v.layout)) {
                    ++count[std::size_t(p.y * w + p.x)];
                }
            }
            for (int y = 0; y < h; ++y) {
                for (int x = 0; x < w; ++x) {
                    ASSERT_EQ(count[std::size_t(y * w + x)], 1)
                        << v.name << " pixel " << x << "," << y << " round " << round;
                }
            }
        }
    }
}

TEST(RasterFills, SpanAlgorithmsDrawScanlineByScanlineLeftToRight) {
    const std::vector<Polygon2d> star{{{5, 0.5}, {8, 9.5}, {0.5, 3.5}, {9.5, 3.5}, {2, 9.5}}};
    for (const auto a : {PolygonFillAlgorithm::OrderedEdgeList,
                         PolygonFillAlgorithm::ActiveEdgeList, PolygonFillAlgorithm::EdgeFlag}) {
        const auto got = fillPolygons(a, star, 12, 12);
        EXPECT_EQ(got, sorted(got)) << polygonFillAlgorithmName(a);
    }
}

TEST(RasterFills, TracesHoldTheNotesDecisionData) {
    const std::vector<Polygon2d> tri{{{1, 1}, {7, 2}, {3, 6}}};
    FillTrace oel;
    fillOrderedEdgeList(tri, 8, 8, &oel);
    // 3 edges; rows 1..5 have centres inside the triangle's y range [1, 6): 2 crossings each.
    EXPECT_EQ(oel.crossings.size(), 10u);
    EXPECT_TRUE(std::is_sorted(
        oel.crossings.begin(), oel.crossings.end(),
        [](const auto& a, const auto& b) { return a.y != b.y ? a.y < b.y : a.px < b.px; }));
    FillTrace ael;
    fillActiveEdgeList(tri, 8, 8, EdgeListLayout::YGroups, &ael);
    EXPECT_EQ(ael.ael.size(), 10u);
    ASSERT_FALSE(ael.layoutTable.empty());
    EXPECT_EQ(ael.layoutTable[0][0], 1); // the first y-group starts on row 1
    for (const auto& a : ael.ael) {
        EXPECT_GE(a.dy, 1);
    }
    FillTrace sortedList;
    fillActiveEdgeList(tri, 8, 8, EdgeListLayout::SortedList, &sortedList);
    ASSERT_EQ(sortedList.layoutTable.size(), 1u);
    EXPECT_EQ(std::count(sortedList.layoutTable[0].begin(), sortedList.layoutTable[0].end(), -1),
              2); // groups start on rows 1 and 2
    FillTrace linked;
    fillActiveEdgeList(tri, 8, 8, EdgeListLayout::LinkedTable, &linked);
    EXPECT_EQ(linked.layoutPool.size(), 3u);
    EXPECT_EQ(linked.layoutTable.size(), 2u);
    for (const FillTrace* t : {&sortedList, &linked}) {
        ASSERT_EQ(t->ael.size(), ael.ael.size());
        for (std::size_t i = 0; i < t->ael.size(); ++i) {
            EXPECT_EQ(t->ael[i].edge, ael.ael[i].edge);
            EXPECT_EQ(t->ael[i].dy, ael.ael[i].dy);
        }
    }
    FillTrace fence;
    fillFence(tri, 8, 8, &fence);
    ASSERT_TRUE(fence.fence.has_value());
    EXPECT_EQ(*fence.fence, 4); // middle of x in [1, 7]
    FillTrace edge;
    fillEdge(tri, 8, 8, &edge);
    EXPECT_EQ(edge.complements.size(), 10u);
    for (const auto& c : edge.complements) {
        EXPECT_EQ(c.x1, 8); // complements run to the right border
    }
}

TEST(RasterFills, BadInputThrows) {
    EXPECT_THROW(fillEdge({{{0, 0}, {1, 1}}}, 4, 4), std::invalid_argument);
    EXPECT_THROW(fillEdge({{{0, 0}, {1, 1}, {NAN, 2}}}, 4, 4), std::invalid_argument);
    EXPECT_THROW(fillEdge({{{0, 0}, {1, 1}, {1e9, 2}}}, 4, 4), std::invalid_argument);
    EXPECT_THROW(fillEdge({{{0, 0}, {1, 1}, {0, 2}}}, 0, 4), std::invalid_argument);
    for (const Variant& v : allVariants()) {
        EXPECT_THROW(fillPolygons(v.algorithm, {{{0, 0}, {1, 1}}}, 4, 4, nullptr, v.layout),
                     std::invalid_argument)
            << v.name;
    }
}

TEST(RasterFills, NamesRoundTrip) {
    for (const PolygonFillAlgorithm a : kAllPolygonFillAlgorithms) {
        EXPECT_EQ(polygonFillAlgorithmFromName(polygonFillAlgorithmName(a)), a);
    }
    EXPECT_FALSE(polygonFillAlgorithmFromName("flood").has_value());
    EXPECT_EQ(edgeListLayoutFromName("linked"), EdgeListLayout::LinkedTable);
}

TEST(RasterFills, DrawPolygonFillPaintsTheBitmap) {
    Bitmap b(6, 6, 7);
    drawPolygonFill(b, PolygonFillAlgorithm::EdgeFlag, {{{1, 1}, {3, 1}, {3, 3}, {1, 3}}}, 9);
    int painted = 0;
    for (const auto v : b.values()) {
        painted += v == 9;
    }
    EXPECT_EQ(painted, 4);
    EXPECT_EQ(b.at(1, 1), 9u);
    EXPECT_EQ(b.at(3, 3), 7u);
}

} // namespace
} // namespace sightline

// --- CLI -----------------------------------------------------------------------------------
namespace sightline {
namespace {

class RasterFillCli : public test::TempDirTest {};

TEST_F(RasterFillCli, EveryAlgorithmPrintsTheOraclePixels) {
    const std::vector<Polygon2d> contours{{{0, 0}, {10, 0}, {10, 9}, {0, 9}},
                                          {{2.5, 2.5}, {7, 3}, {4, 7.5}}};
    const std::vector<Pixel> expected = oracleFill(contours, 12, 10);
    for (const std::string algo :
         {"ordered-edge-list", "active-edge-list", "edge-fill", "fence-fill", "edge-flag"}) {
        const auto r =
            test::runCli({"raster", "fill", "--algo", algo, "--polygon", "0,0 10,0 10,9 0,9",
                          "--polygon", "2.5,2.5 7,3 4,7.5", "--size", "12x10", "--trace"},
                         dir());
        ASSERT_EQ(r.status, 0) << algo << ": " << r.err;
        const auto j = nlohmann::json::parse(r.out);
        std::vector<Pixel> got;
        for (const auto& p : j.at("pixels")) {
            got.push_back({p.at(0).get<int>(), p.at(1).get<int>()});
        }
        EXPECT_EQ(sorted(got), expected) << algo;
        EXPECT_EQ(j.at("count").get<std::size_t>(), expected.size());
        EXPECT_TRUE(j.at("trace").is_object()) << algo;
    }
    const auto r = test::runCli({"raster", "fill", "--algo", "active-edge-list", "--layout",
                                 "linked", "--polygon", "1,1 6,2 3,6", "--size", "8x8", "--trace"},
                                dir());
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("layout"), "linked");
    EXPECT_TRUE(j.at("trace").contains("edge_pool"));
    EXPECT_TRUE(j.at("trace").at("ael").at(0).contains("edges"));
}

TEST_F(RasterFillCli, BadInputExitsTwoWithOneLine) {
    const struct {
        std::vector<std::string> args;
        std::string flag;
    } cases[] = {
        {{"--algo", "edge-fill", "--polygon", "0,0 4,0", "--size", "5x5"}, "--polygon"},
        {{"--algo", "edge-fill", "--polygon", "0,0 4,x 4,4", "--size", "5x5"}, "--polygon"},
        {{"--algo", "edge-fill", "--polygon", "0,0 4;0 4,4", "--size", "5x5"}, "--polygon"},
        {{"--algo", "edge-fill", "--polygon", "0,0 4,0 4,4", "--polygon", "1,1", "--size", "5x5"},
         "--polygon"},
        {{"--algo", "edge-fill", "--polygon", "0,0 4,0 4,1e9", "--size", "5x5"}, "--polygon"},
        {{"--algo", "edge-fill", "--polygon", "0,0 4,0 4,4", "--size", "5x0"}, "--size"},
        {{"--algo", "edge-fill", "--polygon", "0,0 4,0 4,4", "--size", "5"}, "--size"},
        {{"--algo", "edge-fill", "--polygon", "0,0 4,0 4,4", "--size", "99999x5"}, "--size"},
        {{"--algo", "flood", "--polygon", "0,0 4,0 4,4", "--size", "5x5"}, "--algo"},
        {{"--algo", "edge-fill", "--layout", "linked", "--polygon", "0,0 4,0 4,4", "--size", "5x5"},
         "--layout"},
        {{"--algo", "active-edge-list", "--layout", "tree", "--polygon", "0,0 4,0 4,4", "--size",
          "5x5"},
         "--layout"},
        {{"--algo", "edge-fill", "--size", "5x5"}, "--polygon"},
    };
    for (const auto& c : cases) {
        std::vector<std::string> args{"raster", "fill"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        test::expectBadInput(args, c.flag, dir());
    }
}

} // namespace
} // namespace sightline

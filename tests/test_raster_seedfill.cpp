// Seed fills (#10 simple stack fill, #11 scanline seed fill) against a breadth-first flood fill
// written here from the region definition alone (a queue, not a stack; its own colour test):
// identical pixel sets for 4- and 8-connectivity, interior- and boundary-defined regions, on
// hand-picked images (diagonal leaks, regions touching the border) and thousands of seeded
// random images. Plus the CLI: JSON output and the bad-input exits.
#include "raster/SeedFill.h"

#include "tests/CliRunner.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <stb_image_write.h>

#include <algorithm>
#include <deque>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace sightline {
namespace {

// The oracle: BFS over the pixels of the region; `interior` true: same colour as `colour`,
// false: any colour but `colour`. The image border bounds the region.
std::set<Pixel> bfsFill(const Bitmap& image, Pixel seed, bool interior, std::uint32_t colour,
                        int connectivity) {
    const auto in = [&](int x, int y) {
        if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) {
            return false;
        }
        return interior ? image.at(x, y) == colour : image.at(x, y) != colour;
    };
    std::set<Pixel> seen;
    if (!in(seed.x, seed.y)) {
        return seen;
    }
    std::deque<Pixel> queue{seed};
    seen.insert(seed);
    while (!queue.empty()) {
        const Pixel p = queue.front();
        queue.pop_front();
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                if ((dx == 0 && dy == 0) || (connectivity == 4 && dx != 0 && dy != 0)) {
                    continue;
                }
                const Pixel q{p.x + dx, p.y + dy};
                if (in(q.x, q.y) && seen.insert(q).second) {
                    queue.push_back(q);
                }
            }
        }
    }
    return seen;
}

using FillFn = SeedFillResult (*)(const Bitmap&, Pixel, const SeedRegion&, SeedFillTrace*);
struct Named {
    FillFn fn;
    const char* name;
};
const Named kFills[] = {{seedFillSimple, "simple"}, {seedFillScanline, "scanline"}};

void expectMatchesOracle(const Bitmap& image, Pixel seed, SeedRegion region,
                         const std::string& what) {
    const bool interior = region.kind == SeedRegionKind::InteriorDefined;
    const int conn = region.connectivity == SeedConnectivity::Eight ? 8 : 4;
    const std::set<Pixel> expected = bfsFill(image, seed, interior, region.colour, conn);
    for (const Named& f : kFills) {
        const SeedFillResult r = f.fn(image, seed, region, nullptr);
        const std::set<Pixel> got(r.pixels.begin(), r.pixels.end());
        ASSERT_EQ(got.size(), r.pixels.size()) << f.name << " fills a pixel twice; " << what;
        ASSERT_EQ(got, expected) << f.name << " differs from BFS; " << what;
        if (!expected.empty()) {
            EXPECT_EQ(r.pixels.front(), seed) << f.name;
            EXPECT_GE(r.maxStackDepth, 1u);
            EXPECT_EQ(r.pushes, r.pops) << f.name << ": every push is popped";
        }
    }
}

// Draws rows of text: '#' boundary (0x000000ff), '.' background (white), 'o' another colour.
Bitmap fromText(const std::vector<std::string>& rows) {
    Bitmap b(int(rows[0].size()), int(rows.size()));
    for (int y = 0; y < b.height(); ++y) {
        for (int x = 0; x < b.width(); ++x) {
            const char c = rows[std::size_t(y)][std::size_t(x)];
            b.set(x, y,
                  c == '#'   ? packRgba(0, 0, 0)
                  : c == 'o' ? packRgba(200, 30, 30)
                             : packRgba(255, 255, 255));
        }
    }
    return b;
}

TEST(RasterSeedFill, DiagonalGapLeaksOnlyWithEightConnectivity) {
    const Bitmap img = fromText({
        "..........",
        ".#####....",
        ".#...#....",
        ".#...#....",
        ".#####....",
        "..........",
    });
    // Break the ring diagonally: remove the corner (5,4); the interior pixel (4,3) now touches
    // the outside only through that diagonal.
    Bitmap leaky = img;
    leaky.set(5, 4, packRgba(255, 255, 255));
    for (const Named& f : kFills) {
        SeedRegion r{SeedRegionKind::BoundaryDefined, packRgba(0, 0, 0), SeedConnectivity::Four};
        EXPECT_EQ(f.fn(img, {3, 2}, r, nullptr).pixels.size(), 6u) << f.name;
        EXPECT_EQ(f.fn(leaky, {3, 2}, r, nullptr).pixels.size(), 6u) << f.name;
        r.connectivity = SeedConnectivity::Eight;
        EXPECT_EQ(f.fn(img, {3, 2}, r, nullptr).pixels.size(), 6u) << f.name;
        EXPECT_GT(f.fn(leaky, {3, 2}, r, nullptr).pixels.size(), 30u) << f.name;
        expectMatchesOracle(leaky, {3, 2}, r, "leaky ring");
    }
}

TEST(RasterSeedFill, RegionsTouchingTheBorderStopThereAndDoNotWrap) {
    const Bitmap img = fromText({
        "...#o",
        "####o",
        "o...#",
        "oo#..",
    });
    for (const int conn : {4, 8}) {
        const auto c = conn == 8 ? SeedConnectivity::Eight : SeedConnectivity::Four;
        for (const Pixel seed : {Pixel{0, 0}, Pixel{4, 0}, Pixel{1, 2}, Pixel{4, 3}, Pixel{0, 3}}) {
            const std::uint32_t colour = img.at(seed.x, seed.y);
            expectMatchesOracle(img, seed, {SeedRegionKind::InteriorDefined, colour, c},
                                "border, interior");
            expectMatchesOracle(img, seed, {SeedRegionKind::BoundaryDefined, packRgba(0, 0, 0), c},
                                "border, boundary");
        }
    }
    // Interior-defined from (0,0): the top-left run only (row 0, x 0..2), no wrap to row 1.
    const auto r = seedFillScanline(
        img, {0, 0}, {SeedRegionKind::InteriorDefined, img.at(0, 0), SeedConnectivity::Four});
    EXPECT_EQ(r.pixels.size(), 3u);
}

TEST(RasterSeedFill, WholeImageAndTinyImages) {
    const Bitmap one(1, 1, 5);
    for (const Named& f : kFills) {
        EXPECT_EQ(
            f.fn(one, {0, 0}, {SeedRegionKind::InteriorDefined, 5, SeedConnectivity::Four}, nullptr)
                .pixels.size(),
            1u);
        EXPECT_TRUE(
            f.fn(one, {0, 0}, {SeedRegionKind::BoundaryDefined, 5, SeedConnectivity::Four}, nullptr)
                .pixels.empty());
        EXPECT_THROW(f.fn(one, {1, 0}, {}, nullptr), std::invalid_argument);
    }
    // An open 64x64 image: the scanline fill's stack stays far below the simple fill's.
    const Bitmap open(64, 64, 1);
    const SeedRegion r{SeedRegionKind::InteriorDefined, 1, SeedConnectivity::Four};
    const auto simple = seedFillSimple(open, {30, 30}, r);
    const auto scan = seedFillScanline(open, {30, 30}, r);
    EXPECT_EQ(simple.pixels.size(), 4096u);
    EXPECT_EQ(scan.pixels.size(), 4096u);
    EXPECT_LT(scan.maxStackDepth * 10, simple.maxStackDepth);
    EXPECT_LE(scan.maxStackDepth, 4u);
}

TEST(RasterSeedFill, ThousandsOfRandomImagesMatchBreadthFirstFill) {
    std::mt19937 rng(1215);
    for (int iter = 0; iter < 2000; ++iter) {
        const int w = 1 + int(rng() % 28);
        const int h = 1 + int(rng() % 22);
        const int colours = 2 + int(rng() % 3);
        Bitmap img(w, h, 0);
        // Random rectangles and single pixels give regions with holes, bays and diagonal links.
        const int strokes = int(rng() % 40);
        for (int s = 0; s < strokes; ++s) {
            const int x0 = int(rng() % unsigned(w));
            const int y0 = int(rng() % unsigned(h));
            const int x1 = std::min(w, x0 + 1 + int(rng() % 6));
            const int y1 = std::min(h, y0 + 1 + int(rng() % 6));
            const auto c = std::uint32_t(rng() % unsigned(colours));
            for (int y = y0; y < y1; ++y) {
                for (int x = x0; x < x1; ++x) {
                    img.set(x, y, c);
                }
            }
        }
        const Pixel seed{int(rng() % unsigned(w)), int(rng() % unsigned(h))};
        for (const auto c : {SeedConnectivity::Four, SeedConnectivity::Eight}) {
            expectMatchesOracle(img, seed,
                                {SeedRegionKind::InteriorDefined, img.at(seed.x, seed.y), c},
                                "random interior " + std::to_string(iter));
            expectMatchesOracle(img, seed,
                                {SeedRegionKind::BoundaryDefined, std::uint32_t(rng() % 3), c},
                                "random boundary " + std::to_string(iter));
            if (::testing::Test::HasFatalFailure()) {
                return;
            }
        }
    }
}

TEST(RasterSeedFill, DarkestColourIsTheLeastLuma) {
    Bitmap b(3, 1);
    b.set(0, 0, packRgba(0, 0, 255));  // luma 114*255
    b.set(1, 0, packRgba(60, 60, 60)); // luma 1000*60 = 60000 > 29070
    b.set(2, 0, packRgba(255, 0, 0));  // 299*255
    EXPECT_EQ(darkestColour(b), packRgba(0, 0, 255));
}

TEST(RasterSeedFill, TraceRecordsPushesPopsAndSpans) {
    const Bitmap img = fromText({"#####", "#...#", "#...#", "#####"});
    const SeedRegion r{SeedRegionKind::BoundaryDefined, packRgba(0, 0, 0), SeedConnectivity::Four};
    SeedFillTrace t;
    const auto res = seedFillScanline(img, {2, 1}, r, &t);
    std::size_t spans = 0;
    std::size_t maxDepth = 0;
    for (const auto& e : t.events) {
        spans += e.op == SeedFillTrace::Op::Span;
        maxDepth = std::max(maxDepth, e.depth);
    }
    EXPECT_EQ(spans, 2u); // two rows, one span each
    EXPECT_EQ(maxDepth, res.maxStackDepth);
    EXPECT_EQ(res.pixels.size(), 6u);
}

// --- CLI -----------------------------------------------------------------------------------

class RasterSeedFillCli : public test::TempDirTest {
protected:
    std::string writePng(const Bitmap& b) {
        std::vector<unsigned char> rgba;
        for (const auto c : b.values()) {
            rgba.insert(rgba.end(),
                        {static_cast<unsigned char>(c >> 24), static_cast<unsigned char>(c >> 16),
                         static_cast<unsigned char>(c >> 8), static_cast<unsigned char>(c)});
        }
        const std::string path = (dir() / "in.png").string();
        EXPECT_NE(
            stbi_write_png(path.c_str(), b.width(), b.height(), 4, rgba.data(), b.width() * 4), 0);
        return path;
    }
};

TEST_F(RasterSeedFillCli, OutputMatchesTheOracle) {
    const Bitmap img = fromText({
        "........",
        ".####...",
        ".#..#.o.",
        ".#..#...",
        ".####...",
        "........",
    });
    const std::string png = writePng(img);
    for (const std::string algo : {"simple", "scanline"}) {
        for (const std::string conn : {"4", "8"}) {
            const auto r =
                test::runCli({"raster", "seedfill", "--algo", algo, "--connectivity", conn,
                              "--image", png, "--seed", "0,0", "--boundary-defined", "--trace"},
                             dir());
            ASSERT_EQ(r.status, 0) << r.err;
            const auto j = nlohmann::json::parse(r.out);
            std::set<Pixel> got;
            for (const auto& p : j.at("pixels")) {
                got.insert({p.at(0).get<int>(), p.at(1).get<int>()});
            }
            EXPECT_EQ(got, bfsFill(img, {0, 0}, false, packRgba(0, 0, 0), std::stoi(conn)));
            EXPECT_GE(j.at("max_stack_depth").get<int>(), 1);
            EXPECT_TRUE(j.at("trace").is_array());
            EXPECT_EQ(j.at("boundary_color"), nlohmann::json({0, 0, 0, 255}));
        }
    }
    // Interior-defined (the default): the pixels of the seed's colour.
    const auto r = test::runCli(
        {"raster", "seedfill", "--algo", "scanline", "--image", png, "--seed", "6,2"}, dir());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out).at("count").get<int>(), 1);
}

TEST_F(RasterSeedFillCli, BadInputExitsTwoWithOneLine) {
    const std::string png = writePng(fromText({"....", ".##.", "...."}));
    test::writeText(dir() / "bad.png", "not a png");
    const struct {
        std::vector<std::string> args;
        std::string flag;
    } cases[] = {
        {{"--algo", "simple", "--image", (dir() / "missing.png").string(), "--seed", "0,0"},
         "--image"},
        {{"--algo", "simple", "--image", (dir() / "bad.png").string(), "--seed", "0,0"}, "--image"},
        {{"--algo", "simple", "--image", png, "--seed", "4,0"}, "--seed"},
        {{"--algo", "simple", "--image", png, "--seed", "-1,0"}, "--seed"},
        {{"--algo", "simple", "--image", png, "--seed", "1"}, "--seed"},
        {{"--algo", "simple", "--image", png, "--seed", "1.5,0"}, "--seed"},
        {{"--algo", "flood", "--image", png, "--seed", "0,0"}, "--algo"},
        {{"--algo", "simple", "--connectivity", "6", "--image", png, "--seed", "0,0"},
         "--connectivity"},
        {{"--algo", "simple", "--image", png, "--seed", "1,1", "--boundary-defined"}, "--seed"},
        {{"--algo", "simple", "--image", png, "--seed", "0,0", "--boundary-color", "0,0,0"},
         "--boundary-color"},
        {{"--algo", "simple", "--image", png, "--seed", "0,0", "--boundary-defined",
          "--boundary-color", "0,0,300"},
         "--boundary-color"},
        {{"--algo", "simple", "--image", png, "--seed", "0,0", "--boundary-defined",
          "--interior-defined"},
         "--boundary-defined"},
    };
    for (const auto& c : cases) {
        std::vector<std::string> args{"raster", "seedfill"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        test::expectBadInput(args, c.flag, dir());
    }
}

} // namespace
} // namespace sightline

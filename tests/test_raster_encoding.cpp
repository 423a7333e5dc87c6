// Encodings (#6, #7): run-length with colour, cell encoding (n x n patterns), raster addressing
// with the incremental address. Oracle: the exact round trip (decode(encode(image)) == image)
// on hand-picked and thousands of seeded random images; the sizes counted by hand for known
// images; addresses against the notes' first formula (base + (x_max - x_min)(y - y_min) +
// (x - x_min)), the incremental ones along random 8-connected walks. Plus the CLI.
#include "raster/RasterEncoding.h"
#include "raster/SeedFill.h"

#include "tests/CliRunner.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <random>
#include <string>
#include <vector>

namespace sightline {
namespace {

Bitmap randomImage(std::mt19937& rng, int w, int h, int colours, int strokes) {
    Bitmap img(w, h, 0);
    for (int s = 0; s < strokes; ++s) {
        const int x0 = int(rng() % unsigned(w));
        const int y0 = int(rng() % unsigned(h));
        const int x1 = std::min(w, x0 + 1 + int(rng() % 9));
        const int y1 = std::min(h, y0 + 1 + int(rng() % 9));
        const auto c = packRgba(rng() % unsigned(colours), 0, 0);
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                img.set(x, y, c);
            }
        }
    }
    return img;
}

TEST(RasterEncoding, RunLengthCountsRunsPerRow) {
    // 7 x 11 like the notes' example size: 77 pixel cells; rows of 3 runs each -> 21 runs.
    Bitmap img(11, 7, packRgba(255, 255, 255));
    for (int y = 0; y < 7; ++y) {
        for (int x = 3; x < 6; ++x) {
            img.set(x, y, packRgba(10, 20, 30));
        }
    }
    const RunLengthImage e = encodeRunLength(img);
    ASSERT_EQ(e.runs.size(), 21u);
    EXPECT_EQ(e.runs[1].x, 3);
    EXPECT_EQ(e.runs[1].length, 3);
    EXPECT_EQ(e.runs[1].colour, packRgba(10, 20, 30));
    EXPECT_EQ(e.size().rawCells, 77u);
    EXPECT_EQ(e.size().encodedCells, 42u);
    EXPECT_DOUBLE_EQ(e.size().ratio(), 77.0 / 42.0);
    EXPECT_EQ(decodeRunLength(e), img);
    // A row of alternating colours loses to pixel storage (the notes: "loses by a factor 2").
    Bitmap stripes(8, 1);
    for (int x = 0; x < 8; ++x) {
        stripes.set(x, 0, std::uint32_t(x % 2));
    }
    EXPECT_DOUBLE_EQ(encodeRunLength(stripes).size().ratio(), 0.5);
}

TEST(RasterEncoding, CellEncodingSharesPatterns) {
    // A 16x8 image of two 8x8 halves, one all white, one all black, plus a repeated 8x8 block.
    Bitmap img(24, 8, 1);
    for (int y = 0; y < 8; ++y) {
        for (int x = 8; x < 16; ++x) {
            img.set(x, y, 2);
        }
    }
    const CellImage e = encodeCells(img, 8);
    EXPECT_EQ(e.columns, 3);
    EXPECT_EQ(e.rows, 1);
    EXPECT_EQ(e.patterns.size(), 2u);
    EXPECT_EQ(e.grid, (std::vector<int>{0, 1, 0}));
    EXPECT_EQ(e.size().encodedCells, 3u + 2u * 64u);
    EXPECT_EQ(decodeCells(e), img);
    // Cells hanging over the border are padded and cropped again.
    const Bitmap odd(13, 5, 7);
    const CellImage o = encodeCells(odd, 4);
    EXPECT_EQ(o.columns, 4);
    EXPECT_EQ(o.rows, 2);
    EXPECT_EQ(decodeCells(o), odd);
    EXPECT_THROW(encodeCells(odd, 0), std::invalid_argument);
}

TEST(RasterEncoding, ThousandsOfRandomImagesRoundTripExactly) {
    std::mt19937 rng(7007);
    for (int iter = 0; iter < 2000; ++iter) {
        const int w = 1 + int(rng() % 40);
        const int h = 1 + int(rng() % 30);
        const Bitmap img = randomImage(rng, w, h, 2 + int(rng() % 5), int(rng() % 30));
        const RunLengthImage rl = encodeRunLength(img);
        ASSERT_EQ(decodeRunLength(rl), img) << iter;
        std::size_t total = 0;
        for (const ColourRun& r : rl.runs) {
            total += std::size_t(r.length);
            ASSERT_TRUE(r.x + r.length == w || img.at(r.x + r.length, r.y) != r.colour);
        }
        ASSERT_EQ(total, std::size_t(w * h));
        const int n = 1 + int(rng() % 9);
        ASSERT_EQ(decodeCells(encodeCells(img, n)), img) << iter << " n=" << n;
        const RasterAddressing a(0, 0, w, h, std::int64_t(rng() % 1000));
        ASSERT_EQ(loadAddressed(storeAddressed(img, a), w, h, a), img) << iter;
    }
}

TEST(RasterEncoding, AddressesFollowTheNotesFormula) {
    std::mt19937 rng(99);
    for (int iter = 0; iter < 200; ++iter) {
        const int xMin = int(rng() % 50) - 25;
        const int yMin = int(rng() % 50) - 25;
        const int xMax = xMin + 1 + int(rng() % 40);
        const int yMax = yMin + 1 + int(rng() % 40);
        const std::int64_t base = std::int64_t(rng() % 100000);
        const RasterAddressing a(xMin, yMin, xMax, yMax, base);
        EXPECT_EQ(a.k2(), xMax - xMin);
        const auto formula = [&](int x, int y) {
            return base + std::int64_t(xMax - xMin) * (y - yMin) + (x - xMin);
        };
        // A random 8-connected walk inside the window, with a few jumps.
        std::vector<Pixel> path{{xMin, yMin}};
        for (int k = 0; k < 300; ++k) {
            Pixel p = path.back();
            if (rng() % 50 == 0) {
                p = {xMin + int(rng() % unsigned(xMax - xMin)),
                     yMin + int(rng() % unsigned(yMax - yMin))};
            } else {
                p.x = std::clamp(p.x + int(rng() % 3) - 1, xMin, xMax - 1);
                p.y = std::clamp(p.y + int(rng() % 3) - 1, yMin, yMax - 1);
            }
            path.push_back(p);
        }
        const auto addressed = addressPath(path, a);
        ASSERT_EQ(addressed.size(), path.size());
        for (const AddressedPixel& p : addressed) {
            ASSERT_EQ(p.address, formula(p.x, p.y)) << (p.incremental ? "incremental" : "direct");
            ASSERT_EQ(a.address(p.x, p.y), formula(p.x, p.y));
        }
        std::size_t incremental = 0;
        for (const AddressedPixel& p : addressed) {
            incremental += p.incremental;
        }
        EXPECT_GT(incremental, addressed.size() / 2); // the walk is mostly neighbour steps
        EXPECT_FALSE(addressed[0].incremental);
    }
    EXPECT_THROW(RasterAddressing(0, 0, 0, 5, 0), std::invalid_argument);
}

TEST(RasterEncoding, SerpentineStoreUsesOnlyIncrementalSteps) {
    const Bitmap img(5, 3, 4);
    const RasterAddressing a(0, 0, 5, 3, 100);
    std::size_t steps = 0;
    const auto memory = storeAddressed(img, a, &steps);
    EXPECT_EQ(memory.size(), 15u);
    EXPECT_EQ(steps, 14u); // one step per pixel after the first
    EXPECT_EQ(a.k1(), 100);
}

class RasterEncodingCli : public test::TempDirTest {};

TEST_F(RasterEncodingCli, EncodesAPolygonAndReportsTheRatio) {
    const std::vector<std::string> base{"raster", "encode", "--polygon", "2,2 10,2 10,8 2,8",
                                        "--size", "12x10"};
    auto args = base;
    args.insert(args.end(), {"--algo", "run-length"});
    auto r = test::runCli(args, dir());
    ASSERT_EQ(r.status, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j.at("round_trip").get<bool>());
    // Rows 0,1,8,9: one white run; rows 2..7: white, black (x 2..9), white -> 4 + 18 runs.
    EXPECT_EQ(j.at("runs").size(), 22u);
    EXPECT_EQ(j.at("raw_cells").get<int>(), 120);
    EXPECT_EQ(j.at("encoded_cells").get<int>(), 44);
    EXPECT_NEAR(j.at("ratio").get<double>(), 120.0 / 44.0, 1e-12);

    args = base;
    args.insert(args.end(), {"--algo", "cell", "--cell", "4", "--trace"});
    r = test::runCli(args, dir());
    ASSERT_EQ(r.status, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("columns").get<int>(), 3);
    EXPECT_EQ(j.at("rows").get<int>(), 3);
    EXPECT_EQ(j.at("trace").at("patterns").size(), j.at("patterns").get<std::size_t>());

    args = base;
    args.insert(args.end(), {"--algo", "address", "--base", "1000", "--path", "0,0 1,0 1,1 5,5"});
    r = test::runCli(args, dir());
    ASSERT_EQ(r.status, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("k2").get<int>(), 12);
    EXPECT_EQ(j.at("path"), nlohmann::json::parse(R"([[0,0,1000,"direct"],[1,0,1001,"incremental"],
        [1,1,1013,"incremental"],[5,5,1065,"direct"]])"));
}

TEST_F(RasterEncodingCli, BadInputExitsTwoWithOneLine) {
    const struct {
        std::vector<std::string> args;
        std::string flag;
    } cases[] = {
        {{"--algo", "zip", "--polygon", "0,0 4,0 4,4", "--size", "5x5"}, "--algo"},
        {{"--algo", "cell", "--cell", "0", "--polygon", "0,0 4,0 4,4", "--size", "5x5"}, "--cell"},
        {{"--algo", "cell", "--polygon", "0,0 4,0", "--size", "5x5"}, "--polygon"},
        {{"--algo", "cell", "--polygon", "0,0 4,0 4,4", "--size", "5x0"}, "--size"},
        {{"--algo", "cell", "--polygon", "0,0 4,0 4,4"}, "--size"},
        {{"--algo", "cell"}, "--image"},
        {{"--algo", "address", "--image", "/nonexistent.png"}, "--image"},
        {{"--algo", "address", "--polygon", "0,0 4,0 4,4", "--size", "5x5", "--path", "9,9"},
         "--path"},
        {{"--algo", "run-length", "--polygon", "0,0 4,0 4,4", "--size", "5x5", "--base", "3"},
         "--base"},
    };
    for (const auto& c : cases) {
        std::vector<std::string> args{"raster", "encode"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        test::expectBadInput(args, c.flag, dir());
    }
}

} // namespace
} // namespace sightline

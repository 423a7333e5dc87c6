// The clipping family through the real CLI (docs/cli.md, `sightline raster`): JSON on stdout,
// --outer and --trace, holes, `convex`; bad input (non-convex window, bad rectangle, malformed
// point lists, too few vertices, zero area, unknown algorithm) one line on stderr naming the
// flag, exit 2.
#include "CliRunner.h"
#include "TempDirTest.h"
#include "raster/ClipAlgorithms.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace sightline {
namespace {

// ---------------------------------------------------------------------------------------------
// Through the real CLI (docs/cli.md): JSON on stdout; bad input one line on stderr naming the
// flag, exit 2.

class RasterClipLineCli : public test::TempDirTest {
protected:
    nlohmann::json ok(const std::vector<std::string>& args) {
        const test::CliResult r = test::runCli(args, dir());
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.err, "");
        return nlohmann::json::parse(r.out);
    }
    void bad(const std::vector<std::string>& args, const std::string& flag) {
        test::expectBadInput(args, flag, dir());
    }
};

TEST_F(RasterClipLineCli, EveryAlgorithm) {
    for (const char* algo : {"simple", "cohen-sutherland", "midpoint", "cyrus-beck"}) {
        const auto j = ok(
            {"raster", "clip-line", "--algo", algo, "--window", "0,0 10,5", "--line", "-5,2,15,2"});
        ASSERT_EQ(j["segments"].size(), 1u) << algo;
        EXPECT_NEAR(j["segments"][0][0].get<double>(), 0, 1e-9) << algo;
        EXPECT_NEAR(j["segments"][0][2].get<double>(), 10, 1e-9) << algo;
        const auto outer = ok({"raster", "clip-line", "--algo", algo, "--window", "0,0 10,5",
                               "--line", "-5,2,15,2", "--outer"});
        EXPECT_EQ(outer["segments"].size(), 2u) << algo;
        const auto traced = ok({"raster", "clip-line", "--algo", algo, "--window", "0,0 10,5",
                                "--line", "-5,2,15,2", "--trace"});
        ASSERT_TRUE(traced.contains("trace")) << algo;
        EXPECT_FALSE(traced["trace"].empty()) << algo;
        EXPECT_TRUE(traced["trace"][0].contains("step")) << algo;
    }
    const auto cb = ok({"raster", "clip-line", "--algo", "cyrus-beck", "--window",
                        "0,0 4,0 4,4 0,4", "--line", "2,-2,2,6", "--trace"});
    EXPECT_NEAR(cb["segments"][0][1].get<double>(), 0, 1e-12);
    EXPECT_NEAR(cb["segments"][0][3].get<double>(), 4, 1e-12);
    EXPECT_EQ(cb["trace"][0]["group"], "lower"); // bottom edge, normal (0, 4): D > 0
    const auto missed = ok({"raster", "clip-line", "--algo", "simple", "--window", "0,0 10,5",
                            "--line", "20,20,30,30"});
    EXPECT_TRUE(missed["segments"].empty());
    const auto simple = ok({"raster", "clip-line", "--algo", "simple", "--window", "0,0 10,5",
                            "--line", "-1,6,11,-1", "--trace"});
    EXPECT_EQ(simple["trace"][0]["T1"], "1001");
}

TEST_F(RasterClipLineCli, BadInput) {
    const std::vector<std::string> base{"raster", "clip-line", "--algo"};
    bad({"raster", "clip-line", "--algo", "cyrus-beck", "--window", "0,0 4,0 1,1 0,4", "--line",
         "0,0,1,1"},
        "--window"); // not convex
    bad({"raster", "clip-line", "--algo", "cohen-sutherland", "--window", "5,0 1,5", "--line",
         "0,0,1,1"},
        "--window"); // xmin > xmax
    bad({"raster", "clip-line", "--algo", "simple", "--window", "0,0 4,0 4,4", "--line", "0,0,1,1"},
        "--window"); // not a rectangle
    bad({"raster", "clip-line", "--algo", "midpoint", "--window", "0,0 a,4", "--line", "0,0,1,1"},
        "--window"); // malformed
    bad({"raster", "clip-line", "--algo", "cyrus-beck", "--window", "0,0 1,1 2,2", "--line",
         "0,0,1,1"},
        "--window"); // degenerate
    bad({"raster", "clip-line", "--algo", "simple", "--window", "0,0 4,4", "--line", "0,0,1"},
        "--line");
    bad({"raster", "clip-line", "--algo", "liang", "--window", "0,0 4,4", "--line", "0,0,1,1"},
        "--algo");
    bad({"raster", "clip-line", "--algo", "midpoint", "--window", "0,0 4,4", "--line", "0,0,1,1",
         "--epsilon", "0"},
        "--epsilon");
}

class RasterClipPolygonCli : public RasterClipLineCli {};

TEST_F(RasterClipPolygonCli, BothAlgorithms) {
    for (const char* algo : {"sutherland-hodgman", "weiler-atherton"}) {
        const auto j = ok({"raster", "clip-polygon", "--algo", algo, "--subject", "0,0 4,0 4,4 0,4",
                           "--clip", "2,2 6,2 6,6 2,6"});
        ASSERT_EQ(j["polygons"].size(), 1u) << algo;
        Polygon2d ring;
        for (const auto& v : j["polygons"][0]) {
            ring.emplace_back(v[0].get<double>(), v[1].get<double>());
        }
        EXPECT_NEAR(signedArea(ring), -4, 1e-12) << algo; // clockwise, as in #19
        const auto outer =
            ok({"raster", "clip-polygon", "--algo", algo, "--subject", "0,0 4,0 4,4 0,4", "--clip",
                "2,2 6,2 6,6 2,6", "--outer", "--trace"});
        EXPECT_FALSE(outer["polygons"].empty()) << algo;
        EXPECT_FALSE(outer["trace"].empty()) << algo;
    }
    // Holes: a repeated --subject is a hole; holes[i] lists the holes of polygons[i].
    const auto frame = ok({"raster", "clip-polygon", "--algo", "weiler-atherton", "--subject",
                           "0,0 10,0 10,10 0,10", "--subject", "3,3 7,3 7,7 3,7", "--clip",
                           "2,2 8,2 8,8 2,8", "--outer"});
    ASSERT_EQ(frame["polygons"].size(), 1u);
    ASSERT_EQ(frame["holes"][0].size(), 1u);
    EXPECT_EQ(frame["holes"][0][0].size(), 4u);
}

TEST_F(RasterClipPolygonCli, BadInput) {
    bad({"raster", "clip-polygon", "--algo", "sutherland-hodgman", "--subject", "0,0 4,0 4,4",
         "--clip", "0,0 4,0 4,4 2,1 0,4"},
        "--clip"); // not convex
    bad({"raster", "clip-polygon", "--algo", "weiler-atherton", "--subject", "0,0 4,0", "--clip",
         "0,0 4,0 4,4"},
        "--subject"); // fewer than 3 vertices
    bad({"raster", "clip-polygon", "--algo", "weiler-atherton", "--subject", "0,0 4,0 4,4",
         "--clip", "0,0 1,1 2,2"},
        "--clip"); // zero area
    bad({"raster", "clip-polygon", "--algo", "weiler-atherton", "--subject", "0,0 4,0 4;4",
         "--clip", "0,0 4,0 4,4"},
        "--subject"); // malformed
    bad({"raster", "clip-polygon", "--algo", "sutherland-hodgman", "--subject", "0,0 4,0 4,4",
         "--subject", "1,1 2,1 2,2", "--clip", "0,0 4,0 4,4"},
        "--subject"); // holes
    bad({"raster", "clip-polygon", "--algo", "vatti", "--subject", "0,0 4,0 4,4", "--clip",
         "0,0 4,0 4,4"},
        "--algo");
}

TEST_F(RasterClipPolygonCli, ConvexCommand) {
    const auto l = ok({"raster", "convex", "--polygon", "0,0 4,0 4,1 1,1 1,4 0,4", "--trace"});
    EXPECT_EQ(l["shape"], "non-convex");
    EXPECT_EQ(l["pieces"].size(), 2u);
    EXPECT_EQ(l["trace"][0]["step"], "split");
    const auto sq = ok({"raster", "convex", "--polygon", "0,0 0,4 4,4 4,0"});
    EXPECT_EQ(sq["shape"], "convex");
    EXPECT_EQ(sq["orientation"], "clockwise");
    EXPECT_EQ(sq["inner_normals"][0], nlohmann::json::parse("[4.0, 0.0]"));
    bad({"raster", "convex", "--polygon", "0,0 1,1"}, "--polygon");
}

} // namespace
} // namespace sightline

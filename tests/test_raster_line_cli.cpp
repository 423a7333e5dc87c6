// `sightline raster line|aaline|circle|ellipse|curve` through the real executable: the JSON
// is the library's output (the algorithms themselves are checked against their oracles in
// test_raster_lines.cpp, test_raster_circles.cpp, test_raster_curves.cpp), --trace carries the
// notes' decision variables, and every kind of bad input ends with one line on stderr, exit 2.
#include "CliRunner.h"
#include "TempDirTest.h"

#include "raster/LineAlgorithms.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace sightline {
namespace {

using nlohmann::json;

class RasterLineCli : public test::TempDirTest {
protected:
    json ok(const std::vector<std::string>& args) {
        std::vector<std::string> full{"raster"};
        full.insert(full.end(), args.begin(), args.end());
        const auto r = test::runCli(full, dir());
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.err, "");
        return json::parse(r.out);
    }

    // Exit 2, one line on stderr that contains `mention`, nothing on stdout.
    void bad(const std::vector<std::string>& args, const std::string& mention) {
        std::vector<std::string> full{"raster"};
        full.insert(full.end(), args.begin(), args.end());
        test::expectBadInput(full, mention, dir());
    }
};

std::vector<Pixel> pixelsOf(const json& doc) {
    std::vector<Pixel> out;
    for (const auto& p : doc.at("pixels")) {
        EXPECT_EQ(p.size(), 2u);
        out.push_back({p[0].get<int>(), p[1].get<int>()});
    }
    return out;
}

TEST_F(RasterLineCli, LineEveryAlgorithm) {
    for (const LineAlgorithm a : allLineAlgorithms()) {
        const json doc =
            ok({"line", "--algo", std::string(algorithmName(a)), "--from", "2,-1", "--to", "13,3"});
        EXPECT_EQ(pixelsOf(doc), drawLine(a, {2, -1}, {13, 3})) << algorithmName(a);
        EXPECT_FALSE(doc.contains("trace"));
    }
    const json doc =
        ok({"line", "--algo", "bresenham", "--from", "0,0", "--to", "-3,-7", "--trace"});
    EXPECT_EQ(pixelsOf(doc), bresenhamLine({0, 0}, {-3, -7}));
    ASSERT_EQ(doc.at("trace").size(), 8u);
    EXPECT_EQ(doc["trace"][0]["e"], 2 * 3 - 7);
    EXPECT_EQ(doc["trace"][0]["x"], 0);
}

TEST_F(RasterLineCli, LineTraces) {
    const json f =
        ok({"line", "--algo", "bresenham-float", "--from", "0,0", "--to", "5,2", "--trace"});
    EXPECT_NEAR(f["trace"][1]["e"].get<double>(), 0.8, 1e-12);
    const json i =
        ok({"line", "--algo", "bresenham-int", "--from", "0,0", "--to", "5,2", "--trace"});
    EXPECT_EQ(i["trace"][1]["e"], 3);
    const json d = ok({"line", "--algo", "dda", "--from", "0,0", "--to", "5,2", "--trace"});
    EXPECT_NEAR(d["trace"][2]["yf"].get<double>(), 0.8, 1e-12);
    EXPECT_EQ(d["trace"][2]["y"], 1);
}

TEST_F(RasterLineCli, AaLine) {
    const json a = ok({"aaline", "--algo", "bresenham-aa", "--from", "0,0", "--to", "5,2"});
    const auto want = bresenhamAaLine({0, 0}, {5, 2});
    ASSERT_EQ(a["pixels"].size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) {
        EXPECT_EQ(a["pixels"][k][0], want[k].x);
        EXPECT_EQ(a["pixels"][k][1], want[k].y);
        EXPECT_DOUBLE_EQ(a["pixels"][k][2].get<double>(), want[k].intensity);
    }
    const json s = ok({"aaline", "--algo", "supersample", "--from", "0,0", "--to", "4,3",
                       "--samples", "8", "--trace"});
    const auto ss = supersampleLine({0, 0}, {4, 3}, 8);
    ASSERT_EQ(s["pixels"].size(), ss.size());
    ASSERT_EQ(s["trace"].size(), ss.size());
    EXPECT_EQ(s["trace"][0]["samples"], 64);
    EXPECT_DOUBLE_EQ(s["pixels"][0][2].get<double>(), s["trace"][0]["hits"].get<double>() / 64);
}

TEST_F(RasterLineCli, CircleAndEllipse) {
    const json b =
        ok({"circle", "--algo", "bresenham", "--center", "10,10", "--radius", "3", "--trace"});
    EXPECT_EQ(pixelsOf(b), bresenhamCircle({10, 10}, 3));
    ASSERT_EQ(b["trace"].size(), 3u);
    EXPECT_EQ(b["trace"][0]["Delta"], -4);
    EXPECT_EQ(b["trace"][0]["delta"], -3);
    EXPECT_EQ(b["trace"][0]["step"], "horizontal");
    EXPECT_EQ(b["trace"][2]["deltaPrime"], -3);
    EXPECT_FALSE(b["trace"][2].contains("delta"));
    const json m = ok({"circle", "--algo", "midpoint", "--center", "0,0", "--radius", "0"});
    EXPECT_EQ(pixelsOf(m), (std::vector<Pixel>{{0, 0}}));
    const json e =
        ok({"ellipse", "--algo", "midpoint", "--center", "1,2", "--axes", "40,1", "--trace"});
    EXPECT_EQ(pixelsOf(e), midpointEllipse({1, 2}, 40, 1));
    EXPECT_EQ(e["trace"].back()["step"], "end");
    EXPECT_EQ(e["trace"][0]["region"], 1);
}

TEST_F(RasterLineCli, Curves) {
    const json c = ok({"curve", "--param", "20*cos(t);20*sin(t)", "--t", "0,6.283185307179586"});
    const CurveFunction x = [](double t) { return 20 * std::cos(t); };
    const CurveFunction y = [](double t) { return 20 * std::sin(t); };
    EXPECT_EQ(pixelsOf(c), parametricCurve(x, y, 0, 6.283185307179586));
    const json p = ok({"curve", "--polar", "5*phi", "--phi", "0,9", "--trace"});
    const CurveFunction rho = [](double phi) { return 5 * phi; };
    EXPECT_EQ(pixelsOf(p), polarCurve(rho, 0, 9));
    ASSERT_FALSE(p["trace"].empty());
    const auto& s = p["trace"][10];
    const double r = 5 * s["t"].get<double>();
    EXPECT_NEAR(s["R"].get<double>(), std::pow(r * r + 25, 1.5) / (r * r + 50), 1e-3);
    EXPECT_NEAR(s["theta"].get<double>(), 1 / s["R"].get<double>(), 1e-12);
    // A straight curve: R is infinite, written as null.
    const json l = ok({"curve", "--param", "t;2*t", "--t", "0,3", "--trace"});
    EXPECT_TRUE(l["trace"][1]["R"].is_null() || l["trace"][1]["R"].get<double>() > 1e6);
}

TEST_F(RasterLineCli, BadInput) {
    bad({"line", "--algo", "wu", "--from", "0,0", "--to", "1,1"}, "--algo");
    bad({"line", "--algo", "dda", "--from", "0;0", "--to", "1,1"}, "--from");
    bad({"line", "--algo", "dda", "--from", "0,0", "--to", "1.5,1"}, "--to");
    bad({"line", "--algo", "dda", "--from", "0,0"}, "--to");
    bad({"line", "--from", "0,0", "--to", "1,1"}, "--algo");
    bad({"line", "--algo", "bresenham-float", "--from", "0,0", "--to", "3,7"}, "first octant");
    bad({"line", "--algo", "bresenham-int", "--from", "0,0", "--to", "-5,-1"}, "first octant");
    bad({"line", "--algo", "dda", "--from", "0,0", "--to", "2000000,0"}, "--to");
    bad({"aaline", "--algo", "bresenham", "--from", "0,0", "--to", "1,1"}, "--algo");
    bad({"aaline", "--algo", "supersample", "--from", "0,0", "--to", "1,1", "--samples", "0"},
        "--samples");
    bad({"aaline", "--algo", "bresenham-aa", "--from", "0,0", "--to", "1,1", "--samples", "4"},
        "--samples");
    bad({"circle", "--algo", "bresenham", "--center", "0,0", "--radius", "-1"}, "--radius");
    bad({"circle", "--algo", "midpoint", "--center", "0,0", "--radius", "2.5"}, "--radius");
    bad({"circle", "--algo", "midpoint", "--center", "0,0", "--radius", "abc"}, "--radius");
    bad({"circle", "--algo", "bresenham", "--center", "x", "--radius", "3"}, "--center");
    bad({"circle", "--algo", "squares", "--center", "0,0", "--radius", "3"}, "--algo");
    bad({"circle", "--algo", "bresenham", "--center", "0,0"}, "--radius");
    bad({"ellipse", "--algo", "bresenham", "--center", "0,0", "--axes", "3,2"}, "--algo");
    bad({"ellipse", "--algo", "midpoint", "--center", "0,0", "--axes", "3"}, "--axes");
    bad({"ellipse", "--algo", "midpoint", "--center", "0,0", "--axes", "-3,2"}, "--axes");
    bad({"ellipse", "--algo", "midpoint", "--center", "0,0", "--axes", "3,20000"}, "--axes");
    bad({"curve", "--param", "cos(t)", "--t", "0,1"}, "--param");
    bad({"curve", "--param", "cos(t);sin(u)", "--t", "0,1"}, "--param");
    bad({"curve", "--param", "cos(t;sin(t)", "--t", "0,1"}, "--param");
    bad({"curve", "--param", "cos(t);sin(t)"}, "--t");
    bad({"curve", "--param", "cos(t);sin(t)", "--t", "0"}, "--t");
    bad({"curve", "--polar", "phi", "--phi", "0,1", "--param", "t;t", "--t", "0,1"}, "not both");
    bad({"curve", "--t", "0,1"}, "--param");
    bad({"curve", "--polar", "phi", "--t", "0,1"}, "--t");
    bad({"curve", "--polar", "sqrt(phi-1)", "--phi", "0,3"}, "--polar");
    bad({"curve", "--param", "t<1 ? 0 : 50; 0", "--t", "0,2"}, "jumps");
    bad({"curve", "--param", "1e9*t;0", "--t", "0,1"}, "4000000 samples");
    bad({"curve", "--param", "1e8+t;0", "--t", "0,1"}, "leaves");
}

} // namespace
} // namespace sightline

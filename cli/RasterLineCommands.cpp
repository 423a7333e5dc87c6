// `sightline raster line|aaline|circle|ellipse|curve` (docs/cli.md): the line family of
// raster/ (#2-#5, #12), one algorithm per call, {"pixels": [...]} on stdout in drawing order,
// `--trace` adds the notes' decision variables of every step. Bad input: one line, exit 2.
#include "cli/RasterArgs.h"
#include "cli/RasterCommand.h"
#include "core/scene/SceneError.h"
#include "raster/LineAlgorithms.h"

#include <muParser.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

namespace sightline {

namespace {

using nlohmann::json;

constexpr long long kMaxLineSpan = 1 << 20;

struct Options {
    std::string algo;
    std::string from;
    std::string to;
    std::string center;
    std::string radius;
    std::string axes;
    std::string samples;
    std::string param;
    std::string polar;
    std::string tRange;
    std::string phiRange;
    bool trace = false;
};

[[noreturn]] void fail(std::string_view flag, std::string_view why) {
    throw InputError(std::string(flag) + ": " + std::string(why));
}

Pixel intPoint(std::string_view flag, const std::string& text) {
    Pixel p;
    parseRasterIntPoint(flag, text, p.x, p.y);
    return p;
}

// An integer in 0..limit from `text` (one number).
int boundedInt(std::string_view flag, const std::string& text, double value, int lo, int hi) {
    if (value != std::floor(value) || value < lo || value > hi) {
        fail(flag, "'" + text + "': expected an integer in " + std::to_string(lo) + ".." +
                       std::to_string(hi));
    }
    return static_cast<int>(value);
}

void checkSpan(Pixel from, Pixel to) {
    const long long span = std::max(std::llabs(static_cast<long long>(to.x) - from.x),
                                    std::llabs(static_cast<long long>(to.y) - from.y));
    if (span > kMaxLineSpan) {
        fail("--to", "the line spans " + std::to_string(span) + " pixels, more than 1048576");
    }
}

std::string algoList(std::span<const std::string_view> names) {
    std::string list;
    for (const auto n : names) {
        list.append(list.empty() ? "" : ", ").append(n);
    }
    return list;
}

template <class Algorithm, class Parse>
Algorithm pickAlgorithm(const std::string& text, std::span<const Algorithm> all, Parse parse) {
    if (const auto a = parse(text)) {
        return *a;
    }
    std::vector<std::string_view> names;
    for (const Algorithm a : all) {
        names.push_back(algorithmName(a));
    }
    fail("--algo", "'" + text + "': expected one of " + algoList(names));
}

json pixelArray(const std::vector<Pixel>& pixels) {
    json a = json::array();
    for (const Pixel& p : pixels) {
        a.push_back({p.x, p.y});
    }
    return a;
}

int runLine(const Options& o) {
    const LineAlgorithm algo = pickAlgorithm(o.algo, allLineAlgorithms(), parseLineAlgorithm);
    const Pixel from = intPoint("--from", o.from);
    const Pixel to = intPoint("--to", o.to);
    checkSpan(from, to);
    if (!lineAlgorithmAccepts(algo, from, to)) {
        // The simple variants of #4 are first-octant algorithms: no silent reduction.
        fail("--algo", std::string(algorithmName(algo)) +
                           " draws the first octant only (0 <= y1 - y0 <= x1 - x0); use "
                           "--algo bresenham for the other octants");
    }
    std::vector<Pixel> pixels;
    json trace = json::array();
    switch (algo) {
    case LineAlgorithm::Dda: {
        std::vector<DdaStep> steps;
        ddaLine(from, to, pixels, o.trace ? &steps : nullptr);
        for (const auto& s : steps) {
            trace.push_back({{"x", s.x}, {"y", s.y}, {"xf", s.xf}, {"yf", s.yf}});
        }
        break;
    }
    case LineAlgorithm::BresenhamFloat: {
        std::vector<BresenhamFloatStep> steps;
        bresenhamFloatLine(from, to, pixels, o.trace ? &steps : nullptr);
        for (const auto& s : steps) {
            trace.push_back({{"x", s.x}, {"y", s.y}, {"e", s.e}});
        }
        break;
    }
    case LineAlgorithm::BresenhamInt:
    case LineAlgorithm::Bresenham: {
        std::vector<BresenhamIntStep> steps;
        if (algo == LineAlgorithm::BresenhamInt) {
            bresenhamIntLine(from, to, pixels, o.trace ? &steps : nullptr);
        } else {
            bresenhamLine(from, to, pixels, o.trace ? &steps : nullptr);
        }
        for (const auto& s : steps) {
            trace.push_back({{"x", s.x}, {"y", s.y}, {"e", s.e}});
        }
        break;
    }
    }
    json doc{{"pixels", pixelArray(pixels)}};
    if (o.trace) {
        doc["trace"] = std::move(trace);
    }
    printRasterJson(doc);
    return 0;
}

int runAaLine(const Options& o) {
    const AaLineAlgorithm algo = pickAlgorithm(o.algo, allAaLineAlgorithms(), parseAaLineAlgorithm);
    const Pixel from = intPoint("--from", o.from);
    const Pixel to = intPoint("--to", o.to);
    checkSpan(from, to);
    int n = 4;
    if (!o.samples.empty()) {
        if (algo != AaLineAlgorithm::Supersample) {
            fail("--samples", "only --algo supersample takes a subsample count");
        }
        n = boundedInt("--samples", o.samples, parseRasterNumbers("--samples", o.samples, 1)[0], 1,
                       kMaxSupersample);
    }
    std::vector<WeightedPixel> pixels;
    json trace = json::array();
    if (algo == AaLineAlgorithm::BresenhamAa) {
        std::vector<AaStep> steps;
        bresenhamAaLine(from, to, pixels, o.trace ? &steps : nullptr);
        for (const auto& s : steps) {
            trace.push_back({{"x", s.x}, {"y", s.y}, {"S", s.S}, {"Sscaled", s.Sscaled}});
        }
    } else {
        std::vector<SupersampleStep> steps;
        supersampleLine(from, to, n, pixels, o.trace ? &steps : nullptr);
        for (const auto& s : steps) {
            trace.push_back({{"x", s.x}, {"y", s.y}, {"hits", s.hits}, {"samples", s.samples}});
        }
    }
    json a = json::array();
    for (const WeightedPixel& p : pixels) {
        a.push_back({p.x, p.y, p.intensity});
    }
    json doc{{"pixels", std::move(a)}};
    if (o.trace) {
        doc["trace"] = std::move(trace);
    }
    printRasterJson(doc);
    return 0;
}

int runCircle(const Options& o) {
    const CircleAlgorithm algo = pickAlgorithm(o.algo, allCircleAlgorithms(), parseCircleAlgorithm);
    const Pixel center = intPoint("--center", o.center);
    const int radius = boundedInt(
        "--radius", o.radius, parseRasterNumbers("--radius", o.radius, 1)[0], 0, kMaxEllipseAxis);
    std::vector<Pixel> pixels;
    json trace = json::array();
    if (algo == CircleAlgorithm::Bresenham) {
        std::vector<BresenhamCircleStep> steps;
        bresenhamCircle(center, radius, pixels, o.trace ? &steps : nullptr);
        for (const auto& s : steps) {
            json step{{"x", s.x}, {"y", s.y}, {"Delta", s.Delta}};
            if (s.hasDelta) {
                step["delta"] = s.delta;
            }
            if (s.hasDeltaPrime) {
                step["deltaPrime"] = s.deltaPrime;
            }
            step["step"] = s.step == CircleStepKind::Horizontal ? "horizontal"
                           : s.step == CircleStepKind::Diagonal ? "diagonal"
                                                                : "vertical";
            trace.push_back(std::move(step));
        }
    } else {
        std::vector<MidpointStep> steps;
        midpointCircle(center, radius, pixels, o.trace ? &steps : nullptr);
        for (const auto& s : steps) {
            trace.push_back({{"x", s.x}, {"y", s.y}, {"f", s.f}, {"step", std::string(1, s.step)}});
        }
    }
    json doc{{"pixels", pixelArray(pixels)}};
    if (o.trace) {
        doc["trace"] = std::move(trace);
    }
    printRasterJson(doc);
    return 0;
}

int runEllipse(const Options& o) {
    if (o.algo != "midpoint") {
        fail("--algo", "'" + o.algo + "': expected midpoint");
    }
    const Pixel center = intPoint("--center", o.center);
    const auto axes = parseRasterNumbers("--axes", o.axes, 2);
    const int a = boundedInt("--axes", o.axes, axes[0], 0, kMaxEllipseAxis);
    const int b = boundedInt("--axes", o.axes, axes[1], 0, kMaxEllipseAxis);
    std::vector<Pixel> pixels;
    std::vector<MidpointStep> steps;
    midpointEllipse(center, a, b, pixels, o.trace ? &steps : nullptr);
    json doc{{"pixels", pixelArray(pixels)}};
    if (o.trace) {
        json trace = json::array();
        for (const auto& s : steps) {
            json step{{"x", s.x}, {"y", s.y}, {"region", s.region}};
            if (s.region != 0) {
                step["f"] = s.f;
            }
            step["step"] = s.step == 'T' ? "tail" : s.step == 'E' ? "end" : std::string(1, s.step);
            trace.push_back(std::move(step));
        }
        doc["trace"] = std::move(trace);
    }
    printRasterJson(doc);
    return 0;
}

// One muparser expression of one variable, as a callback for raster/CurveStep.h.
class Expression {
public:
    Expression(std::string_view flag, const std::string& text, const char* variable)
        : m_flag(flag), m_text(text), m_value(std::make_unique<double>(0)) {
        try {
            m_parser.DefineVar(variable, m_value.get());
            m_parser.DefineConst("pi", 3.14159265358979323846);
            m_parser.SetExpr(text);
            (void)m_parser.Eval(); // syntax and unknown names are reported here
        } catch (const mu::Parser::exception_type& e) {
            fail(m_flag, "'" + text + "': " + e.GetMsg());
        }
    }

    double operator()(double v) const {
        *m_value = v;
        try {
            return m_parser.Eval();
        } catch (const mu::Parser::exception_type& e) {
            fail(m_flag, "'" + m_text + "': " + e.GetMsg());
        }
    }

private:
    std::string m_flag;
    std::string m_text;
    std::unique_ptr<double> m_value;
    mu::Parser m_parser;
};

int runCurve(const Options& o) {
    const bool param = !o.param.empty();
    const bool polar = !o.polar.empty();
    if (param == polar) {
        fail("curve", param ? "give either --param or --polar, not both"
                            : "give --param \"x(t);y(t)\" with --t T0,T1, or --polar "
                              "\"rho(phi)\" with --phi P0,P1");
    }
    if (param && !o.phiRange.empty()) {
        fail("--phi", "goes with --polar; --param takes --t T0,T1");
    }
    if (polar && !o.tRange.empty()) {
        fail("--t", "goes with --param; --polar takes --phi P0,P1");
    }
    const char* rangeFlag = param ? "--t" : "--phi";
    const std::string& rangeText = param ? o.tRange : o.phiRange;
    if (rangeText.empty()) {
        fail(rangeFlag, "is required");
    }
    const auto range = parseRasterNumbers(rangeFlag, rangeText, 2);
    std::vector<Pixel> pixels;
    std::vector<CurveSample> samples;
    try {
        if (param) {
            const std::size_t semicolon = o.param.find(';');
            if (semicolon == std::string::npos ||
                o.param.find(';', semicolon + 1) != std::string::npos) {
                fail("--param", "'" + o.param + "': expected \"x(t);y(t)\", two expressions");
            }
            const Expression x("--param", o.param.substr(0, semicolon), "t");
            const Expression y("--param", o.param.substr(semicolon + 1), "t");
            parametricCurve(std::cref(x), std::cref(y), range[0], range[1], pixels,
                            o.trace ? &samples : nullptr);
        } else {
            const Expression rho("--polar", o.polar, "phi");
            polarCurve(std::cref(rho), range[0], range[1], pixels, o.trace ? &samples : nullptr);
        }
    } catch (const std::domain_error& e) {
        fail(param ? "--param" : "--polar", e.what());
    } catch (const std::length_error& e) {
        fail(rangeFlag, e.what());
    }
    json doc{{"pixels", pixelArray(pixels)}};
    if (o.trace) {
        json trace = json::array();
        for (const auto& s : samples) {
            trace.push_back({{"t", s.t},
                             {"x", s.x},
                             {"y", s.y},
                             {"R", std::isfinite(s.R) ? json(s.R) : json(nullptr)},
                             {"theta", s.theta},
                             {"dt", s.dt}});
        }
        doc["trace"] = std::move(trace);
    }
    printRasterJson(doc);
    return 0;
}

using Runner = int (*)(const Options&);

CLI::App* addCommand(CLI::App& raster, std::function<int()>& run, const char* name,
                     const char* help, Runner runner, std::shared_ptr<Options>& options) {
    options = std::make_shared<Options>();
    CLI::App* cmd = raster.add_subcommand(name, help);
    cmd->add_flag("--trace", options->trace, "add the decision variables of every step");
    cmd->callback(
        [options, runner, &run] { run = [options, runner] { return runner(*options); }; });
    return cmd;
}

} // namespace

void addRasterLineCommands(CLI::App& raster, std::function<int()>& run) {
    std::shared_ptr<Options> o;

    CLI::App* line = addCommand(raster, run, "line", "rasterise a segment (#3, #4)", runLine, o);
    line->add_option("--algo", o->algo, "dda|bresenham-float|bresenham-int|bresenham")->required();
    line->add_option("--from", o->from, "start pixel X0,Y0")->required();
    line->add_option("--to", o->to, "end pixel X1,Y1")->required();

    CLI::App* aaline = addCommand(raster, run, "aaline", "antialiased segment (#12)", runAaLine, o);
    aaline->add_option("--algo", o->algo, "bresenham-aa|supersample")->required();
    aaline->add_option("--from", o->from, "start pixel X0,Y0")->required();
    aaline->add_option("--to", o->to, "end pixel X1,Y1")->required();
    aaline->add_option("--samples", o->samples, "supersample: n for n x n subsamples (default 4)");

    CLI::App* circle = addCommand(raster, run, "circle", "circle (#5, #2)", runCircle, o);
    circle->add_option("--algo", o->algo, "bresenham|midpoint")->required();
    circle->add_option("--center", o->center, "centre pixel X,Y")->required();
    circle->add_option("--radius", o->radius, "integer radius 0..16384")->required();

    CLI::App* ellipse = addCommand(raster, run, "ellipse", "midpoint ellipse (#2)", runEllipse, o);
    ellipse->add_option("--algo", o->algo, "midpoint")->required();
    ellipse->add_option("--center", o->center, "centre pixel X,Y")->required();
    ellipse->add_option("--axes", o->axes, "integer semi-axes A,B in 0..16384")->required();

    CLI::App* curve =
        addCommand(raster, run, "curve", "parametric or polar curve, step 1/R (#5)", runCurve, o);
    curve->add_option("--param", o->param, "\"x(t);y(t)\" (muparser expressions of t)");
    curve->add_option("--t", o->tRange, "T0,T1 for --param");
    curve->add_option("--polar", o->polar, "\"rho(phi)\" (muparser expression of phi)");
    curve->add_option("--phi", o->phiRange, "P0,P1 (radians) for --polar");
}

} // namespace sightline

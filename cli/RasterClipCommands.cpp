// `sightline raster clip-line | clip-polygon | convex | transform` (docs/cli.md): the
// clipping family (#13-#19) and the 2D transforms (#43), one call each, JSON on stdout.
// Bad input -> InputError naming the flag (one line on stderr, exit 2).
#include "cli/RasterArgs.h"
#include "cli/RasterCommand.h"
#include "core/scene/SceneError.h"
#include "raster/ClipAlgorithms.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace sightline {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& flag, const std::string& text, const std::string& why) {
    throw InputError(flag + ": '" + text + "': " + why);
}

Polygon2d toPolygon(const std::vector<RasterPoint>& points) {
    Polygon2d p;
    p.reserve(points.size());
    for (const RasterPoint& q : points) {
        p.emplace_back(q.x, q.y);
    }
    return p;
}

json traceJson(const ClipTrace& trace) {
    json steps = json::array();
    for (const TraceStep& s : trace) {
        json step = {{"step", s.step}};
        for (const auto& [name, value] : s.numbers) {
            step[name] = std::isfinite(value) ? json(value) : json(nullptr);
        }
        for (const auto& [name, value] : s.labels) {
            step[name] = value;
        }
        steps.push_back(std::move(step));
    }
    return steps;
}

json ringJson(const Polygon2d& ring) {
    json r = json::array();
    for (const Vec2d& v : ring) {
        r.push_back({v.x, v.y});
    }
    return r;
}

struct ClipLineOptions {
    std::string algo;
    std::string window;
    std::string line;
    double epsilon = kMidpointEpsilon;
    bool outer = false;
    bool trace = false;
};

int runClipLine(const ClipLineOptions& o) {
    LineClipAlgorithm algorithm{};
    if (!parseLineClipAlgorithm(o.algo, algorithm)) {
        fail("--algo", o.algo, "expected simple, cohen-sutherland, midpoint or cyrus-beck");
    }
    const bool rectangle = algorithm != LineClipAlgorithm::CyrusBeck;
    const Polygon2d window = toPolygon(parseRasterPointList("--window", o.window, 2));
    if (rectangle && window.size() != 2) {
        fail("--window", o.window, o.algo + " takes a rectangle 'xmin,ymin xmax,ymax'");
    }
    try {
        if (window.size() == 2) {
            rectFromCorners(window);
        } else {
            const ConvexityReport report = analyzeConvexity(window);
            if (report.shape != PolygonShape::Convex) {
                fail("--window", o.window, "window must be convex: " + report.reason);
            }
        }
    } catch (const std::invalid_argument& e) {
        fail("--window", o.window, e.what());
    }
    if (!(o.epsilon > 0) || !std::isfinite(o.epsilon)) {
        fail("--epsilon", std::to_string(o.epsilon), "must be a positive number");
    }
    const auto v = parseRasterNumbers("--line", o.line, 4);
    const Segment2d line{{v[0], v[1]}, {v[2], v[3]}};
    ClipTrace trace;
    const std::vector<Segment2d> segments =
        clipLine(algorithm, window, line, o.outer, o.trace ? &trace : nullptr, o.epsilon);
    json out = {{"segments", json::array()}};
    for (const Segment2d& s : segments) {
        out["segments"].push_back({s.p1.x, s.p1.y, s.p2.x, s.p2.y});
    }
    if (o.trace) {
        out["trace"] = traceJson(trace);
    }
    printRasterJson(out);
    return 0;
}

struct ClipPolygonOptions {
    std::string algo;
    std::vector<std::string> subject;
    std::vector<std::string> clip;
    bool outer = false;
    bool trace = false;
};

// First ring: the outer boundary; further ones: holes. Each needs 3 distinct vertices and area.
PolygonWithHoles parseRegion(const std::string& flag, const std::vector<std::string>& rings) {
    PolygonWithHoles region;
    for (std::size_t i = 0; i < rings.size(); ++i) {
        Polygon2d ring = toPolygon(parseRasterPointList(flag, rings[i], 3));
        if (removeDuplicateVertices(ring).size() < 3) {
            fail(flag, rings[i], "fewer than 3 distinct vertices");
        }
        if (signedArea(ring) == 0) {
            fail(flag, rings[i], "the polygon has zero area");
        }
        (i == 0 ? region.outer : region.holes.emplace_back()) = std::move(ring);
    }
    return region;
}

int runClipPolygon(const ClipPolygonOptions& o) {
    PolygonClipAlgorithm algorithm{};
    if (!parsePolygonClipAlgorithm(o.algo, algorithm)) {
        fail("--algo", o.algo, "expected sutherland-hodgman or weiler-atherton");
    }
    const PolygonWithHoles subject = parseRegion("--subject", o.subject);
    const PolygonWithHoles clip = parseRegion("--clip", o.clip);
    if (algorithm == PolygonClipAlgorithm::SutherlandHodgman) {
        if (!subject.holes.empty()) {
            fail("--subject", o.subject[1], "sutherland-hodgman takes no holes");
        }
        if (!clip.holes.empty()) {
            fail("--clip", o.clip[1], "sutherland-hodgman takes no holes");
        }
        const ConvexityReport report = analyzeConvexity(clip.outer);
        if (report.shape != PolygonShape::Convex) {
            fail("--clip", o.clip[0], "window must be convex: " + report.reason);
        }
    }
    ClipTrace trace;
    PolygonSet result;
    try {
        result = clipPolygon(algorithm, subject, clip, o.outer, o.trace ? &trace : nullptr);
    } catch (const std::invalid_argument& e) {
        const bool clipRing = std::string(e.what()).find("clip ring") != std::string::npos;
        fail(clipRing ? "--clip" : "--subject", clipRing ? o.clip[0] : o.subject[0], e.what());
    }
    json out = {{"polygons", json::array()}};
    bool anyHoles = false;
    json holes = json::array();
    for (const PolygonWithHoles& p : result) {
        out["polygons"].push_back(ringJson(p.outer));
        json h = json::array();
        for (const Polygon2d& ring : p.holes) {
            h.push_back(ringJson(ring));
            anyHoles = true;
        }
        holes.push_back(std::move(h));
    }
    if (anyHoles) {
        out["holes"] = std::move(holes); // holes[i]: the holes of polygons[i]
    }
    if (o.trace) {
        out["trace"] = traceJson(trace);
    }
    printRasterJson(out);
    return 0;
}

struct ConvexOptions {
    std::string polygon;
    bool trace = false;
};

int runConvex(const ConvexOptions& o) {
    const Polygon2d polygon = toPolygon(parseRasterPointList("--polygon", o.polygon, 3));
    const ConvexityReport report = analyzeConvexity(polygon);
    const char* shape = report.shape == PolygonShape::Convex      ? "convex"
                        : report.shape == PolygonShape::NonConvex ? "non-convex"
                                                                  : "degenerate";
    json out = {{"shape", shape}, {"cross_products", report.crossProducts}};
    if (!report.reason.empty()) {
        out["reason"] = report.reason;
    }
    if (report.shape == PolygonShape::Convex) {
        out["orientation"] = report.orientation > 0 ? "counter-clockwise" : "clockwise";
        json normals = json::array();
        for (const Vec2d& n : innerNormals(report.vertices, report.orientation)) {
            normals.push_back({n.x, n.y});
        }
        out["inner_normals"] = std::move(normals);
    }
    ClipTrace trace;
    if (report.shape != PolygonShape::Degenerate) {
        json pieces = json::array();
        for (const Polygon2d& piece : splitIntoConvex(polygon, o.trace ? &trace : nullptr)) {
            pieces.push_back(ringJson(piece));
        }
        out["pieces"] = std::move(pieces);
    }
    if (o.trace) {
        out["trace"] = traceJson(trace);
    }
    printRasterJson(out);
    return 0;
}

struct TransformOptions {
    std::string points;
    std::vector<std::string> ops;
};

// "translate:DX,DY", "scale:KX,KY[,XM,YM]", "rotate:DEG[,XC,YC]".
Transform2d parseOp(const std::string& text) {
    const std::size_t colon = text.find(':');
    const std::string name = text.substr(0, colon);
    const std::string args = colon == std::string::npos ? "" : text.substr(colon + 1);
    const auto numbers = [&](std::size_t a, std::size_t b) {
        const std::size_t count =
            args.empty() ? 0 : std::size_t(std::count(args.begin(), args.end(), ',')) + 1;
        if (count != a && count != b) {
            fail("--op", text,
                 name + " takes " + std::to_string(a) + " or " + std::to_string(b) +
                     " comma-separated numbers");
        }
        return parseRasterNumbers("--op", args, count);
    };
    if (name == "translate") {
        const auto v = numbers(2, 2);
        return Transform2d::translate(v[0], v[1]);
    }
    if (name == "scale") {
        const auto v = numbers(2, 4);
        return Transform2d::scale(v[0], v[1], v.size() == 4 ? v[2] : 0, v.size() == 4 ? v[3] : 0);
    }
    if (name == "rotate") {
        const auto v = numbers(1, 3);
        return Transform2d::rotate(radians(v[0]), v.size() == 3 ? v[1] : 0,
                                   v.size() == 3 ? v[2] : 0);
    }
    fail("--op", text, "expected translate:DX,DY, scale:KX,KY[,XM,YM] or rotate:DEG[,XC,YC]");
}

int runTransform(const TransformOptions& o) {
    const Polygon2d points = toPolygon(parseRasterPointList("--points", o.points, 1));
    Transform2d m;
    for (const std::string& op : o.ops) {
        m = m * parseOp(op); // first to last: (x y 1) M1 M2 ...
    }
    // A product of large factors overflows to infinity (and inf - inf to NaN), which JSON
    // writes as null: bad input, refused before anything is printed.
    json matrix = json::array();
    for (const auto& row : m.rows()) {
        if (!std::isfinite(row[0]) || !std::isfinite(row[1]) || !std::isfinite(row[2])) {
            throw InputError("--op: the composed transform goes past the range of double");
        }
        matrix.push_back({row[0], row[1], row[2]});
    }
    json out = {{"matrix", matrix}, {"points", json::array()}};
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec2d q = m.apply(points[i]);
        if (!std::isfinite(q.x) || !std::isfinite(q.y)) {
            throw InputError("--points: point " + std::to_string(i + 1) +
                             " is transformed past the range of double");
        }
        out["points"].push_back({q.x, q.y});
    }
    printRasterJson(out);
    return 0;
}

} // namespace

void addRasterClipCommands(CLI::App& raster, std::function<int()>& run) {
    {
        auto o = std::make_shared<ClipLineOptions>();
        CLI::App* cmd = raster.add_subcommand("clip-line", "clip a segment by a window (#13-#17)");
        cmd->add_option("--algo", o->algo, "simple|cohen-sutherland|midpoint|cyrus-beck")
            ->required();
        cmd->add_option("--window", o->window,
                        "\"xmin,ymin xmax,ymax\", or a convex polygon \"x,y x,y ...\" for "
                        "cyrus-beck")
            ->required();
        cmd->add_option("--line", o->line, "X0,Y0,X1,Y1")->required();
        cmd->add_option("--epsilon", o->epsilon, "midpoint: subdivision tolerance (1e-9)");
        cmd->add_flag("--outer", o->outer, "the parts outside the window (#17)");
        cmd->add_flag("--trace", o->trace, "add the decision variables of every step");
        cmd->callback([o, &run] { run = [o] { return runClipLine(*o); }; });
    }
    {
        auto o = std::make_shared<ClipPolygonOptions>();
        CLI::App* cmd =
            raster.add_subcommand("clip-polygon", "clip a polygon by another (#17-#19)");
        cmd->add_option("--algo", o->algo, "sutherland-hodgman|weiler-atherton")->required();
        cmd->add_option("--subject", o->subject,
                        "\"x,y x,y ...\"; repeat for holes (weiler-atherton)")
            ->required()
            ->expected(1)
            ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
        cmd->add_option("--clip", o->clip, "\"x,y x,y ...\" (convex for sutherland-hodgman)")
            ->required()
            ->expected(1)
            ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
        cmd->add_flag("--outer", o->outer, "subject minus clip instead of their intersection");
        cmd->add_flag("--trace", o->trace, "add the decision variables of every step");
        cmd->callback([o, &run] { run = [o] { return runClipPolygon(*o); }; });
    }
    {
        auto o = std::make_shared<ConvexOptions>();
        CLI::App* cmd = raster.add_subcommand(
            "convex", "convexity, inner normals and the convex split of a polygon (#17)");
        cmd->add_option("--polygon", o->polygon, "\"x,y x,y ...\"")->required();
        cmd->add_flag("--trace", o->trace, "add every split step");
        cmd->callback([o, &run] { run = [o] { return runConvex(*o); }; });
    }
    {
        auto o = std::make_shared<TransformOptions>();
        CLI::App* cmd =
            raster.add_subcommand("transform", "apply composed 2D transforms to points (#43)");
        cmd->add_option("--points", o->points, "\"x,y x,y ...\"")->required();
        cmd->add_option("--op", o->ops,
                        "translate:DX,DY | scale:KX,KY[,XM,YM] | rotate:DEG[,XC,YC]; repeat, "
                        "applied first to last")
            ->expected(1)
            ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
        cmd->callback([o, &run] { run = [o] { return runTransform(*o); }; });
    }
}

} // namespace sightline

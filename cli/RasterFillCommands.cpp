// `sightline raster fill | seedfill | encode` (docs/cli.md, docs/raster-fills.md): the polygon
// fills (#6, #8, #9), the seed fills (#10, #11) and the encodings (#6, #7), one call each, one
// JSON document on stdout. Everything is computed before anything is printed, so bad input
// (one line on stderr naming the flag, exit 2) never leaves partial output.
//
// stb_image: the Debian libstb that PkgConfig::STB links is a compiled library that already
// holds the stb_image implementation (stbi_load), so no STB_IMAGE_IMPLEMENTATION is defined here
// (defining it would duplicate every stbi_ symbol of libstb).
#include "cli/RasterArgs.h"
#include "cli/RasterCommand.h"
#include "core/scene/SceneError.h"
#include "raster/FillAlgorithms.h"
#include "raster/RasterEncoding.h"
#include "raster/SeedFill.h"

#include <nlohmann/json.hpp>
#include <stb_image.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace sightline {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& flag, const std::string& text, const std::string& why) {
    throw InputError(flag + ": '" + text + "': " + why);
}

std::vector<Polygon2d> parsePolygons(const std::vector<std::string>& texts) {
    std::vector<Polygon2d> contours;
    for (const std::string& t : texts) {
        Polygon2d p;
        for (const RasterPoint& v : parseRasterPointList("--polygon", t, 3)) {
            if (std::abs(v.x) > kFillCoordinateLimit || std::abs(v.y) > kFillCoordinateLimit) {
                fail("--polygon", t, "coordinates beyond +-1048576");
            }
            p.push_back({v.x, v.y});
        }
        contours.push_back(std::move(p));
    }
    return contours;
}

json pixelArray(const std::vector<Pixel>& pixels) {
    json a = json::array();
    for (const Pixel& p : pixels) {
        a.push_back({p.x, p.y});
    }
    return a;
}

json colourJson(std::uint32_t c) {
    return {(c >> 24) & 255u, (c >> 16) & 255u, (c >> 8) & 255u, c & 255u};
}

// --- fill --------------------------------------------------------------------------------

struct FillOptions {
    std::string algo;
    std::vector<std::string> polygons;
    std::string size;
    std::string layout = "y-groups";
    bool layoutGiven = false;
    bool trace = false;
};

json fillTraceJson(const FillTrace& t, PolygonFillAlgorithm algorithm) {
    json j = json::object();
    if (!t.crossings.empty()) {
        json a = json::array();
        for (const auto& c : t.crossings) {
            a.push_back({{"y", c.y}, {"edge", c.edge}, {"x", c.x}, {"px", c.px}});
        }
        j["crossings"] = std::move(a);
    }
    if (algorithm == PolygonFillAlgorithm::ActiveEdgeList) {
        json rows = json::array();
        for (std::size_t i = 0; i < t.ael.size();) {
            const int y = t.ael[i].y;
            json edges = json::array();
            for (; i < t.ael.size() && t.ael[i].y == y; ++i) {
                const auto& a = t.ael[i];
                edges.push_back({{"edge", a.edge}, {"x", a.x}, {"dx", a.dx}, {"dy", a.dy}});
            }
            rows.push_back({{"y", y}, {"edges", std::move(edges)}});
        }
        j["ael"] = std::move(rows);
        j["edge_table"] = t.layoutTable;
        if (!t.layoutPool.empty()) {
            j["edge_pool"] = t.layoutPool;
        }
    }
    if (!t.complements.empty()) {
        json a = json::array();
        for (const auto& c : t.complements) {
            a.push_back({{"y", c.y}, {"edge", c.edge}, {"x0", c.x0}, {"x1", c.x1}});
        }
        j["complements"] = std::move(a);
    }
    if (t.fence) {
        j["fence"] = *t.fence;
    }
    if (!t.spans.empty()) {
        json spans = json::array();
        for (const auto& s : t.spans) {
            spans.push_back({s.y, s.x0, s.x1});
        }
        j["spans"] = std::move(spans);
    }
    return j;
}

int runFill(const FillOptions& o) {
    const auto algorithm = polygonFillAlgorithmFromName(o.algo);
    if (!algorithm) {
        fail("--algo", o.algo,
             "expected ordered-edge-list, active-edge-list, edge-fill, fence-fill or edge-flag");
    }
    const auto layout = edgeListLayoutFromName(o.layout);
    if (!layout) {
        fail("--layout", o.layout, "expected y-groups, sorted-list or linked");
    }
    if (o.layoutGiven && *algorithm != PolygonFillAlgorithm::ActiveEdgeList) {
        fail("--layout", o.layout, "only active-edge-list has edge-table layouts");
    }
    const RasterSize size = parseRasterSize("--size", o.size);
    const std::vector<Polygon2d> contours = parsePolygons(o.polygons);
    FillTrace trace;
    const std::vector<Pixel> pixels = fillPolygons(*algorithm, contours, size.width, size.height,
                                                   o.trace ? &trace : nullptr, *layout);
    json doc = {{"algo", o.algo}, {"width", size.width}, {"height", size.height}};
    if (*algorithm == PolygonFillAlgorithm::ActiveEdgeList) {
        doc["layout"] = o.layout;
    }
    doc["count"] = pixels.size();
    doc["pixels"] = pixelArray(pixels);
    if (o.trace) {
        doc["trace"] = fillTraceJson(trace, *algorithm);
    }
    printRasterJson(doc);
    return 0;
}

// --- images ------------------------------------------------------------------------------

Bitmap readImage(const std::string& path) {
    int w = 0;
    int h = 0;
    int channels = 0;
    std::unique_ptr<unsigned char, void (*)(void*)> data(
        stbi_load(path.c_str(), &w, &h, &channels, 4), stbi_image_free);
    if (!data) {
        const char* why = stbi_failure_reason();
        fail("--image", path, std::string("cannot read the image: ") + (why ? why : "unknown"));
    }
    if (w < 1 || h < 1 || w > 16384 || h > 16384) {
        fail("--image", path, "image sides must be in 1..16384");
    }
    Bitmap image(w, h);
    const unsigned char* p = data.get();
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x, p += 4) {
            image.set(x, y, packRgba(p[0], p[1], p[2], p[3]));
        }
    }
    return image;
}

// "R,G,B" or "R,G,B,A", each 0..255.
std::uint32_t parseColour(const std::string& flag, const std::string& text) {
    std::vector<double> v;
    try {
        v = parseRasterNumbers(flag, text, 4);
    } catch (const InputError&) {
        v = parseRasterNumbers(flag, text, 3);
        v.push_back(255);
    }
    for (const double c : v) {
        if (c != std::floor(c) || c < 0 || c > 255) {
            fail(flag, text, "colour components must be integers in 0..255");
        }
    }
    return packRgba(std::uint32_t(v[0]), std::uint32_t(v[1]), std::uint32_t(v[2]),
                    std::uint32_t(v[3]));
}

// --- seedfill ----------------------------------------------------------------------------

struct SeedOptions {
    std::string algo;
    int connectivity = 4;
    std::string image;
    std::string seed;
    bool boundaryDefined = false;
    bool interiorDefined = false;
    std::string boundaryColour;
    bool trace = false;
};

const char* opName(SeedFillTrace::Op op) {
    switch (op) {
    case SeedFillTrace::Op::Push:
        return "push";
    case SeedFillTrace::Op::Pop:
        return "pop";
    case SeedFillTrace::Op::Span:
        return "span";
    }
    return "";
}

int runSeedFill(const SeedOptions& o) {
    if (o.algo != "simple" && o.algo != "scanline") {
        fail("--algo", o.algo, "expected simple or scanline");
    }
    if (o.connectivity != 4 && o.connectivity != 8) {
        fail("--connectivity", std::to_string(o.connectivity), "expected 4 or 8");
    }
    if (!o.boundaryColour.empty() && !o.boundaryDefined) {
        fail("--boundary-color", o.boundaryColour, "needs --boundary-defined");
    }
    int sx = 0;
    int sy = 0;
    parseRasterIntPoint("--seed", o.seed, sx, sy);
    const Bitmap image = readImage(o.image);
    if (!image.contains(sx, sy)) {
        fail("--seed", o.seed,
             "outside the " + std::to_string(image.width()) + "x" + std::to_string(image.height()) +
                 " image");
    }
    SeedRegion region;
    region.connectivity = o.connectivity == 8 ? SeedConnectivity::Eight : SeedConnectivity::Four;
    if (o.boundaryDefined) {
        region.kind = SeedRegionKind::BoundaryDefined;
        region.colour = o.boundaryColour.empty()
                            ? darkestColour(image)
                            : parseColour("--boundary-color", o.boundaryColour);
        if (image.at(sx, sy) == region.colour) {
            fail("--seed", o.seed, "the seed pixel has the boundary colour: nothing to fill");
        }
    } else {
        region.kind = SeedRegionKind::InteriorDefined;
        region.colour = image.at(sx, sy);
    }
    SeedFillTrace trace;
    const SeedFillResult r =
        o.algo == "simple" ? seedFillSimple(image, {sx, sy}, region, o.trace ? &trace : nullptr)
                           : seedFillScanline(image, {sx, sy}, region, o.trace ? &trace : nullptr);
    json doc = {
        {"algo", o.algo},
        {"connectivity", o.connectivity},
        {"region", o.boundaryDefined ? "boundary-defined" : "interior-defined"},
        {o.boundaryDefined ? "boundary_color" : "interior_color", colourJson(region.colour)},
        {"width", image.width()},
        {"height", image.height()},
        {"count", r.pixels.size()},
        {"max_stack_depth", r.maxStackDepth},
        {"pushes", r.pushes},
        {"pops", r.pops}};
    doc["pixels"] = pixelArray(r.pixels);
    if (o.trace) {
        json events = json::array();
        for (const auto& e : trace.events) {
            json ev = {{"op", opName(e.op)}, {"y", e.y}, {"depth", e.depth}};
            if (e.op == SeedFillTrace::Op::Span) {
                ev["x0"] = e.x;
                ev["x1"] = e.x1;
            } else {
                ev["x"] = e.x;
            }
            events.push_back(std::move(ev));
        }
        doc["trace"] = std::move(events);
    }
    printRasterJson(doc);
    return 0;
}

// --- encode ------------------------------------------------------------------------------

struct EncodeOptions {
    std::string algo;
    std::string image;
    std::vector<std::string> polygons;
    std::string size;
    int cell = 8;
    long long base = 0;
    std::string path;
    bool trace = false;
};

void putSize(json& doc, const EncodingSize& s) {
    doc["raw_cells"] = s.rawCells;
    doc["encoded_cells"] = s.encodedCells;
    doc["ratio"] = s.ratio();
}

int runEncode(const EncodeOptions& o) {
    if (o.algo != "run-length" && o.algo != "cell" && o.algo != "address") {
        fail("--algo", o.algo, "expected run-length, cell or address");
    }
    if (o.image.empty() == o.polygons.empty()) {
        throw InputError("--image/--polygon: give either --image FILE or --polygon with --size");
    }
    if (!o.polygons.empty() && o.size.empty()) {
        throw InputError("--size: required with --polygon");
    }
    if (o.algo != "cell" && o.cell != 8) {
        fail("--cell", std::to_string(o.cell), "only the cell encoding takes a cell size");
    }
    if (o.algo == "cell" && (o.cell < 1 || o.cell > 64)) {
        fail("--cell", std::to_string(o.cell), "cell size must be in 1..64");
    }
    if (o.algo != "address" && (!o.path.empty() || o.base != 0)) {
        throw InputError("--path/--base: only the address encoding takes them");
    }
    if (std::llabs(o.base) > (1LL << 40)) {
        fail("--base", std::to_string(o.base), "base address beyond +-2^40");
    }
    std::vector<Pixel> path;
    if (!o.path.empty()) {
        for (const RasterPoint& p : parseRasterPointList("--path", o.path, 1)) {
            if (p.x != std::floor(p.x) || p.y != std::floor(p.y) || std::abs(p.x) > 16384 ||
                std::abs(p.y) > 16384) {
                fail("--path", o.path, "expected integer pixel coordinates inside the image");
            }
            path.push_back({int(p.x), int(p.y)});
        }
    }
    Bitmap image;
    if (!o.image.empty()) {
        image = readImage(o.image);
    } else {
        const RasterSize size = parseRasterSize("--size", o.size);
        image = Bitmap(size.width, size.height, packRgba(255, 255, 255));
        drawPolygonFill(image, PolygonFillAlgorithm::EdgeFlag, parsePolygons(o.polygons),
                        packRgba(0, 0, 0));
    }
    for (const Pixel& p : path) {
        if (!image.contains(p.x, p.y)) {
            fail("--path", o.path, "a pixel lies outside the image");
        }
    }
    json doc = {{"algo", o.algo}, {"width", image.width()}, {"height", image.height()}};
    bool roundTrip = false;
    if (o.algo == "run-length") {
        const RunLengthImage e = encodeRunLength(image);
        json runs = json::array();
        for (const ColourRun& r : e.runs) {
            runs.push_back({r.y, r.x, r.length, colourJson(r.colour)});
        }
        doc["runs"] = std::move(runs);
        putSize(doc, e.size());
        roundTrip = decodeRunLength(e) == image;
    } else if (o.algo == "cell") {
        const CellImage e = encodeCells(image, o.cell);
        doc["n"] = e.n;
        doc["columns"] = e.columns;
        doc["rows"] = e.rows;
        doc["patterns"] = e.patterns.size();
        json grid = json::array();
        for (int r = 0; r < e.rows; ++r) {
            grid.push_back(std::vector<int>(e.grid.begin() + r * e.columns,
                                            e.grid.begin() + (r + 1) * e.columns));
        }
        doc["grid"] = std::move(grid);
        if (o.trace) {
            json patterns = json::array();
            for (const auto& p : e.patterns) {
                json cells = json::array();
                for (const std::uint32_t c : p) {
                    cells.push_back(colourJson(c));
                }
                patterns.push_back(std::move(cells));
            }
            doc["trace"] = {{"patterns", std::move(patterns)}};
        }
        putSize(doc, e.size());
        roundTrip = decodeCells(e) == image;
    } else {
        const RasterAddressing a(0, 0, image.width(), image.height(), o.base);
        std::size_t steps = 0;
        const auto memory = storeAddressed(image, a, &steps);
        doc["k1"] = a.k1();
        doc["k2"] = a.k2();
        doc["base"] = a.base();
        doc["incremental_steps"] = steps;
        json addressed = json::array();
        for (const AddressedPixel& p : addressPath(path, a)) {
            addressed.push_back({p.x, p.y, p.address, p.incremental ? "incremental" : "direct"});
        }
        doc["path"] = std::move(addressed);
        putSize(doc, {memory.size(), memory.size()});
        roundTrip = loadAddressed(memory, image.width(), image.height(), a) == image;
    }
    doc["round_trip"] = roundTrip;
    if (!roundTrip) {
        throw std::runtime_error("encode: the round trip of " + o.algo + " is not exact");
    }
    printRasterJson(doc);
    return 0;
}

} // namespace

void addRasterFillCommands(CLI::App& raster, std::function<int()>& run) {
    {
        auto o = std::make_shared<FillOptions>();
        CLI::App* cmd = raster.add_subcommand("fill", "scan-convert polygons (#6, #8, #9)");
        cmd->add_option("--algo", o->algo,
                        "ordered-edge-list|active-edge-list|edge-fill|fence-fill|edge-flag")
            ->required();
        cmd->add_option("--polygon", o->polygons,
                        "\"x,y x,y ...\"; repeat for more contours (one even-odd region)")
            ->required()
            ->expected(1)
            ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
        cmd->add_option("--size", o->size, "WxH")->required();
        cmd->add_option("--layout", o->layout,
                        "active-edge-list edge table: y-groups (default), sorted-list, linked")
            ->each([o](const std::string&) { o->layoutGiven = true; });
        cmd->add_flag("--trace", o->trace, "add the per-scanline decision data");
        cmd->callback([o, &run] { run = [o] { return runFill(*o); }; });
    }
    {
        auto o = std::make_shared<SeedOptions>();
        CLI::App* cmd = raster.add_subcommand("seedfill", "seed fill a PNG region (#10, #11)");
        cmd->add_option("--algo", o->algo, "simple|scanline")->required();
        cmd->add_option("--connectivity", o->connectivity, "4 (default) or 8");
        cmd->add_option("--image", o->image, "PNG file")->required();
        cmd->add_option("--seed", o->seed, "X,Y seed pixel")->required();
        auto* b = cmd->add_flag("--boundary-defined", o->boundaryDefined,
                                "region = pixels not of the boundary colour");
        auto* i = cmd->add_flag("--interior-defined", o->interiorDefined,
                                "region = pixels of the seed's colour (default)");
        b->excludes(i);
        cmd->add_option("--boundary-color", o->boundaryColour,
                        "R,G,B[,A] boundary colour (default: the darkest colour of the image)");
        cmd->add_flag("--trace", o->trace, "add every stack push, pop and span");
        cmd->callback([o, &run] { run = [o] { return runSeedFill(*o); }; });
    }
    {
        auto o = std::make_shared<EncodeOptions>();
        CLI::App* cmd =
            raster.add_subcommand("encode", "encode an image: run-length, cell, address (#6, #7)");
        cmd->add_option("--algo", o->algo, "run-length|cell|address")->required();
        cmd->add_option("--image", o->image, "PNG file");
        cmd->add_option("--polygon", o->polygons, "or: a polygon drawn black on white")
            ->expected(1)
            ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
        cmd->add_option("--size", o->size, "WxH, with --polygon");
        cmd->add_option("--cell", o->cell, "cell: cell side n (default 8)");
        cmd->add_option("--base", o->base, "address: base address (default 0)");
        cmd->add_option("--path", o->path, "address: \"x,y x,y ...\" pixels to address");
        cmd->add_flag("--trace", o->trace, "cell: add the patterns");
        cmd->callback([o, &run] { run = [o] { return runEncode(*o); }; });
    }
}

} // namespace sightline

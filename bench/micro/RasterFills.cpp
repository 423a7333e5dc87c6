// Micro-benchmarks of the fills family (#6-#11): every polygon fill (and every active-edge-list
// layout), cairo filling the same polygons (A8 image surface, CAIRO_ANTIALIAS_NONE,
// CAIRO_FILL_RULE_EVEN_ODD) for the side-by-side ratio, the two seed fills and the three
// encodings. Items are primitives (polygons, fills, images); "pixels/s" counts output pixels.
#include "raster/FillAlgorithms.h"
#include "raster/RasterEncoding.h"
#include "raster/SeedFill.h"

#include <benchmark/benchmark.h>
#include <cairo.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace sightline {
namespace {

constexpr int kSize = 512;

// 64 random star-shaped polygons of 12 vertices (radius 20..120 px), some self-intersecting by
// shuffling two vertices, spread over a 512 x 512 image; the same set for every benchmark.
const std::vector<std::vector<Polygon2d>>& polygonSet() {
    static const std::vector<std::vector<Polygon2d>> set = [] {
        std::mt19937 rng(42);
        std::uniform_real_distribution<double> u(0, 1);
        std::vector<std::vector<Polygon2d>> out;
        for (int k = 0; k < 64; ++k) {
            const Vec2d c{60 + u(rng) * (kSize - 120), 60 + u(rng) * (kSize - 120)};
            const double r = 20 + u(rng) * 100;
            Polygon2d p;
            for (int i = 0; i < 12; ++i) {
                const double a = 2 * std::numbers::pi * (i + 0.8 * u(rng)) / 12;
                const double rr = r * (0.4 + 0.6 * u(rng));
                // Snap to the 1/256 grid the fills use, so cairo gets identical input.
                p.push_back({std::round((c.x + rr * std::cos(a)) * 256) / 256,
                             std::round((c.y + rr * std::sin(a)) * 256) / 256});
            }
            if (k % 4 == 0) {
                std::swap(p[2], p[7]);
            }
            out.push_back({p});
        }
        return out;
    }();
    return set;
}

std::size_t setPixels() {
    static const std::size_t n = [] {
        std::size_t total = 0;
        for (const auto& poly : polygonSet()) {
            total += fillOrderedEdgeList(poly, kSize, kSize).size();
        }
        return total;
    }();
    return n;
}

void reportPolygons(benchmark::State& state) {
    const auto polygons = std::int64_t(polygonSet().size());
    state.SetItemsProcessed(std::int64_t(state.iterations()) * polygons);
    state.counters["pixels/s"] =
        benchmark::Counter(double(setPixels()), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["polygons/s"] =
        benchmark::Counter(double(polygons), benchmark::Counter::kIsIterationInvariantRate);
}

void runFill(benchmark::State& state, PolygonFillAlgorithm algorithm, EdgeListLayout layout) {
    const auto& set = polygonSet();
    for (auto _ : state) {
        for (const auto& poly : set) {
            auto pixels = fillPolygons(algorithm, poly, kSize, kSize, nullptr, layout);
            benchmark::DoNotOptimize(pixels.data());
        }
    }
    reportPolygons(state);
}

void RasterFillOrderedEdgeList(benchmark::State& s) {
    runFill(s, PolygonFillAlgorithm::OrderedEdgeList, EdgeListLayout::YGroups);
}
void RasterFillActiveEdgeListYGroups(benchmark::State& s) {
    runFill(s, PolygonFillAlgorithm::ActiveEdgeList, EdgeListLayout::YGroups);
}
void RasterFillActiveEdgeListSortedList(benchmark::State& s) {
    runFill(s, PolygonFillAlgorithm::ActiveEdgeList, EdgeListLayout::SortedList);
}
void RasterFillActiveEdgeListLinked(benchmark::State& s) {
    runFill(s, PolygonFillAlgorithm::ActiveEdgeList, EdgeListLayout::LinkedTable);
}
void RasterFillEdge(benchmark::State& s) {
    runFill(s, PolygonFillAlgorithm::EdgeFill, EdgeListLayout::YGroups);
}
void RasterFillFence(benchmark::State& s) {
    runFill(s, PolygonFillAlgorithm::FenceFill, EdgeListLayout::YGroups);
}
void RasterFillEdgeFlag(benchmark::State& s) {
    runFill(s, PolygonFillAlgorithm::EdgeFlag, EdgeListLayout::YGroups);
}

// The same polygons drawn by cairo into one A8 surface (the peer writes pixels into a surface,
// ours return pixel lists: both produce every covered pixel once).
void RasterFillCairoA8(benchmark::State& state) {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_A8, kSize, kSize);
    cairo_t* cr = cairo_create(surface);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    cairo_set_source_rgba(cr, 0, 0, 0, 1);
    const auto& set = polygonSet();
    for (auto _ : state) {
        for (const auto& poly : set) {
            for (const Polygon2d& contour : poly) {
                cairo_move_to(cr, contour[0].x, contour[0].y);
                for (std::size_t i = 1; i < contour.size(); ++i) {
                    cairo_line_to(cr, contour[i].x, contour[i].y);
                }
                cairo_close_path(cr);
            }
            cairo_fill(cr);
        }
        cairo_surface_flush(surface);
        benchmark::DoNotOptimize(cairo_image_surface_get_data(surface));
    }
    reportPolygons(state);
    // Not timed: how many pixels cairo's aliased even-odd fill sets differently from ours. Its
    // sampling and tie rules are its own: docs/raster-fills.md has the breakdown.
    std::size_t differ = 0;
    cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
    for (const auto& poly : set) {
        cairo_set_source_rgba(cr, 0, 0, 0, 0);
        cairo_paint(cr);
        cairo_set_source_rgba(cr, 0, 0, 0, 1);
        for (const Polygon2d& contour : poly) {
            cairo_move_to(cr, contour[0].x, contour[0].y);
            for (std::size_t i = 1; i < contour.size(); ++i) {
                cairo_line_to(cr, contour[i].x, contour[i].y);
            }
            cairo_close_path(cr);
        }
        cairo_fill(cr);
        cairo_surface_flush(surface);
        std::vector<std::uint8_t> ours(std::size_t(kSize) * kSize, 0);
        for (const Pixel& p : fillEdgeFlag(poly, kSize, kSize)) {
            ours[std::size_t(p.y) * kSize + std::size_t(p.x)] = 1;
        }
        const unsigned char* data = cairo_image_surface_get_data(surface);
        const int stride = cairo_image_surface_get_stride(surface);
        for (int y = 0; y < kSize; ++y) {
            for (int x = 0; x < kSize; ++x) {
                const bool c = data[y * stride + x] != 0;
                differ += c != (ours[std::size_t(y) * kSize + std::size_t(x)] != 0);
            }
        }
    }
    state.counters["pixels_differing_from_ours"] = double(differ);
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
}

// A 256 x 256 image with a ring of boundary walls and random blocks: one large, irregular
// interior region (the seed fills' stack depth depends on it).
const Bitmap& seedImage() {
    static const Bitmap image = [] {
        Bitmap b(256, 256, packRgba(255, 255, 255));
        std::mt19937 rng(5);
        for (int k = 0; k < 300; ++k) {
            const int x0 = int(rng() % 250);
            const int y0 = int(rng() % 250);
            const int len = 2 + int(rng() % 6);
            for (int i = 0; i < len; ++i) {
                b.set(x0 + i, y0, packRgba(0, 0, 0));
            }
        }
        b.set(128, 128, packRgba(255, 255, 255));
        return b;
    }();
    return image;
}

template <SeedFillResult (*Fill)(const Bitmap&, Pixel, const SeedRegion&, SeedFillTrace*)>
void runSeed(benchmark::State& state, SeedConnectivity c) {
    const Bitmap& image = seedImage();
    const SeedRegion region{SeedRegionKind::BoundaryDefined, packRgba(0, 0, 0), c};
    std::size_t pixels = 0;
    std::size_t depth = 0;
    for (auto _ : state) {
        const SeedFillResult r = Fill(image, {128, 128}, region, nullptr);
        pixels = r.pixels.size();
        depth = r.maxStackDepth;
        benchmark::DoNotOptimize(r.pixels.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()));
    state.counters["pixels/s"] =
        benchmark::Counter(double(pixels), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["max_stack"] = double(depth);
}

void RasterSeedFillSimple4(benchmark::State& s) {
    runSeed<seedFillSimple>(s, SeedConnectivity::Four);
}
void RasterSeedFillSimple8(benchmark::State& s) {
    runSeed<seedFillSimple>(s, SeedConnectivity::Eight);
}
void RasterSeedFillScanline4(benchmark::State& s) {
    runSeed<seedFillScanline>(s, SeedConnectivity::Four);
}
void RasterSeedFillScanline8(benchmark::State& s) {
    runSeed<seedFillScanline>(s, SeedConnectivity::Eight);
}

// The polygon set drawn on white: the encodings' input.
const Bitmap& encodeImage() {
    static const Bitmap image = [] {
        Bitmap b(kSize, kSize, packRgba(255, 255, 255));
        std::uint32_t shade = 0;
        for (const auto& poly : polygonSet()) {
            drawPolygonFill(b, PolygonFillAlgorithm::EdgeFlag, poly, packRgba(shade, 0, 0));
            shade = (shade + 37) % 200;
        }
        return b;
    }();
    return image;
}

void reportImage(benchmark::State& state, double ratio) {
    state.SetItemsProcessed(std::int64_t(state.iterations()));
    state.counters["pixels/s"] =
        benchmark::Counter(double(kSize) * kSize, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["ratio"] = ratio;
}

void RasterEncodeRunLength(benchmark::State& state) {
    double ratio = 0;
    for (auto _ : state) {
        const RunLengthImage e = encodeRunLength(encodeImage());
        ratio = e.size().ratio();
        benchmark::DoNotOptimize(e.runs.data());
    }
    reportImage(state, ratio);
}

void RasterEncodeCell8(benchmark::State& state) {
    double ratio = 0;
    for (auto _ : state) {
        const CellImage e = encodeCells(encodeImage(), 8);
        ratio = e.size().ratio();
        benchmark::DoNotOptimize(e.grid.data());
    }
    reportImage(state, ratio);
}

void RasterEncodeAddress(benchmark::State& state) {
    const RasterAddressing a(0, 0, kSize, kSize, 0);
    for (auto _ : state) {
        auto memory = storeAddressed(encodeImage(), a);
        benchmark::DoNotOptimize(memory.data());
    }
    reportImage(state, 1.0);
}

BENCHMARK(RasterFillOrderedEdgeList);
BENCHMARK(RasterFillActiveEdgeListYGroups);
BENCHMARK(RasterFillActiveEdgeListSortedList);
BENCHMARK(RasterFillActiveEdgeListLinked);
BENCHMARK(RasterFillEdge);
BENCHMARK(RasterFillFence);
BENCHMARK(RasterFillEdgeFlag);
BENCHMARK(RasterFillCairoA8);
BENCHMARK(RasterSeedFillSimple4);
BENCHMARK(RasterSeedFillSimple8);
BENCHMARK(RasterSeedFillScanline4);
BENCHMARK(RasterSeedFillScanline8);
BENCHMARK(RasterEncodeRunLength);
BENCHMARK(RasterEncodeCell8);
BENCHMARK(RasterEncodeAddress);

} // namespace
} // namespace sightline

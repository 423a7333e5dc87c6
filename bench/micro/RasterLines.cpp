// The line family of raster/ (#2-#5, #12), one benchmark per algorithm: primitives/s (lines,
// circles, ellipses, curves per second) and pixels/s (items/s), and cairo drawing the same
// primitives in the same binary (512x512 A8 image surface, CAIRO_ANTIALIAS_NONE, line width 1,
// one stroke per primitive) so that the ratio can be read off side by side. Our kernels
// append pixels to a reused vector; the *ToBuffer variants also write them into an A8 buffer
// like cairo does. cairo's pixels/s counts the pixels of the equivalent Bresenham primitive.
//
//     build/bench/sightline-micro --benchmark_filter=Raster --benchmark_min_time=0.05
#include "raster/LineAlgorithms.h"

#include <benchmark/benchmark.h>
#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using namespace sightline;

namespace {

constexpr int kSize = 512;

struct Segment {
    Pixel from, to;
};

// 1024 seeded segments inside the image: any octant, or first octant only (the domain of the
// simple Bresenham variants; every algorithm is also run on this set to compare like with like).
std::vector<Segment> makeSegments(bool firstOctant) {
    std::mt19937 rng(firstOctant ? 11 : 12);
    std::uniform_int_distribution<int> c(0, kSize - 1);
    std::vector<Segment> s;
    while (s.size() < 1024) {
        Segment g{{c(rng), c(rng)}, {c(rng), c(rng)}};
        if (firstOctant) {
            if (g.to.x < g.from.x) {
                std::swap(g.from, g.to);
            }
            const int dx = g.to.x - g.from.x;
            int dy = g.to.y - g.from.y;
            if (dy < 0 || dy > dx) {
                dy = std::abs(dy) % (dx + 1);
                if (g.from.y + dy >= kSize) {
                    continue;
                }
                g.to.y = g.from.y + dy;
            }
        }
        s.push_back(g);
    }
    return s;
}

const std::vector<Segment>& segments(bool firstOctant) {
    static const std::vector<Segment> all = makeSegments(false);
    static const std::vector<Segment> first = makeSegments(true);
    return firstOctant ? first : all;
}

void report(benchmark::State& state, std::size_t primitives, std::size_t pixels) {
    state.SetItemsProcessed(static_cast<std::int64_t>(pixels));
    state.counters["primitives/s"] =
        benchmark::Counter(double(primitives), benchmark::Counter::kIsRate);
    state.counters["pixels/s"] = benchmark::Counter(double(pixels), benchmark::Counter::kIsRate);
}

template <class Draw>
void runLines(benchmark::State& state, bool firstOctant, Draw draw) {
    const auto& set = segments(firstOctant);
    std::vector<Pixel> out;
    out.reserve(4 * kSize);
    std::size_t primitives = 0, pixels = 0;
    for (auto _ : state) {
        for (const Segment& s : set) {
            out.clear();
            draw(s.from, s.to, out);
            pixels += out.size();
            benchmark::DoNotOptimize(out.data());
        }
        primitives += set.size();
    }
    report(state, primitives, pixels);
}

void RasterLineDda(benchmark::State& state) {
    runLines(state, state.range(0) != 0,
             [](Pixel a, Pixel b, std::vector<Pixel>& o) { ddaLine(a, b, o); });
}
void RasterLineBresenhamFloat(benchmark::State& state) {
    runLines(state, true,
             [](Pixel a, Pixel b, std::vector<Pixel>& o) { bresenhamFloatLine(a, b, o); });
}
void RasterLineBresenhamInt(benchmark::State& state) {
    runLines(state, true,
             [](Pixel a, Pixel b, std::vector<Pixel>& o) { bresenhamIntLine(a, b, o); });
}
void RasterLineBresenham(benchmark::State& state) {
    runLines(state, state.range(0) != 0,
             [](Pixel a, Pixel b, std::vector<Pixel>& o) { bresenhamLine(a, b, o); });
}

// The general Bresenham plus writing its pixels into an A8 buffer: the same job as cairo's.
void RasterLineBresenhamToBuffer(benchmark::State& state) {
    std::vector<std::uint8_t> image(kSize * kSize, 0);
    runLines(state, state.range(0) != 0, [&image](Pixel a, Pixel b, std::vector<Pixel>& o) {
        bresenhamLine(a, b, o);
        for (const Pixel& p : o) {
            image[static_cast<std::size_t>(p.y) * kSize + static_cast<std::size_t>(p.x)] = 255;
        }
    });
}

struct CairoA8 {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_A8, kSize, kSize);
    cairo_t* cr = cairo_create(surface);
    explicit CairoA8(cairo_antialias_t antialias) {
        cairo_set_antialias(cr, antialias);
        cairo_set_line_width(cr, 1.0);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
        cairo_set_source_rgba(cr, 0, 0, 0, 1);
    }
    ~CairoA8() {
        cairo_destroy(cr);
        cairo_surface_destroy(surface);
    }
    CairoA8(const CairoA8&) = delete;
    CairoA8& operator=(const CairoA8&) = delete;
};

// cairo strokes the segment between the pixel centres, one stroke per segment.
void cairoLines(benchmark::State& state, cairo_antialias_t antialias) {
    const auto& set = segments(state.range(0) != 0);
    CairoA8 c(antialias);
    std::size_t equivalent = 0;
    for (const Segment& s : set) {
        equivalent += bresenhamLine(s.from, s.to).size();
    }
    std::size_t primitives = 0, pixels = 0;
    for (auto _ : state) {
        for (const Segment& s : set) {
            cairo_move_to(c.cr, s.from.x + 0.5, s.from.y + 0.5);
            cairo_line_to(c.cr, s.to.x + 0.5, s.to.y + 0.5);
            cairo_stroke(c.cr);
        }
        cairo_surface_flush(c.surface);
        primitives += set.size();
        pixels += equivalent;
    }
    report(state, primitives, pixels);
}

void RasterLineCairo(benchmark::State& state) {
    cairoLines(state, CAIRO_ANTIALIAS_NONE);
}
void RasterAaLineCairo(benchmark::State& state) {
    cairoLines(state, CAIRO_ANTIALIAS_GRAY);
}

void runAaLines(benchmark::State& state, bool supersample) {
    const auto& set = segments(false);
    std::vector<WeightedPixel> out;
    out.reserve(8 * kSize);
    const int n = supersample ? static_cast<int>(state.range(0)) : 0;
    std::size_t primitives = 0, pixels = 0;
    for (auto _ : state) {
        for (const Segment& s : set) {
            out.clear();
            if (supersample) {
                supersampleLine(s.from, s.to, n, out);
            } else {
                bresenhamAaLine(s.from, s.to, out);
            }
            pixels += out.size();
            benchmark::DoNotOptimize(out.data());
        }
        primitives += set.size();
    }
    report(state, primitives, pixels);
}

void RasterAaLineBresenhamAa(benchmark::State& state) {
    runAaLines(state, false);
}
void RasterAaLineSupersample(benchmark::State& state) {
    runAaLines(state, true);
}

std::vector<int> radii() {
    std::mt19937 rng(13);
    std::uniform_int_distribution<int> r(1, kSize / 2 - 1);
    std::vector<int> v(256);
    for (int& x : v) {
        x = r(rng);
    }
    return v;
}

void runCircles(benchmark::State& state, bool midpoint) {
    static const std::vector<int> rs = radii();
    std::vector<Pixel> out;
    out.reserve(8 * kSize);
    std::size_t primitives = 0, pixels = 0;
    for (auto _ : state) {
        for (const int r : rs) {
            out.clear();
            if (midpoint) {
                midpointCircle({kSize / 2, kSize / 2}, r, out);
            } else {
                bresenhamCircle({kSize / 2, kSize / 2}, r, out);
            }
            pixels += out.size();
            benchmark::DoNotOptimize(out.data());
        }
        primitives += rs.size();
    }
    report(state, primitives, pixels);
}

void RasterCircleBresenham(benchmark::State& state) {
    runCircles(state, false);
}
void RasterCircleMidpoint(benchmark::State& state) {
    runCircles(state, true);
}

void RasterCircleCairo(benchmark::State& state) {
    static const std::vector<int> rs = radii();
    CairoA8 c(CAIRO_ANTIALIAS_NONE);
    std::size_t equivalent = 0;
    for (const int r : rs) {
        equivalent += bresenhamCircle({kSize / 2, kSize / 2}, r).size();
    }
    std::size_t primitives = 0, pixels = 0;
    for (auto _ : state) {
        for (const int r : rs) {
            cairo_new_sub_path(c.cr);
            cairo_arc(c.cr, kSize / 2 + 0.5, kSize / 2 + 0.5, r, 0, 2 * M_PI);
            cairo_stroke(c.cr);
        }
        cairo_surface_flush(c.surface);
        primitives += rs.size();
        pixels += equivalent;
    }
    report(state, primitives, pixels);
}

void RasterEllipseMidpoint(benchmark::State& state) {
    std::mt19937 rng(14);
    std::uniform_int_distribution<int> axis(0, kSize / 2 - 1);
    std::vector<std::pair<int, int>> axes(256);
    for (auto& a : axes) {
        a = {axis(rng), axis(rng)};
    }
    std::vector<Pixel> out;
    out.reserve(8 * kSize);
    std::size_t primitives = 0, pixels = 0;
    for (auto _ : state) {
        for (const auto& [a, b] : axes) {
            out.clear();
            midpointEllipse({kSize / 2, kSize / 2}, a, b, out);
            pixels += out.size();
            benchmark::DoNotOptimize(out.data());
        }
        primitives += axes.size();
    }
    report(state, primitives, pixels);
}

// Curves through std::function callbacks (what the CLI's muparser expressions plug into).
void RasterCurveParametric(benchmark::State& state) {
    const CurveFunction x = [](double t) { return 256 + 200 * std::cos(t); };
    const CurveFunction y = [](double t) { return 256 + 120 * std::sin(2 * t); };
    std::vector<Pixel> out;
    std::size_t primitives = 0, pixels = 0;
    for (auto _ : state) {
        out.clear();
        parametricCurve(x, y, 0, 2 * M_PI, out);
        pixels += out.size();
        ++primitives;
    }
    report(state, primitives, pixels);
}

void RasterCurvePolar(benchmark::State& state) {
    const CurveFunction rho = [](double phi) { return 200 * std::cos(3 * phi); };
    std::vector<Pixel> out;
    std::size_t primitives = 0, pixels = 0;
    for (auto _ : state) {
        out.clear();
        polarCurve(rho, 0, M_PI, out);
        pixels += out.size();
        ++primitives;
    }
    report(state, primitives, pixels);
}

} // namespace

// Arg 1: the first-octant segment set; 0: any octant.
BENCHMARK(RasterLineDda)->Arg(1)->Arg(0);
BENCHMARK(RasterLineBresenhamFloat);
BENCHMARK(RasterLineBresenhamInt);
BENCHMARK(RasterLineBresenham)->Arg(1)->Arg(0);
BENCHMARK(RasterLineBresenhamToBuffer)->Arg(1)->Arg(0);
BENCHMARK(RasterLineCairo)->Arg(1)->Arg(0);
BENCHMARK(RasterAaLineBresenhamAa);
BENCHMARK(RasterAaLineSupersample)->Arg(4)->Arg(8);
BENCHMARK(RasterAaLineCairo)->Arg(0);
BENCHMARK(RasterCircleBresenham);
BENCHMARK(RasterCircleMidpoint);
BENCHMARK(RasterCircleCairo);
BENCHMARK(RasterEllipseMidpoint);
BENCHMARK(RasterCurveParametric);
BENCHMARK(RasterCurvePolar);

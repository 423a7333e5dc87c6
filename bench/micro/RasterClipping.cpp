// The clipping family (#13-#19) and the 2D transforms (#43), one thread; items/s is primitives
// per second (segments, polygons or points).
//
//     build/bench/sightline-micro --benchmark_filter=Raster --benchmark_min_time=0.05
#include "raster/ClipAlgorithms.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace sightline;

namespace {

const ClipRect kWindow{100, 100, 540, 380};

std::vector<Segment2d> randomSegments() {
    std::mt19937 rng(77);
    std::uniform_real_distribution<double> x(0, 640), y(0, 480);
    std::vector<Segment2d> s(1024);
    for (Segment2d& seg : s) {
        seg = {{x(rng), y(rng)}, {x(rng), y(rng)}};
    }
    return s;
}

template <typename Clip>
void runLines(benchmark::State& state, Clip clip) {
    const std::vector<Segment2d> segments = randomSegments();
    std::size_t visible = 0;
    for (auto _ : state) {
        for (const Segment2d& s : segments) {
            const LineClipResult r = clip(s);
            visible += r.visible ? 1 : 0;
        }
        benchmark::DoNotOptimize(visible);
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(segments.size()));
}

void RasterClipLine_Simple(benchmark::State& state) {
    runLines(state, [](const Segment2d& s) { return clipLineSimple(kWindow, s); });
}
void RasterClipLine_CohenSutherland(benchmark::State& state) {
    runLines(state, [](const Segment2d& s) { return clipLineCohenSutherland(kWindow, s); });
}
void RasterClipLine_Midpoint(benchmark::State& state) {
    runLines(state, [](const Segment2d& s) { return clipLineMidpoint(kWindow, s, 1e-9); });
}
// The notes' hardware tolerance, epsilon ~ sqrt 2 pixels.
void RasterClipLine_MidpointSqrt2(benchmark::State& state) {
    runLines(state,
             [](const Segment2d& s) { return clipLineMidpoint(kWindow, s, std::sqrt(2.0)); });
}
void RasterClipLine_CyrusBeck(benchmark::State& state) {
    const ConvexWindow w = ConvexWindow::fromRect(kWindow);
    runLines(state, [&w](const Segment2d& s) { return clipLineCyrusBeck(w, s); });
}
void RasterClipLine_CyrusBeckOctagon(benchmark::State& state) {
    Polygon2d octagon;
    for (int k = 0; k < 8; ++k) {
        octagon.emplace_back(320 + 200 * std::cos(k * kPi / 4), 240 + 200 * std::sin(k * kPi / 4));
    }
    const ConvexWindow w(octagon);
    runLines(state, [&w](const Segment2d& s) { return clipLineCyrusBeck(w, s); });
}

Polygon2d star(std::mt19937& rng, int n, double cx, double cy, double r0, double r1) {
    std::uniform_real_distribution<double> angle(0, 2 * kPi), radius(r0, r1);
    std::vector<double> a(static_cast<std::size_t>(n));
    for (double& v : a) {
        v = angle(rng);
    }
    std::sort(a.begin(), a.end());
    Polygon2d p;
    for (const double t : a) {
        const double r = radius(rng);
        p.emplace_back(cx + r * std::cos(t), cy + r * std::sin(t));
    }
    return p;
}

std::vector<Polygon2d> subjects(int count, int vertices) {
    std::mt19937 rng(78);
    std::uniform_real_distribution<double> c(150, 490);
    std::vector<Polygon2d> s;
    for (int i = 0; i < count; ++i) {
        s.push_back(star(rng, vertices, c(rng), c(rng) - 80, 40, 160));
    }
    return s;
}

void RasterClipPolygon_SutherlandHodgman(benchmark::State& state) {
    const auto polys = subjects(64, int(state.range(0)));
    const ConvexWindow w = ConvexWindow::fromRect(kWindow);
    for (auto _ : state) {
        for (const Polygon2d& p : polys) {
            benchmark::DoNotOptimize(sutherlandHodgman(p, w));
        }
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(polys.size()));
}

void RasterClipPolygon_SutherlandHodgmanOuter(benchmark::State& state) {
    const auto polys = subjects(64, int(state.range(0)));
    const ConvexWindow w = ConvexWindow::fromRect(kWindow);
    for (auto _ : state) {
        for (const Polygon2d& p : polys) {
            benchmark::DoNotOptimize(sutherlandHodgmanOuter(p, w));
        }
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(polys.size()));
}

void runWeilerAtherton(benchmark::State& state, bool outer) {
    const auto polys = subjects(64, int(state.range(0)));
    std::mt19937 rng(79);
    const PolygonWithHoles clip{star(rng, int(state.range(0)), 320, 240, 60, 200), {}};
    for (auto _ : state) {
        for (const Polygon2d& p : polys) {
            benchmark::DoNotOptimize(weilerAtherton({p, {}}, clip, outer));
        }
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(polys.size()));
}
void RasterClipPolygon_WeilerAthertonInner(benchmark::State& state) {
    runWeilerAtherton(state, false);
}
void RasterClipPolygon_WeilerAthertonOuter(benchmark::State& state) {
    runWeilerAtherton(state, true);
}

void RasterConvexity(benchmark::State& state) {
    const auto polys = subjects(64, int(state.range(0)));
    for (auto _ : state) {
        for (const Polygon2d& p : polys) {
            benchmark::DoNotOptimize(analyzeConvexity(p));
        }
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(polys.size()));
}

void RasterConvexSplit(benchmark::State& state) {
    const auto polys = subjects(64, int(state.range(0)));
    for (auto _ : state) {
        for (const Polygon2d& p : polys) {
            benchmark::DoNotOptimize(splitIntoConvex(p));
        }
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(polys.size()));
}

void RasterTransform2d_Apply(benchmark::State& state) {
    const Transform2d m = Transform2d::rotate(0.3, 320, 240) *
                          Transform2d::scale(1.5, 0.5, 10, 10) * Transform2d::translate(3, -4);
    std::vector<Vec2d> points(4096);
    std::mt19937 rng(80);
    std::uniform_real_distribution<double> u(0, 640);
    for (Vec2d& p : points) {
        p = Vec2d(u(rng), u(rng));
    }
    for (auto _ : state) {
        for (Vec2d& p : points) {
            p = m.apply(p);
        }
        benchmark::DoNotOptimize(points.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(points.size()));
}

} // namespace

BENCHMARK(RasterClipLine_Simple);
BENCHMARK(RasterClipLine_CohenSutherland);
BENCHMARK(RasterClipLine_Midpoint);
BENCHMARK(RasterClipLine_MidpointSqrt2);
BENCHMARK(RasterClipLine_CyrusBeck);
BENCHMARK(RasterClipLine_CyrusBeckOctagon);
BENCHMARK(RasterClipPolygon_SutherlandHodgman)->Arg(12);
BENCHMARK(RasterClipPolygon_SutherlandHodgmanOuter)->Arg(12);
BENCHMARK(RasterClipPolygon_WeilerAthertonInner)->Arg(12);
BENCHMARK(RasterClipPolygon_WeilerAthertonOuter)->Arg(12);
BENCHMARK(RasterConvexity)->Arg(12);
BENCHMARK(RasterConvexSplit)->Arg(12);
BENCHMARK(RasterTransform2d_Apply);

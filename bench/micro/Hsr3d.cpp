// The 3D clippers of #22 and #23, one thread; items/s is segments per second. The segments are
// random in a region 1.5 times the volume's size, so about half are partly visible.
//
//     build/bench/sightline-micro --benchmark_filter=Hsr3d --benchmark_min_time=0.05
#include "hsr/CyrusBeck3d.h"
#include "hsr/MidpointClip3d.h"
#include "hsr/ObjectModels.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

using namespace sightline;

namespace {

const ClipBox3d kBox{{-1, -1, -1}, {1, 1, 1}};
const ViewPyramid3d kPyramid{4, 1, -3, -1.5, 1.5, -1, 1};

std::vector<Segment3d> randomSegments(const Vec3d& lo, const Vec3d& hi) {
    std::mt19937 rng(2207);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Segment3d> s(1024);
    for (Segment3d& seg : s) {
        seg = {lo + Vec3d(u(rng), u(rng), u(rng)) * (hi - lo),
               lo + Vec3d(u(rng), u(rng), u(rng)) * (hi - lo)};
    }
    return s;
}

template <typename Clip>
void runSegments(benchmark::State& state, const std::vector<Segment3d>& segments, Clip clip) {
    std::size_t visible = 0;
    for (auto _ : state) {
        for (const Segment3d& s : segments) {
            visible += clip(s).visible ? 1 : 0;
        }
        benchmark::DoNotOptimize(visible);
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(segments.size()));
}

void Hsr3dMidpointBox(benchmark::State& state) {
    const double eps = 1.0 / double(state.range(0));
    runSegments(state, randomSegments({-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}),
                [&](const Segment3d& s) { return clipMidpoint3d(kBox, s, eps); });
}
BENCHMARK(Hsr3dMidpointBox)->Arg(100)->Arg(10000)->Arg(1000000);

void Hsr3dMidpointPyramid(benchmark::State& state) {
    const double eps = 1.0 / double(state.range(0));
    runSegments(state, randomSegments({-3, -2, -4}, {3, 2, 2}),
                [&](const Segment3d& s) { return clipMidpoint3d(kPyramid, s, eps); });
}
BENCHMARK(Hsr3dMidpointPyramid)->Arg(100)->Arg(10000)->Arg(1000000);

void Hsr3dCyrusBeckBox(benchmark::State& state) {
    const auto planes = kBox.planes();
    runSegments(state, randomSegments({-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}),
                [&](const Segment3d& s) { return clipCyrusBeck3d(planes, s); });
}
BENCHMARK(Hsr3dCyrusBeckBox);

void Hsr3dCyrusBeckPyramid(benchmark::State& state) {
    const auto planes = kPyramid.planes();
    runSegments(state, randomSegments({-3, -2, -4}, {3, 2, 2}),
                [&](const Segment3d& s) { return clipCyrusBeck3d(planes, s); });
}
BENCHMARK(Hsr3dCyrusBeckPyramid);

// A polyhedron with range(0) faces: tangent planes of the unit sphere around a tetrahedron.
void Hsr3dCyrusBeckPolyhedron(benchmark::State& state) {
    std::mt19937 rng(2208);
    std::normal_distribution<double> g(0, 1);
    std::vector<Plane3d> planes{{glm::normalize(Vec3d(1, 1, 1)), -1},
                                {glm::normalize(Vec3d(1, -1, -1)), -1},
                                {glm::normalize(Vec3d(-1, 1, -1)), -1},
                                {glm::normalize(Vec3d(-1, -1, 1)), -1}};
    while (planes.size() < std::size_t(state.range(0))) {
        planes.push_back({glm::normalize(Vec3d(g(rng), g(rng), g(rng)) + 1e-9), -1});
    }
    runSegments(state, randomSegments({-2, -2, -2}, {2, 2, 2}),
                [&](const Segment3d& s) { return clipCyrusBeck3d(planes, s); });
}
BENCHMARK(Hsr3dCyrusBeckPolyhedron)->Arg(6)->Arg(20)->Arg(100);

// #20: solid → surface for range(0) planes.
void Hsr3dSolidToSurface(benchmark::State& state) {
    std::mt19937 rng(2209);
    std::normal_distribution<double> g(0, 1);
    SolidModel solid{{{glm::normalize(Vec3d(1, 1, 1)), -1},
                      {glm::normalize(Vec3d(1, -1, -1)), -1},
                      {glm::normalize(Vec3d(-1, 1, -1)), -1},
                      {glm::normalize(Vec3d(-1, -1, 1)), -1}}};
    while (solid.planes.size() < std::size_t(state.range(0))) {
        solid.planes.push_back({glm::normalize(Vec3d(g(rng), g(rng), g(rng)) + 1e-9), -1});
    }
    for (auto _ : state) {
        benchmark::DoNotOptimize(solidToSurface(solid).ok);
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()));
}
BENCHMARK(Hsr3dSolidToSurface)->Arg(6)->Arg(20)->Arg(100);

} // namespace

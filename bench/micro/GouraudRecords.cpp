// The Gouraud records of shown triangles (hsr/GouraudRecords.h), 16 per call as the shading
// pass asks for them, one thread: the batch (8 triangles a pass in AVX-512 lanes where compiled
// in) against the one-at-a-time scalar builder. items/s is records per second. Args: kind, then
// the records per call (16 as the shading pass asks; fewer for a batch's remainder).
//   GouraudRecords_Batch/0/N, _Scalar/0/N   bunny-like: small triangles of a smooth mesh (three
//                                           different vertex normals), in memory order
//   GouraudRecords_Batch/1/N, _Scalar/1/N   soup-like: small flat triangles (one normal), read
//                                           in a shuffled order (a soup's shown triangles are
//                                           scattered)
// 65,536 triangles (6 MB of scene triangles, 8 MB of records: out of L2, as in a frame) at
// 1280 × 720; every record is a plain one (neither kExact nor off screen).
//
//     build/bench/sightline-micro --benchmark_filter=GouraudRecords
#include "hsr/GouraudRecords.h"
#include "core/math/Camera.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <vector>

namespace sightline {
namespace {

constexpr int kTriangles = 1 << 16;

struct RecordInputs {
    FilmMapping film;
    std::vector<SceneTriangle> triangles;
    std::vector<const SceneTriangle*> order;
    std::vector<std::array<Vec3f, 3>> colors;
};

RecordInputs makeInputs(bool soup) {
    CameraDesc desc;
    desc.eye = Vec3d(0.3, 0.2, -3);
    desc.lookAt = Vec3d(0, 0, 0);
    RecordInputs in{FilmMapping(Camera(desc, 1280, 720)), {}, {}, {}};
    std::mt19937 rng(soup ? 11 : 7);
    std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
    in.triangles.resize(kTriangles);
    in.colors.resize(kTriangles);
    for (SceneTriangle& t : in.triangles) {
        const double x = 640 + 600 * u(rng), y = 360 + 340 * u(rng), z = 2.5 + unit(rng);
        const double size = soup ? 2.0 : 6.0; // pixels
        for (int k = 0; k < 3; ++k) {
            t.position[k] =
                Vec3f(in.film.eye + (z + 0.01 * u(rng)) *
                                        in.film.direction(x + size * u(rng), y + size * u(rng)));
        }
        t.faceNormal = glm::normalize(
            glm::cross(t.position[1] - t.position[0], t.position[2] - t.position[0]));
        for (int k = 0; k < 3; ++k) {
            t.normal[k] = soup
                              ? t.faceNormal
                              : glm::normalize(t.faceNormal + 0.3f * Vec3f(u(rng), u(rng), u(rng)));
        }
        t.objectId = 1;
    }
    for (auto& c : in.colors) {
        for (Vec3f& v : c) {
            v = Vec3f(unit(rng), unit(rng), unit(rng));
        }
    }
    for (const SceneTriangle& t : in.triangles) {
        in.order.push_back(&t);
    }
    if (soup) {
        std::shuffle(in.order.begin(), in.order.end(), rng);
    }
    return in;
}

template <bool kScalar>
void records(benchmark::State& state) {
    const RecordInputs in = makeInputs(state.range(0) == 1);
    std::vector<GouraudTriangle> out(kTriangles);
    const int batch = int(state.range(1));
    const int calls = kTriangles / batch;
    for (auto _ : state) {
        for (int first = 0; first + batch <= kTriangles; first += batch) {
            const auto* colors =
                reinterpret_cast<const Vec3f(*)[3]>(in.colors[std::size_t(first)].data());
            if constexpr (kScalar) {
                gouraudTrianglesScalar(&in.order[std::size_t(first)], colors, batch, in.film, 1e-3,
                                       &out[std::size_t(first)]);
            } else {
                gouraudTriangles(&in.order[std::size_t(first)], colors, batch, in.film, 1e-3,
                                 &out[std::size_t(first)]);
            }
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * calls * batch);
}

void GouraudRecords_Batch(benchmark::State& state) {
    records<false>(state);
}
void GouraudRecords_Scalar(benchmark::State& state) {
    records<true>(state);
}
#define SIGHTLINE_RECORD_ARGS                                                                      \
    Args({0, 16})->Args({1, 16})->Args({0, 1})->Args({0, 2})->Args({0, 3})->Args({0, 4})
BENCHMARK(GouraudRecords_Batch)->SIGHTLINE_RECORD_ARGS->Unit(benchmark::kMicrosecond);
BENCHMARK(GouraudRecords_Scalar)->SIGHTLINE_RECORD_ARGS->Unit(benchmark::kMicrosecond);

} // namespace
} // namespace sightline

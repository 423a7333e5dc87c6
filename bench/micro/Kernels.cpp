// Micro-benchmarks of the ray-casting kernels (issue #6, item 6), one thread, Google Benchmark:
//   Kernel_RaySphere          SceneGeometry's direct sphere test (object space)
//   Kernel_RayBox             the slab test of ShapeKernels.h on an axis-aligned box
//   Kernel_RayBoxRotated      a rotated box through SceneGeometry (ray into object space first)
//   Kernel_QuadricDirect      the direct object-space quadric test (SceneGeometry::intersectObject)
//   Kernel_QuadricAligned     the notes' #36 method (SeedIntersector on a one-quadric scene:
//                             bounding sphere, ray-aligned frame, box test, quadric in z')
//   Kernel_QuadricFast        the fast path's full query on the same one-quadric scene
//                             (FastIntersector: BVH root test + the direct test), the fair peer
//                             of Kernel_QuadricAligned
//   Kernel_BvhTraversal/N     nearest-hit queries of camera rays through the fast path's BVH
//                             over N generated random spheres (bench/Sweep.h), N = 1e3..1e5
//   Kernel_ShadowRays/N       occlusion queries (FastIntersector::visibility) from the primary
//                             hits towards the light, same scenes
//   Kernel_ShadowRaysSeed/N   the same shadow rays through the seed path (every object tested)
// items/s is rays per second. The ray sets are fixed (seeded) and prepared outside the loops.
// The raster kernels have their own files (Raster*). Bench files already covered elsewhere:
// RayThroughput.cpp (native against Embree on the scene files).
//
//     build/bench/sightline-micro --benchmark_filter=Kernel --benchmark_min_time=0.05
//         --benchmark_format=json > kernels.json      (one command line)
#include "bench/Sweep.h"
#include "core/scene/Scene.h"
#include "raytrace/FastIntersector.h"
#include "raytrace/SceneGeometry.h"
#include "raytrace/SeedIntersector.h"
#include "raytrace/ShapeKernels.h"
#include "raytrace/SpawnOffset.h"

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>

using namespace sightline;

namespace {

constexpr int kRays = 4096; // rays per set; the loops cycle through them

// Rays from random points on a sphere of radius 4 round the origin towards random points in
// [−1, 1]³: about half of them hit a unit-sized object at the origin.
std::vector<Ray> randomRays(std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n;
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<Ray> rays;
    rays.reserve(kRays);
    for (int i = 0; i < kRays; ++i) {
        const Vec3f origin = 4.0f * glm::normalize(Vec3f(n(rng), n(rng), n(rng)));
        const Vec3f target(u(rng), u(rng), u(rng));
        rays.push_back({origin, glm::normalize(target - origin)});
    }
    return rays;
}

// One object scene, prepared for the direct test, the seed path and the fast path.
struct OneObject {
    Scene scene;
    SceneGeometry geometry;
    SeedIntersector seed;
    FastIntersector fast;
    std::vector<Ray> rays = randomRays(36);

    explicit OneObject(SceneObject object) {
        scene.camera.eye = {0, 0, -4};
        scene.materials.push_back(Material{}); // material 0, the default
        scene.objects.push_back(std::move(object));
        geometry.build(scene);
        seed.build(scene, geometry);
        fast.build(scene, geometry);
    }
};

OneObject& sphereScene() {
    static OneObject s([] {
        SceneObject o;
        o.shape = SphereShape{Vec3d(0.1, 0.2, 0), 0.8};
        return o;
    }());
    return s;
}

OneObject& rotatedBoxScene() {
    static OneObject s([] {
        SceneObject o;
        o.shape = BoxShape{Box3d{Vec3d(-0.6, -0.4, -0.5), Vec3d(0.6, 0.4, 0.5)}};
        o.renderFromObject = Transform::rotate({1, 1, 0}, 30);
        return o;
    }());
    return s;
}

// A one-sheet hyperboloid x² − y² + z² = 0.25 clipped to [−1, 1]³, turned and moved off the
// origin so that the direct test transforms each ray into object space, as in scenes.
OneObject& quadricScene() {
    static OneObject s([] {
        SceneObject o;
        QuadricShape q;
        q.coefficients = {1, -1, 1, 0, 0, 0, 0, 0, 0, -0.25};
        q.bounds = Box3d{Vec3d(-1), Vec3d(1)};
        o.shape = q;
        o.renderFromObject =
            Transform::rotate({0, 0, 1}, 20).then(Transform::translate({0.1, 0, 0}));
        return o;
    }());
    return s;
}

void directTest(benchmark::State& state, OneObject& s) {
    std::size_t i = 0, hits = 0;
    for (auto _ : state) {
        float t;
        std::int32_t triangle = -1;
        hits += s.geometry.intersectObject(0, s.rays[i], Interval::positive(), t, triangle);
        benchmark::DoNotOptimize(t);
        i = (i + 1) % s.rays.size();
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["hit_fraction"] =
        double(hits) / double(std::max<std::int64_t>(state.iterations(), 1));
}

void Kernel_RaySphere(benchmark::State& state) {
    directTest(state, sphereScene());
}

void Kernel_RayBox(benchmark::State& state) {
    const std::vector<Ray> rays = randomRays(37);
    const Vec3f lo(-0.6f, -0.4f, -0.5f), hi(0.6f, 0.4f, 0.5f);
    std::size_t i = 0, hits = 0;
    for (auto _ : state) {
        float tNear, tFar;
        hits +=
            intersectSlabs(rays[i].origin, rays[i].direction, lo, hi, tNear, tFar) && tFar > 0.0f;
        benchmark::DoNotOptimize(tNear);
        i = (i + 1) % rays.size();
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["hit_fraction"] =
        double(hits) / double(std::max<std::int64_t>(state.iterations(), 1));
}

void Kernel_RayBoxRotated(benchmark::State& state) {
    directTest(state, rotatedBoxScene());
}

void Kernel_QuadricDirect(benchmark::State& state) {
    directTest(state, quadricScene());
}

template <typename Intersector>
void nearestQueries(benchmark::State& state, const Intersector& intersector,
                    const std::vector<Ray>& rays) {
    std::size_t i = 0, hits = 0;
    for (auto _ : state) {
        NearestHit hit;
        hits += intersector.intersect(rays[i], Interval::positive(), hit);
        benchmark::DoNotOptimize(hit);
        i = (i + 1) % rays.size();
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["hit_fraction"] =
        double(hits) / double(std::max<std::int64_t>(state.iterations(), 1));
}

void Kernel_QuadricAligned(benchmark::State& state) {
    OneObject& s = quadricScene();
    nearestQueries(state, s.seed, s.rays);
}

void Kernel_QuadricFast(benchmark::State& state) {
    OneObject& s = quadricScene();
    nearestQueries(state, s.fast, s.rays);
}

// N random spheres (the sweep's generator), camera rays at 256×192 and the shadow rays of
// their hits towards the light.
struct ManySpheres {
    Scene scene;
    SceneGeometry geometry;
    FastIntersector fast;
    std::unique_ptr<SeedIntersector> seed; // built on first use (its set-up is O(N) too)
    std::vector<Ray> primary;
    std::vector<Ray> shadow;
    std::vector<float> shadowLength;

    explicit ManySpheres(long long n)
        : scene(generateSweepScene(SweepGenerator::Spheres, n, 256, 192)) {
        geometry.build(scene);
        fast.build(scene, geometry);
        const Camera camera(scene.camera, 256, 192);
        const Vec3f light(scene.lights[0].position);
        for (int y = 0; y < 192; ++y) {
            for (int x = 0; x < 256; ++x) {
                const Ray ray = camera.generateRay(x, y);
                primary.push_back(ray);
                NearestHit hit;
                if (fast.intersect(ray, Interval::positive(), hit)) {
                    const HitRecord h = geometry.hitRecord(ray, hit);
                    const Vec3f origin = offsetRayOrigin(h.position, h.geometricNormal);
                    shadow.push_back({origin, glm::normalize(light - origin)});
                    shadowLength.push_back(glm::length(light - origin));
                }
            }
        }
    }
};

ManySpheres& manySpheres(long long n) {
    static std::map<long long, std::unique_ptr<ManySpheres>> cache;
    auto& s = cache[n];
    if (!s) {
        s = std::make_unique<ManySpheres>(n);
    }
    return *s;
}

void Kernel_BvhTraversal(benchmark::State& state) {
    ManySpheres& s = manySpheres(state.range(0));
    nearestQueries(state, s.fast, s.primary);
}

template <typename Intersector>
void shadowQueries(benchmark::State& state, const Intersector& intersector, const ManySpheres& s) {
    if (s.shadow.empty()) {
        state.SkipWithError("no primary hits");
        return;
    }
    std::size_t i = 0;
    double lit = 0;
    for (auto _ : state) {
        const float v = intersector.visibility(s.shadow[i], Interval(0.0f, s.shadowLength[i]));
        lit += v;
        benchmark::DoNotOptimize(v);
        i = (i + 1) % s.shadow.size();
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["lit_fraction"] = lit / double(std::max<std::int64_t>(state.iterations(), 1));
}

void Kernel_ShadowRays(benchmark::State& state) {
    ManySpheres& s = manySpheres(state.range(0));
    shadowQueries(state, s.fast, s);
}

void Kernel_ShadowRaysSeed(benchmark::State& state) {
    ManySpheres& s = manySpheres(state.range(0));
    if (!s.seed) {
        s.seed = std::make_unique<SeedIntersector>();
        s.seed->build(s.scene, s.geometry);
    }
    shadowQueries(state, *s.seed, s);
}

} // namespace

BENCHMARK(Kernel_RaySphere);
BENCHMARK(Kernel_RayBox);
BENCHMARK(Kernel_RayBoxRotated);
BENCHMARK(Kernel_QuadricDirect);
BENCHMARK(Kernel_QuadricAligned);
BENCHMARK(Kernel_QuadricFast);
BENCHMARK(Kernel_BvhTraversal)->Arg(1000)->Arg(10000)->Arg(100000);
BENCHMARK(Kernel_ShadowRays)->Arg(1000)->Arg(10000)->Arg(100000);
BENCHMARK(Kernel_ShadowRaysSeed)->Arg(100)->Arg(1000);

// `sightline validate SCENE`: the native intersector against Intel Embree on the same rays.
// Rays: camera rays, random rays through the scene's bounds, rays grazing surfaces, and
// secondary rays spawned from native hits. Each is classified: agree, hit/miss disagreement,
// other object, t mismatch, normal angle;
// grazing rays (|n·d| < 0.05 at either answer) are counted apart, since there the answer is
// ill-conditioned for any floating-point intersector, and so are ties between coincident
// surfaces (two objects at the same t). Exit status 1 when the disagreement rate
// outside grazing rays exceeds 1e-4 for exact primitives or 1e-3 for tessellated ones.
#include "cli/Commands.h"
#include "cli/SceneInput.h"
#include "core/image/AtomicFile.h"
#include "core/math/RandomDirection.h"
#include "core/scene/SceneError.h"
#include "raytrace/EmbreeIntersector.h"
#include "raytrace/FastIntersector.h"
#include "raytrace/SpawnOffset.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>

namespace sightline {

namespace {

struct ValidateOptions {
    std::string scene;
    long long rays = 100000;
    unsigned seed = 1;
    std::string json;
};

enum class Verdict { Agree, HitMiss, OtherObject, TMismatch, NormalMismatch };
const char* verdictName(Verdict v) {
    switch (v) {
    case Verdict::Agree:
        return "agree";
    case Verdict::HitMiss:
        return "hit/miss";
    case Verdict::OtherObject:
        return "other object";
    case Verdict::TMismatch:
        return "t mismatch";
    case Verdict::NormalMismatch:
        return "normal angle";
    }
    return "?";
}

struct Case {
    Ray ray;
    const char* kind;
    bool nativeHit, embreeHit;
    NearestHit native, embree;
    Verdict verdict;
    bool grazing, tessellated;
    double severity; // for ranking the worst cases
};

nlohmann::json hitJson(bool hit, const NearestHit& h) {
    if (!hit) {
        return nullptr;
    }
    return {{"object", h.object + 1}, {"t", h.t}};
}

int runValidate(const ValidateOptions& o) {
    if (o.rays < 1 || o.rays > 100000000) {
        throw InputError("--rays: expected 1..100000000");
    }
    const Scene scene = loadSceneArgument(o.scene);
    SceneGeometry geometry;
    geometry.build(scene);
    FastIntersector native;
    native.build(scene, geometry);
    EmbreeIntersector embree;
    embree.build(scene, geometry);

    const Camera camera(scene.camera, scene.width, scene.height);
    Box3d extent = scene.boundedExtent();
    if (extent.empty()) {
        extent = {scene.camera.lookAt - Vec3d(1), scene.camera.lookAt + Vec3d(1)};
    }
    const double radius = glm::length(extent.extent());
    std::mt19937 rng(o.seed);
    std::uniform_real_distribution<double> u(0, 1);

    std::uint64_t counts[5] = {}, grazingCount = 0, coincident = 0, exactRays = 0,
                  tessellatedRays = 0;
    std::uint64_t exactBad = 0, tessellatedBad = 0;
    std::vector<Case> worst;
    const std::size_t keepWorst = 10;
    for (long long i = 0; i < o.rays; ++i) {
        // 40 % camera rays, 30 % random rays through the bounds, 10 % rays grazing a surface
        // found by a random ray, 20 % secondary rays spawned from native hits.
        Ray ray;
        const char* kind;
        const double pick = u(rng);
        if (pick < 0.4) {
            ray = [&] {
                const RayD r = camera.generateRayD(u(rng) * scene.width, u(rng) * scene.height);
                return Ray{Vec3f(r.origin), Vec3f(r.direction)};
            }();
            kind = "camera";
        } else {
            const RayD r = randomRayThrough(extent, rng);
            ray = {Vec3f(r.origin), Vec3f(r.direction)};
            kind = "random";
            if (pick >= 0.7 && pick < 0.8) {
                NearestHit first;
                if (native.intersect(ray, Interval::positive(), first)) {
                    // Through the hit point almost along the surface: |n·d| ≈ 0.02.
                    const HitRecord h = geometry.hitRecord(ray, first);
                    Vec3f tangent = glm::cross(h.geometricNormal, Vec3f(randomUnitVector(rng)));
                    tangent = glm::normalize(tangent);
                    const Vec3f d = glm::normalize(tangent - 0.02f * h.geometricNormal);
                    ray = {h.position - d * float(2.0 * radius + 1e-6), d};
                    kind = "grazing";
                }
            } else if (pick >= 0.8) {
                NearestHit first;
                if (native.intersect(ray, Interval::positive(), first)) {
                    const HitRecord h = geometry.hitRecord(ray, first);
                    Vec3f w(randomUnitVector(rng));
                    if (glm::dot(w, h.geometricNormal) < 0) {
                        w = -w;
                    }
                    const float margin = embree.surfaceTolerance(h.object);
                    ray = {
                        offsetRayOrigin(h.position + margin * h.geometricNormal, h.geometricNormal),
                        w};
                    kind = "secondary";
                }
            }
        }
        Case c{ray, kind, false, false, {}, {}, Verdict::Agree, false, false, 0};
        c.nativeHit = native.intersect(ray, Interval::positive(), c.native);
        Vec3f embreeNormal(0);
        c.embreeHit = embree.intersect(ray, Interval::positive(), c.embree, embreeNormal);
        auto cosine = [&](const NearestHit& h) {
            return std::abs(glm::dot(geometry.hitRecord(ray, h).geometricNormal, ray.direction));
        };
        c.tessellated = (c.nativeHit && embree.chordError(std::size_t(c.native.object)) > 0) ||
                        (c.embreeHit && embree.chordError(std::size_t(c.embree.object)) > 0);
        c.grazing =
            (c.nativeHit && cosine(c.native) < 0.05f) || (c.embreeHit && cosine(c.embree) < 0.05f);
        if (c.nativeHit != c.embreeHit) {
            c.verdict = Verdict::HitMiss;
            c.severity = 3;
        } else if (c.nativeHit && c.native.object != c.embree.object &&
                   std::abs(c.native.t - c.embree.t) > 1e-5f * std::max(1.0f, c.native.t)) {
            c.verdict = Verdict::OtherObject;
            c.severity = 2;
        } else if (c.nativeHit && c.native.object != c.embree.object) {
            // Two objects at the same t: coincident surfaces (a box standing on the floor
            // plane, seen from below). Either answer is right.
            ++coincident;
            continue;
        } else if (c.nativeHit) {
            // Exact shapes: relative 1e-4. Tessellated: the chord error over the cosine.
            const double chord = embree.chordError(std::size_t(c.native.object));
            const double tol = chord > 0 ? 2.0 * chord / std::max(0.05, double(cosine(c.native)))
                                         : 1e-4 * std::max(1.0, double(c.native.t));
            const double dt = std::abs(double(c.native.t) - double(c.embree.t));
            // Normals: Embree's facet normal against the analytic one, within 1° on exact
            // shapes, within 10° on tessellated ones (facets of chord error 1e-3 of the size).
            const Vec3f nativeNormal = geometry.hitRecord(ray, c.native).geometricNormal;
            const float cosAngle = std::abs(glm::dot(nativeNormal, glm::normalize(embreeNormal)));
            const float minCos = std::cos(glm::radians(chord > 0 ? 10.0f : 1.0f));
            if (dt > tol) {
                c.verdict = Verdict::TMismatch;
                c.severity = 1 + std::min(0.99, dt / (dt + tol));
            } else if (!(cosAngle >= minCos)) {
                c.verdict = Verdict::NormalMismatch;
                c.severity = 0.5;
            }
        }
        if (c.grazing && c.verdict != Verdict::Agree) {
            ++grazingCount;
            continue;
        }
        ++counts[int(c.verdict)];
        (c.tessellated ? tessellatedRays : exactRays) += 1;
        if (c.verdict != Verdict::Agree) {
            (c.tessellated ? tessellatedBad : exactBad) += 1;
            worst.push_back(c);
            std::sort(worst.begin(), worst.end(),
                      [](const Case& a, const Case& b) { return a.severity > b.severity; });
            if (worst.size() > keepWorst) {
                worst.pop_back();
            }
        }
    }

    const double exactRate = exactRays ? double(exactBad) / double(exactRays) : 0;
    const double tessRate = tessellatedRays ? double(tessellatedBad) / double(tessellatedRays) : 0;
    const bool pass = exactRate <= 1e-4 && tessRate <= 1e-3;
    std::printf("%s: %lld rays, seed %u, native (fast path) against Embree %d.%d.%d\n",
                o.scene.empty() ? "scenes/whitted.json (built in)" : o.scene.c_str(), o.rays,
                o.seed, RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH);
    for (int v = 0; v < 5; ++v) {
        std::printf("  %-13s %llu\n", verdictName(Verdict(v)), (unsigned long long)counts[v]);
    }
    std::printf("  grazing (|n.d| < 0.05), disagreeing, not counted: %llu\n",
                (unsigned long long)grazingCount);
    std::printf("  coincident surfaces (other object at the same t), not counted: %llu\n",
                (unsigned long long)coincident);
    std::printf("  disagreement: exact shapes %.2e of %llu rays (limit 1e-4), tessellated %.2e "
                "of %llu rays (limit 1e-3): %s\n",
                exactRate, (unsigned long long)exactRays, tessRate,
                (unsigned long long)tessellatedRays, pass ? "PASS" : "FAIL");
    nlohmann::json worstJson = nlohmann::json::array();
    for (const Case& c : worst) {
        std::printf("  worst: %s %s origin (%.9g, %.9g, %.9g) direction (%.9g, %.9g, %.9g) "
                    "native %s embree %s\n",
                    verdictName(c.verdict), c.kind, c.ray.origin.x, c.ray.origin.y, c.ray.origin.z,
                    c.ray.direction.x, c.ray.direction.y, c.ray.direction.z,
                    hitJson(c.nativeHit, c.native).dump().c_str(),
                    hitJson(c.embreeHit, c.embree).dump().c_str());
        worstJson.push_back(
            {{"verdict", verdictName(c.verdict)},
             {"kind", c.kind},
             {"origin", {c.ray.origin.x, c.ray.origin.y, c.ray.origin.z}},
             {"direction", {c.ray.direction.x, c.ray.direction.y, c.ray.direction.z}},
             {"native", hitJson(c.nativeHit, c.native)},
             {"embree", hitJson(c.embreeHit, c.embree)}});
    }
    if (!o.json.empty()) {
        AtomicFile file(o.json);
        {
            std::ofstream out(file.tempPath());
            out << nlohmann::json{{"scene", o.scene.empty() ? "scenes/whitted.json" : o.scene},
                                  {"rays", o.rays},
                                  {"seed", o.seed},
                                  {"counts",
                                   {{"agree", counts[0]},
                                    {"hit_miss", counts[1]},
                                    {"other_object", counts[2]},
                                    {"t_mismatch", counts[3]},
                                    {"normal_mismatch", counts[4]},
                                    {"grazing", grazingCount},
                                    {"coincident", coincident}}},
                                  {"exact_disagreement", exactRate},
                                  {"tessellated_disagreement", tessRate},
                                  {"pass", pass},
                                  {"worst", worstJson}}
                       .dump(2)
                << '\n';
        }
        file.commit();
    }
    return pass ? 0 : 1;
}

} // namespace

void addValidateCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<ValidateOptions>();
    CLI::App* cmd =
        app.add_subcommand("validate", "compare the native intersector with Embree on many rays");
    cmd->add_option("scene", o->scene, "scene file (default: the built-in whitted scene)");
    cmd->add_option("--rays", o->rays, "rays to cast (default 100000)");
    cmd->add_option("--seed", o->seed, "random seed (default 1)");
    cmd->add_option("--json", o->json, "write counts and worst cases as JSON");
    cmd->callback([o, &run] { run = [o] { return runValidate(*o); }; });
}

} // namespace sightline

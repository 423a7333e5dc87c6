// The third referee: where the native fast path and Embree disagree on a ray, a brute-force
// intersector in double precision over every object of the scene decides, and the native answer
// must be the right one (outside grazing rays).
#include "core/math/Camera.h"
#include "core/math/RandomDirection.h"
#include "core/scene/SceneLoader.h"
#include "raytrace/EmbreeIntersector.h"
#include "raytrace/FastIntersector.h"
#include "raytrace/SeedIntersector.h"
#include "tests/BodyReference.h"
#include "tests/MeshReference.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>

using namespace sightline;

namespace {

struct RefereeHit {
    double t = std::numeric_limits<double>::infinity();
    int object = -1;
};

// The nearest root of a t² + b t + c in (0, tBest) whose point passes `inside`.
template <typename Inside>
void nearestRoot(double a, double b, double c, double& tBest, Inside&& inside) {
    if (a == 0) {
        if (b != 0 && -c / b > 0 && -c / b < tBest && inside(-c / b)) {
            tBest = -c / b;
        }
        return;
    }
    const double disc = b * b - 4 * a * c;
    if (disc < 0) {
        return;
    }
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    for (double t : {q / a, q != 0 ? c / q : q / a}) {
        if (t > 0 && t < tBest && inside(t)) {
            tBest = t;
        }
    }
}

// Every object, exactly, in double: the analytic shapes in object space, meshes triangle by
// triangle.
RefereeHit referee(const Scene& scene, const RayD& world) {
    RefereeHit best;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& obj = scene.objects[i];
        const Transform inv = obj.renderFromObject.inverse();
        const Vec3d o = inv.point(world.origin), d = inv.vector(world.direction);
        double t = best.t;
        if (const auto* p = std::get_if<PlaneShape>(&obj.shape)) {
            const double denom = glm::dot(p->normal, d);
            const double tp = denom != 0 ? (p->offset - glm::dot(p->normal, o)) / denom : -1;
            if (tp > 0 && tp < t) {
                t = tp;
            }
        } else if (const auto* s = std::get_if<SphereShape>(&obj.shape)) {
            const Vec3d oc = o - s->center;
            nearestRoot(glm::dot(d, d), 2 * glm::dot(oc, d),
                        glm::dot(oc, oc) - s->radius * s->radius, t, [](double) { return true; });
        } else if (const auto* b = std::get_if<BoxShape>(&obj.shape)) {
            double t0 = 0, t1 = t;
            bool hit = true;
            for (int a = 0; a < 3 && hit; ++a) {
                if (d[a] == 0) {
                    hit = o[a] >= b->box.min[a] && o[a] <= b->box.max[a];
                    continue;
                }
                double n = (b->box.min[a] - o[a]) / d[a], f = (b->box.max[a] - o[a]) / d[a];
                if (n > f) {
                    std::swap(n, f);
                }
                t0 = std::max(t0, n);
                t1 = std::min(t1, f);
                hit = t0 <= t1;
            }
            if (hit) {
                // Entering from outside: t0; from inside: the exit t1.
                const double tb = t0 > 0 ? t0 : t1;
                if (tb > 0 && tb < t) {
                    t = tb;
                }
            }
        } else if (const auto* q = std::get_if<QuadricShape>(&obj.shape)) {
            const auto& k = q->coefficients;
            const double a = k[0] * d.x * d.x + k[1] * d.y * d.y + k[2] * d.z * d.z +
                             k[3] * d.y * d.z + k[4] * d.x * d.z + k[5] * d.x * d.y;
            const double bb = 2 * (k[0] * o.x * d.x + k[1] * o.y * d.y + k[2] * o.z * d.z) +
                              k[3] * (o.y * d.z + o.z * d.y) + k[4] * (o.x * d.z + o.z * d.x) +
                              k[5] * (o.x * d.y + o.y * d.x) + k[6] * d.x + k[7] * d.y + k[8] * d.z;
            nearestRoot(a, bb, q->value(o), t,
                        [&](double tt) { return q->bounds.contains(o + tt * d); });
        } else if (const auto* m = std::get_if<MeshShape>(&obj.shape)) {
            t = test::nearestTriangleHit(*m->mesh, o, d, t);
        } else if (const auto* poly = std::get_if<PolyhedronShape>(&obj.shape)) {
            t = test::nearestPolyhedronHit(poly->solid->planes, o, d, t).t;
        } else if (const auto* h = std::get_if<HeightfieldShape>(&obj.shape)) {
            // The grid from the samples, built once per heightfield.
            static std::map<const void*, TriangleMesh> grids;
            auto [it, added] = grids.try_emplace(h->field.get());
            if (added) {
                it->second = test::heightfieldGrid(*h->field);
            }
            t = test::nearestTriangleHit(it->second, o, d, t);
        }
        if (t < best.t) {
            best = {t, int(i)};
        }
    }
    return best;
}

} // namespace

TEST(Referee, WhereNativeAndEmbreeDisagreeNativeMatchesDoublePrecision) {
    for (const char* file : {"scenes/whitted.json", "scenes/quadrics.json", "scenes/bunny.json",
                             "scenes/bodies.json"}) {
        const Scene scene = loadScene(std::filesystem::path(SIGHTLINE_SOURCE_DIR) / file);
        SceneGeometry geometry;
        geometry.build(scene);
        FastIntersector native;
        native.build(scene, geometry);
        EmbreeIntersector embree;
        embree.build(scene, geometry);
        const Box3d extent = scene.boundedExtent();
        std::mt19937 rng(11);
        int disagreements = 0, nativeWrong = 0;
        for (int i = 0; i < 20000; ++i) {
            const RayD rayD = randomRayThrough(extent, rng);
            const Ray ray{Vec3f(rayD.origin), Vec3f(rayD.direction)};
            NearestHit a, b;
            const bool ha = native.intersect(ray, Interval::positive(), a);
            const bool hb = embree.intersect(ray, Interval::positive(), b);
            const bool sameObject = ha == hb && (!ha || a.object == b.object);
            if (sameObject) {
                continue;
            }
            const NearestHit& any = ha ? a : b;
            const float cosine =
                std::abs(glm::dot(geometry.hitRecord(ray, any).geometricNormal, ray.direction));
            if (cosine < 0.05f) {
                continue; // grazing: ill-conditioned for every intersector
            }
            ++disagreements;
            // The ray as the float intersectors saw it, in double.
            const RefereeHit ref = referee(scene, {Vec3d(ray.origin), Vec3d(ray.direction)});
            // Coincident surfaces (the same t for two objects) may go either way.
            const bool tie = ha && ref.object >= 0 && std::abs(ref.t - a.t) <= 1e-5 * ref.t;
            const bool nativeRight = (ha ? a.object : -1) == ref.object || tie;
            if (!nativeRight) {
                ++nativeWrong;
                ADD_FAILURE() << file << ": ray " << i << " native " << (ha ? a.object : -1)
                              << " embree " << (hb ? b.object : -1) << " referee " << ref.object;
            }
        }
        EXPECT_EQ(nativeWrong, 0) << file << " (of " << disagreements << " disagreements)";
        std::printf("%s: %d non-grazing disagreements in 20000 rays; the referee sides with "
                    "native on %d\n",
                    file, disagreements, disagreements - nativeWrong);
    }
}

// The packet queries (SIMD over rays) against the same double-precision referee: every lane of
// a packet, coherent (eight neighbouring camera rays) or not (random rays through the scene),
// must find the referee's object at its t, and a shadow ray must be blocked exactly when the
// referee finds an opaque object before its end.
TEST(Referee, PacketQueriesMatchDoublePrecision) {
    for (const char* file : {"scenes/whitted.json", "scenes/quadrics.json", "scenes/bunny.json",
                             "scenes/bodies.json"}) {
        const Scene scene = loadScene(std::filesystem::path(SIGHTLINE_SOURCE_DIR) / file);
        SceneGeometry geometry;
        geometry.build(scene);
        FastIntersector native;
        native.build(scene, geometry);
        const Camera camera(scene.camera, scene.width, scene.height);
        const Box3d extent = scene.boundedExtent();
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        int checked = 0, wrong = 0, shadowChecked = 0, shadowWrong = 0;
        // The brute-force referee is slow on the bunny's 69,666 triangles: fewer packets there.
        const int packets = std::string(file).find("bunny") != std::string::npos    ? 100
                            : std::string(file).find("bodies") != std::string::npos ? 400
                                                                                    : 1500;
        for (int packetIndex = 0; packetIndex < packets; ++packetIndex) {
            RayPacket packet;
            const bool coherent = packetIndex % 2 == 0;
            const int x0 = int(unit(rng) * float(scene.width - 8));
            const int y = int(unit(rng) * float(scene.height - 1));
            for (int lane = 0; lane < RayPacket::kWidth; ++lane) {
                Ray ray = camera.generateRay(x0 + lane, y);
                if (!coherent) {
                    const RayD r = randomRayThrough(extent, rng);
                    ray = {Vec3f(r.origin), Vec3f(r.direction)};
                }
                packet.set(lane, ray, 0.0f);
            }
            alignas(RayPacket::kAlign) float tMax[RayPacket::kWidth];
            NearestHit hits[RayPacket::kWidth];
            std::fill(std::begin(tMax), std::end(tMax), kInfinity);
            native.intersectPacket(packet, RayPacket::kAllLanes, tMax, hits);
            // Shadow rays along each lane, ending halfway to (or beyond) the referee's hit.
            alignas(RayPacket::kAlign) float tEnd[RayPacket::kWidth];
            RefereeHit refs[RayPacket::kWidth];
            for (int lane = 0; lane < RayPacket::kWidth; ++lane) {
                const Ray ray = packet.ray(lane);
                refs[lane] = referee(scene, {Vec3d(ray.origin), Vec3d(ray.direction)});
                const double t = refs[lane].object >= 0 ? refs[lane].t : 100.0;
                tEnd[lane] = float(t * (lane % 2 == 0 ? 0.5 : 1.5));
            }
            float passed[RayPacket::kWidth];
            native.visibilityPacket(packet, RayPacket::kAllLanes, tEnd, passed);
            for (int lane = 0; lane < RayPacket::kWidth; ++lane) {
                const Ray ray = packet.ray(lane);
                const RefereeHit& ref = refs[lane];
                const NearestHit& hit = hits[lane];
                const NearestHit& any =
                    hit.object >= 0 ? hit : NearestHit{float(ref.t), ref.object};
                if (any.object >= 0 &&
                    std::abs(glm::dot(geometry.hitRecord(ray, any).geometricNormal,
                                      ray.direction)) < 0.05f) {
                    continue; // grazing: ill-conditioned for every intersector
                }
                ++checked;
                const bool tie =
                    hit.object >= 0 && ref.object >= 0 && std::abs(ref.t - hit.t) <= 1e-5 * ref.t;
                const bool sameObject = hit.object == ref.object || tie;
                const bool sameT = ref.object < 0 || std::abs(ref.t - hit.t) <= 1e-4 * ref.t;
                if (!sameObject || !sameT) {
                    ++wrong;
                    ADD_FAILURE() << file << ": packet " << packetIndex << " lane " << lane
                                  << " packet hit " << hit.object << " at " << hit.t << ", referee "
                                  << ref.object << " at " << ref.t;
                }
                // Blocked before the end by an opaque object, or free (nearest hit beyond).
                const bool before = ref.object >= 0 && lane % 2 == 1;
                const bool opaque = before && geometry.transmit(std::size_t(ref.object)) == 0.0f;
                if (before && !opaque) {
                    continue; // a transparent first object: the product depends on the rest
                }
                ++shadowChecked;
                if ((passed[lane] == 0.0f) != opaque) {
                    ++shadowWrong;
                    ADD_FAILURE() << file << ": packet " << packetIndex << " lane " << lane
                                  << " passed " << passed[lane] << " but the referee says "
                                  << (opaque ? "blocked" : "free");
                }
            }
        }
        EXPECT_EQ(wrong, 0) << file << " of " << checked;
        EXPECT_EQ(shadowWrong, 0) << file << " of " << shadowChecked;
        EXPECT_GT(checked, packets * RayPacket::kWidth * 3 / 4) << file;
    }
}

// Random convex polyhedra under random affine transforms: the fast path's and the seed path's
// #23 clips against the referee's plane-by-plane search (BodyReference.h), in t, in hit or
// miss, and in the normal, which must be the hit plane's.
TEST(Referee, PolyhedraOnFastAndSeedPathsMatchDoublePrecision) {
    std::mt19937 rng(77);
    std::uniform_int_distribution<int> count(4, 16);
    std::uniform_real_distribution<double> unit(0, 1);
    int scenes = 0, rays = 0, hits = 0, wrongT = 0, wrongHit = 0, wrongNormal = 0;
    while (scenes < 40) {
        std::vector<Vec4d> planes;
        for (int k = 0, n = count(rng); k < n; ++k) {
            // Unnormalised on purpose: the loader's normalisation is part of what is tested.
            planes.emplace_back(randomUnitVector(rng) * (0.5 + unit(rng)), -(0.5 + unit(rng)));
        }
        PolyhedronShape shape;
        try {
            shape = makePolyhedron(planes);
        } catch (const std::invalid_argument&) {
            continue; // unbounded: draw again
        }
        ++scenes;
        Scene scene;
        scene.materials = {Material{}};
        SceneObject object;
        object.shape = shape;
        object.renderFromObject =
            Transform::scale(Vec3d(0.5 + unit(rng), 0.5 + unit(rng), 0.5 + unit(rng)))
                .then(Transform::rotate(randomUnitVector(rng), 360 * unit(rng)))
                .then(Transform::translate(Vec3d(unit(rng), unit(rng), unit(rng)) * 4.0 - 2.0));
        scene.objects.push_back(object);
        SceneGeometry geometry;
        geometry.build(scene);
        FastIntersector fast;
        fast.build(scene, geometry);
        SeedIntersector seed;
        seed.build(scene, geometry);
        const Transform inv = object.renderFromObject.inverse();
        for (int i = 0; i < 500; ++i) {
            const RayD r = randomRayThrough(object.worldBounds(), rng);
            const Ray ray{Vec3f(r.origin), Vec3f(r.direction)};
            // The referee sees the float ray, in object space, with the input planes.
            const Vec3d o = inv.point(Vec3d(ray.origin)), d = inv.vector(Vec3d(ray.direction));
            const test::PlaneHit ref =
                test::nearestPolyhedronHit(planes, o, d, std::numeric_limits<double>::infinity());
            ++rays;
            hits += ref.plane >= 0;
            Vec3d refNormal(0.0);
            if (ref.plane >= 0) {
                refNormal = glm::normalize(
                    object.renderFromObject.normal(Vec3d(planes[std::size_t(ref.plane)])));
            }
            for (const Intersector* path :
                 {static_cast<const Intersector*>(&fast), static_cast<const Intersector*>(&seed)}) {
                NearestHit hit;
                const bool found = path->intersect(ray, Interval::positive(), hit);
                if (found != (ref.plane >= 0)) {
                    ++wrongHit; // only rays through an edge or a vertex may do this
                    continue;
                }
                if (!found) {
                    continue;
                }
                if (std::abs(hit.t - ref.t) > 1e-4 * ref.t) {
                    ++wrongT;
                    ADD_FAILURE() << path->name() << " t " << hit.t << " referee " << ref.t;
                }
                const HitRecord rec = geometry.hitRecord(ray, hit);
                if (std::abs(glm::dot(Vec3d(rec.geometricNormal), refNormal)) < 0.9999) {
                    ++wrongNormal; // an edge hit may pick the neighbouring plane
                }
                EXPECT_LT(glm::dot(rec.geometricNormal, ray.direction), 0.0f) << "faces the ray";
            }
        }
    }
    EXPECT_EQ(rays, 40 * 500);
    EXPECT_GT(hits, rays / 4);
    EXPECT_EQ(wrongT, 0);
    EXPECT_LE(wrongHit, rays / 500) << "of " << 2 * rays;
    EXPECT_LE(wrongNormal, rays / 500) << "of " << 2 * hits;
}

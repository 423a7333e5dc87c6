// SceneGeometry::hitRecordLanes (the hit records of a shading block in SoA) against the scalar
// SceneGeometry::hitRecord of each lane's ray and hit: on random scenes of every shape
// (untransformed and placed spheres, planes, boxes, clipped quadrics) and on the shipped scenes
// (polyhedra, meshes, heightfields), blocks of every length, each lane equal to the scalar
// record bit for bit (both come from the same operations, none contracted: the vector loop's
// records must round as the scalar ones do), and the untransformed spheres' and planes' records
// equal to the analytic point and normal in double precision; and a lane's record the same bit
// for bit whatever lanes share its block; and the placed spheres', boxes' and quadrics' records
// equal to the analytic ones in double precision.
#include "core/math/Camera.h"
#include "core/math/RandomDirection.h"
#include "core/scene/SceneLoader.h"
#include "raytrace/FastIntersector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <filesystem>
#include <random>
#include <vector>

namespace sightline {
namespace {

Transform randomPlacement(std::mt19937& rng) {
    std::uniform_real_distribution<double> s(0.4, 1.6), t(-4, 4), deg(0, 360);
    return Transform::scale({s(rng), s(rng), s(rng)})
        .then(Transform::rotate(randomUnitVector(rng), deg(rng)))
        .then(Transform::translate({t(rng), t(rng), t(rng)}));
}

// Mostly untransformed spheres and planes (the vector lanes), with placed spheres, boxes and
// quadrics among them (the scalar lanes).
Scene randomScene(std::mt19937& rng, int count) {
    Scene s;
    s.materials = {Material{}};
    std::uniform_int_distribution<int> kind(0, 9);
    std::uniform_real_distribution<double> u(-1, 1), c(-4, 4), r(0.3, 2.0);
    for (int i = 0; i < count; ++i) {
        SceneObject o;
        o.material = 0;
        const int k = kind(rng);
        if (k <= 1) {
            o.shape = PlaneShape{glm::normalize(Vec3d(u(rng), 1 + u(rng), u(rng))), 2 * u(rng) - 3};
        } else if (k <= 5) {
            o.shape = SphereShape{{c(rng), c(rng), c(rng)}, r(rng)};
        } else if (k == 6) {
            o.shape = SphereShape{{0, 0, 0}, 1};
            o.renderFromObject = randomPlacement(rng);
        } else if (k == 7) {
            o.shape = BoxShape{{{-1, -0.5, -0.8}, {1, 0.5, 0.8}}};
            o.renderFromObject = randomPlacement(rng);
        } else {
            QuadricShape q;
            q.coefficients = {1, -1, 1, 0.3, 0, 0.2, 0, 0, 0, -0.25};
            q.bounds = {{-1, -1, -1}, {1, 1, 1}};
            o.shape = q;
            o.renderFromObject = randomPlacement(rng);
        }
        s.objects.push_back(o);
    }
    return s;
}

struct TracedHit {
    Ray ray;
    NearestHit hit;
};

std::uint32_t bits(float x) {
    return std::bit_cast<std::uint32_t>(x);
}

// The analytic record of a hit on an untransformed sphere or plane, in double precision from
// the float ray and t: o + t·d moved onto the surface, the unit normal towards the ray. Checks
// `got` within 1e-6 of the point's magnitude (the float point o + t·d is rounded at that scale
// before it is moved); returns false for other shapes.
bool checkAnalytic(const Scene& scene, const TracedHit& h, const HitRecord& got) {
    const SceneObject& object = scene.objects[std::size_t(h.hit.object)];
    if (!object.renderFromObject.isIdentity()) {
        return false;
    }
    const Vec3d o(h.ray.origin), d(h.ray.direction);
    const Vec3d p = o + double(h.hit.t) * d;
    Vec3d q, n;
    double radius = 1.0;
    if (const auto* sphere = std::get_if<SphereShape>(&object.shape)) {
        radius = sphere->radius;
        q = sphere->center + glm::normalize(p - sphere->center) * sphere->radius;
        n = glm::normalize(q - sphere->center);
    } else if (const auto* plane = std::get_if<PlaneShape>(&object.shape)) {
        const Vec3d u = glm::normalize(plane->normal);
        q = p - (glm::dot(u, p) - plane->offset * glm::length(plane->normal)) * u;
        n = u;
    } else {
        return false;
    }
    if (glm::dot(n, d) > 0.0) {
        n = -n;
    }
    const double scale = std::max(
        1.0, std::max({std::abs(o.x), std::abs(o.y), std::abs(o.z)}) +
                 double(h.hit.t) * std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}));
    const double tolP = 1e-6 * scale, tolN = 1e-6 + tolP / radius;
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(got.position[a], q[a], tolP) << "object " << h.hit.object;
        EXPECT_NEAR(got.normal[a], n[a], tolN) << "object " << h.hit.object;
        EXPECT_NEAR(got.geometricNormal[a], n[a], tolN);
    }
    return true;
}

// The analytic record of a hit on a placed sphere, a box or a clipped quadric, in double
// precision from the float ray and t: the ray into object space by the inverse transform,
// o + t·d there moved onto the surface (onto the sphere's radius, the face plane of the box,
// two Newton steps onto the quadric), back into world space, the normal by the inverse
// transpose, faced to the ray. Checks `got` within 1e-5 of the point's magnitude (1e-4 for the
// normals); returns the shape (0 sphere, 1 box, 2 quadric), or -1 for other objects.
int checkPlacedAnalytic(const Scene& scene, const TracedHit& h, const HitRecord& got) {
    const SceneObject& object = scene.objects[std::size_t(h.hit.object)];
    const auto* sphere = std::get_if<SphereShape>(&object.shape);
    const auto* box = std::get_if<BoxShape>(&object.shape);
    const auto* quadric = std::get_if<QuadricShape>(&object.shape);
    if ((sphere && object.renderFromObject.isIdentity()) || (!sphere && !box && !quadric)) {
        return -1;
    }
    const Transform& toWorld = object.renderFromObject;
    const Mat4d inverse = toWorld.inverseMatrix();
    const Vec3d o(h.ray.origin), d(h.ray.direction);
    const Vec3d oo = Vec3d(inverse * Vec4d(o, 1.0)), od = Mat3d(inverse) * d;
    Vec3d p = oo + double(h.hit.t) * od, n;
    if (sphere) {
        p = sphere->center + glm::normalize(p - sphere->center) * sphere->radius;
        n = p - sphere->center;
    } else if (box) {
        const Vec3d c = 0.5 * (box->box.min + box->box.max),
                    half = 0.5 * (box->box.max - box->box.min);
        const Vec3d rel = (p - c) / half;
        int axis = 0;
        for (int a = 1; a < 3; ++a) {
            axis = std::abs(rel[a]) > std::abs(rel[axis]) ? a : axis;
        }
        p[axis] = rel[axis] < 0 ? box->box.min[axis] : box->box.max[axis];
        n = Vec3d(0.0);
        n[axis] = rel[axis] < 0 ? -1.0 : 1.0;
    } else {
        const auto& q = quadric->coefficients;
        const auto gradient = [&](const Vec3d& x) {
            return Vec3d(2 * q[0] * x.x + q[4] * x.z + q[5] * x.y + q[6],
                         2 * q[1] * x.y + q[3] * x.z + q[5] * x.x + q[7],
                         2 * q[2] * x.z + q[3] * x.y + q[4] * x.x + q[8]);
        };
        for (int step = 0; step < 2; ++step) {
            const double value = q[0] * p.x * p.x + q[1] * p.y * p.y + q[2] * p.z * p.z +
                                 q[3] * p.y * p.z + q[4] * p.x * p.z + q[5] * p.x * p.y +
                                 q[6] * p.x + q[7] * p.y + q[8] * p.z + q[9];
            const Vec3d g = gradient(p);
            if (glm::dot(g, g) > 0.0) {
                p -= (value / glm::dot(g, g)) * g;
            }
        }
        n = gradient(p);
    }
    const Vec3d world = toWorld.point(p);
    Vec3d normal = glm::normalize(toWorld.normal(n));
    if (glm::dot(normal, d) > 0.0) {
        normal = -normal;
    }
    const double scale = std::max(
        1.0, std::max({std::abs(o.x), std::abs(o.y), std::abs(o.z)}) +
                 double(h.hit.t) * std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}));
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(got.position[a], world[a], 1e-5 * scale) << "object " << h.hit.object;
        EXPECT_NEAR(got.normal[a], normal[a], 1e-4) << "object " << h.hit.object;
        EXPECT_NEAR(got.geometricNormal[a], normal[a], 1e-4) << "object " << h.hit.object;
    }
    return sphere ? 0 : (box ? 1 : 2);
}

// Every block of `hits` (lengths 1..kHitLanes in turn) against hitRecord lane by lane; returns
// the number of lanes compared and counts the lanes taken by the vector code's shapes.
int compareBlocks(const Scene& scene, const SceneGeometry& geometry,
                  const std::vector<TracedHit>& hits, int& vectorShapes, int& analytic) {
    int compared = 0;
    std::size_t next = 0;
    for (int length = 1; next < hits.size(); length = length % kHitLanes + 1) {
        const int lanes = int(std::min<std::size_t>(std::size_t(length), hits.size() - next));
        RayLanes rays;
        NearestHit nearest[kHitLanes];
        for (int i = 0; i < lanes; ++i) {
            rays.set(i, hits[next + std::size_t(i)].ray);
            nearest[i] = hits[next + std::size_t(i)].hit;
        }
        HitLanes out{};
        geometry.hitRecordLanes(rays, nearest, lanes, out);
        for (int i = 0; i < lanes; ++i) {
            const TracedHit& h = hits[next + std::size_t(i)];
            const HitRecord want = geometry.hitRecord(h.ray, h.hit);
            const HitRecord got = out.record(i);
            const ShapeKind kind = geometry.kind(std::size_t(h.hit.object));
            vectorShapes += kind == ShapeKind::Sphere || kind == ShapeKind::Plane;
            EXPECT_EQ(got.object, want.object);
            EXPECT_EQ(bits(got.t), bits(want.t));
            for (int a = 0; a < 3; ++a) {
                EXPECT_EQ(bits(got.position[a]), bits(want.position[a]))
                    << got.position[a] << " vs " << want.position[a] << " object " << want.object;
                EXPECT_EQ(bits(got.normal[a]), bits(want.normal[a]))
                    << got.normal[a] << " vs " << want.normal[a] << " object " << want.object;
                EXPECT_EQ(bits(got.geometricNormal[a]), bits(want.geometricNormal[a]));
            }
            EXPECT_EQ(got.entering, want.entering);
            analytic += checkAnalytic(scene, h, got);
            ++compared;
        }
        next += std::size_t(lanes);
    }
    return compared;
}

std::vector<TracedHit> traceRandom(const Scene& scene, const FastIntersector& path,
                                   std::mt19937& rng, int rays) {
    Box3d box = scene.boundedExtent();
    if (!(box.min.x <= box.max.x)) {
        box = {{-1, -1, -1}, {1, 1, 1}};
    }
    std::vector<TracedHit> hits;
    for (int i = 0; i < rays; ++i) {
        const RayD d = randomRayThrough(box, rng);
        const Ray ray{Vec3f(d.origin), Vec3f(d.direction)};
        NearestHit hit;
        if (path.intersect(ray, {0.0f, kInfinity}, hit)) {
            hits.push_back({ray, hit});
        }
    }
    return hits;
}

TEST(HitLanes, LanesMatchHitRecordOnRandomScenes) {
    std::mt19937 rng(20261217);
    int compared = 0, vectorShapes = 0, analytic = 0, scenes = 0;
    for (int n = 0; n < 60; ++n) {
        const Scene scene = randomScene(rng, 2 + n % 12);
        SceneGeometry geometry;
        geometry.build(scene);
        FastIntersector path;
        path.build(scene, geometry);
        compared += compareBlocks(scene, geometry, traceRandom(scene, path, rng, 400), vectorShapes,
                                  analytic);
        ++scenes;
    }
    EXPECT_EQ(scenes, 60);
    EXPECT_GT(compared, 10000);
    // Both kinds of lane occur in numbers.
    EXPECT_GT(vectorShapes, compared / 4);
    EXPECT_GT(compared - vectorShapes, compared / 20);
    EXPECT_GT(analytic, compared / 5);
}

// The placed spheres', boxes' and quadrics' lanes (placedLane, vector code in blocks) against
// the analytic record in double precision, on the random scenes of the first test; each shape
// in numbers.
TEST(HitLanes, PlacedShapesMatchTheAnalyticRecord) {
    std::mt19937 rng(20261217);
    int shapes[3] = {0, 0, 0}, scenes = 0;
    for (int n = 0; n < 60; ++n) {
        const Scene scene = randomScene(rng, 2 + n % 12);
        SceneGeometry geometry;
        geometry.build(scene);
        FastIntersector path;
        path.build(scene, geometry);
        const std::vector<TracedHit> hits = traceRandom(scene, path, rng, 400);
        for (std::size_t next = 0; next < hits.size(); next += kHitLanes) {
            const int lanes = int(std::min<std::size_t>(kHitLanes, hits.size() - next));
            RayLanes rays;
            NearestHit nearest[kHitLanes];
            for (int i = 0; i < lanes; ++i) {
                rays.set(i, hits[next + std::size_t(i)].ray);
                nearest[i] = hits[next + std::size_t(i)].hit;
            }
            HitLanes out{};
            geometry.hitRecordLanes(rays, nearest, lanes, out);
            for (int i = 0; i < lanes; ++i) {
                const int shape =
                    checkPlacedAnalytic(scene, hits[next + std::size_t(i)], out.record(i));
                shapes[std::max(shape, 0)] += shape >= 0;
            }
        }
        ++scenes;
    }
    EXPECT_EQ(scenes, 60);
    EXPECT_GT(shapes[0], 300) << "placed spheres";
    EXPECT_GT(shapes[1], 500) << "boxes";
    EXPECT_GT(shapes[2], 500) << "quadrics";
}

// The shipped scenes (meshes, heightfields and polyhedra among them) by their camera rays.
TEST(HitLanes, LanesMatchHitRecordOnShippedScenes) {
    int compared = 0, vectorShapes = 0, analytic = 0, scenes = 0;
    for (const char* name : {"whitted", "whitted2", "quadrics", "bodies", "bunny", "animated"}) {
        const Scene scene = loadScene(std::filesystem::path(SIGHTLINE_SOURCE_DIR) / "scenes" /
                                      (std::string(name) + ".json"));
        SceneGeometry geometry;
        geometry.build(scene);
        FastIntersector path;
        path.build(scene, geometry);
        const Camera camera(scene.camera, 97, 61);
        std::vector<TracedHit> hits;
        for (int y = 0; y < 61; ++y) {
            for (int x = 0; x < 97; ++x) {
                const Ray ray = camera.generateRay(x, y);
                NearestHit hit;
                if (path.intersect(ray, {0.0f, kInfinity}, hit)) {
                    hits.push_back({ray, hit});
                }
            }
        }
        EXPECT_GT(hits.size(), 500u) << name;
        compared += compareBlocks(scene, geometry, hits, vectorShapes, analytic);
        ++scenes;
    }
    EXPECT_EQ(scenes, 6);
    EXPECT_GT(compared, 6 * 500);
    EXPECT_GT(vectorShapes, 1000);
    EXPECT_GT(analytic, 1000);
}

// A lane's record among other hits, shifted to every position of the block: bit for bit the
// same.
TEST(HitLanes, ALaneDoesNotDependOnItsBlockMates) {
    std::mt19937 rng(1217);
    int checked = 0;
    for (int n = 0; n < 20; ++n) {
        const Scene scene = randomScene(rng, 8);
        SceneGeometry geometry;
        geometry.build(scene);
        FastIntersector path;
        path.build(scene, geometry);
        const std::vector<TracedHit> hits = traceRandom(scene, path, rng, 300);
        if (hits.size() < std::size_t(2 * kHitLanes)) {
            continue;
        }
        std::uniform_int_distribution<std::size_t> pick(0, hits.size() - 1);
        for (int trial = 0; trial < 20; ++trial) {
            const TracedHit& probe = hits[pick(rng)];
            HitLanes reference{};
            {
                RayLanes rays;
                rays.set(0, probe.ray);
                geometry.hitRecordLanes(rays, &probe.hit, 1, reference);
            }
            for (int lane = 0; lane < kHitLanes; ++lane) {
                RayLanes rays;
                NearestHit nearest[kHitLanes];
                const int lanes = std::uniform_int_distribution<int>(lane + 1, kHitLanes)(rng);
                for (int i = 0; i < lanes; ++i) {
                    const TracedHit& h = i == lane ? probe : hits[pick(rng)];
                    rays.set(i, h.ray);
                    nearest[i] = h.hit;
                }
                HitLanes out{};
                geometry.hitRecordLanes(rays, nearest, lanes, out);
                const float* got[] = {out.px, out.py, out.pz, out.nx, out.ny,
                                      out.nz, out.gx, out.gy, out.gz, out.t};
                const float* want[] = {reference.px, reference.py, reference.pz, reference.nx,
                                       reference.ny, reference.nz, reference.gx, reference.gy,
                                       reference.gz, reference.t};
                for (int f = 0; f < 10; ++f) {
                    EXPECT_EQ(std::bit_cast<std::uint32_t>(got[f][lane]),
                              std::bit_cast<std::uint32_t>(want[f][0]))
                        << "field " << f << " lane " << lane;
                }
                EXPECT_EQ(out.entering >> lane & 1u, reference.entering & 1u);
                EXPECT_EQ(out.object[lane], reference.object[0]);
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 2000);
}

} // namespace
} // namespace sightline

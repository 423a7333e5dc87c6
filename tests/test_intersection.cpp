// Ray–shape intersection against analytic answers: re-intersection of spawned rays at scales
// 1e-3..1e4 (pbrt's shapes test), tangent and grazing rays, rays starting inside, rays parallel
// to faces and planes; and the seed path against the fast path on random rays.
#include "core/math/RandomDirection.h"
#include "core/scene/SceneLoader.h"
#include "raytrace/FastIntersector.h"
#include "raytrace/SeedIntersector.h"
#include "raytrace/SpawnOffset.h"
#include "tests/MeshReference.h"

#include <gtest/gtest.h>

#include <random>

using namespace sightline;

namespace {

// A scene holding one object and nothing else.
Scene singleObjectScene(const Shape& shape, const Transform& renderFromObject) {
    Scene s;
    s.materials = {Material{}};
    SceneObject o;
    o.shape = shape;
    o.renderFromObject = renderFromObject;
    s.objects.push_back(o);
    return s;
}

struct Prepared {
    SceneGeometry geometry;
    FastIntersector fast;
    SeedIntersector seed;

    explicit Prepared(const Scene& scene) {
        geometry.build(scene);
        fast.build(scene, geometry);
        seed.build(scene, geometry);
    }
};

// A random similarity-plus-stretch transform at scale `scale`: non-uniform scale, rotation,
// translation by up to a few times the scale.
Transform randomTransform(std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(0.5, 2.0), t(-3.0, 3.0), deg(0, 360);
    return Transform::scale(scale * Vec3d(u(rng), u(rng), u(rng)))
        .then(Transform::rotate(randomUnitVector(rng), deg(rng)))
        .then(Transform::translate(scale * Vec3d(t(rng), t(rng), t(rng))));
}

std::vector<Shape> convexShapes() {
    QuadricShape ellipsoid;
    ellipsoid.coefficients = {1, 1.0 / 4, 1, 0, 0, 0, 0, 0, 0, -1}; // x² + y²/4 + z² = 1
    ellipsoid.bounds = {{-1.5, -2.5, -1.5}, {1.5, 2.5, 1.5}};
    return {SphereShape{{0.2, -0.1, 0.3}, 1.0}, BoxShape{{{-1, -0.5, -2}, {1, 0.5, 2}}}, ellipsoid};
}

const char* shapeName(std::size_t i) {
    static const char* names[] = {"sphere", "box", "ellipsoid quadric"};
    return names[i];
}

} // namespace

TEST(Intersection, SpawnedRaysNeverReHitTheirConvexShape) {
    // pbrt's shapes_test "reintersect": from a hit on a convex shape, rays leaving into the
    // outer hemisphere must not hit the shape again, at every scale from 1e-3 to 1e4; rays
    // spawned into the inner hemisphere must hit it (the far side).
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> logScale(-3, 4);
    const std::vector<Shape> shapes = convexShapes();
    for (std::size_t s = 0; s < shapes.size(); ++s) {
        int hits = 0, outwardFailures = 0, inwardFailures = 0;
        for (int trial = 0; trial < 1000; ++trial) {
            const double scale = std::pow(10.0, logScale(rng));
            const Scene scene = singleObjectScene(shapes[s], randomTransform(rng, scale));
            const Prepared p(scene);
            // Aim at a point inside the shape: every shape holds the ball of radius 0.25
            // around its object-space bounds centre, so every ray must hit.
            const SceneObject& object = scene.objects[0];
            const Vec3d inside =
                object.objectBounds().center() +
                0.25 * std::uniform_real_distribution<double>(0, 1)(rng) * randomUnitVector(rng);
            const Vec3d target = object.renderFromObject.point(inside);
            const Box3d wb = object.worldBounds();
            const Vec3d origin = target + randomUnitVector(rng) * (5.0 * glm::length(wb.extent()));
            const Ray ray{Vec3f(origin), Vec3f(glm::normalize(target - origin))};
            NearestHit nearest;
            if (!p.fast.intersect(ray, Interval::positive(), nearest)) {
                continue;
            }
            ++hits;
            const HitRecord hit = p.geometry.hitRecord(ray, nearest);
            for (int k = 0; k < 4; ++k) {
                Vec3f w = Vec3f(randomUnitVector(rng));
                if (glm::dot(w, hit.geometricNormal) < 0) {
                    w = -w;
                }
                const Ray out{offsetRayOrigin(hit.position, hit.geometricNormal), w};
                NearestHit again;
                const bool fastAgain = p.fast.intersect(out, Interval::positive(), again);
                const float tFast = again.t;
                const bool seedAgain = p.seed.intersect(out, Interval::positive(), again);
                if (fastAgain || seedAgain) {
                    if (outwardFailures < 5) {
                        ADD_FAILURE() << shapeName(s) << " scale " << scale << " fast " << fastAgain
                                      << " t " << tFast << " seed " << seedAgain << " t " << again.t
                                      << " cos " << glm::dot(w, hit.geometricNormal);
                    }
                    ++outwardFailures;
                }
                // Clearly inward (not grazing): must find the far side.
                if (glm::dot(w, hit.geometricNormal) > 0.1f) {
                    const Ray in{offsetRayOrigin(hit.position, -hit.geometricNormal), -w};
                    NearestHit far;
                    if (!p.fast.intersect(in, Interval::positive(), far)) {
                        ++inwardFailures;
                    }
                }
            }
        }
        EXPECT_EQ(hits, 1000) << shapeName(s);
        EXPECT_EQ(outwardFailures, 0) << shapeName(s);
        EXPECT_EQ(inwardFailures, 0) << shapeName(s);
    }
}

TEST(Intersection, RayStartingInsideHitsTheFarSide) {
    {
        const Prepared p(singleObjectScene(SphereShape{{0, 0, 0}, 2.0}, Transform()));
        NearestHit hit;
        ASSERT_TRUE(p.fast.intersect({{0.5f, 0, 0}, {1, 0, 0}}, Interval::positive(), hit));
        EXPECT_NEAR(hit.t, 1.5f, 1e-6);
        ASSERT_TRUE(p.seed.intersect({{0.5f, 0, 0}, {1, 0, 0}}, Interval::positive(), hit));
        EXPECT_NEAR(hit.t, 1.5f, 1e-6);
        const HitRecord rec = p.geometry.hitRecord({{0.5f, 0, 0}, {1, 0, 0}}, hit);
        EXPECT_FALSE(rec.entering);
        EXPECT_NEAR(rec.normal.x, -1.0f, 1e-6); // faces the ray
    }
    {
        const Prepared p(singleObjectScene(BoxShape{{{-1, -1, -1}, {1, 1, 1}}}, Transform()));
        NearestHit hit;
        ASSERT_TRUE(p.fast.intersect({{0, 0.25f, 0}, {0, 1, 0}}, Interval::positive(), hit));
        EXPECT_NEAR(hit.t, 0.75f, 1e-6);
    }
}

TEST(Intersection, TangentAndGrazingRaysAreFinite) {
    const Prepared p(singleObjectScene(SphereShape{{0, 0, 0}, 1.0}, Transform()));
    // Exactly tangent at (0, 1, 0): a hit there or a miss, never NaN.
    NearestHit hit;
    if (p.fast.intersect({{-5, 1, 0}, {1, 0, 0}}, Interval::positive(), hit)) {
        EXPECT_NEAR(hit.t, 5.0f, 1e-2);
        const HitRecord rec = p.geometry.hitRecord({{-5, 1, 0}, {1, 0, 0}}, hit);
        EXPECT_TRUE(isFinite(rec.normal));
        EXPECT_TRUE(isFinite(rec.position));
    }
    // Just inside and just outside the silhouette.
    EXPECT_TRUE(p.fast.intersect({{-5, 0.999f, 0}, {1, 0, 0}}, Interval::positive(), hit));
    EXPECT_NEAR(hit.t, 5.0f - std::sqrt(1.0f - 0.999f * 0.999f), 1e-4);
    EXPECT_FALSE(p.fast.intersect({{-5, 1.001f, 0}, {1, 0, 0}}, Interval::positive(), hit));
    EXPECT_FALSE(p.seed.intersect({{-5, 1.001f, 0}, {1, 0, 0}}, Interval::positive(), hit));
}

TEST(Intersection, RaysParallelToBoxFacesAndPlanes) {
    const Prepared box(singleObjectScene(BoxShape{{{-1, -1, -1}, {1, 1, 1}}}, Transform()));
    NearestHit hit;
    // Parallel to the x faces, inside the slab: enters through x = −1.
    ASSERT_TRUE(box.fast.intersect({{-5, 0.5f, 0}, {1, 0, 0}}, Interval::positive(), hit));
    EXPECT_FLOAT_EQ(hit.t, 4.0f);
    // Parallel and outside the y slab: misses.
    EXPECT_FALSE(box.fast.intersect({{-5, 1.5f, 0}, {1, 0, 0}}, Interval::positive(), hit));
    EXPECT_FALSE(box.seed.intersect({{-5, 1.5f, 0}, {1, 0, 0}}, Interval::positive(), hit));
    // Exactly in the plane of a face (y = 1), the slab test's 0·inf case: a hit on the edge
    // or a miss, but a finite answer.
    if (box.fast.intersect({{-5, 1, 0}, {1, 0, 0}}, Interval::positive(), hit)) {
        EXPECT_TRUE(std::isfinite(hit.t));
    }

    const Prepared plane(singleObjectScene(PlaneShape{{0, 1, 0}, 0}, Transform()));
    EXPECT_FALSE(plane.fast.intersect({{0, 1, 0}, {1, 0, 0}}, Interval::positive(), hit));
    EXPECT_FALSE(plane.seed.intersect({{0, 1, 0}, {1, 0, 0}}, Interval::positive(), hit));
    EXPECT_FALSE(plane.fast.intersect({{0, 0, 0}, {0, 0, 1}}, Interval::positive(), hit));
    ASSERT_TRUE(plane.fast.intersect({{0, 2, 0}, glm::normalize(Vec3f(1, -1, 0))},
                                     Interval::positive(), hit));
    EXPECT_NEAR(hit.t, 2.0f * std::sqrt(2.0f), 1e-5);
}

TEST(Intersection, ClippedQuadricShowsItsInside) {
    // The cylinder x² + z² = 1 clipped to |y| ≤ 1 is open at both ends: a ray down the axis
    // never meets the wall; a slanted one enters through the open top and hits the wall's
    // inside at x = 1.
    QuadricShape cylinder;
    cylinder.coefficients = {1, 0, 1, 0, 0, 0, 0, 0, 0, -1};
    cylinder.bounds = {{-1, -1, -1}, {1, 1, 1}};
    const Prepared p(singleObjectScene(cylinder, Transform()));
    NearestHit hit;
    EXPECT_FALSE(p.fast.intersect({{0, 5, 0}, {0, -1, 0}}, Interval::positive(), hit));
    const Vec3f d = glm::normalize(Vec3f(1, -2, 0));
    ASSERT_TRUE(p.fast.intersect({{0, 1.5f, 0}, d}, Interval::positive(), hit));
    // The wall hit is where x = t·d.x = 1 (at y = 1.5 − 2/1 = −0.5, inside the bounds).
    EXPECT_NEAR(hit.t, 1.0f / d.x, 1e-5);
    ASSERT_TRUE(p.seed.intersect({{0, 1.5f, 0}, d}, Interval::positive(), hit));
    EXPECT_NEAR(hit.t, 1.0f / d.x, 1e-5);
}

TEST(Intersection, SeedAndFastPathsAgreeOnRandomRays) {
    for (const char* file : {"scenes/whitted.json", "scenes/quadrics.json", "scenes/bodies.json"}) {
        // The scenes ship with the repository: a missing one fails in loadScene.
        const Scene scene = loadScene(std::filesystem::path(SIGHTLINE_SOURCE_DIR) / file);
        const Prepared p(scene);
        const Box3d extent = scene.boundedExtent();
        std::mt19937 rng(99);
        int compared = 0, mismatches = 0;
        for (int i = 0; i < 4000; ++i) {
            const RayD rayD = randomRayThrough(extent, rng);
            const Ray ray{Vec3f(rayD.origin), Vec3f(rayD.direction)};
            NearestHit a, b;
            const bool ha = p.fast.intersect(ray, Interval::positive(), a);
            const bool hb = p.seed.intersect(ray, Interval::positive(), b);
            ++compared;
            if (ha == hb && (!ha || (a.object == b.object &&
                                     std::abs(a.t - b.t) <= 1e-4f * std::max(1.0f, a.t)))) {
                continue;
            }
            // Float and double may disagree only where the answer is ill-conditioned: grazing
            // rays and hits on a clip edge.
            const NearestHit& h = ha ? a : b;
            const HitRecord rec = p.geometry.hitRecord(ray, h);
            const bool grazing = std::abs(glm::dot(rec.geometricNormal, ray.direction)) < 0.02f;
            if (!grazing) {
                ++mismatches;
                ADD_FAILURE() << file << ": ray " << i << " fast " << ha << " obj " << a.object
                              << " t " << a.t << ", seed " << hb << " obj " << b.object << " t "
                              << b.t;
            }
        }
        EXPECT_EQ(mismatches, 0) << file << " of " << compared;
    }
}

TEST(Intersection, MeshBvhAgreesWithBruteForceOverAllTriangles) {
    // A soup of random triangles; the oracle tests every triangle in double precision.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-4, 4), small(-0.6f, 0.6f);
    auto mesh = std::make_shared<TriangleMesh>();
    for (int i = 0; i < 600; ++i) {
        const Vec3f c(u(rng), u(rng), u(rng));
        for (int k = 0; k < 3; ++k) {
            mesh->positions.push_back(c + Vec3f(small(rng), small(rng), small(rng)));
        }
        mesh->triangles.push_back(
            {std::uint32_t(3 * i), std::uint32_t(3 * i + 1), std::uint32_t(3 * i + 2)});
    }
    MeshShape shape;
    shape.mesh = mesh;
    const Transform transform =
        Transform::rotate({1, 2, 3}, 25).then(Transform::translate({1, 0, 2}));
    const Scene scene = singleObjectScene(shape, transform);
    const Prepared p(scene);

    auto bruteForce = [&](const RayD& worldRay, double& tBest) {
        const Transform inv = transform.inverse();
        const Vec3d o = inv.point(worldRay.origin), d = inv.vector(worldRay.direction);
        tBest = test::nearestTriangleHit(*mesh, o, d, std::numeric_limits<double>::infinity());
        return std::isfinite(tBest);
    };
    int hits = 0, disagreements = 0;
    for (int i = 0; i < 3000; ++i) {
        const Vec3d origin = Vec3d(randomUnitVector(rng)) * 12.0;
        const Vec3d target = transform.point(Vec3d(u(rng), u(rng), u(rng)));
        const RayD rayD{origin, glm::normalize(target - origin)};
        const Ray ray{Vec3f(rayD.origin), Vec3f(rayD.direction)};
        double tRef;
        const bool ref = bruteForce(rayD, tRef);
        NearestHit fast, seed;
        const bool hf = p.fast.intersect(ray, Interval::positive(), fast);
        const bool hs = p.seed.intersect(ray, Interval::positive(), seed);
        hits += ref;
        // Rays through a shared edge or a vertex may go either way in float.
        if (hf != ref || hs != ref ||
            (ref &&
             (std::abs(fast.t - tRef) > 1e-4 * tRef || std::abs(seed.t - tRef) > 1e-4 * tRef))) {
            ++disagreements;
        }
    }
    EXPECT_GT(hits, 1000);
    EXPECT_LE(disagreements, 3) << "of 3000 rays";
}

namespace {

// Rays from above at a point over the heightfield's rectangle: the hit, moved into object
// space, must lie on y = f(x, z) within `tolerance`, on both paths.
template <typename F>
void expectHitsOnFunction(const char* function, F f, int samples, double tolerance) {
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> u(0, 1);
    const Transform transform = Transform::scale({1.5, 0.8, 1.2})
                                    .then(Transform::rotate({1, 2, 3}, 20))
                                    .then(Transform::translate({1, -2, 0.5}));
    const Scene scene =
        singleObjectScene(makeHeightfield(function, {-3, 3}, {-2, 2}, samples, samples), transform);
    const Prepared p(scene);
    const Transform inv = transform.inverse();
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
        // Inside the rectangle by a margin, from a point above it.
        const double x = -2.9 + 5.8 * u(rng), z = -1.9 + 3.8 * u(rng);
        const Vec3d target(x, f(x, z), z);
        Vec3d up = Vec3d(randomUnitVector(rng));
        up.y = std::abs(up.y) + 0.5;
        const Vec3d origin = target + 6.0 * glm::normalize(up);
        const Ray ray{Vec3f(transform.point(origin)),
                      Vec3f(transform.vector(glm::normalize(target - origin)))};
        for (const Intersector* path :
             {static_cast<const Intersector*>(&p.fast), static_cast<const Intersector*>(&p.seed)}) {
            NearestHit hit;
            if (!path->intersect(ray, Interval::positive(), hit)) {
                ADD_FAILURE() << path->name() << " missed at x " << x << " z " << z;
                continue;
            }
            ++hits;
            const HitRecord rec = p.geometry.hitRecord(ray, hit);
            const Vec3d q = inv.point(Vec3d(rec.position));
            EXPECT_NEAR(q.y, f(q.x, q.z), tolerance)
                << path->name() << " x " << q.x << " z " << q.z;
            EXPECT_TRUE(rec.entering) << "from above is from outside (+y)";
        }
    }
    EXPECT_EQ(hits, 2 * 2000);
}

} // namespace

TEST(Intersection, HeightfieldHitLiesOnTheFunction) {
    // A plane is its own triangulation: exact to float rounding.
    expectHitsOnFunction(
        "0.3*x - 0.2*z + 1", [](double x, double z) { return 0.3 * x - 0.2 * z + 1; }, 7, 2e-5);
    // A curved surface: within the linear interpolation error of a 241² grid (spacing 0.025;
    // |f''| ≤ 0.5 gives about 0.5·0.5·(2·0.025)² ≈ 6e-4).
    expectHitsOnFunction(
        "0.5*sin(x)*cos(z)", [](double x, double z) { return 0.5 * std::sin(x) * std::cos(z); },
        241, 1e-3);
}

// raytrace/SecondaryLanes.h (the secondary rays of a shading block in SoA): on random hits (unit
// directions, unit normals facing the ray, entering and leaving, indices of refraction 1.0-2.5
// and near total internal reflection), each lane of secondaryLanes equal to secondaryRay of the
// same hit bit for bit, in blocks of every length and whatever its block mates; the reflected
// and refracted directions against #40's mirror and #42's Snell law in double precision (the
// total internal reflection decision the same except within 1e-5 of its threshold), and both
// spawn origins equal to SpawnOffset.h's spawnOrigin bit for bit.
#include "core/math/RandomDirection.h"
#include "raytrace/SecondaryLanes.h"
#include "raytrace/SpawnOffset.h"

#include <gtest/gtest.h>

#include <bit>
#include <random>
#include <vector>

namespace sightline {
namespace {

struct Case {
    Vec3f d;
    HitRecord hit;
    float margin, ior;
};

std::uint32_t bits(float x) {
    return std::bit_cast<std::uint32_t>(x);
}

std::vector<Case> randomCases(std::mt19937& rng, int count) {
    std::uniform_real_distribution<double> u(-1, 1), ior(1.0, 2.5), scale(-3, 4);
    std::vector<Case> cases;
    for (int i = 0; i < count; ++i) {
        Case c;
        c.d = Vec3f(randomUnitVector(rng));
        Vec3f n = Vec3f(randomUnitVector(rng));
        if (glm::dot(n, c.d) > 0.0f) {
            n = -n; // faced to the ray, as hit records are
        }
        c.hit.normal = n;
        // The geometric normal near the shading one (meshes), or equal to it.
        c.hit.geometricNormal =
            i % 3 == 0 ? glm::normalize(n + 0.05f * Vec3f(randomUnitVector(rng))) : n;
        c.hit.position = float(std::pow(10.0, scale(rng))) * Vec3f(u(rng), u(rng), u(rng));
        c.hit.entering = i % 2 == 0;
        c.margin = i % 4 == 0 ? 0.0f : 1e-4f;
        c.ior = float(ior(rng));
        cases.push_back(c);
    }
    return cases;
}

// #40 and #42 in double precision: returns whether the ray refracts (sin²θt < 1).
bool analytic(const Case& c, Vec3d& reflected, Vec3d& refracted, double& sin2Out) {
    const Vec3d d(c.d), n(c.hit.normal);
    reflected = d - 2.0 * glm::dot(d, n) * n;
    const double eta = c.hit.entering ? 1.0 / double(c.ior) : double(c.ior);
    const double cosIn = -glm::dot(d, n);
    sin2Out = eta * eta * std::max(0.0, 1.0 - cosIn * cosIn);
    if (sin2Out >= 1.0) {
        return false;
    }
    refracted = glm::normalize(eta * d + (eta * cosIn - std::sqrt(1.0 - sin2Out)) * n);
    return true;
}

TEST(SecondaryLanes, LanesMatchOneHitAndTheAnalyticRays) {
    std::mt19937 rng(1712);
    const std::vector<Case> cases = randomCases(rng, 20000);
    const float scale = 0.5f;
    int compared = 0, refracting = 0, internal = 0;
    std::size_t next = 0;
    for (int length = 1; next < cases.size(); length = length % kHitLanes + 1) {
        const int lanes = int(std::min<std::size_t>(std::size_t(length), cases.size() - next));
        RayLanes rays{};
        HitLanes hits{};
        alignas(64) float margin[kHitLanes] = {}, ior[kHitLanes] = {};
        for (int i = 0; i < lanes; ++i) {
            const Case& c = cases[next + std::size_t(i)];
            rays.set(i, Ray{Vec3f(0.0f), c.d});
            hits.set(i, c.hit);
            margin[i] = c.margin;
            ior[i] = c.ior;
        }
        SecondaryLanes out{};
        secondaryLanes(rays, hits, margin, ior, scale, out);
        for (int i = 0; i < lanes; ++i) {
            const Case& c = cases[next + std::size_t(i)];
            const SecondaryRay want = secondaryRay(c.d, c.hit, c.margin, c.ior, scale);
            const SecondaryRay got = out.ray(i);
            ASSERT_EQ(got.refracts, want.refracts);
            for (int a = 0; a < 3; ++a) {
                EXPECT_EQ(bits(got.reflected[a]), bits(want.reflected[a]));
                EXPECT_EQ(bits(got.outer[a]), bits(want.outer[a]));
                EXPECT_EQ(bits(got.inner[a]), bits(want.inner[a]));
                if (want.refracts) {
                    EXPECT_EQ(bits(got.refracted[a]), bits(want.refracted[a]));
                }
            }
            // Independent references: the spawn origins by spawnOrigin, the directions in
            // double precision.
            const Vec3f outer = spawnOrigin(c.hit.position, c.hit.geometricNormal, c.margin, scale);
            const Vec3f inner =
                spawnOrigin(c.hit.position, -c.hit.geometricNormal, c.margin, scale);
            Vec3d reflected, refracted;
            double sin2Out = 0;
            const bool refracts = analytic(c, reflected, refracted, sin2Out);
            for (int a = 0; a < 3; ++a) {
                EXPECT_EQ(bits(got.outer[a]), bits(outer[a]));
                EXPECT_EQ(bits(got.inner[a]), bits(inner[a]));
                EXPECT_NEAR(got.reflected[a], reflected[a], 1e-6);
            }
            if (std::abs(sin2Out - 1.0) > 1e-5) {
                EXPECT_EQ(got.refracts, refracts) << "sin2 " << sin2Out;
            }
            if (got.refracts && refracts) {
                for (int a = 0; a < 3; ++a) {
                    EXPECT_NEAR(got.refracted[a], refracted[a], 1e-4);
                }
                ++refracting;
            }
            internal += !refracts;
            ++compared;
        }
        next += std::size_t(lanes);
    }
    EXPECT_EQ(compared, 20000);
    EXPECT_GT(refracting, 5000);
    EXPECT_GT(internal, 1000);
}

// A lane's rays among random block mates at every lane position: bit for bit the same.
TEST(SecondaryLanes, ALaneDoesNotDependOnItsBlockMates) {
    std::mt19937 rng(2026);
    const std::vector<Case> cases = randomCases(rng, 400);
    std::uniform_int_distribution<std::size_t> pick(0, cases.size() - 1);
    int checked = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const Case& probe = cases[pick(rng)];
        const SecondaryRay want = secondaryRay(probe.d, probe.hit, probe.margin, probe.ior, 1.0f);
        for (int lane = 0; lane < kHitLanes; ++lane) {
            RayLanes rays{};
            HitLanes hits{};
            alignas(64) float margin[kHitLanes] = {}, ior[kHitLanes] = {};
            for (int i = 0; i < kHitLanes; ++i) {
                const Case& c = i == lane ? probe : cases[pick(rng)];
                rays.set(i, Ray{Vec3f(0.0f), c.d});
                hits.set(i, c.hit);
                margin[i] = c.margin;
                ior[i] = c.ior;
            }
            SecondaryLanes out{};
            secondaryLanes(rays, hits, margin, ior, 1.0f, out);
            const SecondaryRay got = out.ray(lane);
            EXPECT_EQ(got.refracts, want.refracts);
            for (int a = 0; a < 3; ++a) {
                EXPECT_EQ(bits(got.reflected[a]), bits(want.reflected[a]));
                EXPECT_EQ(bits(got.inner[a]), bits(want.inner[a]));
                if (want.refracts) {
                    EXPECT_EQ(bits(got.refracted[a]), bits(want.refracted[a]));
                }
            }
            ++checked;
        }
    }
    EXPECT_EQ(checked, 40 * kHitLanes);
}

} // namespace
} // namespace sightline

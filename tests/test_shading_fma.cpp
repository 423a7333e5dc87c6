// core/math/Fma.h and the #37 shading functions written with it (core/shading/Shading.h)
// against an oracle built here from correctly rounded float operations that never use a fused
// instruction: products, sums, quotients and square roots of floats worked out in double and
// rounded to float once (exact, or innocuous double rounding: double has more than 2·24 + 2
// bits), and a fused multiply-add as the exact double product plus the addend with its exact
// error term (TwoSum), rounded to float once. Every case must agree bit for bit, in every
// build: the hsr lanes (hsr/LaneMath.h) rely on these very operations at -O0 as at -O3. Each
// test also counts the cases where fusing or not gives different bits, so that it would fail
// with a fused multiply-add dropped (a·b + c rounded twice) or one added.
#include "core/math/Fma.h"
#include "core/shading/Shading.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>

namespace sightline {
namespace {

// ---- The oracle: correctly rounded float operations, no fused instruction ----
// (Each result passes through a volatile double, so that the optimiser can neither narrow the
// double operation to a float one nor contract a product into a later sum.)

float mulF(float a, float b) {
    const volatile double p = double(a) * double(b); // exact in double
    return float(p);
}
float addF(float a, float b) {
    const volatile double s = double(a) + double(b); // innocuous double rounding: 53 ≥ 2·24 + 2
    return float(s);
}
float divF(float a, float b) {
    const volatile double q = double(a) / double(b);
    return float(q);
}
float sqrtF(float a) {
    const volatile double r = std::sqrt(double(a));
    return float(r);
}

// a·b + c rounded once: s = p + c in double with its exact error e (TwoSum; p = a·b exact), so
// that the exact value is s + e. Rounding s to float gives the right float unless s is exactly
// halfway between two floats and e ≠ 0: then e says which side the exact value lies on.
float fmaF(float a, float b, float c) {
    const volatile double product = double(a) * double(b);
    const double p = product, cd = c;
    const double s = p + cd;
    const double bv = s - p, av = s - bv;
    const double e = (p - av) + (cd - bv);
    const float f = float(s);
    if (e == 0.0 || double(f) == s) {
        return f;
    }
    const float other = std::nextafter(f, double(f) < s ? kInfinity : -kInfinity);
    if ((double(f) + double(other)) * 0.5 != s) {
        return f; // not a tie
    }
    const float up = std::max(f, other), down = std::min(f, other);
    return e > 0.0 ? up : down;
}

// The oracle's operations with the fused multiply-adds optionally rounded twice (fused false):
// the other form, to count the cases where the two differ.
struct Oracle {
    bool fused = true;

    float fma(float a, float b, float c) const {
        return fused ? fmaF(a, b, c) : addF(mulF(a, b), c);
    }
    float dot(const Vec3f& a, const Vec3f& b) const {
        return fma(a.z, b.z, fma(a.y, b.y, mulF(a.x, b.x)));
    }
    Vec3f normalizedOr(const Vec3f& n, const Vec3f& fallback) const {
        const float len = sqrtF(dot(n, n));
        if (!(len > 0.0f) || !std::isfinite(len)) {
            return fallback;
        }
        const float inverse = divF(1.0f, len);
        return Vec3f(mulF(n.x, inverse), mulF(n.y, inverse), mulF(n.z, inverse));
    }
    FacedNormals faceNormals(const Vec3f& outward, const Vec3f& interpolated,
                             const Vec3f& direction) const {
        FacedNormals f;
        Vec3f g = normalizedOr(outward, -direction);
        f.entering = dot(g, direction) < 0.0f;
        if (!f.entering) {
            g = -g;
        }
        f.geometricNormal = g;
        const Vec3f s = normalizedOr(interpolated, g);
        f.normal = dot(s, g) < 0.0f ? -s : s;
        return f;
    }
    std::optional<Vec3f> localTerm(const ShadingMaterial& m, const Vec3f& color,
                                   const Vec3f& normal, const Vec3f& geometric,
                                   const Vec3f& toLight, const Vec3f& view) const {
        const float cosTheta = dot(normal, toLight);
        if (cosTheta <= 0.0f || dot(geometric, toLight) <= 0.0f) {
            return std::nullopt;
        }
        const float kdCos = mulF(m.kd, cosTheta);
        Vec3f local(mulF(kdCos, color.x), mulF(kdCos, color.y), mulF(kdCos, color.z));
        if (m.ks > 0.0f) {
            const float twoCos = mulF(2.0f, cosTheta);
            const Vec3f r(fma(twoCos, normal.x, -toLight.x), fma(twoCos, normal.y, -toLight.y),
                          fma(twoCos, normal.z, -toLight.z));
            const float cosAlpha = dot(r, view);
            if (cosAlpha > 0.0f) {
                // (libm's powf on both sides: the oracle is about the arithmetic around it.)
                const float power =
                    cosAlpha > m.specularZero ? std::pow(cosAlpha, m.shininess) : 0.0f;
                const float specular = mulF(m.ks, power);
                local = Vec3f(addF(local.x, specular), addF(local.y, specular),
                              addF(local.z, specular));
            }
        }
        return local;
    }
};

bool sameBits(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}
bool sameBits(const Vec3f& a, const Vec3f& b) {
    return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.z, b.z);
}
bool sameBits(const std::optional<Vec3f>& a, const std::optional<Vec3f>& b) {
    return a.has_value() == b.has_value() && (!a || sameBits(*a, *b));
}

// A float of random sign and magnitude over 2^−12 .. 2^12.
float randomFloat(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_int_distribution<int> e(-12, 12);
    return std::ldexp(u(rng), e(rng));
}
Vec3f randomVector(std::mt19937& rng) {
    return Vec3f(randomFloat(rng), randomFloat(rng), randomFloat(rng));
}
Vec3f randomUnit(std::mt19937& rng) {
    std::normal_distribution<float> g(0.0f, 1.0f);
    for (;;) {
        const Vec3d v(g(rng), g(rng), g(rng));
        const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
        if (len > 1e-3) {
            return Vec3f(v / len);
        }
    }
}

// A unit vector at right angles to v (worked out in double, then rounded to float).
Vec3f perpendicular(const Vec3f& v, std::mt19937& rng) {
    const Vec3d w(v);
    for (;;) {
        const Vec3d t(randomVector(rng));
        const Vec3d p = t - (glm::dot(t, w) / glm::dot(w, w)) * w;
        const double len = std::sqrt(glm::dot(p, p));
        if (len > 1e-3 * std::sqrt(glm::dot(t, t))) {
            return Vec3f(p / len);
        }
    }
}

TEST(ShadingFma, TheOracleRoundsAFusedMultiplyAddOnce) {
    // Cases worked out by hand: (1 + 2^−12)² − 1 = 2^−11 + 2^−24 exactly; rounded twice, the
    // square loses its 2^−24 first and gives 2^−11.
    const float a = 1.0f + std::ldexp(1.0f, -12);
    EXPECT_EQ(fmaF(a, a, -1.0f), std::ldexp(1.0f, -11) + std::ldexp(1.0f, -24));
    EXPECT_EQ(addF(mulF(a, a), -1.0f), std::ldexp(1.0f, -11));
    // The tie 1 + 3·2^−24 (halfway between 1 + 2^−23 and 1 + 2^−22) itself: to even.
    const float c = 1.0f + std::ldexp(1.0f, -23);
    EXPECT_EQ(fmaF(std::ldexp(1.0f, -24), 1.0f, c), 1.0f + std::ldexp(1.0f, -22));
    // Just below the tie by 2^−70, which double cannot hold: (1 + 2^−23)·(1 − 2^−23)·2^−24 =
    // 2^−24 − 2^−70. Double rounds the sum to the tie, which would go up to even; the error
    // term sends it down.
    const float b = std::ldexp(1.0f - std::ldexp(1.0f, -23), -24);
    EXPECT_EQ(float(double(c) * double(b) + double(c)), 1.0f + std::ldexp(1.0f, -22));
    EXPECT_EQ(fmaF(c, b, c), c);
}

TEST(ShadingFma, HelpersAreTheCorrectlyRoundedFusedOperations) {
    std::mt19937 rng(1737);
    int cases = 0, dotDiffers = 0, addDiffers = 0, subDiffers = 0;
    for (int i = 0; i < 200000; ++i) {
        const Vec3f a = randomVector(rng), b = randomVector(rng), c = randomVector(rng);
        const float s = randomFloat(rng);
        const Oracle fused, twice{false};
        ASSERT_TRUE(sameBits(fmaDot(a, b), fused.dot(a, b))) << i;
        dotDiffers += !sameBits(fused.dot(a, b), twice.dot(a, b));
        ASSERT_TRUE(sameBits(fmaLength(a), sqrtF(fused.dot(a, a)))) << i;
        const Vec3f sum = fmaAdd(a, b, c);
        ASSERT_TRUE(
            sameBits(sum, Vec3f(fmaF(a.x, b.x, c.x), fmaF(a.y, b.y, c.y), fmaF(a.z, b.z, c.z))))
            << i;
        addDiffers += !sameBits(sum.x, addF(mulF(a.x, b.x), c.x));
        ASSERT_TRUE(sameBits(addLight(c, a, b), sum)) << i;
        const Vec3f difference = fmaSub(s, a, b);
        ASSERT_TRUE(
            sameBits(difference, Vec3f(fmaF(s, a.x, -b.x), fmaF(s, a.y, -b.y), fmaF(s, a.z, -b.z))))
            << i;
        subDiffers += !sameBits(difference.x, addF(mulF(s, a.x), -b.x));
        // unfused: the product rounded, then the sum rounded (an optimising build would fuse
        // a·b + c here without the barrier).
        ASSERT_TRUE(sameBits(unfused(a.x * b.x) + c.x, addF(mulF(a.x, b.x), c.x))) << i;
        ++cases;
    }
    EXPECT_EQ(cases, 200000);
    // The two roundings differ often enough that a dropped (or added) fusion cannot pass.
    EXPECT_GT(dotDiffers, 20000);
    EXPECT_GT(addDiffers, 10000);
    EXPECT_GT(subDiffers, 10000);
}

// Random normals, lights and views of the kind shading meets, and materials with and without
// a specular term.
ShadingMaterial randomMaterial(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    ShadingMaterial m;
    m.color = Vec3f(u(rng), u(rng), u(rng));
    m.ka = u(rng);
    m.kd = u(rng);
    m.ks = u(rng) < 0.25f ? 0.0f : u(rng);
    m.shininess = 1.0f + 200.0f * u(rng) * u(rng);
    m.specularZero = specularZeroBelow(m.shininess);
    return m;
}

TEST(ShadingFma, LocalTermIsTheFusedOperations) {
    std::mt19937 rng(3740);
    int cases = 0, lit = 0, specular = 0, differs = 0, litDiffers = 0;
    const Oracle fused, twice{false};
    for (int i = 0; i < 100000; ++i) {
        const ShadingMaterial m = randomMaterial(rng);
        const Vec3f normal =
            fused.normalizedOr(randomUnit(rng) + 0.3f * randomUnit(rng), Vec3f(0, 1, 0));
        const Vec3f geometric =
            i % 2 ? normal : fused.normalizedOr(normal + 0.2f * randomUnit(rng), normal);
        // Some lights grazing the surface by one normal or the other (to float rounding),
        // where the tests n·L > 0 and g·L > 0 depend on the last bits of their dot products.
        const Vec3f toLight = i % 5 == 3   ? perpendicular(normal, rng)
                              : i % 5 == 4 ? perpendicular(geometric, rng)
                                           : randomUnit(rng);
        // Views mostly on the normal's side, so that highlights occur.
        const Vec3f view = fused.normalizedOr(randomUnit(rng) + 1.5f * normal, normal);
        const std::optional<Vec3f> got = localTerm(m, m.color, normal, geometric, toLight, view);
        const std::optional<Vec3f> want =
            fused.localTerm(m, m.color, normal, geometric, toLight, view);
        ASSERT_TRUE(sameBits(got, want)) << i;
        const std::optional<Vec3f> other =
            twice.localTerm(m, m.color, normal, geometric, toLight, view);
        differs += !sameBits(want, other);
        litDiffers += want.has_value() != other.has_value();
        lit += want.has_value();
        // A specular term was added: the red channel is above the diffuse product.
        specular +=
            want.has_value() && want->x > mulF(mulF(m.kd, fused.dot(normal, toLight)), m.color.x);
        ++cases;
    }
    EXPECT_EQ(cases, 100000);
    EXPECT_GT(lit, 30000);
    EXPECT_GT(specular, 6000);
    EXPECT_GT(differs, 15000);
    EXPECT_GT(litDiffers, 4000);
}

TEST(ShadingFma, NormalisingAndFacingAreTheFusedOperations) {
    std::mt19937 rng(3741);
    int cases = 0, fallbacks = 0, flipped = 0, differs = 0, enteringDiffers = 0, sideDiffers = 0;
    const Oracle fused, twice{false};
    for (int i = 0; i < 100000; ++i) {
        Vec3f outward = randomVector(rng), interpolated = outward + 0.5f * randomVector(rng);
        Vec3f direction = fused.normalizedOr(randomVector(rng), Vec3f(0, 0, 1));
        // A quarter of the cases grazing: the direction or the interpolated normal at right
        // angles to the outward normal (to float rounding), where the facing tests' signs
        // depend on the last bits of their dot products.
        if (i % 4 == 2) {
            direction = perpendicular(outward, rng);
        } else if (i % 4 == 3) {
            interpolated = perpendicular(outward, rng);
        }
        // Now and then a zero normal: the fallbacks.
        if (i % 50 == 0) {
            outward = Vec3f(0);
        } else if (i % 50 == 1) {
            interpolated = Vec3f(0);
        }
        const Vec3f fallback = randomUnit(rng);
        ASSERT_TRUE(
            sameBits(normalizedOr(outward, fallback), fused.normalizedOr(outward, fallback)))
            << i;
        fallbacks += sameBits(fused.normalizedOr(outward, fallback), fallback);
        const FacedNormals got = faceNormals(outward, interpolated, direction);
        const FacedNormals want = fused.faceNormals(outward, interpolated, direction);
        ASSERT_TRUE(sameBits(got.normal, want.normal)) << i;
        ASSERT_TRUE(sameBits(got.geometricNormal, want.geometricNormal)) << i;
        ASSERT_EQ(got.entering, want.entering) << i;
        // The overload without an interpolated normal: the geometric one is the shading one.
        const FacedNormals flat = faceNormals(outward, direction);
        ASSERT_TRUE(sameBits(flat.geometricNormal, want.geometricNormal)) << i;
        ASSERT_TRUE(sameBits(flat.normal, want.geometricNormal)) << i;
        flipped += !want.entering;
        const FacedNormals other = twice.faceNormals(outward, interpolated, direction);
        differs += !sameBits(want.normal, other.normal);
        enteringDiffers += want.entering != other.entering;
        sideDiffers += sameBits(want.geometricNormal, other.geometricNormal) &&
                       sameBits(want.normal, -other.normal);
        ++cases;
    }
    EXPECT_EQ(cases, 100000);
    EXPECT_GT(fallbacks, 1000);
    EXPECT_GT(flipped, 30000);
    EXPECT_GT(differs, 8000);
    EXPECT_GT(enteringDiffers, 2000);
    EXPECT_GT(sideDiffers, 2000);
}

} // namespace
} // namespace sightline

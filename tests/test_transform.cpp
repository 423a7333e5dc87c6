// Transforms against closed forms (#21): rotations, order of composition, inverses, normals.
#include "core/math/Transform.h"

#include <gtest/gtest.h>

#include <random>

using namespace sightline;

namespace {

void expectNear(const Vec3d& a, const Vec3d& b, double tol = 1e-12) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

} // namespace

TEST(Transform, RightHandedRotations) {
    expectNear(Transform::rotate({0, 0, 1}, 90).point({1, 0, 0}), {0, 1, 0});
    expectNear(Transform::rotate({0, 1, 0}, 90).point({1, 0, 0}), {0, 0, -1});
    expectNear(Transform::rotate({1, 0, 0}, 90).point({0, 1, 0}), {0, 0, 1});
    // The axis need not be unit length; 120° about (1, 1, 1) cycles the axes.
    expectNear(Transform::rotate({2, 2, 2}, 120).point({1, 0, 0}), {0, 1, 0});
}

TEST(Transform, CompositionFollowsTheListOrder) {
    const Transform s = Transform::scale({2, 2, 2});
    const Transform t = Transform::translate({1, 0, 0});
    // Scale first, then translate: (1,0,0) → (2,0,0) → (3,0,0).
    expectNear(s.then(t).point({1, 0, 0}), {3, 0, 0});
    // Translate first, then scale: (1,0,0) → (2,0,0) → (4,0,0).
    expectNear(t.then(s).point({1, 0, 0}), {4, 0, 0});
    expectNear((t * s).point({1, 0, 0}), {3, 0, 0});
}

TEST(Transform, AboutAPoint) {
    expectNear(Transform::rotateAbout({1, 0, 0}, {0, 0, 1}, 90).point({2, 0, 0}), {1, 1, 0});
    expectNear(Transform::scaleAbout({1, 1, 1}, {2, 2, 2}).point({2, 2, 2}), {3, 3, 3});
    expectNear(Transform::scaleAbout({1, 1, 1}, {2, 2, 2}).point({1, 1, 1}), {1, 1, 1});
}

TEST(Transform, InverseUndoesRandomCompositions) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int k = 0; k < 100; ++k) {
        Transform t = Transform::scale({u(rng) + 3.5, u(rng) + 3.5, -(u(rng) + 3.5)})
                          .then(Transform::rotate({u(rng), u(rng), u(rng) + 0.01}, u(rng) * 60))
                          .then(Transform::translate({u(rng), u(rng), u(rng)}));
        const Vec3d p(u(rng), u(rng), u(rng));
        expectNear(t.inverse().point(t.point(p)), p, 1e-12);
        expectNear(t.point(t.inverse().point(p)), p, 1e-12);
        // The stored inverse is the matrix inverse.
        const Mat4d product = t.matrix() * t.inverseMatrix();
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) {
                EXPECT_NEAR(product[c][r], c == r ? 1.0 : 0.0, 1e-12);
            }
        }
    }
}

TEST(Transform, NormalsStayPerpendicularUnderNonUniformScale) {
    // The plane x + y = 0 has normal (1, 1, 0) and tangent (1, −1, 0). After scaling y by 2,
    // the tangent becomes (1, −2, 0) and the normal must be ∝ (2, 1, 0), not (1, 2, 0).
    const Transform t = Transform::scale({1, 2, 1}).then(Transform::rotate({0, 0, 1}, 30));
    const Vec3d n = t.normal({1, 1, 0});
    const Vec3d tangent = t.vector({1, -1, 0});
    EXPECT_NEAR(glm::dot(n, tangent), 0.0, 1e-12);
    expectNear(glm::normalize(Transform::scale({1, 2, 1}).normal({1, 1, 0})),
               glm::normalize(Vec3d(2, 1, 0)));
}

TEST(Transform, VectorsIgnoreTranslation) {
    const Transform t = Transform::translate({5, 6, 7});
    expectNear(t.vector({1, 2, 3}), {1, 2, 3});
    expectNear(t.point({1, 2, 3}), {6, 8, 10});
}

TEST(Transform, MaxStretchIsTheSpectralNorm) {
    EXPECT_NEAR(Transform().maxStretch(), 1.0, 1e-12);
    EXPECT_NEAR(Transform::scale({1, 3, 2}).then(Transform::rotate({1, 2, 3}, 40)).maxStretch(),
                3.0, 1e-9);
    EXPECT_NEAR(Transform::scale({-0.5, 0.25, 0.1}).maxStretch(), 0.5, 1e-12);
    // A shear's largest singular value: for [[1, 1], [0, 1]] it is the golden ratio.
    const Mat4d shear{{1, 0, 0, 0}, {1, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    EXPECT_NEAR(Transform(shear, glm::inverse(shear)).maxStretch(), (1 + std::sqrt(5.0)) / 2, 1e-9);
}

TEST(Transform, BoxOfRotatedBox) {
    const Box3d unit{{-1, -1, -1}, {1, 1, 1}};
    const Box3d b = Transform::rotate({0, 0, 1}, 45).box(unit);
    expectNear(b.max, {std::sqrt(2.0), std::sqrt(2.0), 1});
    expectNear(b.min, {-std::sqrt(2.0), -std::sqrt(2.0), -1});
}

// Random triangle soups for the Z-buffer tests (tests/test_hsr_zbuffer_fast.cpp,
// tests/test_hsr_zbuffer_depth.cpp).
#pragma once

#include "core/scene/Scene.h"

#include <cstdint>
#include <memory>
#include <random>
#include <utility>

namespace sightline::test {

// A soup of `count` random triangles: centres in [−1, 1]³, vertices up to `spread` from the
// centre, seen from (0, 0, −eyeDistance). With a spread larger than eyeDistance many
// triangles pass through the near plane and around the eye. With `twinEvery` = n > 0, every
// n-th triangle is followed by its exact twin (the same three vertices), which pins the rule
// for equal depths; the other triangles are the same as without twins.
inline Scene triangleSoup(int count, double spread, double eyeDistance, int width, int height,
                          std::uint32_t seed, int twinEvery = 0) {
    Scene s;
    s.width = width;
    s.height = height;
    s.camera.eye = {0, 0, -eyeDistance};
    s.camera.lookAt = {0, 0, 0};
    s.camera.fovY = 50;
    s.lights.push_back({Vec3d(-3, 5, -6), Vec3d(1)});
    s.materials.push_back(Material{});
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> pos(-1, 1);
    auto mesh = std::make_shared<TriangleMesh>();
    for (int i = 0; i < count; ++i) {
        const Vec3d c(pos(rng), pos(rng), pos(rng));
        const auto base = std::uint32_t(mesh->positions.size());
        for (int v = 0; v < 3; ++v) {
            mesh->positions.push_back(Vec3f(c + spread * Vec3d(pos(rng), pos(rng), pos(rng))));
        }
        mesh->triangles.push_back({base, base + 1, base + 2});
        if (twinEvery > 0 && i % twinEvery == 0) {
            mesh->triangles.push_back({base, base + 1, base + 2});
        }
    }
    SceneObject o;
    o.shape = MeshShape{mesh, "soup", false};
    s.objects.push_back(std::move(o));
    return s;
}

} // namespace sightline::test

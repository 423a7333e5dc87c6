// The shared vertices' records (hsr/SharedVertexColors.h) lit every frame in SIMD lanes and one
// vertex at a time, against the per-corner reference lightCorner (the scalar calls of #37/#38
// for one corner) bit for bit, on random meshes with shared corners: both sides of the
// surfaces seen, lights behind faces and grazing them (the face's own test dropping a light
// the vertex normal keeps), zero vertex and face normals, a checker material (never shared),
// the eye and a light exactly at vertices (the normalisations' fallbacks), 1–16 lights, any
// partition of the vertices; more than 16 lights share nothing. The vertex count against a
// brute-force count of the distinct (position, normal, material) triples.
#include "hsr/CornerLighting.h"
#include "hsr/SharedVertexColors.h"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstring>
#include <random>
#include <set>

namespace sightline {
namespace {

bool sameBits(const Vec3f& a, const Vec3f& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Lights (one of them, with `lightAt`, exactly at *lightAt), three materials: specular,
// matte, checker.
Scene randomShadingScene(std::mt19937& rng, int lights, const Vec3f* lightAt) {
    std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
    Scene s;
    s.ambient = Vec3d(0.2 + 0.3 * pos(rng), 0.3 * pos(rng), 0.4 * pos(rng));
    for (int l = 0; l < lights; ++l) {
        s.lights.push_back({Vec3d(5 * u(rng), 5 * u(rng), 5 * u(rng)),
                            Vec3d(0.2 + pos(rng), 0.2 + pos(rng), 0.2 + pos(rng))});
    }
    if (lightAt != nullptr) {
        s.lights[0].position = Vec3d(*lightAt);
    }
    for (int k = 0; k < 3; ++k) {
        Material m;
        m.color = Vec3d(pos(rng), pos(rng), pos(rng));
        m.ka = 0.05 + 0.3 * pos(rng);
        m.kd = 0.2 + 0.8 * pos(rng);
        m.ks = k == 1 ? 0.0 : 0.1 + 0.8 * pos(rng);
        m.shininess = 1 + 300 * pos(rng) * pos(rng);
        if (k == 2) {
            m.pattern = CheckerPattern{{Vec3d(0.9, 0.9, 0.9), Vec3d(0.1, 0.2, 0.1)}, 0.7};
        }
        s.materials.push_back(m);
    }
    return s;
}

Vec3f randomDirection(std::mt19937& rng, float length) {
    std::normal_distribution<float> g(0, 1);
    const Vec3f d(g(rng), g(rng), g(rng));
    return d * (length / glm::length(d));
}

// A bumpy n × n grid of shared vertices (random normals near the surface's, some across it,
// some zero), two triangles per cell, some of them flipped, with random materials per patch.
std::vector<SceneTriangle> randomMesh(std::mt19937& rng, int n) {
    std::uniform_real_distribution<float> u(-1, 1), pos(0, 1);
    std::vector<Vec3f> position(std::size_t(n * n)), normal(std::size_t(n * n));
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const std::size_t v = std::size_t(j * n + i);
            position[v] = Vec3f(4.0f * float(i) / float(n - 1) - 2.0f, 0.6f * u(rng),
                                4.0f * float(j) / float(n - 1) - 2.0f);
            const float kind = pos(rng);
            normal[v] = kind < 0.03f ? Vec3f(0)
                        : kind < 0.15f
                            ? randomDirection(rng, 1.0f)
                            : glm::normalize(Vec3f(0, 1, 0) + randomDirection(rng, 0.7f));
        }
    }
    std::vector<SceneTriangle> triangles;
    for (int j = 0; j + 1 < n; ++j) {
        for (int i = 0; i + 1 < n; ++i) {
            const std::size_t a = std::size_t(j * n + i), b = a + 1, c = a + std::size_t(n),
                              d = c + 1;
            const int material = (i / 3 + j / 3) % 5 == 0 ? 2 : ((i / 4 + j / 2) % 2);
            for (const std::array<std::size_t, 3>& corner :
                 {std::array<std::size_t, 3>{a, c, b}, std::array<std::size_t, 3>{b, c, d}}) {
                SceneTriangle t;
                for (int k = 0; k < 3; ++k) {
                    t.position[k] = position[corner[std::size_t(k)]];
                    t.normal[k] = normal[corner[std::size_t(k)]];
                }
                t.faceNormal = glm::normalize(
                    glm::cross(t.position[1] - t.position[0], t.position[2] - t.position[0]));
                const float kind = pos(rng);
                if (kind < 0.02f) {
                    t.faceNormal = Vec3f(0); // degenerate: never shared
                } else if (kind < 0.1f) {
                    t.faceNormal = -t.faceNormal; // seen from its other side
                }
                t.objectId = 1;
                t.material = material;
                triangles.push_back(t);
            }
        }
    }
    return triangles;
}

// The distinct (position bits, normal bits, material) triples of the corners prepare() may
// share: not checker, a face normal and a vertex normal.
std::size_t distinctShareable(const std::vector<SceneTriangle>& triangles, const Scene& scene) {
    std::set<std::array<std::uint32_t, 7>> seen;
    for (const SceneTriangle& t : triangles) {
        if (scene.materials[std::size_t(t.material)].pattern || t.faceNormal == Vec3f(0)) {
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            if (t.normal[k] == Vec3f(0)) {
                continue;
            }
            std::array<std::uint32_t, 7> key;
            std::memcpy(key.data(), &t.position[k], 12);
            std::memcpy(key.data() + 3, &t.normal[k], 12);
            key[6] = std::uint32_t(t.material);
            seen.insert(key);
        }
    }
    return seen.size();
}

// One round of the lanes' tests: a random mesh of 10–16 triangles, a scene of 1–5 lights (16
// every eighth round) and an eye; round % 5 == 1 puts a light at a vertex, == 2 the eye there.
struct RandomRound {
    RandomRound(std::mt19937& rng, int round)
        : triangles(randomMesh(rng, 10 + round % 7)),
          vertex(triangles[std::size_t(round) % triangles.size()].position[1]),
          scene(randomShadingScene(rng, round % 8 == 7 ? 16 : 1 + round % 5,
                                   round % 5 == 1 ? &vertex : nullptr)),
          shading(scene), eye(round % 5 == 2 ? Vec3d(vertex) : randomEye(rng)) {}
    RandomRound(const RandomRound&) = delete; // shading refers to scene

    static Vec3d randomEye(std::mt19937& rng) {
        std::uniform_real_distribution<float> u(-1, 1);
        return Vec3d(Vec3f(5 * u(rng), 3 * u(rng), 5 * u(rng) - 2));
    }

    const std::vector<SceneTriangle> triangles;
    const Vec3f vertex;
    const Scene scene;
    const SceneShading shading;
    const Vec3d eye;
};

TEST(HsrSharedVertexLanes, RecordsGiveLightCornerBitForBit) {
    std::mt19937 rng(3840);
    std::uniform_real_distribution<float> pos(0, 1);
    std::size_t compared = 0, grazing = 0, backSide = 0, specular = 0, fallbacks = 0;
    std::size_t checkers = 0, rounds = 0;
    for (int round = 0; round < 160; ++round) {
        const RandomRound r(rng, round);
        const std::vector<SceneTriangle>& triangles = r.triangles;
        const Scene& scene = r.scene;
        const SceneShading& shading = r.shading;
        const Vec3d& eye = r.eye;
        SharedVertexColors lanes, scalar;
        lanes.prepare(triangles, shading, true);
        scalar.prepare(triangles, shading, true);
        ASSERT_TRUE(lanes.active()) << round;
        const std::size_t count = lanes.vertexCount();
        EXPECT_EQ(count, distinctShareable(triangles, scene)) << round;
        EXPECT_EQ(scalar.light(0, std::uint32_t(count), eye, shading, false), count);
        // The lanes over a random partition (ranges not aligned to 16).
        std::size_t lit = 0;
        for (std::uint32_t begin = 0; begin < count;) {
            const std::uint32_t end = std::min<std::uint32_t>(
                std::uint32_t(count), begin + 1 + std::uint32_t(pos(rng) * 70));
            lit += lanes.light(begin, end, eye, shading, true);
            begin = end;
        }
        EXPECT_EQ(lit, count);
        for (std::uint32_t t = 0; t < triangles.size(); ++t) {
            const SceneTriangle& tri = triangles[t];
            const ShadingMaterial& m = shading.materials()[std::size_t(tri.material)];
            Vec3f fromLanes[3], fromScalar[3];
            const unsigned doneLanes = lanes.triangleColors(t, tri.faceNormal, shading, fromLanes);
            const unsigned doneScalar =
                scalar.triangleColors(t, tri.faceNormal, shading, fromScalar);
            EXPECT_EQ(doneLanes, doneScalar) << round << " " << t;
            for (int k = 0; k < 3; ++k) {
                Vec3f one;
                EXPECT_EQ(lanes.cornerColor(t, k, tri.faceNormal, shading, one),
                          (doneLanes >> k & 1) != 0);
                if ((doneLanes >> k & 1) == 0) {
                    checkers += m.checker ? 1 : 0;
                    fallbacks +=
                        !m.checker && tri.faceNormal != Vec3f(0) && tri.normal[k] != Vec3f(0) ? 1
                                                                                              : 0;
                    continue;
                }
                EXPECT_FALSE(m.checker);
                EXPECT_TRUE(sameBits(one, fromLanes[k]));
                const Vec3f expected =
                    lightCorner(m, shading, tri.position[k], tri.faceNormal, tri.normal[k], eye);
                EXPECT_TRUE(sameBits(fromLanes[k], expected))
                    << round << " " << t << " " << k << ": " << fromLanes[k].x << " " << expected.x;
                EXPECT_TRUE(sameBits(fromScalar[k], expected)) << round << " " << t << " " << k;
                ++compared;
                specular += m.ks > 0 ? 1 : 0;
                // What the corner exercised, found the per-corner way: the shading normal
                // turned to the back of the vertex normal, a light the shading normal keeps
                // and the face's own test drops.
                const Vec3f dir = glm::normalize(Vec3f(Vec3d(tri.position[k]) - eye));
                const FacedNormals n = faceNormals(tri.faceNormal, tri.normal[k], dir);
                backSide += glm::dot(n.normal, tri.normal[k]) < 0 ? 1 : 0;
                for (const ShadingLight& light : shading.lights()) {
                    const Vec3f toLight = glm::normalize(light.position - tri.position[k]);
                    grazing +=
                        glm::dot(n.normal, toLight) > 0 && glm::dot(n.geometricNormal, toLight) <= 0
                            ? 1
                            : 0;
                }
            }
        }
        ++rounds;
    }
    EXPECT_EQ(rounds, 160u);
    EXPECT_GT(compared, 60000u);
    EXPECT_GT(specular, 30000u);
    EXPECT_GT(backSide, 15000u);
    EXPECT_GT(grazing, 3000u);
    EXPECT_GT(checkers, 5000u);
    EXPECT_GT(fallbacks, 20u); // the corners at the eye or at a light
}

// chunkColors (16 triangles per corner index in lanes) on random chunks of 1–16 triangles in
// random order, repeats included: each corner it colours against lightCorner bit for bit, the
// corners it leaves against those triangleColors leaves, and the scalar chunk form likewise.
TEST(HsrSharedVertexLanes, ChunkColorsGiveLightCornerBitForBit) {
    std::mt19937 rng(9127);
    std::uniform_real_distribution<float> pos(0, 1);
    std::size_t compared = 0, left = 0, grazing = 0, partialChunks = 0;
    for (int round = 0; round < 60; ++round) {
        const RandomRound r(rng, round);
        const std::vector<SceneTriangle>& triangles = r.triangles;
        const SceneShading& shading = r.shading;
        const Vec3d& eye = r.eye;
        SharedVertexColors shared;
        shared.prepare(triangles, shading, true);
        ASSERT_TRUE(shared.active()) << round;
        shared.light(0, std::uint32_t(shared.vertexCount()), eye, shading, true);
        std::uniform_int_distribution<std::uint32_t> pick(0, std::uint32_t(triangles.size() - 1));
        for (int chunk = 0; chunk < 200; ++chunk) {
            const int n = 1 + int(pos(rng) * 16.0f) % 16;
            std::uint32_t t[16];
            for (int i = 0; i < n; ++i) {
                t[i] = pick(rng);
            }
            Vec3f fromLanes[16][3], fromScalar[16][3];
            std::uint16_t doneLanes[3], doneScalar[3];
            shared.chunkColors(t, n, triangles.data(), shading, fromLanes, doneLanes);
            shared.chunkColorsScalar(t, n, triangles.data(), shading, fromScalar, doneScalar);
            bool anyGrazing = false;
            for (int i = 0; i < n; ++i) {
                const SceneTriangle& tri = triangles[t[i]];
                const ShadingMaterial& m = shading.materials()[std::size_t(tri.material)];
                Vec3f one[3];
                const unsigned bits = shared.triangleColors(t[i], tri.faceNormal, shading, one);
                for (int k = 0; k < 3; ++k) {
                    const bool done = (doneLanes[k] >> i & 1) != 0;
                    EXPECT_EQ(done, (bits >> k & 1) != 0) << round << " " << t[i] << " " << k;
                    EXPECT_EQ(done, (doneScalar[k] >> i & 1) != 0);
                    if (!done) {
                        ++left;
                        continue;
                    }
                    const Vec3f expected = lightCorner(m, shading, tri.position[k], tri.faceNormal,
                                                       tri.normal[k], eye);
                    EXPECT_TRUE(sameBits(fromLanes[i][k], expected))
                        << round << " " << t[i] << " " << k << ": " << fromLanes[i][k].x << " "
                        << expected.x;
                    EXPECT_TRUE(sameBits(fromScalar[i][k], expected));
                    ++compared;
                    const Vec3f dir = glm::normalize(Vec3f(Vec3d(tri.position[k]) - eye));
                    const FacedNormals f = faceNormals(tri.faceNormal, tri.normal[k], dir);
                    for (const ShadingLight& light : shading.lights()) {
                        const Vec3f toLight = glm::normalize(light.position - tri.position[k]);
                        if (glm::dot(f.normal, toLight) > 0 &&
                            glm::dot(f.geometricNormal, toLight) <= 0) {
                            ++grazing;
                            anyGrazing = true;
                        }
                    }
                }
            }
            partialChunks += anyGrazing ? 1 : 0;
        }
    }
    EXPECT_GT(compared, 200000u);
    EXPECT_GT(left, 20000u);   // checkers, zero normals, fallbacks
    EXPECT_GT(grazing, 8000u); // corners the face's own test drops a kept light of
    EXPECT_GT(partialChunks, 2000u);
}

TEST(HsrSharedVertexLanes, MoreThanSixteenLightsOrOnlyCheckersShareNothing) {
    std::mt19937 rng(17);
    std::vector<SceneTriangle> triangles = randomMesh(rng, 8);
    SharedVertexColors shared;
    const Scene many = randomShadingScene(rng, 17, nullptr);
    shared.prepare(triangles, SceneShading(many), true);
    EXPECT_FALSE(shared.active());
    const Scene few = randomShadingScene(rng, 16, nullptr);
    shared.prepare(triangles, SceneShading(few), true);
    EXPECT_TRUE(shared.active());
    shared.prepare(triangles, SceneShading(few), false);
    EXPECT_FALSE(shared.active());
    for (SceneTriangle& t : triangles) {
        t.material = 2; // the checker
    }
    shared.prepare(triangles, SceneShading(few), true);
    EXPECT_FALSE(shared.active());
}

} // namespace
} // namespace sightline

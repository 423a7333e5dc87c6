// The scene triangles' spatial storage order (hsr/SpatialOrder.h): mortonCode against a
// bit-by-bit interleave of the cells computed here, and spatialOrder against its definition
// (a permutation; each object's triangles together, objects in order of first appearance; within
// an object the Morton codes of the centroids non-decreasing, ties in scene order), on random
// scenes of interleaved objects, plus a property an order along a curve must have: the
// triangles of a small box of space fall into few runs of storage.
#include "hsr/SpatialOrder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <vector>

namespace sightline {
namespace {

// The cell of x in [lo, lo + size) at 1024 cells, clamped, computed in double.
std::uint32_t cellOf(double x, double lo, double size) {
    const double c = std::floor((x - lo) / size * 1024.0);
    return std::uint32_t(std::clamp(c, 0.0, 1023.0));
}

// Bit b of axis a goes to bit 3·b + a.
std::uint32_t interleave(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    std::uint32_t code = 0;
    for (int b = 0; b < 10; ++b) {
        code |=
            (x >> b & 1u) << (3 * b) | (y >> b & 1u) << (3 * b + 1) | (z >> b & 1u) << (3 * b + 2);
    }
    return code;
}

TEST(HsrSpatialOrder, MortonCodeInterleavesTheCellsBitByBit) {
    std::mt19937 rng(1913);
    std::uniform_real_distribution<float> coordinate(-3.0f, 5.0f);
    const Vec3f lo(-1.0f, 0.0f, 0.5f), size(2.0f, 3.0f, 1.5f);
    int clamped = 0;
    for (int i = 0; i < 100000; ++i) {
        const Vec3f p(coordinate(rng), coordinate(rng), coordinate(rng));
        const std::uint32_t x = cellOf(p.x, lo.x, size.x), y = cellOf(p.y, lo.y, size.y),
                            z = cellOf(p.z, lo.z, size.z);
        // Points within float rounding of a cell boundary may fall either side: skip them.
        const auto nearEdge = [](double v, double l, double s) {
            const double f = (v - l) / s * 1024.0;
            return std::abs(f - std::round(f)) < 1e-3;
        };
        if (nearEdge(p.x, lo.x, size.x) || nearEdge(p.y, lo.y, size.y) ||
            nearEdge(p.z, lo.z, size.z)) {
            continue;
        }
        clamped += (x == 0 || x == 1023) ? 1 : 0;
        ASSERT_EQ(mortonCode(p, lo, size), interleave(x, y, z)) << p.x << " " << p.y << " " << p.z;
    }
    EXPECT_GT(clamped, 10000);
    // The corners of the box.
    EXPECT_EQ(mortonCode(lo, lo, size), 0u);
    EXPECT_EQ(mortonCode(lo + size, lo, size), (1u << 30) - 1u);
    // A flat box (zero size on an axis) puts every point in cell 0 of that axis.
    EXPECT_EQ(
        mortonCode(Vec3f(0.25f, 7.0f, 1.0f), Vec3f(0.0f, 7.0f, 0.0f), Vec3f(1.0f, 0.0f, 2.0f)),
        interleave(256, 0, 512));
}

TEST(HsrSpatialOrder, ObjectsStayTogetherAndEachFollowsItsMortonCodes) {
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::size_t triangles = 0, ties = 0;
    for (int round = 0; round < 40; ++round) {
        const int objects = 1 + round % 5;
        const std::size_t n = std::size_t(round == 0 ? 1 : 200 + 97 * round);
        std::vector<SceneTriangle> scene(n);
        for (std::size_t t = 0; t < n; ++t) {
            SceneTriangle& tri = scene[t];
            // Objects interleaved in the scene's order, each in its own box.
            tri.objectId = std::uint32_t(1 + (t * 7 + t / 3) % std::size_t(objects));
            const Vec3f offset(float(tri.objectId) * 10.0f, 0.0f, -float(tri.objectId));
            const Vec3f c = offset + Vec3f(unit(rng), unit(rng), unit(rng)) * 4.0f;
            for (int k = 0; k < 3; ++k) {
                tri.position[k] = c + Vec3f(unit(rng), unit(rng), unit(rng)) * 0.05f;
            }
            if (t % 11 == 5 && t > 0) {
                scene[t] = scene[t - 1]; // a duplicate: equal codes, scene order must decide
                scene[t].objectId = scene[t - 1].objectId;
            }
        }
        const std::vector<std::uint32_t> order = spatialOrder(scene);
        ASSERT_EQ(order.size(), n);
        std::vector<std::uint32_t> sorted = order;
        std::sort(sorted.begin(), sorted.end());
        for (std::size_t i = 0; i < n; ++i) {
            ASSERT_EQ(sorted[i], i) << "not a permutation";
        }
        // The objects' order of first appearance, and each one's centroid box.
        std::map<std::uint32_t, int> rank;
        std::map<std::uint32_t, std::pair<Vec3f, Vec3f>> box;
        for (const SceneTriangle& tri : scene) {
            const Vec3f c = (tri.position[0] + tri.position[1] + tri.position[2]) / 3.0f;
            if (rank.try_emplace(tri.objectId, int(rank.size())).second) {
                box[tri.objectId] = {c, c};
            }
            box[tri.objectId].first = glm::min(box[tri.objectId].first, c);
            box[tri.objectId].second = glm::max(box[tri.objectId].second, c);
        }
        const auto code = [&](std::uint32_t t) {
            const SceneTriangle& tri = scene[t];
            const Vec3f c = (tri.position[0] + tri.position[1] + tri.position[2]) / 3.0f;
            const auto& b = box[tri.objectId];
            return mortonCode(c, b.first, b.second - b.first);
        };
        for (std::size_t slot = 1; slot < n; ++slot) {
            const std::uint32_t a = order[slot - 1], b = order[slot];
            const int ra = rank[scene[a].objectId], rb = rank[scene[b].objectId];
            ASSERT_LE(ra, rb) << "objects not in order of first appearance";
            if (ra == rb) {
                ASSERT_LE(code(a), code(b)) << "Morton codes out of order";
                if (code(a) == code(b)) {
                    ASSERT_LT(a, b) << "a tie not in scene order";
                    ++ties;
                }
            }
        }
        triangles += n;
    }
    EXPECT_GT(triangles, 80000u);
    EXPECT_GT(ties, 5000u);
}

TEST(HsrSpatialOrder, ASmallBoxOfSpaceFallsIntoFewRunsOfStorage) {
    // 64 × 64 × 4 triangles on a grid, stored in a scattered scene order; the 16 × 16 × 4 of a
    // corner box of the grid take 4 · 256 slots, which a curve through space visits in a few
    // runs (a Morton curve exactly one: the box is an aligned quadrant of a quadrant).
    std::vector<SceneTriangle> scene;
    for (int i = 0; i < 64 * 64 * 4; ++i) {
        const int cell = (i * 2654435761u) % (64 * 64 * 4); // a scattered permutation
        SceneTriangle tri{};
        tri.objectId = 1;
        const Vec3f c(float(cell % 64), float(cell / 64 % 64), float(cell / 4096));
        for (int k = 0; k < 3; ++k) {
            tri.position[k] = c;
        }
        scene.push_back(tri);
    }
    const std::vector<std::uint32_t> order = spatialOrder(scene);
    int runs = 0, inside = 0;
    bool was = false;
    for (const std::uint32_t t : order) {
        const Vec3f c = scene[t].position[0];
        const bool in = c.x < 16.0f && c.y < 16.0f;
        inside += in ? 1 : 0;
        runs += in && !was ? 1 : 0;
        was = in;
    }
    EXPECT_EQ(inside, 16 * 16 * 4);
    EXPECT_LE(runs, 4);
}

} // namespace
} // namespace sightline

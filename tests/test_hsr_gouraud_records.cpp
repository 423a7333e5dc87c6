// The Gouraud records (hsr/GouraudRecords.h) built in batches, 8 triangles a pass in AVX-512
// lanes, against the one-at-a-time scalar builder, bit for bit in every field, on random
// triangles of every kind the builder branches on; and the batch's records against an
// independent long-double evaluation of the perspective-correct mix Σ b_k·value_k at random
// pixel centres (the plane hit by the film's ray, barycentrics by Cramer's rule).
#include "core/math/Camera.h"
#include "hsr/GouraudRecords.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace sightline {
namespace {

// What a random triangle is made to exercise.
enum class Kind {
    InView,     // an ordinary triangle on screen
    Huge,       // vertices 10⁴ apart, through the frustum
    Tiny,       // 10⁻⁴ across
    Degenerate, // collinear or a repeated vertex: no face normal, zero gradients
    ThroughEye, // its plane passes through (or within 10⁻⁴ of) the eye: kExact
    Behind,     // v0 behind the eye: no reference pixel
    FarOff,     // 10⁴ away and far off screen: the reference pixel clamped
    NoFace,     // a zero or infinite face normal: kExact
    Count
};

FilmMapping randomFilm(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1), fov(5, 150);
    CameraDesc desc;
    const double far = std::uniform_int_distribution<int>(0, 3)(rng) == 0 ? 1e5 : 5;
    desc.eye = far * Vec3d(u(rng), u(rng), u(rng));
    desc.lookAt = desc.eye + Vec3d(u(rng), u(rng), u(rng) + 0.5);
    desc.fovY = fov(rng);
    return FilmMapping(Camera(desc, std::uniform_int_distribution<int>(1, 4000)(rng),
                              std::uniform_int_distribution<int>(1, 3000)(rng)));
}

// Vertex normals: flat (the face normal, or one random normal thrice, or a non-unit one,
// or zero, or equal by == but not by bits), two equal and one not, or three random ones.
void randomNormals(std::mt19937& rng, SceneTriangle& t) {
    std::uniform_real_distribution<double> u(-1, 1);
    const int choice = std::uniform_int_distribution<int>(0, 5)(rng);
    for (int k = 0; k < 3; ++k) {
        t.normal[k] = glm::normalize(Vec3f(u(rng), u(rng), u(rng)));
    }
    if (choice <= 1) {
        t.normal[0] = t.normal[1] = t.normal[2] = t.faceNormal;
    } else if (choice == 2) {
        t.normal[0] = t.normal[1] = t.normal[2] = Vec3f(0.5f, -0.0f, 0.0f);
        const int variant = std::uniform_int_distribution<int>(0, 2)(rng);
        if (variant == 1) {
            t.normal[1] = Vec3f(0.5f, 0.0f, -0.0f);
        } else if (variant == 2) {
            t.normal[0] = t.normal[1] = t.normal[2] = Vec3f(0);
        }
    } else if (choice == 3) {
        t.normal[1] = t.normal[2] = t.normal[0];
    } else if (choice == 4) {
        t.normal[1] = -t.normal[0];
        t.normal[2] = t.normal[0];
    }
}

SceneTriangle randomTriangle(std::mt19937& rng, const FilmMapping& film, Kind kind) {
    std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
    SceneTriangle t{};
    const double spread = kind == Kind::Huge ? 1e4 : 1.0;
    const double z = kind == Kind::FarOff ? 1e4 * (0.1 + unit(rng)) : 0.5 + 40 * unit(rng);
    const double off = kind == Kind::FarOff ? 1e4 : 1.0; // pixels from the screen
    for (int k = 0; k < 3; ++k) {
        const double x = 640 + 900 * off * u(rng), y = 360 + 600 * off * u(rng);
        t.position[k] = Vec3f(film.eye + (z + spread * u(rng)) * film.direction(x, y));
    }
    if (kind == Kind::Tiny) {
        for (int k = 1; k < 3; ++k) {
            t.position[k] = t.position[0] + 1e-4f * Vec3f(u(rng), u(rng), u(rng));
        }
    } else if (kind == Kind::Degenerate) {
        t.position[2] = unit(rng) < 0.5 ? t.position[0]
                                        : t.position[0] + 2.0f * (t.position[1] - t.position[0]);
    } else if (kind == Kind::ThroughEye) {
        const Vec3d a = Vec3d(t.position[1]) - film.eye, b = Vec3d(t.position[2]) - film.eye;
        const double off = unit(rng) < 0.5 ? 0.0 : 1e-4 * u(rng);
        t.position[0] = Vec3f(film.eye + u(rng) * a + u(rng) * b + off * glm::cross(a, b));
    } else if (kind == Kind::Behind) {
        t.position[0] = Vec3f(film.eye - (1 + 5 * unit(rng)) * film.forward + u(rng) * film.right);
    }
    const Vec3f cross = glm::cross(t.position[1] - t.position[0], t.position[2] - t.position[0]);
    const float length = glm::length(cross);
    t.faceNormal = length > 0 && kind != Kind::NoFace ? cross / length : Vec3f(0);
    if (kind == Kind::NoFace && unit(rng) < 0.3) {
        t.faceNormal = Vec3f(std::numeric_limits<float>::infinity(), 0, 0);
    }
    randomNormals(rng, t);
    t.objectId = 1 + std::uint32_t(rng() % 1000);
    t.material = int(rng() % 4);
    return t;
}

Vec3f randomColor(std::mt19937& rng) {
    std::uniform_real_distribution<float> c(0, 3);
    return Vec3f(c(rng), c(rng), c(rng));
}

// Every field of the record, by its bits (not the padding after the last).
bool sameRecord(const GouraudTriangle& a, const GouraudTriangle& b) {
    return std::memcmp(&a, &b, offsetof(GouraudTriangle, normalC) + sizeof(Vec3f)) == 0;
}

TEST(HsrGouraudRecords, TheBatchEqualsOneAtATimeBitForBit) {
    std::mt19937 rng(1017);
    constexpr int kMax = 16;
    std::array<int, int(Kind::Count)> kinds{};
    std::array<int, kMax + 1> sizes{};
    int records = 0, exact = 0, constant = 0, smooth = 0, unplaced = 0, clamped = 0;
    for (int batch = 0; batch < 3000; ++batch) {
        const FilmMapping film = randomFilm(rng);
        const double near = rng() % 3 == 0 ? 0.0 : 1e-3 * double(rng() % 100);
        const int count = 1 + int(rng() % kMax);
        SceneTriangle triangles[kMax];
        const SceneTriangle* pointers[kMax];
        Vec3f colors[kMax][3];
        for (int i = 0; i < count; ++i) {
            // Scattered pointers, as the shading pass's shown triangles are: every other one.
            const Kind kind = Kind(rng() % unsigned(Kind::Count));
            ++kinds[std::size_t(kind)];
            const int slot = (2 * i) % kMax + (2 * i) / kMax;
            triangles[slot] = randomTriangle(rng, film, kind);
            pointers[i] = &triangles[slot];
            for (Vec3f& c : colors[i]) {
                c = randomColor(rng);
            }
        }
        ++sizes[std::size_t(count)];
        GouraudTriangle batchOut[kMax], scalarOut[kMax];
        gouraudTriangles(pointers, colors, count, film, near, batchOut);
        gouraudTrianglesScalar(pointers, colors, count, film, near, scalarOut);
        for (int i = 0; i < count; ++i) {
            // The scalar batch is gouraudTriangle with barycentricGradients, one at a time.
            Vec3d origin, g1, g2;
            barycentricGradients(*pointers[i], origin, g1, g2);
            const GouraudTriangle one =
                gouraudTriangle(*pointers[i], origin, g1, g2, colors[i], film, near);
            ASSERT_TRUE(sameRecord(one, scalarOut[i])) << "batch " << batch << " record " << i;
            ASSERT_TRUE(sameRecord(one, batchOut[i]))
                << "batch " << batch << " record " << i << " of " << count << ", flags "
                << one.flags << " / " << batchOut[i].flags;
            ++records;
            const std::uint32_t flags = one.flags;
            exact += (flags & GouraudTriangle::kExact) ? 1 : 0;
            constant += (flags & GouraudTriangle::kConstantNormal) ? 1 : 0;
            smooth += flags == 0 ? 1 : 0;
            if (flags != GouraudTriangle::kExact) {
                unplaced += one.refX == 0 && one.refY == 0 ? 1 : 0;
                clamped += std::abs(one.refX) == 16384.0f || std::abs(one.refY) == 16384.0f;
            }
        }
    }
    EXPECT_GE(records, 20000);
    for (std::size_t k = 0; k < kinds.size(); ++k) {
        EXPECT_GE(kinds[k], 2000) << "kind " << k;
    }
    for (int n = 1; n <= kMax; ++n) {
        EXPECT_GE(sizes[std::size_t(n)], 100) << "batch size " << n;
    }
    EXPECT_GE(exact, 4000);
    EXPECT_GE(constant, 5000);
    EXPECT_GE(smooth, 3000);
    EXPECT_GE(unplaced, 1000); // v0 behind the eye
    EXPECT_GE(clamped, 500);
}

TEST(HsrGouraudRecords, BatchRecordsMatchALongDoubleMixAtPixelCentres) {
    // The oracle, in long double from the film's definition (hsr/PolygonPipeline.h): the ray
    // eye + z·d(x, y) through the pixel centre meets the triangle's plane at depth z; there
    // b_k by Cramer's rule and the expected Σ b_k·value_k, for the colours and the
    // (unnormalised) vertex normals. The pixel loop's value is zf·(A + B·u + C·v) with zf the
    // float depth the visibility buffer holds, in float: A, B, C rounded from double once
    // (2⁻²⁴ relative each), two fused multiply-adds and a product (2⁻²⁴ of the partial sums
    // each), zf itself (2⁻²⁴). So per pixel |error| ≤ 2⁻²⁴·(3·zf·(|A| + |B·u| + |C·v|) +
    // 2·|expected|) plus the double arithmetic of the coefficients (10⁻¹⁶ relative times a
    // triangle's conditioning); the bound below doubles the float terms for that.
    std::mt19937 rng(2203);
    using L = long double;
    constexpr double kUlp = 0x1p-24;
    int pixels = 0, outside = 0, triangles = 0, smoothTriangles = 0;
    double worst = 0; // the largest error as a fraction of its bound
    for (int batch = 0; batch < 500; ++batch) {
        CameraDesc desc;
        std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
        desc.eye = Vec3d(5 * u(rng), 5 * u(rng), 5 * u(rng));
        desc.lookAt = desc.eye + Vec3d(u(rng), u(rng), u(rng) + 2.5);
        desc.fovY = 25 + 45 * unit(rng);
        const FilmMapping film(Camera(desc, 1280, 720));
        constexpr int kCount = 16;
        SceneTriangle tri[kCount];
        const SceneTriangle* pointers[kCount];
        Vec3f colors[kCount][3];
        for (int i = 0; i < kCount; ++i) {
            SceneTriangle& t = tri[i];
            // Not seen edge-on (the plane at least 3° off the line of sight), so that the
            // pixel centres near the triangle hit its plane near it.
            Vec3f cross;
            do {
                const double z = 2 + 28 * unit(rng);
                const double cx = 640 + 500 * u(rng), cy = 360 + 300 * u(rng);
                const double size = std::pow(10.0, 0.3 + 2.2 * unit(rng)); // 2 to 300 pixels
                for (int k = 0; k < 3; ++k) {
                    t.position[k] = Vec3f(
                        film.eye + (z * (1 + 0.2 * u(rng))) *
                                       film.direction(cx + size * u(rng), cy + size * u(rng)));
                    colors[i][k] = randomColor(rng);
                }
                cross = glm::cross(t.position[1] - t.position[0], t.position[2] - t.position[0]);
            } while (std::abs(glm::dot(glm::normalize(Vec3d(cross)),
                                       glm::normalize(Vec3d(t.position[0]) - film.eye))) < 0.05);
            t.faceNormal = glm::normalize(cross);
            for (int k = 0; k < 3; ++k) { // smooth, or flat every fourth
                t.normal[k] =
                    i % 4 == 3
                        ? t.faceNormal
                        : glm::normalize(t.faceNormal + 0.6f * Vec3f(u(rng), u(rng), u(rng)));
            }
            t.objectId = 1;
            pointers[i] = &t;
        }
        GouraudTriangle out[kCount];
        gouraudTriangles(pointers, colors, kCount, film, 1e-3, out);
        for (int i = 0; i < kCount; ++i) {
            const GouraudTriangle& g = out[i];
            ASSERT_EQ(g.flags & GouraudTriangle::kExact, 0u);
            ++triangles;
            const bool smooth = (g.flags & GouraudTriangle::kConstantNormal) == 0;
            smoothTriangles += smooth ? 1 : 0;
            const SceneTriangle& t = tri[i];
            const auto ld = [](const Vec3f& v) { return std::array<L, 3>{v.x, v.y, v.z}; };
            const auto sub = [](std::array<L, 3> a, std::array<L, 3> b) {
                return std::array<L, 3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
            };
            const auto cross = [](std::array<L, 3> a, std::array<L, 3> b) {
                return std::array<L, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                        a[0] * b[1] - a[1] * b[0]};
            };
            const auto dot = [](std::array<L, 3> a, std::array<L, 3> b) {
                return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            };
            const std::array<L, 3> p0 = ld(t.position[0]);
            const std::array<L, 3> e1 = sub(ld(t.position[1]), p0), e2 = sub(ld(t.position[2]), p0);
            const std::array<L, 3> n = cross(e1, e2);
            const std::array<L, 3> eye{film.eye.x, film.eye.y, film.eye.z};
            for (int s = 0; s < 12; ++s) {
                // A pixel centre at a random point of the triangle (or just outside it).
                L b[3] = {unit(rng), unit(rng), 0};
                if (b[0] + b[1] > 1) {
                    b[0] = 1 - b[0];
                    b[1] = 1 - b[1];
                }
                std::array<L, 3> p{};
                for (int c = 0; c < 3; ++c) {
                    p[c] = p0[c] + b[0] * e1[c] + b[1] * e2[c];
                }
                const std::array<L, 3> q = sub(p, eye);
                const L depth =
                    q[0] * L(film.forward.x) + q[1] * L(film.forward.y) + q[2] * L(film.forward.z);
                const L rx = (q[0] * L(film.right.x) + q[1] * L(film.right.y) +
                              q[2] * L(film.right.z)) /
                             depth,
                        ry = (q[0] * L(film.up.x) + q[1] * L(film.up.y) + q[2] * L(film.up.z)) /
                             depth;
                const int px = int(std::floor((rx - L(film.ox)) / L(film.kx)));
                const int py = int(std::floor((ry - L(film.oy)) / L(film.ky)));
                // The ray through (px + ½, py + ½) and the plane.
                const L fx = L(film.kx) * (px + 0.5L) + L(film.ox),
                        fy = L(film.ky) * (py + 0.5L) + L(film.oy);
                std::array<L, 3> d{};
                const Vec3d* basis[3] = {&film.forward, &film.right, &film.up};
                for (int c = 0; c < 3; ++c) {
                    d[c] = L((*basis[0])[c]) + fx * L((*basis[1])[c]) + fy * L((*basis[2])[c]);
                }
                const L z = dot(n, sub(p0, eye)) / dot(n, d);
                std::array<L, 3> hit{};
                for (int c = 0; c < 3; ++c) {
                    hit[c] = eye[c] + z * d[c];
                }
                const std::array<L, 3> r = sub(hit, p0);
                const L b1 = dot(cross(r, e2), n) / dot(n, n),
                        b2 = dot(cross(e1, r), n) / dot(n, n);
                const L weight[3] = {1 - b1 - b2, b1, b2};
                if (!(z > 0) || std::min({weight[0], weight[1], weight[2]}) < -0.05L) {
                    ++outside; // a centre beyond an edge: the pixel is another triangle's
                    continue;
                }
                const float zf = float(z);
                const float uu = float(px) - g.refX, vv = float(py) - g.refY;
                const auto check = [&](const Vec3f& A, const Vec3f& B, const Vec3f& C,
                                       const Vec3f* value, const char* what) {
                    for (int c = 0; c < 3; ++c) {
                        L expected = 0;
                        for (int k = 0; k < 3; ++k) {
                            expected += weight[k] * L(value[k][c]);
                        }
                        const float got = zf * gouraudMix(A[c], B[c], C[c], uu, vv);
                        const double terms =
                            double(zf) * (std::abs(double(A[c])) + std::abs(double(B[c]) * uu) +
                                          std::abs(double(C[c]) * vv));
                        const double bound =
                            2 * kUlp * (3 * terms + 2 * std::abs(double(expected))) + 1e-30;
                        const double error = std::abs(double(L(got) - expected));
                        worst = std::max(worst, error / bound);
                        ASSERT_LE(error, bound)
                            << what << " channel " << c << ", batch " << batch << " triangle " << i
                            << " pixel " << px << "," << py;
                    }
                };
                check(g.colorA, g.colorB, g.colorC, colors[i], "colour");
                if (smooth) {
                    check(g.normalA, g.normalB, g.normalC, t.normal, "normal");
                }
                ++pixels;
            }
        }
    }
    EXPECT_EQ(triangles, 500 * 16);
    EXPECT_GE(smoothTriangles, 5000);
    EXPECT_EQ(pixels + outside, triangles * 12);
    EXPECT_GE(pixels, triangles * 9);
    EXPECT_GT(worst, 0.0); // the errors are there and measured, below their bound
}

} // namespace
} // namespace sightline

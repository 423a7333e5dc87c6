// The fast Z-buffer's SIMD kernels (hsr/ZBufferFastKernel.h: this build's row kernel, the
// AVX2 row kernel, which an AVX-512 build compiles and tests without using it, and the
// dispatch the fast path uses) against the scalar kernel, which tests/test_hsr_zbuffer_fast.cpp
// holds to brute-force coverage and the notes path: the same visibility buffer bit for bit
// (triangle and float depth at every pixel), the same counters and the same "covered" answer
// per call, on long sequences of small random triangles drawn into tiles. The triangles are
// built to break a SIMD rasteriser: vertices on the half-pixel lattice (edges exactly through
// centres, horizontal and vertical ones), pairs sharing an edge, degenerate ones, equal and
// near-equal depths (the first at the nearest depth keeps the pixel), depth planes that reach
// the eye inside the triangle, boxes of every width from one pixel to past eight (a row's
// group), and large triangles whose pieces in a tile are narrow. Each coverage is also checked
// against hsr/Coverage.h's covers() directly.
#include "hsr/Coverage.h"
#include "hsr/VisibilityBuffer.h"
#include "hsr/ZBufferFastKernel.h"
#include "tests/KernelResult.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace sightline {
namespace {

using Kernel = std::function<bool(const SnappedTriangle&, const InverseDepthPlane&, std::uint32_t,
                                  const TileTarget&, KernelCounts&)>;

using Drawn = test::KernelTriangle;

// A random small triangle around (cx, cy) of about `size` pixels, its vertices on a lattice
// of 1/`lattice` pixel (2: half pixels, where centres fall on edges; 256: the grid itself).
ProjectedTriangle randomTriangle(std::mt19937& rng, double cx, double cy, double size,
                                 int lattice) {
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    ProjectedTriangle p{};
    for (int k = 0; k < 3; ++k) {
        const double x = cx + size * u(rng), y = cy + size * u(rng);
        p.raster[k] =
            Vec3d(std::round(x * lattice) / lattice, std::round(y * lattice) / lattice, 1);
    }
    return p;
}

// The sequence: `count` triangles over a width × height image; every fifth shares an edge
// with the one before (the other winding), some are degenerate, some axis-aligned, depths
// drawn from few values (ties) or one ulp apart.
std::vector<Drawn> makeSequence(std::uint32_t seed, int count, int width, int height,
                                double maxSize) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> cx(-2, width + 2), cy(-2, height + 2), unit(0, 1);
    std::uniform_int_distribution<int> pick(0, 9);
    std::vector<Drawn> out;
    ProjectedTriangle last{};
    bool haveLast = false;
    for (int i = 0; i < count; ++i) {
        const int kind = pick(rng);
        const double size =
            kind == 9 ? 60 + 200 * unit(rng) : 0.5 + maxSize * unit(rng) * unit(rng);
        const int lattice = kind < 4 ? 2 : (kind < 6 ? 256 : 16);
        ProjectedTriangle p = randomTriangle(rng, cx(rng), cy(rng), size, lattice);
        if (haveLast && i % 5 == 0) {
            // The edge 0–1 of the last triangle, the third vertex on its other side.
            p.raster[0] = last.raster[1];
            p.raster[1] = last.raster[0];
            p.raster[2] = 2.0 * (0.5 * (last.raster[0] + last.raster[1])) - last.raster[2];
            p.raster[2].z = 1;
        } else if (i % 7 == 1) {
            p.raster[1].y = p.raster[0].y; // a horizontal edge
        } else if (i % 7 == 2) {
            p.raster[1].x = p.raster[0].x; // a vertical edge
        } else if (i % 31 == 3) {
            p.raster[2] = 0.5 * (p.raster[0] + p.raster[1]); // degenerate: no area
        }
        // Depth: few distinct planes (exact ties), one ulp apart, or sloped through the eye
        // (1/z ≤ 0 over part of the triangle).
        const double level = 1.0 / (1 + int(4 * unit(rng)));
        if (kind == 7) {
            const double x0 = p.raster[0].x;
            p.invZ = {0.05, 0.0, -0.05 * x0 + 0.01}; // 1/z = 0 just left of vertex 0
        } else if (kind == 8) {
            p.invZ = {0, 0, std::nextafter(level, 1.0)};
        } else {
            p.invZ = {kind % 2 == 0 ? 0.0 : 1e-3, kind % 3 == 0 ? 0.0 : -1e-3, level};
        }
        last = p;
        haveLast = true;
        SnappedTriangle s;
        if (snapTriangle(p, width, height, s)) {
            out.push_back({p, s});
        }
    }
    return out;
}

using Result = test::KernelResult;

Result drawAll(const std::vector<Drawn>& sequence, int width, int height, int tileSize,
               const Kernel& kernel) {
    Result r;
    std::vector<std::uint64_t> keys(std::size_t(width) * std::size_t(height), kEmptyKey);
    for (std::uint32_t t = 0; t < sequence.size(); ++t) {
        for (int ty = 0; ty < height; ty += tileSize) {
            for (int tx = 0; tx < width; tx += tileSize) {
                const TileTarget tile = test::imageTile(keys, width, height, tx, ty, tileSize);
                r.covered.push_back(
                    kernel(sequence[t].snapped, sequence[t].projected.invZ, t, tile, r.counts));
            }
        }
    }
    test::splitKeysInto(keys, r);
    return r;
}

void expectSame(const Result& expected, const Result& actual, const std::string& what) {
    test::expectSameKernelResult(expected, actual, what);
}

// The SIMD kernels this build has, by name.
std::vector<std::pair<std::string, Kernel>> simdKernels() {
    std::vector<std::pair<std::string, Kernel>> kernels;
#if defined(SIGHTLINE_ZFAST_SIMD)
    kernels.emplace_back("row", drawTriangleSimd);
    kernels.emplace_back("dispatch",
                         [](const SnappedTriangle& s, const InverseDepthPlane& invZ,
                            std::uint32_t t, const TileTarget& tile, KernelCounts& counts) {
                             return drawTriangleFast(s, invZ, t, tile, counts, true);
                         });
#endif
#if defined(SIGHTLINE_ZFAST_AVX2)
    kernels.emplace_back("avx2 row", avx2::drawTriangleRow);
#endif
    return kernels;
}

TEST(HsrZBufferKernels, SimdKernelsEqualTheScalarKernelOnSmallTriangles) {
    const auto kernels = simdKernels();
    if (kernels.empty()) {
        GTEST_SKIP() << "built without AVX-512 or AVX2: only the scalar kernel exists";
    }
#if SIGHTLINE_ZFAST_SIMD == 512
    ASSERT_EQ(kernels.size(), 3u); // AVX-512 row, dispatch, AVX2 row
#endif
    const int width = 97, height = 61;
    int sequences = 0, comparisons = 0;
    std::uint64_t tiny = 0, oneGroup = 0, severalGroups = 0, hidden = 0;
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
        // Sizes up to 6 pixels (the bunny's), then up to 24 (past a group of eight).
        const double maxSize = seed <= 3 ? 6 : 24;
        const std::vector<Drawn> sequence = makeSequence(seed, 3000, width, height, maxSize);
        ASSERT_GT(sequence.size(), 1000u);
        for (const Drawn& d : sequence) {
            const int w = d.snapped.x1 - d.snapped.x0, h = d.snapped.y1 - d.snapped.y0;
            tiny += w * h <= kZfastScalarBoxPixels ? 1 : 0; // the dispatch's scalar boxes
            oneGroup += w * h > kZfastScalarBoxPixels && w <= 8 ? 1 : 0;
            severalGroups += w > 8 ? 1 : 0;
        }
        // Tiles of 8 and 16 cut triangles into narrow pieces; 128 leaves every box whole.
        for (int tileSize : {8, 16, 128}) {
            const std::string what =
                "seed " + std::to_string(seed) + ", tile " + std::to_string(tileSize);
            const Result reference = drawAll(sequence, width, height, tileSize, drawTriangleScalar);
            ASSERT_GT(reference.counts.written, 1000u) << what;
            hidden += reference.counts.tested - reference.counts.written;
            for (const auto& [name, kernel] : kernels) {
                expectSame(reference, drawAll(sequence, width, height, tileSize, kernel),
                           what + ", " + name);
                ++comparisons;
            }
            ++sequences;
        }
    }
    EXPECT_EQ(sequences, 18);
    EXPECT_EQ(comparisons, 18 * int(kernels.size()));
    // Every kind of box was drawn.
    EXPECT_GT(tiny, 3000u);
    EXPECT_GT(oneGroup, 1000u);
    EXPECT_GT(severalGroups, 500u);
    EXPECT_GT(hidden, 100000u); // depth tests that failed: ties and occlusion were exercised
}

// Every tile of the image drawn with `kernel` into one tile-sized buffer with the tile's origin,
// cleared per tile and copied out afterwards, as the fused path draws (hsr/ZBufferFast.cpp).
Result drawTileBuffers(const std::vector<Drawn>& sequence, int width, int height, int tileSize,
                       const Kernel& kernel) {
    return test::drawKernelTiles(sequence, width, height, tileSize, true, kernel,
                                 [](const Drawn&, const TileTarget&) {});
}

// The rows a row kernel meets, counted with hsr/Coverage.h's covers() over each triangle's
// box clipped to each tile: rows with no covered centre where the triangle has a horizontal
// edge (the AVX-512 kernel's flat-edge skip) or not (an empty span), rows covered over more
// than four groups of eight, rows whose covered run is not a whole number of groups.
struct RowClasses {
    std::uint64_t flatEmpty = 0, empty = 0, longRows = 0, partial = 0, wideBoxes = 0;
};

void classifyRows(const Drawn& d, int width, int height, int tileSize, RowClasses& c) {
    TriangleCoverage cover;
    if (!setupCoverage(d.projected, width, height, cover)) {
        return;
    }
    const bool flat = cover.edge[0].a == 0 || cover.edge[1].a == 0 || cover.edge[2].a == 0;
    for (int ty = 0; ty < height; ty += tileSize) {
        for (int tx = 0; tx < width; tx += tileSize) {
            const int x0 = std::max(cover.x0, tx), x1 = std::min({cover.x1, tx + tileSize, width});
            const int y0 = std::max(cover.y0, ty), y1 = std::min({cover.y1, ty + tileSize, height});
            if (x0 >= x1 || y0 >= y1) {
                continue;
            }
            c.wideBoxes += x1 - x0 > 16;
            for (int j = y0; j < y1; ++j) {
                int run = 0;
                for (int i = x0; i < x1; ++i) {
                    run += cover.covers(i, j);
                }
                c.flatEmpty += run == 0 && flat;
                c.empty += run == 0 && !flat;
                c.longRows += run > 32;
                c.partial += run > 0 && run % 8 != 0;
            }
        }
    }
}

// Wide and tall triangles (up to 300 pixels across, the bunny floor's and the mirror ball's
// kind, which the stamp kernel hands to the row kernel) drawn into tile buffers with their
// origin and into the whole image's buffer, each SIMD kernel against the scalar kernel bit for
// bit: half-pixel and grid vertices, horizontal and vertical edges, pieces off the image,
// three depth levels (ties) with slopes, and planes through the eye.
TEST(HsrZBufferKernels, SimdKernelsEqualTheScalarKernelOnWideTrianglesInTileBuffers) {
    const auto kernels = simdKernels();
    if (kernels.empty()) {
        GTEST_SKIP() << "built without AVX-512 or AVX2: only the scalar kernel exists";
    }
    const int width = 330, height = 200, tileSize = 64; // partial tiles at the right and bottom
    std::mt19937 rng(61);
    std::uniform_real_distribution<double> cx(-40, width + 40), cy(-40, height + 40), unit(0, 1);
    std::vector<Drawn> sequence;
    for (int i = 0; sequence.size() < 1000; ++i) {
        ProjectedTriangle p =
            randomTriangle(rng, cx(rng), cy(rng), 16 + 300 * unit(rng), i % 2 == 0 ? 2 : 256);
        if (i % 3 == 1) {
            p.raster[1].y = p.raster[0].y; // a horizontal edge
        } else if (i % 3 == 2) {
            p.raster[2].x = p.raster[0].x; // a vertical edge
        }
        const double level = 1.0 / (2 + int(3 * unit(rng)));
        if (i % 11 == 5) {
            p.invZ = {0.01, 0.0, -0.01 * p.raster[0].x + 0.001}; // 1/z ≤ 0 left of vertex 0
        } else {
            p.invZ = {i % 2 == 0 ? 0.0 : 1e-4, i % 4 < 2 ? 0.0 : -2e-4, level};
        }
        SnappedTriangle s;
        if (snapTriangle(p, width, height, s)) {
            sequence.push_back({p, s});
        }
    }
    RowClasses classes;
    for (const Drawn& d : sequence) {
        classifyRows(d, width, height, tileSize, classes);
    }
    // (Seed 61: 2,516 wide boxes, 14,048 rows empty with a horizontal edge and 37,499
    // without, 15,617 long rows, 59,193 partial runs.)
    EXPECT_GT(classes.wideBoxes, 2000u);
    EXPECT_GT(classes.flatEmpty, 10000u);
    EXPECT_GT(classes.empty, 25000u);
    EXPECT_GT(classes.longRows, 10000u);
    EXPECT_GT(classes.partial, 40000u);
    const Result whole = drawAll(sequence, width, height, tileSize, drawTriangleScalar);
    const Result local = drawTileBuffers(sequence, width, height, tileSize, drawTriangleScalar);
    ASSERT_GT(whole.counts.written, 100000u);
    EXPECT_GT(whole.counts.tested - whole.counts.written, 100000u); // occlusion and ties
    for (const auto& [name, kernel] : kernels) {
        expectSame(whole, drawAll(sequence, width, height, tileSize, kernel), name + ", whole");
        expectSame(local, drawTileBuffers(sequence, width, height, tileSize, kernel),
                   name + ", tile buffers");
    }
}

// Each SIMD kernel's coverage of one triangle at a time against brute force (setupCoverage and
// covers at every pixel), on half-pixel vertices where the top-left rule decides many centres.
TEST(HsrZBufferKernels, SimdKernelsFollowTheCoverageRuleOnSmallTriangles) {
    const auto kernels = simdKernels();
    if (kernels.empty()) {
        GTEST_SKIP() << "built without AVX-512 or AVX2: only the scalar kernel exists";
    }
    const int width = 45, height = 37;
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> cx(-1, width + 1), cy(-1, height + 1), size(0.5, 20);
    std::vector<std::uint64_t> keys(std::size_t(width * height));
    int triangles = 0;
    std::uint64_t onEdge = 0, covered = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        ProjectedTriangle p = randomTriangle(rng, cx(rng), cy(rng), size(rng), 2);
        if (trial % 3 == 1) {
            p.raster[1].y = p.raster[0].y;
        } else if (trial % 3 == 2) {
            p.raster[1].x = p.raster[0].x;
        }
        p.invZ = {0.001, -0.002, 0.5};
        TriangleCoverage cover;
        SnappedTriangle s;
        const bool any = setupCoverage(p, width, height, cover);
        ASSERT_EQ(any, snapTriangle(p, width, height, s));
        if (!any) {
            continue;
        }
        for (const auto& [name, kernel] : kernels) {
            for (int tileSize : {8, 64}) {
                std::fill(keys.begin(), keys.end(), kEmptyKey);
                KernelCounts counts;
                for (int ty = 0; ty < height; ty += tileSize) {
                    for (int tx = 0; tx < width; tx += tileSize) {
                        const TileTarget tile{keys.data(),
                                              std::size_t(width),
                                              tx,
                                              ty,
                                              std::min(width, tx + tileSize),
                                              std::min(height, ty + tileSize)};
                        kernel(s, p.invZ, 1, tile, counts);
                    }
                }
                std::uint64_t expectedCount = 0;
                for (int j = 0; j < height; ++j) {
                    for (int i = 0; i < width; ++i) {
                        const bool expected = i >= cover.x0 && i < cover.x1 && j >= cover.y0 &&
                                              j < cover.y1 && cover.covers(i, j);
                        expectedCount += expected ? 1 : 0;
                        const std::uint64_t got = keys[std::size_t(j * width + i)];
                        ASSERT_EQ(expected, got != kEmptyKey && std::uint32_t(got) == 1u)
                            << name << ", trial " << trial << " pixel " << i << "," << j << " tile "
                            << tileSize;
                        for (int k = 0; k < 3 && expected && tileSize == 8; ++k) {
                            onEdge += cover.edge[k].at(TriangleCoverage::centre(i),
                                                       TriangleCoverage::centre(j)) == 0;
                        }
                    }
                }
                EXPECT_EQ(counts.tested, expectedCount) << name;
                EXPECT_EQ(counts.written, expectedCount) << name;
                covered += expectedCount;
            }
        }
        ++triangles;
    }
    EXPECT_GT(triangles, 2000);
    EXPECT_GT(onEdge, 1000u * kernels.size());
    EXPECT_GT(covered, 30000u * kernels.size());
}

} // namespace
} // namespace sightline

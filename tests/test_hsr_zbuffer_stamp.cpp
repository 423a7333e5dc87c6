// The fast Z-buffer's AVX-512 stamp kernel (hsr/ZBufferFastStamp512.cpp) and the fast path's
// dispatch against the scalar kernel (drawTriangleScalar, which tests/test_hsr_zbuffer_fast.cpp
// and tests/test_hsr_zbuffer_depth.cpp hold to brute-force coverage, the rule's depth and the
// notes path): bit for bit the same ids and depths at every pixel, the same counters and the
// same "covered" answer per call, on thousands of random triangles of every stamp class (boxes
// up to 4, 8 and 16 wide, one stamp and several stamps tall, boxes 17–64 wide in strips of 16
// columns, and the ones it hands to the row kernel: boxes past 64 wide, and boxes of triangles
// spanning 64 pixels or more, where 32-bit edge values would not be exact, many of them
// covered whole, which the row kernel draws without edge tests), drawn tile by tile into
// tile-local buffers with an origin as the fused tiles draw them (tiles of 8, 16, 64 and 128,
// so boxes are cut at tile edges) and into a whole-image buffer as the two-phase path draws
// them. The triangles: vertices on the half-pixel lattice (edges exactly through centres, the
// top-left rule deciding), on the 1/256-pixel grid and at random; twins drawn one after the
// other (the first at a depth keeps the pixel); slivers; depth planes reaching the eye inside
// the triangle (1/z ≤ 0 at centres the snapping covers); a few depth levels so many depth
// tests tie.
#include "hsr/Coverage.h"
#include "hsr/VisibilityBuffer.h"
#include "hsr/ZBufferFastKernel.h"
#include "tests/KernelResult.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace sightline {
namespace {

#if defined(SIGHTLINE_ZFAST_STAMP)

using Drawn = test::KernelTriangle;

double onLattice(double v, int lattice) {
    return lattice > 0 ? std::round(v * lattice) / lattice : v;
}

// A sequence of `count` triangles over width × height: sizes from under a pixel to 90 pixels,
// slivers up to 80 pixels long, huge ones up to 600 pixels (their pieces in small tiles are
// narrow boxes whose edge values exceed 32 bits), every sixth an exact twin of the one before.
std::vector<Drawn> makeSequence(std::uint32_t seed, int count, int width, int height) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> cx(-3, width + 3), cy(-3, height + 3), unit(0, 1),
        centred(-0.5, 0.5);
    std::uniform_int_distribution<int> pick(0, 12);
    std::vector<Drawn> out;
    ProjectedTriangle last{};
    for (int i = 0; out.size() < std::size_t(count); ++i) {
        ProjectedTriangle p{};
        const int kind = pick(rng);
        const int lattice = i % 3 == 0 ? 2 : (i % 3 == 1 ? 256 : 0);
        if (i % 6 == 5 && !out.empty()) {
            p = last; // a twin: the same triangle and plane again
        } else {
            const double x = cx(rng), y = cy(rng);
            double sx, sy;
            if (kind < 4) {
                sx = sy = 0.5 + 5 * unit(rng); // the bunny's: boxes up to about 4 × 4
            } else if (kind < 6) {
                sx = sy = 5 + 12 * unit(rng); // up to 8 and 16 wide
            } else if (kind == 6) {
                sx = sy = 15 + 6 * unit(rng); // around 16 wide: one stamp or strips
            } else if (kind == 7) {
                sx = sy = 20 + 70 * unit(rng); // the row kernel's
            } else if (kind == 8) {
                sx = 0.5 + 3 * unit(rng); // tall slivers, both sides of 64 pixels
                sy = 40 + 40 * unit(rng);
            } else if (kind == 12) {
                sx = sy = 150 + 450 * unit(rng); // huge: 32-bit edge values would overflow
            } else if (kind == 9) {
                sx = 30 + 50 * unit(rng); // flat slivers
                sy = 0.5 + 2 * unit(rng);
            } else {
                sx = sy = 1 + 10 * unit(rng);
            }
            for (int k = 0; k < 3; ++k) {
                p.raster[k] = Vec3d(onLattice(x + sx * centred(rng), lattice),
                                    onLattice(y + sy * centred(rng), lattice), 1);
            }
            if (i % 11 == 1) {
                p.raster[1].y = p.raster[0].y; // a horizontal edge
            } else if (i % 11 == 2) {
                p.raster[1].x = p.raster[0].x; // a vertical edge
            }
            const double level = 1.0 / (1 + int(3 * unit(rng)));
            if (kind == 10) {
                // 1/z = 0 through vertex 0: part of the triangle behind the eye.
                const double x0 = p.raster[0].x, y0 = p.raster[0].y;
                const double a = 0.03 * centred(rng), b = 0.03 * centred(rng);
                p.invZ = {a, b, -a * x0 - b * y0};
            } else if (kind == 11) {
                p.invZ = {0, 0, std::nextafter(level, 1.0)}; // one ulp from a level
            } else {
                p.invZ = {i % 2 ? 1e-3 : 0.0, i % 4 < 2 ? -7e-4 : 0.0, level};
            }
        }
        last = p;
        SnappedTriangle s;
        if (snapTriangle(p, width, height, s)) {
            out.push_back({p, s});
        }
    }
    return out;
}

// What a class of (triangle, tile) calls the stamp kernel sees.
struct ClassCounts {
    std::uint64_t four = 0, eight = 0, sixteen = 0, tallStamps = 0, wide = 0, notExact = 0;
    std::uint64_t partialStamp = 0; // the last step's stamp with rows past the box
    std::uint64_t strips = 0;       // boxes 17–64 wide, stamped in strips of 16 columns
    std::uint64_t partialStrip = 0; // of those, with a last strip narrower than 16
    std::uint64_t coveredWhole = 0; // the row kernel's boxes with every centre covered
};

// Whether every centre of the box [x0, x1) × [y0, y1) is covered by `p` (hsr/Coverage.h's
// rule, centre by centre).
bool coversWhole(const ProjectedTriangle& p, int width, int height, int x0, int y0, int x1,
                 int y1) {
    TriangleCoverage coverage;
    if (!setupCoverage(p, width, height, coverage)) {
        return false;
    }
    for (int j = y0; j < y1; ++j) {
        for (int i = x0; i < x1; ++i) {
            if (!coverage.covers(i, j)) {
                return false;
            }
        }
    }
    return true;
}

void classify(const Drawn& d, const TileTarget& tile, int width, int height, ClassCounts& c) {
    const SnappedTriangle& s = d.snapped;
    const int x0 = std::max(s.x0, tile.x0), x1 = std::min(s.x1, tile.x1);
    const int y0 = std::max(s.y0, tile.y0), y1 = std::min(s.y1, tile.y1);
    if (x0 >= x1 || y0 >= y1) {
        return;
    }
    const int w = x1 - x0, h = y1 - y0;
    const auto [minX, maxX] = std::minmax({s.x[0], s.x[1], s.x[2]});
    const auto [minY, maxY] = std::minmax({s.y[0], s.y[1], s.y[2]});
    const bool exact = maxX - minX < 64 * 256 && maxY - minY < 64 * 256;
    if (w > 64 || !exact) {
        c.wide += w > 64 ? 1 : 0;
        c.notExact += w > 64 ? 0 : 1;
        c.coveredWhole += coversWhole(d.projected, width, height, x0, y0, x1, y1) ? 1 : 0;
    } else if (w > 16) {
        ++c.strips;
        c.partialStrip += w % 16 != 0 ? 1 : 0;
    } else {
        c.four += w <= 4;
        c.eight += w > 4 && w <= 8;
        c.sixteen += w > 8;
        c.tallStamps += (w <= 4 && h > 4) || (w > 4 && w <= 8 && h > 2) || (w > 8 && h > 1);
        c.partialStamp += (w <= 4 && h % 4 != 0) || (w > 4 && w <= 8 && h % 2 != 0);
    }
}

using Kernel = bool (*)(const SnappedTriangle&, const InverseDepthPlane&, std::uint32_t,
                        const TileTarget&, KernelCounts&);

using Result = test::KernelResult;
using test::splitKeysInto;

// Every tile of the image drawn with `kernel`: with `local`, into one tile-sized buffer with
// the tile's origin, cleared per tile and copied out afterwards (the fused path); else into
// the whole image's buffer (the two-phase path).
Result drawTiles(const std::vector<Drawn>& sequence, int width, int height, int tileSize,
                 bool local, Kernel kernel, ClassCounts* classes) {
    return test::drawKernelTiles(sequence, width, height, tileSize, local, kernel,
                                 [&](const Drawn& d, const TileTarget& tile) {
                                     if (classes != nullptr) {
                                         classify(d, tile, width, height, *classes);
                                     }
                                 });
}

void expectSame(const Result& expected, const Result& actual, const std::string& what) {
    test::expectSameKernelResult(expected, actual, what);
}

bool fastKernel(const SnappedTriangle& s, const InverseDepthPlane& invZ, std::uint32_t t,
                const TileTarget& tile, KernelCounts& counts) {
    return drawTriangleFast(s, invZ, t, tile, counts, true);
}

TEST(HsrZBufferStamp, StampKernelAndDispatchEqualTheScalarKernel) {
    const int width = 150, height = 110;
    ClassCounts classes;
    int runs = 0;
    std::uint64_t hidden = 0, tested = 0, behindEye = 0;
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
        const std::vector<Drawn> sequence = makeSequence(seed, 3000, width, height);
        for (int tileSize : {8, 16, 64, 128}) {
            for (bool local : {true, false}) {
                if (!local && tileSize != 64) {
                    continue; // the two-phase path's tiles are the bins' 64
                }
                const std::string what = "seed " + std::to_string(seed) + ", tile " +
                                         std::to_string(tileSize) + (local ? " local" : " whole");
                const Result reference = drawTiles(sequence, width, height, tileSize, local,
                                                   drawTriangleScalar, &classes);
                expectSame(
                    reference,
                    drawTiles(sequence, width, height, tileSize, local, drawTriangleStamp, nullptr),
                    what + ", stamp");
                expectSame(reference,
                           drawTiles(sequence, width, height, tileSize, local, fastKernel, nullptr),
                           what + ", dispatch");
                hidden += reference.counts.tested - reference.counts.written;
                tested += reference.counts.tested;
                ++runs;
            }
        }
        for (const Drawn& d : sequence) {
            behindEye += d.projected.invZ.c <= 0 ? 1 : 0;
        }
    }
    EXPECT_EQ(runs, 20);
    // Every class the kernel has (per triangle and tile it meets), many times.
    EXPECT_GT(classes.four, 40000u);
    EXPECT_GT(classes.eight, 20000u);
    EXPECT_GT(classes.sixteen, 7000u);
    EXPECT_GT(classes.tallStamps, 35000u);
    EXPECT_GT(classes.partialStamp, 35000u);
    EXPECT_GT(classes.strips, 2000u);
    EXPECT_GT(classes.partialStrip, 1900u);
    EXPECT_GT(classes.wide, 300u); // boxes past 64 wide (tiles of 128)
    EXPECT_GT(classes.notExact, 90000u);
    EXPECT_GT(classes.coveredWhole, 20000u); // the row kernel's boxes covered whole
    EXPECT_GT(tested, 1000000u);
    EXPECT_GT(hidden, 600000u); // failed depth tests: ties (twins, levels) and occlusion
    EXPECT_GT(behindEye, 300u);
}

// Triangles at the exactness bound: narrow boxes of triangles 63.9 pixels tall (stamped; their
// edge values at the box's far corner are the largest the 32-bit lanes hold) and 64 pixels tall
// (handed to the row kernel), and steep slivers 6000 pixels tall with vertices far outside the
// image, whose narrow boxes in a tile have edge values past 2^31 (the row kernel's too): each
// drawn alone in tiles of 32 of a whole-image buffer, against the scalar kernel.
TEST(HsrZBufferStamp, StampKernelIsExactAtItsBound) {
    const int width = 40, height = 140;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0, 1);
    int cases[3] = {0, 0, 0};
    std::uint64_t tested[3] = {0, 0, 0};
    std::uint64_t stamped = 0, notExact = 0;
    for (int trial = 0; trial < 600; ++trial) {
        const int kind = trial % 3;
        const double x = 4 + 22 * unit(rng), y = 2 + 60 * unit(rng);
        ProjectedTriangle p{};
        if (kind < 2) {
            const double tall = kind == 0 ? 63.9 : 64.0;
            p.raster[0] = Vec3d(x, y, 1);
            p.raster[1] = Vec3d(x + 3.9 * unit(rng), y + tall, 1);
            p.raster[2] = Vec3d(x - 3.9 * unit(rng), y + tall * unit(rng), 1);
        } else {
            const double wide = 6 + 8 * unit(rng);
            p.raster[0] = Vec3d(x, -3000, 1);
            p.raster[1] = Vec3d(x + wide, 3000, 1);
            p.raster[2] = Vec3d(x + wide * unit(rng), y, 1);
        }
        p.invZ = {1e-3, 2e-3, 0.25};
        SnappedTriangle s;
        if (!snapTriangle(p, width, height, s)) {
            continue;
        }
        const std::vector<Drawn> one = {{p, s}};
        ClassCounts c;
        const Result reference = drawTiles(one, width, height, 32, false, drawTriangleScalar, &c);
        expectSame(reference, drawTiles(one, width, height, 32, false, drawTriangleStamp, nullptr),
                   "trial " + std::to_string(trial));
        tested[kind] += reference.counts.tested;
        stamped += kind == 0 ? c.four + c.eight : 0;
        notExact += kind != 0 ? c.notExact : 0;
        ++cases[kind];
    }
    EXPECT_GT(cases[0], 190);
    EXPECT_GT(cases[1], 190);
    EXPECT_GT(cases[2], 190);
    EXPECT_GT(tested[0], 10000u);
    EXPECT_GT(tested[1], 10000u);
    EXPECT_GT(tested[2], 40000u);
    EXPECT_GT(stamped, 400u);   // tile pieces of the 63.9-pixel triangles, stamped
    EXPECT_GT(notExact, 1200u); // of the others, to the row kernel
}

// The same bound across: flat triangles 63.9 pixels wide (their boxes in tiles of 64, up to 64
// wide, stamped in strips of 16 columns, the last strip's edge values the largest) and 64
// pixels wide (handed to the row kernel), each drawn alone into a whole-image buffer, against
// the scalar kernel.
TEST(HsrZBufferStamp, StampKernelIsExactAtItsBoundInStrips) {
    const int width = 140, height = 40;
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> unit(0, 1);
    int cases[2] = {0, 0};
    std::uint64_t tested[2] = {0, 0};
    std::uint64_t strips = 0, notExact = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const int kind = trial % 2;
        const double x = 2 + 60 * unit(rng), y = 4 + 22 * unit(rng);
        const double wide = kind == 0 ? 63.9 : 64.0;
        ProjectedTriangle p{};
        p.raster[0] = Vec3d(x, y, 1);
        p.raster[1] = Vec3d(x + wide, y + 3.9 * unit(rng), 1);
        p.raster[2] = Vec3d(x + wide * unit(rng), y - 3.9 * unit(rng), 1);
        p.invZ = {2e-3, 1e-3, 0.25};
        SnappedTriangle s;
        if (!snapTriangle(p, width, height, s)) {
            continue;
        }
        const std::vector<Drawn> one = {{p, s}};
        ClassCounts c;
        const Result reference = drawTiles(one, width, height, 64, false, drawTriangleScalar, &c);
        expectSame(reference, drawTiles(one, width, height, 64, false, drawTriangleStamp, nullptr),
                   "trial " + std::to_string(trial));
        tested[kind] += reference.counts.tested;
        strips += kind == 0 ? c.strips : 0;
        notExact += kind == 1 ? c.notExact : 0;
        ++cases[kind];
    }
    EXPECT_GT(cases[0], 190);
    EXPECT_GT(cases[1], 190);
    EXPECT_GT(tested[0], 12000u);
    EXPECT_GT(tested[1], 12000u);
    EXPECT_GT(strips, 250u);   // tile pieces of the 63.9-pixel triangles, in strips
    EXPECT_GT(notExact, 250u); // of the others, to the row kernel
}

// Hand-made boxes anywhere in a 1100 × 1100 image for triangles up to 63 pixels across, near
// them and far from them (snapTriangle's boxes never leave the triangle's bounds): the stamp
// kernel takes a box whose first centre is less than 128 pixels from every vertex (its edge
// values then fit 32 bits) and hands the others to the row kernel, the same pixels either way.
// Sequences of 40 drawn into the whole image's buffer, against the scalar kernel.
TEST(HsrZBufferStamp, StampKernelTakesBoxesNearAndFarFromTheTriangle) {
    const int width = 1100, height = 1100;
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> vertex(0, 63 * 256), where(0, 1030 * 256), boxW(1, 16),
        boxH(1, 64), offset(-160, 160), inside(0, 50);
    int cases = 0, stamped = 0, far = 0;
    std::uint64_t tested = 0;
    Result reference, stamp;
    std::vector<std::uint64_t> keys; // kept between runs
    for (int run = 0; run < 100; ++run) {
        std::vector<Drawn> sequence;
        for (int i = 0; i < 40; ++i) {
            Drawn d{};
            SnappedTriangle& s = d.snapped;
            const int ox = where(rng), oy = where(rng);
            for (int k = 0; k < 3; ++k) {
                s.x[k] = ox + vertex(rng);
                s.y[k] = oy + vertex(rng);
            }
            // The box's first pixel inside the triangle's bounds, within 160 pixels of vertex 0
            // (near or far), or anywhere.
            const int w = boxW(rng), h = boxH(rng);
            auto first = [&](int origin, int v) {
                return i % 4 < 2 ? origin / 256 + inside(rng)
                                 : (i % 4 == 2 ? v / 256 + offset(rng) : where(rng) / 256);
            };
            const int bx = std::clamp(first(ox, s.x[0]), 0, width - w);
            const int by = std::clamp(first(oy, s.y[0]), 0, height - h);
            s.x0 = bx;
            s.y0 = by;
            s.x1 = bx + w;
            s.y1 = by + h;
            d.projected.invZ = {1e-4 * (i % 3), -2e-4 * (i % 2), 0.5 / (1 + i % 3)};
            bool within = true;
            for (int k = 0; k < 3; ++k) {
                const int cx = 256 * bx + 128, cy = 256 * by + 128;
                within = within && std::abs(cx - s.x[k]) < (1 << 15) &&
                         std::abs(cy - s.y[k]) < (1 << 15);
            }
            stamped += within ? 1 : 0;
            far += within ? 0 : 1;
            sequence.push_back(d);
        }
        // The whole image as one tile, the buffers kept between runs (drawTiles' would cost a
        // fresh 1100 × 1100 allocation per call).
        const TileTarget image{nullptr, std::size_t(width), 0, 0, width, height};
        for (auto [kernel, result] : {std::pair{Kernel(drawTriangleScalar), &reference},
                                      std::pair{Kernel(drawTriangleStamp), &stamp}}) {
            keys.assign(std::size_t(width) * std::size_t(height), kEmptyKey);
            result->counts = {};
            result->covered.clear();
            TileTarget target = image;
            target.key = keys.data();
            for (std::uint32_t t = 0; t < sequence.size(); ++t) {
                result->covered.push_back(kernel(sequence[t].snapped, sequence[t].projected.invZ, t,
                                                 target, result->counts));
            }
            splitKeysInto(keys, *result);
        }
        expectSame(reference, stamp, "run " + std::to_string(run));
        tested += reference.counts.tested;
        cases += int(sequence.size());
    }
    EXPECT_EQ(cases, 4000);
    EXPECT_GT(stamped, 2500); // the stamp kernel's
    EXPECT_GT(far, 900);      // the row kernel's
    EXPECT_GT(tested, 35000u);
}

#else

TEST(HsrZBufferStamp, StampKernelAndDispatchEqualTheScalarKernel) {
    GTEST_SKIP() << "built without AVX-512: no stamp kernel";
}

#endif

} // namespace
} // namespace sightline

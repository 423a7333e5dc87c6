// The fast path of `zbuffer` (hsr/ZBufferFast.h) against the notes path (hsr/ZBufferRenderer.h):
// the same visibility buffer bit for bit (triangle, hence objectId, and float Z at every pixel)
// and the same counters ("pixels written" only where both draw a tile's triangles in the same
// order; see Written below), on the shipped scenes and on random triangle soups built to break a
// binned SIMD rasteriser (triangles across tile borders, sub-pixel slivers, huge triangles
// through the near plane), for every thread count and tile size. The notes path is itself
// tested against the Embree ray-cast oracle; here the fast path is also held to that oracle on
// a scene of its own, and its kernels are checked pixel by pixel against the brute-force
// coverage rule of hsr/Coverage.h on triangles whose edges run through pixel centres.
#include "CliRunner.h"
#include "HsrOracle.h"
#include "TriangleSoup.h"

#include "bench/Sweep.h"
#include "core/scene/SceneLoader.h"
#include "hsr/Coverage.h"
#include "hsr/ZBufferFast.h"
#include "hsr/ZBufferFastKernel.h"
#include "hsr/ZBufferRenderer.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>

namespace sightline {
namespace {

struct Frame {
    Framebuffer image;
    FrameStats stats;
    VisibilityBuffer visible;
};

template <typename R>
Frame renderWith(R& renderer, const Scene& scene, int threads, int tile) {
    RenderSettings settings;
    settings.threads = threads;
    settings.tileSize = tile;
    renderer.setScene(scene, settings);
    const Camera camera(scene.camera, scene.width, scene.height);
    Frame f{Framebuffer(scene.width, scene.height), {}, {}};
    renderer.renderFrame(camera, f.image, f.stats);
    f.visible = renderer.visibility();
    return f;
}

Frame renderNotes(const Scene& scene) {
    ZBufferRenderer notes;
    return renderWith(notes, scene, 1, 16);
}

Frame renderFast(const Scene& scene, int threads = 2, int renderTile = 16, int binTile = 64,
                 bool simd = true) {
    ZBufferFastOptions options;
    options.binTileSize = binTile;
    options.simd = simd;
    ZBufferFastRenderer fast(options);
    return renderWith(fast, scene, threads, renderTile);
}

// How "pixels written" must compare: equal (the same drawing order: the notes path and the
// scalar kernel draw each tile's triangles in order), or, where the fast path draws its tiles
// grouped by stamp class (hsr/ZBufferFast.h: its own count in its own order, which
// tests/test_hsr_zbuffer_depth.cpp derives exactly from that order), between the pixels
// shown and "pixels tested".
enum class Written { Same, Bounded };

// The drawing order of the fast path with these options.
Written fastWritten(bool simd) {
    return simd && zfastStampAvailable() ? Written::Bounded : Written::Same;
}

// Bit-for-bit equality of the two visibility buffers and of the objectId and Z channels.
void expectSameFrame(const Frame& expected, const Frame& actual, const std::string& what,
                     Written written = Written::Same) {
    ASSERT_EQ(expected.visible.width(), actual.visible.width()) << what;
    ASSERT_EQ(expected.visible.height(), actual.visible.height()) << what;
    const std::size_t n = expected.visible.trianglePlane().size();
    ASSERT_GT(n, 0u);
    std::size_t triangleDiffs = 0, depthDiffs = 0;
    for (std::size_t i = 0; i < n; ++i) {
        triangleDiffs += expected.visible.trianglePlane()[i] != actual.visible.trianglePlane()[i];
        depthDiffs += std::memcmp(&expected.visible.depthPlane()[i],
                                  &actual.visible.depthPlane()[i], sizeof(float)) != 0;
    }
    EXPECT_EQ(triangleDiffs, 0u) << what << ": pixels with another triangle";
    EXPECT_EQ(depthDiffs, 0u) << what << ": pixels with another depth";
    EXPECT_TRUE(expected.image.objectIdPlane() == actual.image.objectIdPlane()) << what;
    EXPECT_EQ(std::memcmp(expected.image.depthPlane().data(), actual.image.depthPlane().data(),
                          n * sizeof(float)),
              0)
        << what;
    for (const char* counter : {"polygons drawn", "pixels tested"}) {
        EXPECT_EQ(expected.stats.count(counter), actual.stats.count(counter))
            << what << ": " << counter;
    }
    if (written == Written::Same) {
        EXPECT_EQ(expected.stats.count("pixels written"), actual.stats.count("pixels written"))
            << what << ": pixels written";
        return;
    }
    const auto shown = std::uint64_t(
        std::count_if(actual.visible.trianglePlane().begin(), actual.visible.trianglePlane().end(),
                      [](std::uint32_t t) { return t != VisibilityBuffer::kNone; }));
    EXPECT_GE(actual.stats.count("pixels written"), shown) << what << ": pixels written";
    EXPECT_LE(actual.stats.count("pixels written"), actual.stats.count("pixels tested"))
        << what << ": pixels written";
}

// How much the notes frame shows, so a blank or one-triangle scene cannot pass.
std::size_t distinctTriangles(const Frame& f) {
    return std::set<std::uint32_t>(f.visible.trianglePlane().begin(),
                                   f.visible.trianglePlane().end())
        .size();
}

Scene loadSized(const std::string& relative, int width, int height) {
    Scene scene = loadScene(std::string(SIGHTLINE_SOURCE_DIR) + "/" + relative);
    scene.width = width;
    scene.height = height;
    return scene;
}

using test::triangleSoup;

// Slivers: long triangles thinner than a pixel, in every direction.
Scene sliverSoup(int count, int width, int height, std::uint32_t seed) {
    Scene s = triangleSoup(0, 0, 3, width, height, seed);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> pos(-1, 1), thin(-0.004, 0.004);
    auto mesh = std::make_shared<TriangleMesh>();
    for (int i = 0; i < count; ++i) {
        const Vec3d a(pos(rng), pos(rng), pos(rng)), b(pos(rng), pos(rng), pos(rng));
        const Vec3d offset(thin(rng), thin(rng), thin(rng));
        mesh->positions.push_back(Vec3f(a));
        mesh->positions.push_back(Vec3f(b));
        mesh->positions.push_back(Vec3f(0.5 * (a + b) + offset));
        const auto base = std::uint32_t(3 * i);
        mesh->triangles.push_back({base, base + 1, base + 2});
    }
    s.objects.back().shape = MeshShape{mesh, "slivers", false};
    return s;
}

void expectFastEqualsNotes(const Scene& scene, std::size_t minTriangles, const std::string& what) {
    const Frame notes = renderNotes(scene);
    ASSERT_GE(distinctTriangles(notes), minTriangles) << what;
    ASSERT_GT(notes.stats.count("pixels written"), 0u) << what;
    expectSameFrame(notes, renderFast(scene), what + " (SIMD kernel)", fastWritten(true));
    expectSameFrame(notes, renderFast(scene, 1, 16, 64, false), what + " (scalar kernel)");
}

TEST(HsrZBufferFast, EqualsNotesPathOnShippedScenes) {
    int scenes = 0;
    for (const char* file : {"scenes/whitted.json", "scenes/quadrics.json"}) {
        expectFastEqualsNotes(loadSized(file, 203, 117), 50, file);
        ++scenes;
    }
    EXPECT_EQ(scenes, 2);
}

TEST(HsrZBufferFast, EqualsNotesPathOnTheOracleScenes) {
    int scenes = 0;
    for (const char* file : {"tests/scenes/interpenetrating.json", "tests/scenes/cyclic.json",
                             "tests/scenes/open_cylinder.json", "tests/scenes/floor_near.json",
                             "tests/scenes/edge_on.json"}) {
        expectFastEqualsNotes(loadSized(file, 161, 119), 3, file);
        ++scenes;
    }
    EXPECT_EQ(scenes, 5);
}

TEST(HsrZBufferFast, EqualsNotesPathOnTheBunny) {
    if (!std::filesystem::exists("/usr/share/glmark2/models/bunny.obj")) {
        GTEST_SKIP() << "glmark2-data is not installed";
    }
    expectFastEqualsNotes(loadSized("scenes/bunny.json", 320, 180), 2000, "bunny");
}

TEST(HsrZBufferFast, EqualsNotesPathOnTriangleSoups) {
    int soups = 0;
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        // Triangles of a few pixels to half the image: many cross bin tile borders.
        expectFastEqualsNotes(triangleSoup(400, 0.3, 4, 211, 143, seed), 100, "medium soup");
        // Sub-pixel triangles, as in the 1M-triangle benchmark soup.
        expectFastEqualsNotes(triangleSoup(20000, 0.01, 4, 160, 120, seed), 400, "tiny soup");
        // Huge triangles through the near plane and around the eye.
        expectFastEqualsNotes(triangleSoup(150, 6, 1.5, 173, 131, seed), 5, "huge soup");
        expectFastEqualsNotes(sliverSoup(3000, 190, 110, seed), 500, "slivers");
        soups += 4;
    }
    EXPECT_EQ(soups, 12);
}

TEST(HsrZBufferFast, EqualsNotesPathOnTheSweepSoup) {
    const Scene scene = generateSweepScene(SweepGenerator::Triangles, 30000, 256, 144);
    expectFastEqualsNotes(scene, 3000, "sweep soup");
}

TEST(HsrZBufferFast, SameImageForAnyThreadCountAndTileSize) {
    const Scene scene = triangleSoup(600, 0.25, 3, 250, 170, 7);
    const Frame reference = renderFast(scene, 1, 16, 64);
    ASSERT_GE(distinctTriangles(reference), 200u);
    int runs = 0;
    for (int threads : {1, 2, 3}) {
        for (int binTile : {8, 16, 24, 64, 128, 256}) {
            // The drawing order within a tile depends on the bin tile only.
            const std::uint64_t written =
                renderFast(scene, 1, 16, binTile).stats.count("pixels written");
            for (int renderTile : {7, 16, 64}) {
                const std::string what = "threads " + std::to_string(threads) + ", bin tile " +
                                         std::to_string(binTile) + ", tile " +
                                         std::to_string(renderTile);
                const Frame f = renderFast(scene, threads, renderTile, binTile);
                expectSameFrame(reference, f, what,
                                binTile == 64 ? Written::Same : fastWritten(true));
                EXPECT_EQ(f.stats.count("pixels written"), written) << what;
                EXPECT_TRUE(reference.image.rgbaPlane() == f.image.rgbaPlane()) << what;
                ++runs;
            }
        }
    }
    EXPECT_EQ(runs, 54);
}

// One object per triangle, so equal ids mean the same triangle and Z is compared there.
Scene splitIntoObjects(Scene scene) {
    const std::shared_ptr<const TriangleMesh> soup =
        std::get<MeshShape>(scene.objects.front().shape).mesh;
    const TriangleMesh& mesh = *soup;
    scene.objects.clear();
    for (const auto& tri : mesh.triangles) {
        auto one = std::make_shared<TriangleMesh>();
        for (int k = 0; k < 3; ++k) {
            one->positions.push_back(mesh.positions[tri[std::size_t(k)]]);
        }
        one->triangles.push_back({0, 1, 2});
        SceneObject o;
        o.shape = MeshShape{one, "triangle", false};
        scene.objects.push_back(std::move(o));
    }
    return scene;
}

TEST(HsrZBufferFast, MatchesTheRayCastOracle) {
    const Scene scene = splitIntoObjects(triangleSoup(300, 0.4, 4, 160, 120, 11));
    ASSERT_EQ(scene.objects.size(), 300u);
    const Frame f = renderFast(scene);
    const test::RayCastOracle oracle(scenePolygons(scene, {}));
    const Camera camera(scene.camera, scene.width, scene.height);
    const test::OracleImage reference = oracle.render(camera);
    const test::OracleComparison c = test::compareWithOracle(reference, f.image);
    ASSERT_EQ(c.pixels, std::size_t(scene.width) * std::size_t(scene.height));
    ASSERT_GE(double(reference.hits()), 0.25 * double(c.pixels));
    test::expectMatchesOracle(c, "soup");
}

// The inline rounding of the binning against std::llround (via snapToGrid), on random
// coordinates across the guard band and on every kind of halfway case.
TEST(HsrZBufferFast, GridRoundingEqualsLlround) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-16386, 16386);
    std::uniform_int_distribution<int> lattice(-16386 * 512, 16386 * 512);
    int cases = 0;
    for (int i = 0; i < 200000; ++i) {
        // Odd multiples of 1/512 are exactly halfway between two grid points.
        for (double v : {u(rng), lattice(rng) / 512.0, std::nextafter(lattice(rng) / 512.0, 0.0),
                         std::nextafter(lattice(rng) / 512.0, 1e9)}) {
            ASSERT_EQ(roundToGrid(v), snapToGrid(v)) << v;
            ++cases;
        }
    }
    EXPECT_EQ(cases, 800000);
}

// The kernels against brute force: setupCoverage + covers at every pixel of the image, for
// triangles with vertices on the half-pixel lattice, so many pixel centres lie exactly on
// edges and the top-left rule decides them; a second triangle sharing the first's edge must
// cover no centre twice.
TEST(HsrZBufferFast, KernelsFollowTheTopLeftRuleAtEveryPixel) {
    const int width = 77, height = 53, binTile = 16;
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> coord(-20, 2 * 80 + 20); // half pixels, beyond the image
    std::vector<std::uint64_t> keys(std::size_t(width * height));
    int triangles = 0, onEdge = 0;
    for (int trial = 0; trial < 400; ++trial) {
        ProjectedTriangle p{};
        for (int k = 0; k < 3; ++k) {
            p.raster[k] = Vec3d(0.5 * coord(rng), 0.5 * coord(rng), 1);
        }
        // Horizontal and vertical edges too, where the top/left/bottom/right cases differ.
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
        for (int simd = 0; simd < (zfastSimdAvailable() ? 2 : 1); ++simd) {
            std::fill(keys.begin(), keys.end(), kEmptyKey);
            KernelCounts counts;
            for (int ty = 0; ty < height; ty += binTile) {
                for (int tx = 0; tx < width; tx += binTile) {
                    const TileTarget tile{keys.data(),
                                          std::size_t(width),
                                          tx,
                                          ty,
                                          std::min(width, tx + binTile),
                                          std::min(height, ty + binTile)};
#if defined(SIGHTLINE_ZFAST_SIMD)
                    if (simd) {
                        drawTriangleSimd(s, p.invZ, 1, tile, counts);
                        continue;
                    }
#endif
                    drawTriangleScalar(s, p.invZ, 1, tile, counts);
                }
            }
            std::uint64_t covered = 0;
            for (int j = 0; j < height; ++j) {
                for (int i = 0; i < width; ++i) {
                    const bool expected = i >= cover.x0 && i < cover.x1 && j >= cover.y0 &&
                                          j < cover.y1 && cover.covers(i, j);
                    covered += expected ? 1 : 0;
                    const std::uint64_t got = keys[std::size_t(j * width + i)];
                    ASSERT_EQ(expected, got != kEmptyKey && std::uint32_t(got) == 1u)
                        << "trial " << trial << " pixel " << i << "," << j << " simd " << simd;
                    for (int k = 0; k < 3 && expected && simd == 0; ++k) {
                        onEdge += cover.edge[k].at(TriangleCoverage::centre(i),
                                                   TriangleCoverage::centre(j)) == 0;
                    }
                }
            }
            EXPECT_EQ(counts.tested, covered);
        }
        ++triangles;
    }
    EXPECT_GE(triangles, 200);
    EXPECT_GE(onEdge, 200); // the rule was exercised, not just interiors
}

// The bins against brute force: for every tile, the triangles whose candidate box (from
// hsr/Coverage.h's setupCoverage, not the binning's own snapping) meets the tile, in increasing
// index, for several tile sizes and group counts; each binned triangle's record (snapped eight
// at a time with AVX-512 where built in) holds what snapTriangle gives and its depth plane, and
// the tile's copy of it is that record.
TEST(HsrZBufferFast, BinsListEveryTriangleOfEveryTileInOrder) {
    const int width = 203, height = 117;
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> centre(-30, 240), size(0, 1), unit(-1, 1);
    std::vector<ProjectedTriangle> triangles;
    for (int i = 0; i < 3000; ++i) {
        ProjectedTriangle p{};
        // Mostly small, some up to 120 px, some sub-pixel (no centre) or degenerate.
        const double extent = i % 10 == 0 ? 120 * size(rng) : 6 * size(rng) * size(rng);
        const double cx = centre(rng), cy = 0.6 * centre(rng);
        for (int k = 0; k < 3; ++k) {
            p.raster[k] = Vec3d(cx + extent * unit(rng), cy + extent * unit(rng), 1);
        }
        if (i % 7 == 3) {
            // On odd multiples of 1/512: exactly halfway between grid points (the rounding's
            // ties, away from zero, on both sides of 0).
            for (Vec3d& r : p.raster) {
                r.x = (2 * std::round(r.x * 256) + 1) / 512;
                r.y = (2 * std::round(r.y * 256) - 1) / 512;
            }
        }
        if (i % 97 == 0) {
            p.raster[2] = p.raster[1]; // no area
        }
        p.invZ = {unit(rng), unit(rng), 2 + unit(rng)};
        triangles.push_back(p);
    }
    tbb::task_arena arena(2);
    int layouts = 0;
    std::uint64_t nonEmptyTiles = 0, multiTile = 0;
    for (int tileSize : {8, 16, 50, 64, 256}) {
        for (int groups : {1, 3, 8}) {
            TileBins bins;
            bins.configure(width, height, tileSize, groups);
            bins.bin(triangles, arena);
            ASSERT_EQ(bins.tilesX(), (width + tileSize - 1) / tileSize);
            ASSERT_EQ(bins.tilesY(), (height + tileSize - 1) / tileSize);
            std::uint64_t entries = 0;
            std::vector<int> tilesOf(triangles.size(), 0);
            for (int tile = 0; tile < bins.tileCount(); ++tile) {
                const int x0 = (tile % bins.tilesX()) * tileSize;
                const int y0 = (tile / bins.tilesX()) * tileSize;
                const int x1 = std::min(width, x0 + tileSize), y1 = std::min(height, y0 + tileSize);
                std::vector<std::uint32_t> expected;
                for (std::uint32_t t = 0; t < triangles.size(); ++t) {
                    TriangleCoverage c;
                    if (setupCoverage(triangles[t], width, height, c) && c.x0 < x1 && c.x1 > x0 &&
                        c.y0 < y1 && c.y1 > y0) {
                        expected.push_back(t);
                    }
                }
                const std::span<const std::uint32_t> got = bins.list(tile);
                ASSERT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), expected)
                    << "tile " << tile << " of size " << tileSize << ", groups " << groups;
                entries += got.size();
                nonEmptyTiles += got.empty() ? 0 : 1;
                const std::span<const BinRecord> copies = bins.binned(tile);
                ASSERT_EQ(copies.size(), got.size());
                for (std::size_t k = 0; k < got.size(); ++k) {
                    ASSERT_EQ(std::memcmp(&copies[k], &bins.records()[got[k]], sizeof(BinRecord)),
                              0);
                }
                for (const std::uint32_t t : got) {
                    ++tilesOf[t];
                    SnappedTriangle s;
                    ASSERT_TRUE(snapTriangle(triangles[t], width, height, s));
                    const BinRecord& r = bins.records()[t];
                    ASSERT_EQ(std::memcmp(&r.snapped, &s, sizeof s), 0) << t;
                    ASSERT_EQ(r.invZ.a, triangles[t].invZ.a);
                    ASSERT_EQ(r.invZ.b, triangles[t].invZ.b);
                    ASSERT_EQ(r.invZ.c, triangles[t].invZ.c);
                }
            }
            EXPECT_EQ(bins.entries(), entries);
            std::uint64_t binned = 0;
            for (const int n : tilesOf) {
                binned += n > 0 ? 1 : 0;
                multiTile += n > 1 ? 1 : 0;
            }
            EXPECT_EQ(bins.triangles(), binned);
            EXPECT_GT(binned, 1000u);
            EXPECT_LT(binned, triangles.size()); // some draw nothing and are left out
            ++layouts;
        }
    }
    EXPECT_EQ(layouts, 15);
    EXPECT_GT(nonEmptyTiles, 500u);
    EXPECT_GT(multiTile, 1000u); // triangles across tile borders were exercised
}

// `--zbuffer-path` takes notes or fast; anything else is bad input on render and bench alike.
TEST(HsrZBufferFast, UnknownPathIsBadInput) {
    const auto dir = std::filesystem::temp_directory_path() / "sightline_zfast_cli";
    std::filesystem::create_directories(dir);
    const std::string out = (dir / "never.exr").string();
    test::expectBadInput({"render", "--method", "zbuffer", "--zbuffer-path", "quick", "-o", out},
                         "--zbuffer-path", dir);
    test::expectBadInput({"bench", "--methods", "zbuffer", "--zbuffer-path", "quick", "--sizes",
                          "32x24", "--frames", "1"},
                         "--zbuffer-path", dir);
    EXPECT_FALSE(std::filesystem::exists(out));
    std::filesystem::remove_all(dir);
}

} // namespace
} // namespace sightline

// `roberts` (#26–#28, #35). Oracles, none of which uses hsr/Roberts*:
//  - edge visibility: points along every body edge (the edges from the scene object itself:
//    the box's corners or the polyhedron's faces), visible exactly when the segment from the
//    eye to the point crosses no body's interior, by clipping that segment against each body's
//    own plane inequalities in the body's object space (brute force);
//  - the body matrix: the sign of every column at random points against the object's own
//    inside test;
//  - penetration lines: the roots of body B's inside function along a dense grid of lines on
//    every face of box A (bisection), against the segments, and the segments' points on both
//    surfaces;
//  - the CLI: `--lines` JSON checked with the same edge samples; bad input by exit status.
#include "CliRunner.h"
#include "TempDirTest.h"
#include "bench/Sweep.h"
#include "core/scene/SceneLoader.h"
#include "hsr/RobertsRenderer.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace sightline {
namespace {

std::string sceneFile(const char* name) {
    return std::string(SIGHTLINE_SOURCE_DIR) + "/" + name;
}

// A body as the scene describes it: outward planes in object space (n·p + d ≤ 0 inside).
struct OracleBody {
    Transform renderFromObject;
    std::vector<Vec4d> planes;
    std::vector<std::pair<Vec3d, Vec3d>> edges; // world space
    double value(const Vec3d& world) const {
        const Vec3d p = renderFromObject.inverse().point(world);
        double v = -1e300;
        for (const Vec4d& q : planes) {
            v = std::max(v, glm::dot(Vec3d(q), p) + q.w);
        }
        return v;
    }
};

std::vector<OracleBody> oracleBodies(const Scene& scene) {
    std::vector<OracleBody> out;
    for (const SceneObject& o : scene.objects) {
        OracleBody b;
        b.renderFromObject = o.renderFromObject;
        if (const auto* box = std::get_if<BoxShape>(&o.shape)) {
            const Box3d& x = box->box;
            b.planes = {{1, 0, 0, -x.max.x}, {-1, 0, 0, x.min.x}, {0, 1, 0, -x.max.y},
                        {0, -1, 0, x.min.y}, {0, 0, 1, -x.max.z}, {0, 0, -1, x.min.z}};
            for (int i = 0; i < 8; ++i) {
                for (int bit = 1; bit < 8; bit <<= 1) {
                    if (!(i & bit)) {
                        b.edges.emplace_back(o.renderFromObject.point(x.corner(i)),
                                             o.renderFromObject.point(x.corner(i | bit)));
                    }
                }
            }
        } else {
            const Polyhedron& p = *std::get<PolyhedronShape>(o.shape).solid;
            b.planes = p.planes;
            std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
            for (const auto& face : p.faces) {
                for (std::size_t k = 0; k < face.size(); ++k) {
                    const std::uint32_t u = face[k], v = face[(k + 1) % face.size()];
                    if (seen.insert({std::min(u, v), std::max(u, v)}).second) {
                        b.edges.emplace_back(o.renderFromObject.point(p.vertices[u]),
                                             o.renderFromObject.point(p.vertices[v]));
                    }
                }
            }
        }
        out.push_back(std::move(b));
    }
    return out;
}

// Whether the segment eye → point passes through the body's interior deeper than `depth`
// (object units): clip it against the body's planes, Cyrus–Beck style.
bool crossesInterior(const OracleBody& body, const Vec3d& eye, const Vec3d& point, double depth) {
    const Vec3d a = body.renderFromObject.inverse().point(point);
    const Vec3d b = body.renderFromObject.inverse().point(eye);
    double s0 = 0, s1 = 1;
    for (const Vec4d& q : body.planes) {
        const double va = glm::dot(Vec3d(q), a) + q.w + depth;
        const double vb = glm::dot(Vec3d(q), b) + q.w + depth;
        if (va >= 0 && vb >= 0) {
            return false;
        }
        if (va >= 0) {
            s0 = std::max(s0, va / (va - vb));
        } else if (vb >= 0) {
            s1 = std::min(s1, va / (va - vb));
        }
    }
    return s1 - s0 > 1e-9;
}

bool oracleVisible(const std::vector<OracleBody>& bodies, const Vec3d& eye, const Vec3d& p) {
    for (const OracleBody& b : bodies) {
        if (crossesInterior(b, eye, p, 1e-7)) {
            return false;
        }
    }
    return true;
}

double distanceToSegment(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
    const Vec3d d = b - a;
    const double len2 = glm::dot(d, d);
    const double t = len2 > 0 ? std::clamp(glm::dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * d));
}

// Whether `p` lies on a visible edge segment of object `id`.
bool inVisibleSegment(const std::vector<LineSegment>& segments, std::uint32_t id, const Vec3d& p,
                      double tolerance) {
    for (const LineSegment& s : segments) {
        if (s.visible && s.objectId == id && s.kind == LineKind::Edge &&
            distanceToSegment(p, s.a, s.b) < tolerance) {
            return true;
        }
    }
    return false;
}

struct EdgeSample {
    std::uint32_t id;
    Vec3d p;
    bool visible;
};

// Samples along every edge, leaving out those within `guard` (in t) of a change of the
// oracle's answer: there a rounding decides, not the method.
std::vector<EdgeSample> edgeSamples(const Scene& scene, const Vec3d& eye, int perEdge) {
    const std::vector<OracleBody> bodies = oracleBodies(scene);
    std::vector<EdgeSample> out;
    const double guard = 0.3 / perEdge;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        for (const auto& [a, b] : bodies[i].edges) {
            for (int k = 1; k < perEdge; ++k) {
                const double t = double(k) / perEdge;
                const bool v = oracleVisible(bodies, eye, a + t * (b - a));
                if (oracleVisible(bodies, eye, a + (t - guard) * (b - a)) != v ||
                    oracleVisible(bodies, eye, a + (t + guard) * (b - a)) != v) {
                    continue;
                }
                out.push_back({std::uint32_t(i + 1), a + t * (b - a), v});
            }
        }
    }
    return out;
}

struct Agreement {
    int samples = 0, agree = 0, visible = 0, hidden = 0;
};

Agreement compareEdges(const Scene& scene, const std::vector<LineSegment>& segments,
                       const Vec3d& eye) {
    Agreement a;
    const double tolerance = 1e-6 * glm::length(scene.boundedExtent().extent());
    for (const EdgeSample& s : edgeSamples(scene, eye, 200)) {
        ++a.samples;
        (s.visible ? a.visible : a.hidden) += 1;
        a.agree += inVisibleSegment(segments, s.id, s.p, tolerance) == s.visible ? 1 : 0;
    }
    return a;
}

struct RobertsRun {
    RobertsRenderer method;
    Framebuffer image{1, 1};
    FrameStats stats;
};

void render(RobertsRun& run, const Scene& scene, int threads = 1) {
    RenderSettings settings;
    settings.threads = threads;
    run.method.setScene(scene, settings);
    const Camera camera(scene.camera, scene.width, scene.height);
    run.image = Framebuffer(scene.width, scene.height);
    run.method.renderFrame(camera, run.image, run.stats);
}

Scene withoutSpheres(Scene scene) {
    std::erase_if(scene.objects,
                  [](const SceneObject& o) { return o.kind() == ShapeKind::Sphere; });
    return scene;
}

TEST(Roberts, BodyMatrixIsPositiveExactlyInside) {
    const Scene scene = loadScene(sceneFile("tests/scenes/roberts.json"));
    const std::vector<OracleBody> oracle = oracleBodies(scene);
    RobertsRun run;
    render(run, scene);
    ASSERT_EQ(run.method.bodies().size(), 6u);
    std::mt19937 rng(7);
    int inside = 0, outside = 0, faces = 0;
    for (std::size_t i = 0; i < oracle.size(); ++i) {
        const RobertsBody& body = run.method.bodies()[i];
        // #27: the inner point gives positive components; each face's vertices zero.
        for (std::size_t f = 0; f < body.faces.size(); ++f) {
            EXPECT_GT(glm::dot(Vec4d(body.inner, 1.0), body.matrix[f]), 0);
            for (const std::uint32_t v : body.faces[f]) {
                EXPECT_NEAR(glm::dot(Vec4d(body.vertices[v], 1.0), body.matrix[f]), 0, 1e-9);
            }
            ++faces;
        }
        Box3d box = body.bounds;
        const Vec3d pad = 0.2 * box.extent();
        std::uniform_real_distribution<double> ux(box.min.x - pad.x, box.max.x + pad.x);
        std::uniform_real_distribution<double> uy(box.min.y - pad.y, box.max.y + pad.y);
        std::uniform_real_distribution<double> uz(box.min.z - pad.z, box.max.z + pad.z);
        for (int k = 0; k < 500; ++k) {
            const Vec3d p(ux(rng), uy(rng), uz(rng));
            const double v = oracle[i].value(p);
            if (std::abs(v) < 1e-6) {
                continue;
            }
            bool allPositive = true;
            for (const Vec4d& c : body.matrix) {
                allPositive = allPositive && glm::dot(Vec4d(p, 1.0), c) > 0;
            }
            EXPECT_EQ(allPositive, v < 0)
                << "body " << i << " at " << p.x << "," << p.y << "," << p.z;
            (v < 0 ? inside : outside) += 1;
        }
    }
    EXPECT_EQ(faces, 6 + 6 + 4 + 5 + 6 + 6);
    EXPECT_GT(inside, 300);
    EXPECT_GT(outside, 300);
}

TEST(Roberts, BackFacesAreThoseTheEyeIsInsideOf) {
    const Scene scene = loadScene(sceneFile("tests/scenes/roberts.json"));
    RobertsRun run;
    render(run, scene);
    int expected = 0, faces = 0;
    for (const OracleBody& b : oracleBodies(scene)) {
        const Vec3d eye = b.renderFromObject.inverse().point(scene.camera.eye);
        for (const Vec4d& q : b.planes) {
            expected += glm::dot(Vec3d(q), eye) + q.w < 0 ? 1 : 0;
            ++faces;
        }
    }
    EXPECT_EQ(faces, 33);
    EXPECT_EQ(run.stats.count("faces"), 33u);
    EXPECT_EQ(run.stats.count("back faces"), std::uint64_t(expected));
    EXPECT_GT(expected, 10);
}

// The scenes of the edge test: each with the bodies hiding, penetrating and touching, from
// more than one eye.
std::vector<std::pair<std::string, Scene>> edgeScenes() {
    std::vector<std::pair<std::string, Scene>> out;
    const Scene roberts = loadScene(sceneFile("tests/scenes/roberts.json"));
    out.emplace_back("roberts", roberts);
    Scene other = roberts;
    other.camera.eye = {-4, 3.5, -3};
    out.emplace_back("roberts from the left", other);
    other.camera.eye = {1.5, -1.5, 5.5};
    other.camera.lookAt = {-0.5, 0.2, 0.8};
    out.emplace_back("roberts from behind, below", other);
    out.emplace_back("interpenetrating",
                     withoutSpheres(loadScene(sceneFile("tests/scenes/interpenetrating.json"))));
    Scene many = generateSweepScene(SweepGenerator::Polyhedra, 40, 160, 120, 1);
    out.emplace_back("gen:polyhedra:40", many);
    return out;
}

TEST(Roberts, EdgeSamplesVisibleExactlyWhenTheWayToTheEyeIsFree) {
    int scenes = 0;
    for (const auto& [name, scene] : edgeScenes()) {
        SCOPED_TRACE(name);
        RobertsRun run;
        render(run, scene);
        const Agreement a = compareEdges(scene, run.method.vectors()->segments, scene.camera.eye);
        EXPECT_GT(a.samples, 3000);
        EXPECT_GT(a.visible, 500);
        EXPECT_GT(a.hidden, 500);
        EXPECT_GE(a.agree, 0.99 * a.samples) << a.agree << " of " << a.samples;
        EXPECT_GT(run.stats.count("hidden intervals"), 0u);
        EXPECT_GT(run.stats.count("edge-body tests"), 0u);
        ++scenes;
    }
    EXPECT_EQ(scenes, 5);
}

TEST(Roberts, SameLinesForAnyThreadCount) {
    const Scene scene = generateSweepScene(SweepGenerator::Polyhedra, 60, 160, 120, 3);
    RobertsRun one, four;
    render(one, scene, 1);
    render(four, scene, 4);
    const auto& a = one.method.vectors()->segments;
    const auto& b = four.method.vectors()->segments;
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 500u);
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_TRUE(a[i].a == b[i].a && a[i].b == b[i].b && a[i].visible == b[i].visible &&
                    a[i].objectId == b[i].objectId)
            << i;
    }
    EXPECT_TRUE(std::equal(one.image.objectIdPlane().begin(), one.image.objectIdPlane().end(),
                           four.image.objectIdPlane().begin()));
}

// Checks the penetration segments of objects 0 (a box) and 1 of `scene`; returns the number of
// brute-force roots found.
int checkPenetration(const Scene& scene) {
    const std::vector<OracleBody> oracle = oracleBodies(scene);
    RobertsRun run;
    render(run, scene);
    const auto& segments = run.method.penetrations();
    EXPECT_GE(segments.size(), 4u);
    const double tolerance = 1e-6;
    // Every segment lies on both surfaces.
    int onBoth = 0;
    for (const PenetrationSegment& s : segments) {
        for (int k = 0; k <= 20; ++k) {
            const Vec3d p = s.a + (k / 20.0) * (s.b - s.a);
            EXPECT_NEAR(oracle[0].value(p), 0, tolerance);
            EXPECT_NEAR(oracle[1].value(p), 0, tolerance);
            ++onBoth;
        }
    }
    EXPECT_GT(onBoth, 80);
    // Brute force: on a grid of lines over each face of box A (object space), the roots of
    // B's inside function (bisection); each must lie on a segment.
    const Box3d box = std::get<BoxShape>(scene.objects[0].shape).box;
    const Transform& toWorld = scene.objects[0].renderFromObject;
    int roots = 0, matched = 0;
    const int grid = 60;
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (int dir = 0; dir < 2; ++dir) {
                const int along = dir == 0 ? u : v, across = dir == 0 ? v : u;
                for (int g = 1; g < grid; ++g) {
                    Vec3d p0, p1;
                    p0[axis] = p1[axis] = side ? box.max[axis] : box.min[axis];
                    p0[across] = p1[across] =
                        box.min[across] + (box.max[across] - box.min[across]) * g / grid;
                    p0[along] = box.min[along];
                    p1[along] = box.max[along];
                    const int steps = 400;
                    for (int k = 0; k < steps; ++k) {
                        Vec3d a = toWorld.point(p0 + (p1 - p0) * (double(k) / steps));
                        Vec3d b = toWorld.point(p0 + (p1 - p0) * (double(k + 1) / steps));
                        double fa = oracle[1].value(a), fb = oracle[1].value(b);
                        if ((fa < 0) == (fb < 0)) {
                            continue;
                        }
                        for (int it = 0; it < 60; ++it) {
                            const Vec3d m = 0.5 * (a + b);
                            const double fm = oracle[1].value(m);
                            ((fm < 0) == (fa < 0) ? a : b) = m;
                            ((fm < 0) == (fa < 0) ? fa : fb) = fm;
                        }
                        ++roots;
                        bool on = false;
                        for (const PenetrationSegment& s : segments) {
                            on = on || distanceToSegment(a, s.a, s.b) < tolerance;
                        }
                        matched += on ? 1 : 0;
                    }
                }
            }
        }
    }
    EXPECT_EQ(matched, roots);
    // The frame carries them, some visible, with the penetration kind.
    int visible = 0;
    for (const LineSegment& s : run.method.vectors()->segments) {
        visible += s.kind == LineKind::Penetration && s.visible ? 1 : 0;
    }
    EXPECT_GT(visible, 0);
    EXPECT_EQ(run.stats.count("penetration segments"), segments.size());
    return roots;
}

TEST(Roberts, PenetrationLinesAreWhereTheSurfacesMeet) {
    // The slab and the post through it in roberts.json, both boxes.
    Scene scene = loadScene(sceneFile("tests/scenes/roberts.json"));
    scene.objects.resize(2);
    EXPECT_GT(checkPenetration(scene), 200);
    // A bar across two edges of a cube (it straddles the face x = 1 and passes through
    // z = ±1): the cut on those faces runs into the cube's own sides.
    Scene bar = scene;
    bar.objects[0].shape = BoxShape{Box3d{Vec3d(-1), Vec3d(1)}};
    bar.objects[0].renderFromObject = Transform{};
    bar.objects[1].shape = BoxShape{Box3d{Vec3d(-0.4, -0.5, -3), Vec3d(0.4, 0.5, 3)}};
    bar.objects[1].renderFromObject =
        Transform::rotate({0, 1, 0}, 10).then(Transform::translate({1.0, 0.2, 0}));
    EXPECT_GT(checkPenetration(bar), 200);
}

TEST(Roberts, TouchingBodiesHaveNoPenetrationLines) {
    // The base and the block on it in roberts.json share a face.
    Scene scene = loadScene(sceneFile("tests/scenes/roberts.json"));
    scene.objects.erase(scene.objects.begin(), scene.objects.begin() + 4);
    ASSERT_EQ(scene.objects.size(), 2u);
    RobertsRun run;
    render(run, scene);
    EXPECT_EQ(run.method.penetrations().size(), 0u);
}

TEST(Roberts, ImageDrawsTheVisibleLinesInTheBodysColour) {
    const Scene scene = loadScene(sceneFile("tests/scenes/roberts.json"));
    RobertsRun run;
    render(run, scene);
    std::set<std::uint32_t> ids(run.image.objectIdPlane().begin(), run.image.objectIdPlane().end());
    EXPECT_EQ(ids, (std::set<std::uint32_t>{0, 1, 2, 3, 4, 5, 6}));
    for (int y = 0; y < run.image.height(); ++y) {
        for (int x = 0; x < run.image.width(); ++x) {
            EXPECT_TRUE(std::isfinite(run.image.depth(x, y)) || run.image.objectId(x, y) == 0);
        }
    }
}

class RobertsCli : public test::TempDirTest {};

TEST_F(RobertsCli, LinesJsonHoldsEveryVisibleSample) {
    const std::string scenePath = sceneFile("tests/scenes/roberts.json");
    const std::string json = (dir() / "lines.json").string();
    const std::string exr = (dir() / "lines.exr").string();
    const test::CliResult r = test::runCli(
        {"render", scenePath, "--method", "roberts", "--lines", json, "-o", exr}, dir());
    ASSERT_EQ(r.status, 0) << r.err;
    std::ifstream in(json);
    const nlohmann::json doc = nlohmann::json::parse(in);
    std::vector<LineSegment> segments;
    for (const auto& s : doc.at("segments")) {
        const auto a = s.at("a"), b = s.at("b");
        segments.push_back({s.at("object").get<std::uint32_t>(),
                            s.at("kind") == "edge" ? LineKind::Edge : LineKind::Penetration,
                            s.at("visible").get<bool>(),
                            {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()},
                            {b[0].get<double>(), b[1].get<double>(), b[2].get<double>()}});
    }
    const Scene scene = loadScene(scenePath);
    const double tolerance = 1e-6 * glm::length(scene.boundedExtent().extent());
    int visibleSamples = 0, found = 0;
    for (const EdgeSample& s : edgeSamples(scene, scene.camera.eye, 100)) {
        if (s.visible) {
            ++visibleSamples;
            found += inVisibleSegment(segments, s.id, s.p, tolerance) ? 1 : 0;
        }
    }
    EXPECT_GT(visibleSamples, 500);
    EXPECT_GE(found, 0.99 * visibleSamples);
}

TEST_F(RobertsCli, OtherObjectTypesAreBadInput) {
    const std::string exr = (dir() / "out.exr").string();
    const std::string scene = sceneFile("tests/scenes/interpenetrating.json");
    test::expectBadInput({"render", scene, "--method", "roberts", "-o", exr},
                         "/objects/2: roberts takes only box and polyhedron bodies, not 'sphere'",
                         dir());
    const test::CliResult r =
        test::runCli({"render", scene, "--method", "roberts", "-o", exr}, dir());
    EXPECT_NE(r.err.find("interpenetrating.json"), std::string::npos) << r.err;
    EXPECT_EQ(listing(), (std::set<std::string>{"stderr.txt", "stdout.txt"}));
}

} // namespace
} // namespace sightline

// 3D segment clipping: #22 midpoint subdivision (box, truncated pyramid of vision) and #23
// Cyrus-Beck (any convex polyhedron). Oracle: exact clipping in rational arithmetic
// (Boost.Multiprecision cpp_rational on the doubles' exact values): every place where the
// segment meets a plane is a candidate t, and between candidates the exact inside test at the
// midpoint decides; the visible set is the union of inside candidates and inside gaps. The
// volumes' inequalities are written here from the parameters, not taken from the clippers.
#include "hsr/CyrusBeck3d.h"
#include "hsr/MidpointClip3d.h"

#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_int.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace sightline {
namespace {

using Q = boost::multiprecision::cpp_rational;

// a·x + b·y + c·z + d ≤ 0, exactly.
struct ExactPlane {
    Q a, b, c, d;
};

struct ExactClip {
    bool visible = false;
    Q t0, t1;
};

std::vector<ExactPlane> exactBox(const ClipBox3d& box) {
    const Q lx(box.lo.x), ly(box.lo.y), lz(box.lo.z), hx(box.hi.x), hy(box.hi.y), hz(box.hi.z);
    return {{-1, 0, 0, lx}, {1, 0, 0, -hx}, {0, -1, 0, ly},
            {0, 1, 0, -hy}, {0, 0, -1, lz}, {0, 0, 1, -hz}};
}

// The sides from #22: x ≤ (z − zC)·xR/(zF − zC) with zF − zC < 0 becomes
// (z − zC)·xR − x·(zF − zC) ≤ 0, and likewise for the others.
std::vector<ExactPlane> exactPyramid(const ViewPyramid3d& p) {
    const Q zc(p.zCentre), zn(p.zNear), zf(p.zFar), xl(p.xLeft), xr(p.xRight), yb(p.yBottom),
        yt(p.yTop);
    const Q k = zf - zc;
    return {{-k, 0, xr, -zc * xr}, {k, 0, -xl, zc * xl}, {0, -k, yt, -zc * yt},
            {0, k, -yb, zc * yb},  {0, 0, 1, -zn},       {0, 0, -1, zf}};
}

std::vector<ExactPlane> exactPlanes(const std::vector<Plane3d>& planes) {
    std::vector<ExactPlane> out;
    for (const Plane3d& p : planes) {
        out.push_back({Q(p.n.x), Q(p.n.y), Q(p.n.z), Q(p.d)});
    }
    return out;
}

ExactClip exactClip(const std::vector<ExactPlane>& planes, const Segment3d& s) {
    const Q ax(s.a.x), ay(s.a.y), az(s.a.z);
    const Q dx = Q(s.b.x) - ax, dy = Q(s.b.y) - ay, dz = Q(s.b.z) - az;
    // Each plane as f(t) = f0 + t·f1 along the segment.
    std::vector<std::pair<Q, Q>> f;
    std::vector<Q> cand{Q(0), Q(1)};
    for (const ExactPlane& p : planes) {
        const Q f0 = p.a * ax + p.b * ay + p.c * az + p.d;
        const Q f1 = p.a * dx + p.b * dy + p.c * dz;
        f.emplace_back(f0, f1);
        if (f1 != 0) {
            const Q t = -f0 / f1;
            if (t > 0 && t < 1) {
                cand.push_back(t);
            }
        }
    }
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    auto inside = [&](const Q& t) {
        for (const auto& [f0, f1] : f) {
            if (f0 + t * f1 > 0) {
                return false;
            }
        }
        return true;
    };
    ExactClip r;
    auto take = [&](const Q& lo, const Q& hi) {
        if (!r.visible) {
            r = {true, lo, hi};
        }
        r.t0 = std::min(r.t0, lo);
        r.t1 = std::max(r.t1, hi);
    };
    for (std::size_t k = 0; k < cand.size(); ++k) {
        if (inside(cand[k])) {
            take(cand[k], cand[k]);
        }
        if (k + 1 < cand.size() && inside((cand[k] + cand[k + 1]) / 2)) {
            take(cand[k], cand[k + 1]);
        }
    }
    return r;
}

Vec3d at(const Segment3d& s, double t) {
    return s.a + t * (s.b - s.a);
}

double toDouble(const Q& q) {
    return q.convert_to<double>();
}

// The exact visible length, and the distance between the clipped ends and the exact ones.
struct Agreement {
    double exactLength = 0;
    double endError = 0;
};

Agreement compare(const ExactClip& e, const Clip3dResult& r, const Segment3d& s) {
    Agreement g;
    const double len = glm::length(s.b - s.a);
    if (e.visible) {
        g.exactLength = toDouble(e.t1 - e.t0) * len;
    }
    if (e.visible && r.visible) {
        g.endError = std::max(glm::length(r.part.a - at(s, toDouble(e.t0))),
                              glm::length(r.part.b - at(s, toDouble(e.t1))));
    }
    return g;
}

const ClipBox3d kBox{{-1, -2, -3}, {2, 1, 0.5}};
const ViewPyramid3d kPyramid{5, 2, -6, -3, 4, -2, 2.5};

Segment3d randomSegment(std::mt19937& rng, const Vec3d& lo, const Vec3d& hi) {
    std::uniform_real_distribution<double> u(0, 1);
    auto point = [&] { return lo + Vec3d(u(rng), u(rng), u(rng)) * (hi - lo); };
    Segment3d s{point(), point()};
    if (u(rng) < 0.05) {
        s.b = s.a; // zero length
    }
    return s;
}

// Checks one clipper against the exact clip: ends within `tol`; a visible part longer than
// `lost` must be found; a found part with no exact counterpart must be a rounding border case.
struct Tally {
    int cases = 0, visible = 0, invisible = 0, tiny = 0, border = 0;
};

void check(const ExactClip& e, const Clip3dResult& r, const Segment3d& s, double tol, double lost,
           Tally& tally, const char* what) {
    const Agreement g = compare(e, r, s);
    ++tally.cases;
    if (e.visible && g.exactLength > lost) {
        ++tally.visible;
        ASSERT_TRUE(r.visible) << what << " lost a part of length " << g.exactLength;
        EXPECT_LE(g.endError, tol) << what;
    } else if (e.visible) {
        // A part no longer than `lost` (a touching point, a zero-length segment inside): may be
        // missed; if found, in the right place.
        ++(r.visible ? tally.tiny : tally.border);
        EXPECT_LE(g.endError, tol) << what;
    } else {
        ++tally.invisible;
        if (r.visible) {
            ++tally.border; // only a rounding border case may show a part
            EXPECT_LE(glm::length(r.part.b - r.part.a), tol) << what << " found a phantom part";
        }
    }
    if (r.visible) {
        EXPECT_LE(r.t0, r.t1);
        EXPECT_NEAR(glm::length(r.part.a - at(s, r.t0)), 0, 1e-12 * (1 + glm::length(s.a)));
        EXPECT_NEAR(glm::length(r.part.b - at(s, r.t1)), 0, 1e-12 * (1 + glm::length(s.b)));
    }
}

TEST(HsrClip3d, EndCodes) {
    EXPECT_EQ(kBox.code({0, 0, 0}), 0u);
    EXPECT_EQ(kBox.code({-1, 1, 0.5}), 0u); // closed
    EXPECT_EQ(kBox.code({-2, 0, 0}), kCodeLeft);
    EXPECT_EQ(kBox.code({3, 2, 1}), kCodeRight | kCodeTop | kCodeNear);
    EXPECT_EQ(kBox.code({0, -3, -4}), kCodeBottom | kCodeFar);
    // The pyramid widens away from the centre (z = 5): at z = −6 x reaches 4, at z = 2 only
    // 4·3/11.
    EXPECT_EQ(kPyramid.code({3.9, 0, -6}), 0u);
    EXPECT_EQ(kPyramid.code({1.2, 0, 2}), kCodeRight);
    EXPECT_EQ(kPyramid.code({-1.0, 0, 2}), kCodeLeft);
    EXPECT_EQ(kPyramid.code({0, 0.7, 2}), kCodeTop);
    EXPECT_EQ(kPyramid.code({0, -0.6, 2}), kCodeBottom);
    EXPECT_EQ(kPyramid.code({0, 0, 3}), kCodeNear);
    EXPECT_EQ(kPyramid.code({0, 0, -7}), kCodeFar);
}

TEST(HsrClip3d, HandCases) {
    const ClipBox3d cube{{-1, -1, -1}, {1, 1, 1}};
    const auto planes = cube.planes();
    struct Case {
        Segment3d s;
        bool visible;
        Segment3d part;
    };
    const Case cases[] = {
        {{{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}}, true, {{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}}},
        {{{2, 0, 0}, {3, 1, 1}}, false, {}},                              // one side
        {{{-2, 0, 0}, {2, 0, 0}}, true, {{-1, 0, 0}, {1, 0, 0}}},         // two planes
        {{{0.5, 0, 3}, {0.5, 0, -3}}, true, {{0.5, 0, 1}, {0.5, 0, -1}}}, // near and far
        {{{0, 2.5, 0}, {2.5, 0, 0}}, false, {}},                  // past a corner, no common bit
        {{{2, 0, 1}, {0, 2, 1}}, true, {{1, 1, 1}, {1, 1, 1}}},   // touches a corner
        {{{1, 1, -2}, {1, 1, 2}}, true, {{1, 1, -1}, {1, 1, 1}}}, // along an edge
        {{{0.2, 0.3, 0.4}, {0.2, 0.3, 0.4}}, true, {{0.2, 0.3, 0.4}, {0.2, 0.3, 0.4}}}, // a point
        {{{0.2, 3, 0.4}, {0.2, 3, 0.4}}, false, {}}, // a point outside
        {{{2, 1, 0}, {3, 1, 0}}, false, {}},         // in a face plane, outside
        // Past the edge x = y = 1 by 1e-7 < epsilon (the line x + y = 2 + 1e-7, cut off centre):
        // undecided pieces shrink below epsilon with both ends outside (one right, one top)
        // before a midpoint falls into the thin right-and-top region; they must be dropped.
        {{{2.3 + 5e-8, -0.3 + 5e-8, 0}, {0.3 + 5e-8, 1.7 + 5e-8, 0}}, false, {}},
    };
    int n = 0;
    const double eps = 1e-6;
    for (const Case& c : cases) {
        const ExactClip e = exactClip(exactBox(cube), c.s);
        ASSERT_EQ(e.visible, c.visible) << "oracle, case " << n;
        if (c.visible) {
            EXPECT_LE(glm::length(at(c.s, toDouble(e.t0)) - c.part.a), 1e-15) << "oracle " << n;
            EXPECT_LE(glm::length(at(c.s, toDouble(e.t1)) - c.part.b), 1e-15) << "oracle " << n;
        }
        const Clip3dResult cb = clipCyrusBeck3d(planes, c.s);
        ASSERT_EQ(cb.visible, c.visible) << "Cyrus-Beck, case " << n;
        if (c.visible) {
            EXPECT_LE(glm::length(cb.part.a - c.part.a), 1e-15) << "Cyrus-Beck " << n;
            EXPECT_LE(glm::length(cb.part.b - c.part.b), 1e-15) << "Cyrus-Beck " << n;
        }
        const Clip3dResult mp = clipMidpoint3d(cube, c.s, eps);
        const bool pointLike =
            c.visible && glm::length(c.part.b - c.part.a) < eps && c.s.a != c.s.b;
        if (!pointLike) { // a single touching point may be missed by the midpoint method
            ASSERT_EQ(mp.visible, c.visible) << "midpoint, case " << n;
        }
        if (mp.visible) {
            EXPECT_LE(glm::length(mp.part.a - c.part.a), eps) << "midpoint " << n;
            EXPECT_LE(glm::length(mp.part.b - c.part.b), eps) << "midpoint " << n;
        }
        ++n;
    }
    EXPECT_EQ(n, 11);
    EXPECT_THROW(clipMidpoint3d(cube, {}, 0), std::invalid_argument);
    EXPECT_FALSE(clipMidpoint3d(cube, {{0, 0, 0}, {NAN, 0, 0}}, 1e-3).visible);
    EXPECT_FALSE(clipCyrusBeck3d(planes, {{0, 0, 0}, {0, INFINITY, 0}}).visible);
    EXPECT_FALSE(clipMidpoint3d(ClipBox3d{{1, 0, 0}, {0, 1, 1}}, {{0, 0, 0}, {1, 1, 1}}, 1e-3)
                     .visible); // an invalid box
}

TEST(HsrClip3d, MidpointAgainstExactOnBoxAndPyramid) {
    std::mt19937 rng(2201);
    const double eps = 1e-4;
    Tally box, pyr;
    for (int i = 0; i < 3000; ++i) {
        const Segment3d s = randomSegment(rng, {-3, -4, -5}, {4, 3, 2.5});
        check(exactClip(exactBox(kBox), s), clipMidpoint3d(kBox, s, eps), s, eps * (1 + 1e-9),
              2 * eps, box, "midpoint box");
        const Segment3d t = randomSegment(rng, {-6, -5, -8}, {7, 5, 6});
        check(exactClip(exactPyramid(kPyramid), t), clipMidpoint3d(kPyramid, t, eps), t,
              eps * (1 + 1e-9), 2 * eps, pyr, "midpoint pyramid");
    }
    EXPECT_EQ(box.cases, 3000);
    EXPECT_EQ(pyr.cases, 3000);
    // Both outcomes are well represented.
    EXPECT_GT(box.visible, 600);
    EXPECT_GT(box.invisible, 600);
    EXPECT_GT(pyr.visible, 600);
    EXPECT_GT(pyr.invisible, 600);
    EXPECT_LT(box.border + pyr.border, 30);
}

TEST(HsrClip3d, CyrusBeckAgainstExact) {
    std::mt19937 rng(2301);
    std::uniform_real_distribution<double> u(-1, 1);
    Tally box, pyr, poly;
    const auto boxPlanes = kBox.planes();
    const auto pyrPlanes = kPyramid.planes();
    for (int i = 0; i < 2000; ++i) {
        const Segment3d s = randomSegment(rng, {-3, -4, -5}, {4, 3, 2.5});
        check(exactClip(exactBox(kBox), s), clipCyrusBeck3d(boxPlanes, s), s, 1e-9, 1e-9, box,
              "Cyrus-Beck box");
        const Segment3d t = randomSegment(rng, {-6, -5, -8}, {7, 5, 6});
        check(exactClip(exactPyramid(kPyramid), t), clipCyrusBeck3d(pyrPlanes, t), t, 1e-9, 1e-9,
              pyr, "Cyrus-Beck pyramid");
    }
    // Random convex polyhedra: 8-30 tangent planes of the unit sphere plus a bounding box.
    for (int body = 0; body < 40; ++body) {
        std::vector<Plane3d> planes;
        for (const Plane3d& p : ClipBox3d{{-1.2, -1.2, -1.2}, {1.2, 1.2, 1.2}}.planes()) {
            planes.push_back(p);
        }
        const int extra = 8 + body % 23;
        for (int k = 0; k < extra; ++k) {
            Vec3d n(u(rng), u(rng), u(rng));
            if (glm::length(n) < 0.1) {
                n = {0, 1, 0};
            }
            planes.push_back({glm::normalize(n), -1.0});
        }
        const std::vector<ExactPlane> exact = exactPlanes(planes);
        for (int k = 0; k < 50; ++k) {
            const Segment3d s = randomSegment(rng, {-2, -2, -2}, {2, 2, 2});
            check(exactClip(exact, s), clipCyrusBeck3d(planes, s), s, 1e-9, 1e-9, poly,
                  "Cyrus-Beck polyhedron");
        }
    }
    EXPECT_EQ(box.cases, 2000);
    EXPECT_EQ(pyr.cases, 2000);
    EXPECT_EQ(poly.cases, 2000);
    EXPECT_GT(poly.visible, 400);
    EXPECT_GT(poly.invisible, 400);
    EXPECT_LT(box.border + pyr.border + poly.border, 10);
}

TEST(HsrClip3d, MidpointAgreesWithCyrusBeckOnABox) {
    std::mt19937 rng(2302);
    const double eps = 1e-5;
    const auto planes = kBox.planes();
    int cases = 0, visible = 0;
    for (int i = 0; i < 5000; ++i) {
        const Segment3d s = randomSegment(rng, {-3, -4, -5}, {4, 3, 2.5});
        const Clip3dResult cb = clipCyrusBeck3d(planes, s);
        const Clip3dResult mp = clipMidpoint3d(kBox, s, eps);
        const double len = cb.visible ? glm::length(cb.part.b - cb.part.a) : 0;
        if (len > 2 * eps) {
            ASSERT_TRUE(mp.visible);
            EXPECT_LE(glm::length(mp.part.a - cb.part.a), eps);
            EXPECT_LE(glm::length(mp.part.b - cb.part.b), eps);
            ++visible;
        } else if (mp.visible) {
            EXPECT_LE(glm::length(mp.part.b - mp.part.a), 3 * eps);
        }
        ++cases;
    }
    EXPECT_EQ(cases, 5000);
    EXPECT_GT(visible, 1000);
}

} // namespace
} // namespace sightline

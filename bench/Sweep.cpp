#include "bench/Sweep.h"

#include "core/scene/SceneError.h"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace sightline {

const char* sweepGeneratorName(SweepGenerator g) {
    switch (g) {
    case SweepGenerator::Spheres:
        return "spheres";
    case SweepGenerator::Triangles:
        return "triangles";
    case SweepGenerator::Polyhedra:
        return "polyhedra";
    case SweepGenerator::Heightfield:
        return "heightfield";
    }
    return "?";
}

std::optional<SweepGenerator> parseSweepGenerator(const std::string& name) {
    for (SweepGenerator g : {SweepGenerator::Spheres, SweepGenerator::Triangles,
                             SweepGenerator::Polyhedra, SweepGenerator::Heightfield}) {
        if (name == sweepGeneratorName(g)) {
            return g;
        }
    }
    return std::nullopt;
}

const char* sweepVariableName(SweepVariable v) {
    switch (v) {
    case SweepVariable::Objects:
        return "objects";
    case SweepVariable::Pixels:
        return "pixels";
    case SweepVariable::Depth:
        return "depth";
    case SweepVariable::Coherence:
        return "coherence";
    }
    return "?";
}

SweepRange parseSweepSpec(const std::string& text) {
    struct Kind {
        SweepVariable variable;
        long long max;
    };
    const Kind kinds[] = {{SweepVariable::Objects, kMaxSweepObjects},
                          {SweepVariable::Pixels, kMaxSweepPixels},
                          {SweepVariable::Depth, kMaxSweepDepth},
                          {SweepVariable::Coherence, kMaxSweepCoherence}};
    const std::size_t eq = text.find('=');
    const std::string name = text.substr(0, eq);
    for (const Kind& kind : kinds) {
        if (name != sweepVariableName(kind.variable)) {
            continue;
        }
        long long lo = 0, hi = 0;
        int used = 0;
        const std::string rest = eq == std::string::npos ? "" : text.substr(eq + 1);
        if (std::sscanf(rest.c_str(), "%lld..%lld%n", &lo, &hi, &used) != 2 ||
            used != int(rest.size()) || lo < 1 || hi < lo || hi > kind.max) {
            throw InputError("--sweep: '" + text + "' is not " + name +
                             "=LO..HI with 1 <= LO <= HI <= " + std::to_string(kind.max));
        }
        return {lo, hi, kind.variable};
    }
    throw InputError("--sweep: '" + text +
                     "' is not VARIABLE=LO..HI with VARIABLE objects, pixels, depth or coherence");
}

std::vector<std::pair<int, int>> sweepPixelSizes(const SweepRange& range, int perDecade, int width,
                                                 int height) {
    const double aspect = double(width) / double(height);
    std::vector<std::pair<int, int>> sizes;
    for (const long long p : sweepCounts(range, perDecade)) {
        const long long h =
            std::clamp<long long>(std::llround(std::sqrt(double(p) / aspect)), 1, 16384);
        const long long w = std::clamp<long long>(std::llround(double(h) * aspect), 1, 16384);
        if (sizes.empty() || w * h > (long long)sizes.back().first * sizes.back().second) {
            sizes.emplace_back(int(w), int(h));
        }
    }
    return sizes;
}

std::vector<long long> sweepCounts(const SweepRange& range, int perDecade) {
    std::vector<long long> out{range.lo};
    const int steps = std::max(perDecade, 1);
    for (int i = 1;; ++i) {
        const double x = double(range.lo) * std::pow(10.0, double(i) / steps);
        if (!(x < double(range.hi))) {
            break;
        }
        const long long n = std::llround(x);
        if (n > out.back() && n < range.hi) {
            out.push_back(n);
        }
    }
    if (range.hi > out.back()) {
        out.push_back(range.hi);
    }
    return out;
}

namespace {

// A uniformly random rotation: a unit quaternion from three uniforms (Shoemake 1992).
Transform randomRotation(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    const double u1 = u(rng), u2 = 2 * kPi * u(rng), u3 = 2 * kPi * u(rng);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    const double w = a * std::sin(u2), x = a * std::cos(u2), y = b * std::sin(u3),
                 z = b * std::cos(u3);
    // Axis-angle of the quaternion (w, x, y, z).
    const double angle = 2 * std::acos(std::clamp(w, -1.0, 1.0));
    const Vec3d axis(x, y, z);
    return glm::length(axis) > 1e-12 ? Transform::rotate(axis, angle * 180 / kPi) : Transform{};
}

// The heightfield sweep's grid side bounds: a million samples at most
// (core/geometry/Heightfield.h).
constexpr long long kMaxHeightfieldGridSide = 1000;

// One N × N grid of a smooth function over [−1, 1]², hills and a ripple across them, seen from
// the front and above so that the near hills hide parts of the far ones (#25's test case).
Scene heightfieldScene(long long n, int width, int height) {
    if (n < 2 || n > kMaxHeightfieldGridSide) {
        throw InputError("gen:heightfield:" + std::to_string(n) + ": the grid side must be 2 to " +
                         std::to_string(kMaxHeightfieldGridSide));
    }
    Scene s;
    s.width = width;
    s.height = height;
    s.camera.eye = {0.2, 1.1, -2.6};
    s.camera.lookAt = {0, 0, 0.1};
    s.camera.fovY = 45;
    s.background = {0.05, 0.05, 0.1};
    s.maxDepth = 0;
    s.lights.push_back({Vec3d(-3, 5, -6), Vec3d(1)});
    s.materials.push_back(Material{});
    SceneObject o;
    o.shape = makeHeightfield("0.3*sin(3*x)*cos(2.5*z) + 0.08*sin(6*x + 5*z)", {-1, 1}, {-1, 1},
                              int(n), int(n));
    o.name = "heightfield";
    s.objects.push_back(std::move(o));
    return s;
}

} // namespace

Scene generateSweepScene(SweepGenerator g, long long n, int width, int height, std::uint32_t seed) {
    if (g == SweepGenerator::Heightfield) {
        return heightfieldScene(n, width, height);
    }
    Scene s;
    s.width = width;
    s.height = height;
    s.camera.eye = {0, 0, -4.5};
    s.camera.lookAt = {0, 0, 0};
    s.camera.fovY = 45;
    s.background = {0.05, 0.05, 0.1};
    s.maxDepth = 0;
    s.lights.push_back({Vec3d(-3, 5, -6), Vec3d(1)});
    s.materials.push_back(Material{});
    std::mt19937 rng(seed + std::uint32_t(g) * 7919u);
    std::uniform_real_distribution<double> pos(-1, 1);
    std::uniform_real_distribution<double> unit(0.5, 1);
    // Every object's size ∝ N^(−1/3), so N objects fill the same fraction of the cube: about
    // 11% for spheres ((4/3)π·0.6³ / 8).
    const double r = 0.6 / std::cbrt(double(n));
    if (g == SweepGenerator::Triangles) {
        auto mesh = std::make_shared<TriangleMesh>();
        mesh->positions.reserve(std::size_t(3 * n));
        mesh->triangles.reserve(std::size_t(n));
        for (long long i = 0; i < n; ++i) {
            const Vec3d c(pos(rng), pos(rng), pos(rng));
            const auto base = std::uint32_t(mesh->positions.size());
            for (int v = 0; v < 3; ++v) {
                const Vec3d d(pos(rng), pos(rng), pos(rng));
                mesh->positions.push_back(Vec3f(c + 1.5 * r * d));
            }
            mesh->triangles.push_back({base, base + 1, base + 2});
        }
        SceneObject o;
        o.shape = MeshShape{mesh, "generated", false};
        o.name = "triangles";
        s.objects.push_back(std::move(o));
        return s;
    }
    s.objects.reserve(std::size_t(n));
    for (long long i = 0; i < n; ++i) {
        const Vec3d c(pos(rng), pos(rng), pos(rng));
        SceneObject o;
        if (g == SweepGenerator::Spheres) {
            o.shape = SphereShape{c, r};
        } else {
            // A convex polyhedron: a box with random half-extents in [r/2, r], randomly turned.
            const Vec3d half = r * Vec3d(unit(rng), unit(rng), unit(rng));
            o.shape = BoxShape{Box3d{-half, half}};
            o.renderFromObject = randomRotation(rng).then(Transform::translate(c));
        }
        s.objects.push_back(std::move(o));
    }
    return s;
}

std::optional<GeneratedSceneName> parseGeneratedSceneName(const std::string& argument) {
    const std::string prefix = kGeneratedScenePrefix;
    if (argument.rfind(prefix, 0) != 0) {
        return std::nullopt;
    }
    const std::string rest = argument.substr(prefix.size());
    const std::size_t colon = rest.find(':');
    const std::string expected =
        "expected gen:KIND:N with KIND spheres, triangles or polyhedra "
        "and 1 <= N <= " +
        std::to_string(kMaxSweepObjects) +
        ", or heightfield and 2 <= N <= " + std::to_string(kMaxHeightfieldGridSide);
    const std::string kind = rest.substr(0, colon);
    const auto g = parseSweepGenerator(kind);
    if (!g) {
        throw InputError("scene '" + argument + "': unknown generated scene kind '" + kind + "' (" +
                         expected + ")");
    }
    long long n = 0;
    int used = 0;
    const std::string count = colon == std::string::npos ? "" : rest.substr(colon + 1);
    if (std::sscanf(count.c_str(), "%lld%n", &n, &used) != 1 || used != int(count.size()) ||
        count.empty() || !std::isdigit(static_cast<unsigned char>(count[0])) || n < 1 ||
        n > kMaxSweepObjects) {
        throw InputError("scene '" + argument + "': '" + count + "' is not an object count (" +
                         expected + ")");
    }
    if (*g == SweepGenerator::Heightfield && (n < 2 || n > kMaxHeightfieldGridSide)) {
        throw InputError("scene '" + argument + "': '" + count + "' is not a grid side (" +
                         expected + ")");
    }
    return GeneratedSceneName{*g, n};
}

Scene generateNamedScene(const GeneratedSceneName& name, int width, int height) {
    Scene s = generateSweepScene(name.generator, name.objects, width, height);
    if (name.generator == SweepGenerator::Heightfield) {
        return s;
    }
    // At distance D the frame's half-height is D·tan(fovY/2) and its half-width that × aspect;
    // both within the cube's half-edge 1 at its mid-plane z = 0 when D = 1 / (tan · max(a, 1)).
    const double aspect = double(width) / double(height);
    const double distance = 1.0 / (std::tan(radians(s.camera.fovY) * 0.5) * std::max(aspect, 1.0));
    s.camera.eye = {0, 0, -distance};
    return s;
}

double PowerFit::countAt(double t) const {
    if (points < 2 || !(k > 0) || !(c > 0) || !(t > 0)) {
        return 0;
    }
    return std::pow(t / c, 1.0 / k);
}

bool PowerFit::trusted() const {
    return points >= 3 && r2 >= kMinTrustedR2;
}

double studentT975(int dof) {
    if (dof < 1) {
        return std::numeric_limits<double>::infinity();
    }
    return boost::math::quantile(boost::math::students_t(double(dof)), 0.975);
}

PowerFit fitPowerLaw(const std::vector<double>& counts, const std::vector<double>& times) {
    PowerFit fit;
    std::vector<double> x, y;
    for (std::size_t i = 0; i < std::min(counts.size(), times.size()); ++i) {
        if (counts[i] > 0 && times[i] > 0 && std::isfinite(times[i])) {
            x.push_back(std::log(counts[i]));
            y.push_back(std::log(times[i]));
        }
    }
    const double m = double(x.size());
    if (x.size() < 2) {
        return fit;
    }
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        mx += x[i];
        my += y[i];
    }
    mx /= m;
    my /= m;
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
        syy += (y[i] - my) * (y[i] - my);
    }
    if (!(sxx > 0)) {
        return fit; // all N equal: no slope
    }
    fit.points = int(x.size());
    fit.k = sxy / sxx;
    fit.c = std::exp(my - fit.k * mx);
    fit.r2 = syy > 0 ? std::min(1.0, (sxy * sxy) / (sxx * syy)) : 1.0;
    // The residual sum of squares Σ(y − ŷ)², over points − 2 degrees of freedom.
    const int dof = fit.points - 2;
    if (dof < 1) {
        fit.kLow = -std::numeric_limits<double>::infinity();
        fit.kHigh = std::numeric_limits<double>::infinity();
        return fit;
    }
    double residual = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double r = y[i] - (my + fit.k * (x[i] - mx));
        residual += r * r;
    }
    fit.kError = std::sqrt(residual / double(dof) / sxx);
    const double half = studentT975(dof) * fit.kError;
    fit.kLow = fit.k - half;
    fit.kHigh = fit.k + half;
    return fit;
}

long long largestWithin(const std::vector<long long>& counts, const std::vector<double>& times,
                        double budget) {
    std::vector<std::pair<long long, double>> byCount;
    for (std::size_t i = 0; i < std::min(counts.size(), times.size()); ++i) {
        byCount.emplace_back(counts[i], times[i]);
    }
    std::sort(byCount.begin(), byCount.end());
    long long best = 0;
    for (const auto& [n, t] : byCount) {
        if (!(t <= budget)) {
            break;
        }
        best = n;
    }
    return best;
}

} // namespace sightline

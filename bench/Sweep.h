// The complexity sweep of `sightline bench --sweep objects=LO..HI`: generated scenes of N random
// objects (spheres, triangles or convex polyhedra) for N in a geometric series, and the fit of
// the cost exponent k in t ≈ c·N^k — the empirical form of Sutherland, Sproull and Schumacker's
// 1974 characterization of hidden-surface algorithms by how their cost grows with the scene.
#pragma once

#include "core/scene/Scene.h"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sightline {

enum class SweepGenerator { Spheres, Triangles, Polyhedra, Heightfield };

// "spheres", "triangles", "polyhedra", "heightfield"
const char* sweepGeneratorName(SweepGenerator g);
std::optional<SweepGenerator> parseSweepGenerator(const std::string& name);

// What a sweep varies (docs/bench-harness.md, "Sweeps"): the number of objects N; the image's
// pixels M at a fixed N; the depth complexity at a fixed N (bench/LayerScene.h); the coherence,
// as the mean area of a triangle in pixels, at a fixed depth complexity (the same covered area
// as few large or many small triangles).
enum class SweepVariable { Objects, Pixels, Depth, Coherence };
const char* sweepVariableName(SweepVariable v); // "objects", "pixels", "depth", "coherence"

struct SweepRange {
    long long lo = 100;
    long long hi = 100000;
    SweepVariable variable = SweepVariable::Objects;
};

// "VARIABLE=LO..HI" with VARIABLE objects, pixels, depth or coherence and 1 <= LO <= HI <= the
// variable's maximum (kMaxSweepObjects, kMaxSweepPixels, kMaxSweepDepth, kMaxSweepCoherence);
// throws InputError naming --sweep.
constexpr long long kMaxSweepObjects = 10000000;
constexpr long long kMaxSweepPixels = 16384LL * 16384LL;
constexpr long long kMaxSweepDepth = 1000;
constexpr long long kMaxSweepCoherence = 10000000;
SweepRange parseSweepSpec(const std::string& text);

// The image sizes of a pixel sweep: for each count P of sweepCounts(range, perDecade) the size
// w × h nearest P pixels at the aspect width/height (h = round(sqrt(P / aspect)), w =
// round(h · aspect), both >= 1 and <= 16384), duplicates dropped; strictly increasing in w · h.
std::vector<std::pair<int, int>> sweepPixelSizes(const SweepRange& range, int perDecade, int width,
                                                 int height);

// LO, then LO·10^(i/perDecade) rounded, ..., always ending with HI; strictly increasing.
std::vector<long long> sweepCounts(const SweepRange& range, int perDecade);

// N random objects of the kind `g` in the cube [−1, 1]³, sized so that the fraction of the
// cube they fill stays the same for every N (a sphere's radius ∝ N^(−1/3)), seen by a camera at
// (0, 0, −4.5) looking at the origin, lit by one point light, with no reflection or refraction.
// Triangles form one mesh object of N triangles. The same (g, n, seed) gives the same scene.
// Heightfield is not random: one N × N grid (2 <= N <= 1000, the sample cap; InputError
// otherwise) of a smooth function over [−1, 1]², seen obliquely from the front and above, for
// floating-horizon (#25) and every other method alike.
Scene generateSweepScene(SweepGenerator g, long long n, int width, int height,
                         std::uint32_t seed = 1974);

// A scene argument of `sightline bench` that names a generated scene instead of a file:
// "gen:KIND:N" with KIND spheres, triangles or polyhedra and 1 <= N <= kMaxSweepObjects, so a
// workload of a performance target is one command (gen:triangles:1000000 is the random soup);
// or KIND heightfield, N the grid side (gen:heightfield:200 is a 200 × 200 grid).
struct GeneratedSceneName {
    SweepGenerator generator = SweepGenerator::Triangles;
    long long objects = 0;
};
constexpr const char* kGeneratedScenePrefix = "gen:";
// nullopt when `argument` does not start with "gen:" (a file name); throws InputError naming
// the argument and what is wrong when it does but is not a valid name.
std::optional<GeneratedSceneName> parseGeneratedSceneName(const std::string& argument);

// The sweep's scene of `name` (generateSweepScene, same objects and seed) with the camera moved
// along its axis to the distance at which the cube's mid-plane z = 0 just covers the frame of
// aspect width/height: every pixel's ray then crosses at least half the cube, so the objects
// fill the whole view and overlap in depth (docs/bench-harness.md, "Generated scenes"). A
// heightfield keeps generateSweepScene's camera.
Scene generateNamedScene(const GeneratedSceneName& name, int width, int height);

// Least squares on (log N, log t): log t = log c + k·log N. Needs at least two distinct N and
// positive times; otherwise `points` < 2 and k = c = 0.
struct PowerFit {
    double k = 0;
    double c = 0;  // t(1), in the unit of the times
    double r2 = 0; // coefficient of determination of the log-log fit
    int points = 0;
    // The standard error of the slope k, sqrt(s² / Σ(log N − mean)²) with s² the residual
    // variance over points − 2 degrees of freedom, and the 95% confidence interval
    // k ± t(0.975, points − 2) · error (Student's t). With two points there is no residual
    // degree of freedom: error 0 and the interval is infinite (kLow = −inf, kHigh = +inf).
    double kError = 0;
    double kLow = 0;
    double kHigh = 0;
    // The N at which the fitted t(N) reaches `t`, or 0 without a fit or for k <= 0.
    double countAt(double t) const;
    // Whether the fit is a result: at least three points and r² >= kMinTrustedR2. A fit that is
    // not is flagged in the output, never printed as an exponent.
    bool trusted() const;
};
constexpr double kMinTrustedR2 = 0.9;
// Student's t quantile t(0.975, dof) for the two-sided 95% interval; +inf for dof < 1.
double studentT975(int dof);
PowerFit fitPowerLaw(const std::vector<double>& counts, const std::vector<double>& times);

// The largest counts[i] such that it and every smaller count have times within `budget` (0 if
// the smallest is over): a larger N that happens to pass after a smaller one failed does not
// count, so one lucky frame cannot move the answer up. The counts need not be sorted.
long long largestWithin(const std::vector<long long>& counts, const std::vector<double>& times,
                        double budget);

} // namespace sightline

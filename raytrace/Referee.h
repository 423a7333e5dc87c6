// The Embree referee behind `sightline validate`: the native fast-path intersector against
// Intel Embree on the same rays (#36's intersections checked by an independent library).
// Rays: camera rays, random rays through the scene's bounds, rays grazing surfaces, and
// secondary rays spawned from native hits. Each ray gets a verdict: agree, hit/miss
// disagreement, other object, t mismatch, normal angle. Grazing rays (|n·d| < 0.05 at either
// answer) are counted apart, since there the answer is ill-conditioned for any floating-point
// intersector, and so are ties between coincident surfaces (two objects at the same t). The
// comparison passes when the disagreement rate outside grazing rays is at most 1e-4 for exact
// primitives and 1e-3 for tessellated ones.
#pragma once

#include "core/math/Ray.h"
#include "core/scene/Scene.h"
#include "raytrace/Intersector.h"

#include <array>
#include <cstdint>
#include <vector>

namespace sightline {

enum class RefereeVerdict { Agree, HitMiss, OtherObject, TMismatch, NormalMismatch };
constexpr int kRefereeVerdicts = 5;

// "agree", "hit/miss", "other object", "t mismatch", "normal angle".
const char* refereeVerdictName(RefereeVerdict v);

// One ray and both answers.
struct RefereeCase {
    Ray ray;
    const char* kind = ""; // "camera", "random", "grazing", "secondary"
    bool nativeHit = false, embreeHit = false;
    NearestHit native, embree;
    RefereeVerdict verdict = RefereeVerdict::Agree;
    bool grazing = false, tessellated = false;
    double severity = 0; // for ranking the worst cases
};

struct RefereeReport {
    long long rays = 0;
    std::array<std::uint64_t, kRefereeVerdicts>
        counts{};                 // by RefereeVerdict, outside the two below
    std::uint64_t grazing = 0;    // grazing rays that disagree, not counted above
    std::uint64_t coincident = 0; // other object at the same t, not counted above
    std::uint64_t exactRays = 0, tessellatedRays = 0;
    double exactDisagreement = 0;       // fraction of exactRays that disagree
    double tessellatedDisagreement = 0; // fraction of tessellatedRays that disagree
    bool pass = false;
    std::vector<RefereeCase> worst; // the most severe disagreements, most severe first

    static constexpr double kExactLimit = 1e-4;
    static constexpr double kTessellatedLimit = 1e-3;
};

// Casts `rays` rays (std::mt19937 seeded with `seed`: the same seed gives the same report) at
// `scene` through both intersectors; keeps the `keepWorst` most severe disagreements.
RefereeReport refereeAgainstEmbree(const Scene& scene, long long rays, unsigned seed,
                                   std::size_t keepWorst = 10);

} // namespace sightline

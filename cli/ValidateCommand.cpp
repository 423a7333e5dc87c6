// `sightline validate SCENE`: the native intersector against Intel Embree on the same rays
// (raytrace/Referee.h does the comparison; this file parses the flags and prints the report).
// Exit status 1 when the comparison fails.
#include "cli/Commands.h"
#include "cli/SceneInput.h"
#include "core/image/AtomicFile.h"
#include "core/scene/SceneError.h"
#include "raytrace/Referee.h"

#include <embree3/rtcore_config.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <ostream>

namespace sightline {

namespace {

struct ValidateOptions {
    std::string scene;
    long long rays = 100000;
    unsigned seed = 1;
    std::string json;
};

nlohmann::json hitJson(bool hit, const NearestHit& h) {
    if (!hit) {
        return nullptr;
    }
    return {{"object", h.object + 1}, {"t", h.t}};
}

int runValidate(const ValidateOptions& o) {
    if (o.rays < 1 || o.rays > 100000000) {
        throw InputError("--rays: expected 1..100000000");
    }
    if (!o.json.empty()) {
        checkOutputPath("--json", o.json);
    }
    const Scene scene = loadSceneArgument(o.scene);
    const RefereeReport report = refereeAgainstEmbree(scene, o.rays, o.seed);
    const auto& counts = report.counts;
    const double exactRate = report.exactDisagreement;
    const double tessRate = report.tessellatedDisagreement;
    const bool pass = report.pass;
    std::printf("%s: %lld rays, seed %u, native (fast path) against Embree %d.%d.%d\n",
                o.scene.empty() ? "scenes/whitted.json (built in)" : o.scene.c_str(), o.rays,
                o.seed, RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH);
    for (int v = 0; v < kRefereeVerdicts; ++v) {
        std::printf("  %-13s %llu\n", refereeVerdictName(RefereeVerdict(v)),
                    (unsigned long long)counts[std::size_t(v)]);
    }
    std::printf("  grazing (|n.d| < 0.05), disagreeing, not counted: %llu\n",
                (unsigned long long)report.grazing);
    std::printf("  coincident surfaces (other object at the same t), not counted: %llu\n",
                (unsigned long long)report.coincident);
    std::printf("  disagreement: exact shapes %.2e of %llu rays (limit 1e-4), tessellated %.2e "
                "of %llu rays (limit 1e-3): %s\n",
                exactRate, (unsigned long long)report.exactRays, tessRate,
                (unsigned long long)report.tessellatedRays, pass ? "PASS" : "FAIL");
    nlohmann::json worstJson = nlohmann::json::array();
    for (const RefereeCase& c : report.worst) {
        std::printf("  worst: %s %s origin (%.9g, %.9g, %.9g) direction (%.9g, %.9g, %.9g) "
                    "native %s embree %s\n",
                    refereeVerdictName(c.verdict), c.kind, c.ray.origin.x, c.ray.origin.y,
                    c.ray.origin.z, c.ray.direction.x, c.ray.direction.y, c.ray.direction.z,
                    hitJson(c.nativeHit, c.native).dump().c_str(),
                    hitJson(c.embreeHit, c.embree).dump().c_str());
        worstJson.push_back(
            {{"verdict", refereeVerdictName(c.verdict)},
             {"kind", c.kind},
             {"origin", {c.ray.origin.x, c.ray.origin.y, c.ray.origin.z}},
             {"direction", {c.ray.direction.x, c.ray.direction.y, c.ray.direction.z}},
             {"native", hitJson(c.nativeHit, c.native)},
             {"embree", hitJson(c.embreeHit, c.embree)}});
    }
    if (!o.json.empty()) {
        writeFileAtomically(o.json, [&](std::ostream& out) {
            out << nlohmann::json{{"scene", o.scene.empty() ? "scenes/whitted.json" : o.scene},
                                  {"rays", o.rays},
                                  {"seed", o.seed},
                                  {"counts",
                                   {{"agree", counts[0]},
                                    {"hit_miss", counts[1]},
                                    {"other_object", counts[2]},
                                    {"t_mismatch", counts[3]},
                                    {"normal_mismatch", counts[4]},
                                    {"grazing", report.grazing},
                                    {"coincident", report.coincident}}},
                                  {"exact_disagreement", exactRate},
                                  {"tessellated_disagreement", tessRate},
                                  {"pass", pass},
                                  {"worst", worstJson}}
                       .dump(2)
                << '\n';
        });
    }
    return pass ? 0 : 1;
}

} // namespace

void addValidateCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<ValidateOptions>();
    CLI::App* cmd =
        app.add_subcommand("validate", "compare the native intersector with Embree on many rays");
    cmd->add_option("scene", o->scene, "scene file (default: the built-in whitted scene)");
    cmd->add_option("--rays", o->rays, "rays to cast (default 100000)");
    cmd->add_option("--seed", o->seed, "random seed (default 1)");
    cmd->add_option("--json", o->json, "write counts and worst cases as JSON");
    cmd->callback([o, &run] { run = [o] { return runValidate(*o); }; });
}

} // namespace sightline

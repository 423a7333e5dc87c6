// `sightline validate` on every scene: 10^5 rays each through the native fast path and Embree,
// exit status 0 and the JSON report's verdict; and the referee library behind it.
#include "core/scene/SceneLoader.h"
#include "raytrace/Referee.h"
#include "tests/TempDirTest.h"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <sys/wait.h>

namespace {

class ValidateTest : public sightline::test::TempDirTest {};

} // namespace

TEST_F(ValidateTest, EveryScenePassesAgainstEmbree) {
    const std::filesystem::path scenes = std::filesystem::path(SIGHTLINE_SOURCE_DIR) / "scenes";
    int validated = 0;
    for (const auto& entry : std::filesystem::directory_iterator(scenes)) {
        if (entry.path().extension() != ".json") {
            continue;
        }
        const std::filesystem::path report = dir() / (entry.path().stem().string() + ".json");
        const std::string command = std::string(SIGHTLINE_EXE) + " validate '" +
                                    entry.path().string() + "' --rays 100000 --seed 7 --json '" +
                                    report.string() + "' > /dev/null";
        const int status = std::system(command.c_str());
        ASSERT_TRUE(WIFEXITED(status)) << command;
        EXPECT_EQ(WEXITSTATUS(status), 0) << command;
        std::ifstream in(report);
        const nlohmann::json j = nlohmann::json::parse(in);
        EXPECT_TRUE(j.at("pass").get<bool>()) << entry.path();
        EXPECT_LE(j.at("exact_disagreement").get<double>(), 1e-4) << entry.path();
        EXPECT_LE(j.at("tessellated_disagreement").get<double>(), 1e-3) << entry.path();
        const auto& c = j.at("counts");
        EXPECT_EQ(c.at("agree").get<long long>() + c.at("hit_miss").get<long long>() +
                      c.at("other_object").get<long long>() + c.at("t_mismatch").get<long long>() +
                      c.at("normal_mismatch").get<long long>() + c.at("grazing").get<long long>() +
                      c.at("coincident").get<long long>(),
                  100000)
            << entry.path();
        ++validated;
    }
    EXPECT_GE(validated, 4);
}

// The referee as a library (raytrace/Referee.h): every ray lands in exactly one count, the same
// seed gives the same report, the pass verdict follows the two documented limits, and the
// worst cases are disagreements, most severe first.
TEST(Referee, ReportIsCompleteDeterministicAndRanked) {
    using namespace sightline;
    const Scene scene =
        loadScene(std::filesystem::path(SIGHTLINE_SOURCE_DIR) / "scenes" / "whitted.json");
    const long long rays = 20000;
    const RefereeReport a = refereeAgainstEmbree(scene, rays, 3, 4);
    const RefereeReport b = refereeAgainstEmbree(scene, rays, 3, 4);
    std::uint64_t counted = 0;
    for (std::uint64_t c : a.counts) {
        counted += c;
    }
    EXPECT_EQ(a.rays, rays);
    EXPECT_EQ(counted + a.grazing + a.coincident, std::uint64_t(rays));
    EXPECT_EQ(a.exactRays + a.tessellatedRays, counted);
    EXPECT_GT(a.counts[std::size_t(RefereeVerdict::Agree)], std::uint64_t(rays) / 2);
    EXPECT_EQ(a.counts, b.counts);
    EXPECT_EQ(a.grazing, b.grazing);
    EXPECT_EQ(a.worst.size(), b.worst.size());
    EXPECT_EQ(a.pass, a.exactDisagreement <= 1e-4 && a.tessellatedDisagreement <= 1e-3);
    EXPECT_LE(a.worst.size(), 4u);
    for (std::size_t i = 0; i < a.worst.size(); ++i) {
        EXPECT_NE(a.worst[i].verdict, RefereeVerdict::Agree);
        if (i > 0) {
            EXPECT_GE(a.worst[i - 1].severity, a.worst[i].severity);
        }
    }
}

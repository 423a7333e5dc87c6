// The fused tiles' numbering of their shown bin entries (hsr/GouraudTile.h, shadeTile's step 2):
// numberShown (16 entries at a time with AVX-512) against the one-entry-at-a-time reference
// numberShownScalar, and both against the definition counted by brute force: on random flag
// arrays of every length from 0 to 300 (tails of 0–15 entries past a multiple of 16) and flag
// densities from none to all.
#include "hsr/GouraudTile.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace sightline {
namespace {

TEST(HsrShadingTiles, NumberShownEqualsTheScalarNumbering) {
    std::mt19937 rng(5417);
    std::uniform_int_distribution<std::uint32_t> any(0, 1u << 30);
    std::uniform_real_distribution<double> unit(0, 1);
    std::size_t cases = 0, flaggedTotal = 0, allFlagged = 0, noneFlagged = 0;
    for (std::size_t entries = 0; entries <= 300; ++entries) {
        for (int round = 0; round < 12; ++round) {
            const double density = round == 0 ? 0.0 : round == 1 ? 1.0 : unit(rng);
            const std::size_t projected = 1 + entries * 3;
            std::vector<std::uint32_t> sources(projected), list(entries), flags(entries);
            for (std::uint32_t& s : sources) {
                s = any(rng);
            }
            for (std::size_t k = 0; k < entries; ++k) {
                list[k] = std::uint32_t(unit(rng) * double(projected - 1));
                // Any non-zero value flags (shadeTile stores 1).
                flags[k] = unit(rng) < density ? 1 + any(rng) % 7 : 0;
            }
            std::vector<std::uint32_t> slotA = flags, slotB = flags;
            std::vector<std::uint32_t> sceneA(entries + 1, 0xDEADBEEF), sceneB = sceneA;
            const int countA =
                numberShown(slotA.data(), entries, list.data(), sources.data(), sceneA.data());
            const int countB = numberShownScalar(slotB.data(), entries, list.data(), sources.data(),
                                                 sceneB.data());
            // The definition: the flagged entries numbered 0, 1, … in order, each slot's scene
            // triangle its entry's source, the rest untouched (0, as they came).
            int expected = 0;
            for (std::size_t k = 0; k < entries; ++k) {
                if (flags[k] != 0) {
                    EXPECT_EQ(slotA[k], std::uint32_t(expected)) << entries << " " << k;
                    EXPECT_EQ(sceneA[std::size_t(expected)], sources[list[k]]);
                    ++expected;
                } else {
                    EXPECT_EQ(slotA[k], 0u) << entries << " " << k;
                }
            }
            EXPECT_EQ(countA, expected) << entries;
            EXPECT_EQ(countB, expected) << entries;
            EXPECT_EQ(slotA, slotB) << entries;
            for (int i = 0; i < expected; ++i) {
                EXPECT_EQ(sceneA[std::size_t(i)], sceneB[std::size_t(i)]);
            }
            // Nothing written past the slots.
            EXPECT_EQ(sceneA[std::size_t(expected)], 0xDEADBEEFu) << entries;
            ++cases;
            flaggedTotal += std::size_t(expected);
            allFlagged += entries > 0 && std::size_t(expected) == entries ? 1 : 0;
            noneFlagged += expected == 0 ? 1 : 0;
        }
    }
    EXPECT_EQ(cases, 301u * 12u);
    EXPECT_GT(flaggedTotal, 200000u);
    EXPECT_GT(allFlagged, 300u);
    EXPECT_GT(noneFlagged, 300u);
}

} // namespace
} // namespace sightline

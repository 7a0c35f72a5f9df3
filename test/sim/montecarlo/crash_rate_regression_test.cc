// The crash gate (issue 16): two-sided, pre-registered, on seeds flown for nothing else.
//
// RULE. The thresholds below are functions of the derivation's counts alone (gate::DeriveGate);
// the gate's seeds were first flown after the thresholds were committed, and are never used for
// tuning. If a change moves the crash rates on purpose, re-run the derivation on a NEW base seed,
// recompute the thresholds from it (ThresholdsFollowFromTheDerivation prints them), and replace
// the gate's seeds by NEW ones no run has flown; never adjust a threshold after a gate result.
//
// SEED SETS (base seeds; trial k of every cell flies DeriveSeed(base, k)):
//   16160: the derivation, config/montecarlo_gate_derivation.yaml, flown once
//          (its results: docs/crash_gate_derivation.md).
//   16161: this fast gate.
//   16162: the long gate (crash_rate_gate_long_test.cc, label long).
//   Used elsewhere, therefore not here: 1 (shipped and CI sweeps), 7 and 8 (rho_c tuning),
//   2024 (the previous gate, flown before rho_c was re-tuned).
//
// CELLS (the derivation's: corridor, default planner limits, a_max 3 m/s^2 per axis):
//   severe_2            MIL-F-8785C severe turbulence on a 2 m/s crosswind; 34 flights per
//                       planner; each planner's crash count inside a two-sided band, and the
//                       primary comparison, search_collision_cost against search paired by seed,
//                       by the exact McNemar test (two-sided, alpha 0.01; it fails on a
//                       significant difference opposite to the derivation's: cc-only < search-only;
//                       one in the derivation's direction is bounded by the bands).
//   severe_preset_mean  the same turbulence on the preset's own 16.5 m/s mean: every flight must
//                       crash; 6 flights per planner, at least 4 crashes each (lower bound only).
// Switching crash detection off fails every lower bound; crashing less than the derivation allows
// fails them too; crashing more fails the upper ones.
//
// DERIVATION (`quadloop montecarlo --config config/montecarlo_gate_derivation.yaml --jobs 2`,
// 30 trials per cell, main at 5837602, 2026-12-20, 26 min wall on the loaded 2-core machine):
//   severe_2: search 7/30, search_collision_cost 11/30, path_based 8/30 (crash causes: 24 of 26
//   overpowered); discordant pairs cc-only 6, search-only 2 (McNemar p 0.29).
//   severe_preset_mean: 30/30 for each planner (all overpowered, within 2.6-2.8 s).
// A band [lo, hi] of n flights: lo the largest count with P(X < lo) <= 0.001 at the lower end of
// the derivation's Wilson interval at z = 0.5, hi the smallest with P(X > hi) <= 0.001 at its
// upper end, X ~ Binomial(n, p) (gate::DeriveBand). Bands (fast gate):
//   severe_2 (n 34): search [1, 18], search_collision_cost [3, 23], path_based [1, 19]
//   severe_preset_mean (n 6): [4, 6] each
//
// FALSE-FAIL PROBABILITY of an unchanged build (binomial at the derivation's rates, union bound
// over the checks: the cells share seeds): bands 1.6e-4 + 9.9e-5 + 1.0e-4 (severe_2) + 0 (preset,
// rate 1), McNemar 2e-6: about 0.04 % in all (printed by ThresholdsFollowFromTheDerivation, which
// requires <= 1 %). If the true rates sit one standard error from the derivation's, each band's
// rises to at most 0.45 %.
//
// COST: 3 x 34 + 3 x 6 flights; see the README's "Regression gate" for the measured time.
#include <gtest/gtest.h>

#include <cstdio>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "test/sim/montecarlo/crash_gate.h"

namespace quadloop::sim {
namespace {

using gate::Band;
using gate::DerivedCell;
using gate::GateLevel;

constexpr std::uint64_t kGateSeed = 16161;

// The thresholds, written down before seed 16161 was flown (recomputed by the first test).
struct GatedCell {
  const char* variant;
  const char* level;
  Band band;
};
constexpr GatedCell kBands[] = {
    {"search", "severe_2", {1, 18}},
    {"search_collision_cost", "severe_2", {3, 23}},
    {"path_based", "severe_2", {1, 19}},
    {"search", "severe_preset_mean", {4, 6}},
    {"search_collision_cost", "severe_preset_mean", {4, 6}},
    {"path_based", "severe_preset_mean", {4, 6}},
};

TEST(CrashGate, ThresholdsFollowFromTheDerivation) {
  std::vector<gate::GatedBand> bands;
  const double fail = gate::DeriveGate(/*fast=*/true, &bands);
  ASSERT_EQ(bands.size(), std::size(kBands));
  for (size_t i = 0; i < bands.size(); ++i) {
    EXPECT_EQ(bands[i].variant, kBands[i].variant);
    EXPECT_EQ(bands[i].level, kBands[i].level);
    EXPECT_EQ(bands[i].band.lo, kBands[i].band.lo) << kBands[i].variant << "/" << kBands[i].level;
    EXPECT_EQ(bands[i].band.hi, kBands[i].band.hi) << kBands[i].variant << "/" << kBands[i].level;
  }
  EXPECT_LE(fail, 0.01);
  // The paired test fails on a significant reversal of the derivation's difference only.
  const gate::DerivedPair& d = gate::kDerivedPair;
  const bool a_worse = d.a_only > d.b_only;
  EXPECT_TRUE(gate::McNemarFails(d, a_worse ? 0 : 12, a_worse ? 12 : 0, gate::kMcNemarAlpha));
  if (d.a_only != d.b_only) {
    EXPECT_FALSE(gate::McNemarFails(d, a_worse ? 12 : 0, a_worse ? 0 : 12, gate::kMcNemarAlpha));
  }
  EXPECT_FALSE(gate::McNemarFails(d, 3, 3, gate::kMcNemarAlpha));
}

const GateLevel& Level(const std::string& name) {
  for (const GateLevel& l : gate::kLevels) {
    if (l.name == name) return l;
  }
  throw std::runtime_error("no gated level " + name);
}

void ExpectInsideBands(const gate::CrashTable& crashes, const std::string& level) {
  for (const GatedCell& g : kBands) {
    if (g.level != level) continue;
    const std::vector<bool>& v = crashes.at(g.variant).at(g.level);
    ASSERT_EQ(static_cast<int>(v.size()), Level(level).fast_trials) << g.variant << "/" << level;
    const int n = gate::Count(v);
    std::printf("[crash-gate] seed %llu, %s/%s: %d of %zu crashed, band [%d, %d]\n",
                static_cast<unsigned long long>(kGateSeed), g.variant, g.level, n, v.size(),
                g.band.lo, g.band.hi);
    EXPECT_GE(n, g.band.lo) << g.variant << "/" << g.level << ": fewer crashes than derived";
    EXPECT_LE(n, g.band.hi) << g.variant << "/" << g.level << ": more crashes than derived";
  }
}

// Every planner crashes where no vehicle can hold its position: the check that crashes are seen.
TEST(CrashGate, SevereLevelCrashesOnFreshSeeds) {
  const GateLevel& l = Level("severe_preset_mean");
  const gate::CrashTable crashes =
      gate::FlyGate(kGateSeed, l.fast_trials, {l.name}, "crash_gate_severe");
  ExpectInsideBands(crashes, l.name);
}

TEST(CrashGate, SevereTwoMetreCrosswindInsideTheBandsOnFreshSeeds) {
  const GateLevel& l = Level(gate::kPrimaryLevel);
  const gate::CrashTable crashes =
      gate::FlyGate(kGateSeed, l.fast_trials, {l.name}, "crash_gate_primary");
  ExpectInsideBands(crashes, l.name);
  EXPECT_TRUE(gate::PrimaryComparisonPasses(crashes, l.fast_trials))
      << "the collision-cost and nominal planners now differ the other way";
}

}  // namespace
}  // namespace quadloop::sim

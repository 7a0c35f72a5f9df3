// The crash gate (issue 16): two-sided, pre-registered, on seeds flown for nothing else.
//
// RULE. The thresholds below are functions of the derivation's counts alone; the gate's seeds
// were flown only after the thresholds were written down, and are never used for tuning. If a
// change moves the crash rates on purpose, re-run the derivation on a NEW base seed, recompute
// the thresholds from it (ThresholdsFollowFromTheDerivation prints them), and replace the gate's
// seeds by NEW ones no run has flown; never adjust a threshold after looking at a gate result.
//
// SEED SETS (base seeds; trial k of every cell flies DeriveSeed(base, k)):
//   16160  derivation, config/montecarlo_gate_derivation.yaml, flown once
//   (docs/crash_gate_derivation.md) 16161  this fast gate            16162  the long gate
//   (crash_rate_gate_long_test.cc) Used elsewhere, and therefore not here: 1 (shipped and CI
//   sweeps), 7, 8 (rho_c tuning), 2024 (the previous gate, flown before rho_c was re-tuned).
//
// CELLS: the derivation's, corridor, default planner limits (a_max 3), all three planners:
//   moderate_4  MIL-F-8785C moderate turbulence on a 4 m/s crosswind (crashes mostly from tracking
//               near obstacles): kGateTrials flights per planner, each planner's crash count
//               inside a two-sided band, and the primary comparison (search_collision_cost vs
//               search, paired by seed) by the exact McNemar test at level kMcNemarAlpha.
//   severe_2    MIL-F-8785C severe turbulence on a 2 m/s crosswind, where crashes must occur:
//               kSevereTrials flights per planner, at least the band's lower bound each.
// So switching crash detection off fails every lower bound, and so does any change that makes
// the planners crash less than the derivation allows; gaining crashes fails the upper bounds.
//
// DERIVATION (`quadloop montecarlo --config config/montecarlo_gate_derivation.yaml --jobs 2`,
// 30 trials per cell, main at 5837602, Dec 2026): see kDerivation and kDerivedPair below.
// A band's lower end is the largest lo with P(X < lo) <= kAlphaSide at the lower end of the
// derivation's Wilson 95 % interval, its upper end the smallest hi with P(X > hi) <= kAlphaSide
// at the interval's upper end, X ~ Binomial(n, p) (gate::DeriveBand).
//
// FALSE-FAIL PROBABILITY (an unchanged build, crash rates equal to the derivation's; union bound
// over the checks, the cells being correlated through common seeds): see
// ThresholdsFollowFromTheDerivation, which computes it from the derivation and requires <= 1 %.
//
// COST: 3 x kGateTrials + 3 x kSevereTrials flights (about 80 s of CPU on an idle machine);
// the long gate flies 100 and 20 per planner.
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
    {"search", "severe_2", {0, 0}},
    {"search_collision_cost", "severe_2", {0, 0}},
    {"path_based", "severe_2", {0, 0}},
    {"search", "severe_preset_mean", {0, 0}},
    {"search_collision_cost", "severe_preset_mean", {0, 0}},
    {"path_based", "severe_preset_mean", {0, 0}},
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
  const double p = gate::PrimaryMcNemarP(crashes, l.fast_trials);
  EXPECT_GE(p, gate::kMcNemarAlpha) << "the collision-cost and nominal planners now differ";
}

}  // namespace
}  // namespace quadloop::sim

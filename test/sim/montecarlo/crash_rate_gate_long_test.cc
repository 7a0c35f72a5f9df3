// The long crash gate: the fast gate's cells (crash_rate_regression_test.cc, whose header gives
// the rule, the derivation and the seed sets) with more trials, on its own fresh base seed 16162,
// so that it bounds the rates more tightly. Its bands follow from the same derivation counts by
// the same rule (gate::DeriveGate, printed), fixed before seed 16162 was flown. Label `long`:
// 3 x 100 + 3 x 20 flights (a few minutes of CPU).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "test/sim/montecarlo/crash_gate.h"

namespace quadloop::sim {
namespace {

constexpr std::uint64_t kLongGateSeed = 16162;

TEST(CrashGateLong, FreshSeedsInsideTheDerivedBands) {
  std::vector<gate::GatedBand> bands;
  const double fail = gate::DeriveGate(/*fast=*/false, &bands);
  EXPECT_LE(fail, 0.01);
  for (const gate::GateLevel& l : gate::kLevels) {
    const gate::CrashTable crashes =
        gate::FlyGate(kLongGateSeed, l.long_trials, {l.name}, std::string("crash_gate_long"));
    for (const gate::GatedBand& b : bands) {
      if (b.level != l.name) continue;
      const int n = gate::Count(crashes.at(b.variant).at(b.level));
      std::printf("[crash-gate-long] seed %llu, %s/%s: %d of %d crashed, band [%d, %d]\n",
                  static_cast<unsigned long long>(kLongGateSeed), b.variant.c_str(),
                  b.level.c_str(), n, l.long_trials, b.band.lo, b.band.hi);
      EXPECT_GE(n, b.band.lo) << b.variant << "/" << b.level;
      EXPECT_LE(n, b.band.hi) << b.variant << "/" << b.level;
    }
    if (std::string(l.name) == gate::kPrimaryLevel) {
      EXPECT_TRUE(gate::PrimaryComparisonPasses(crashes, l.long_trials));
    }
  }
}

}  // namespace
}  // namespace quadloop::sim

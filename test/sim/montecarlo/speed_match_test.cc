// The speed-matched control arm's bisection (sim/montecarlo/speed_match.h) on calm times to goal
// given as functions of v_max: it converges within the tolerance, records the v_max it chose and
// every flight, gives the same answer twice, and says why when the target is not bracketed.
// Also the per-level trial counts of a sweep (levels[].trials) and the sweep keys' checks.
#include "sim/montecarlo/speed_match.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "sim/montecarlo/cells.h"
#include "sim/scenario/sweep_config.h"

namespace quadloop::sim {
namespace {

// A cruise of 38 m at v plus 6 s of fixed costs (start, settle at the goal).
double Cruise(double v) { return 6.0 + 38.0 / v; }

TEST(SpeedMatchTest, ConvergesWithinTheToleranceAndRecordsVMax) {
  const double target = Cruise(1.7);  // what the matched variant flew
  int calls = 0;
  const SpeedMatchResult r = MatchVMax(
      [&](double v) {
        ++calls;
        return Cruise(v);
      },
      target, 0.5, 3.0, 0.01, 10);
  EXPECT_TRUE(r.converged) << r.note;
  EXPECT_LE(std::abs(r.rel_error), 0.01);
  EXPECT_NEAR(r.time_s, Cruise(r.v_max_mps), 1e-12);
  EXPECT_NEAR(r.v_max_mps, 1.7, 0.05);
  EXPECT_EQ(static_cast<int>(r.flights.size()), calls);
  EXPECT_LE(calls, 5);  // the fit T = a + b / v is exact here: v_hi, v_lo and one more
  EXPECT_EQ(r.flights.front().first, 3.0);  // v_hi first
  // Candidates on a 1 mm/s grid, so the record reads back as the number flown.
  for (const auto& f : r.flights) EXPECT_NEAR(f.first * 1000.0, std::round(f.first * 1000.0), 1e-9);
  const nlohmann::ordered_json j = SpeedMatchJson(r, "search", "cc");
  EXPECT_EQ(j["v_max_mps"], r.v_max_mps);
  EXPECT_EQ(j["flights"].size(), r.flights.size());
}

TEST(SpeedMatchTest, ConvergesOnAStaircaseAsALatticeFlies) {
  // Times in whole 0.1 s steps and not of the fitted form: the fit misses, the bracket shrinks.
  const auto stair = [](double v) {
    return std::ceil(10.0 * (4.0 + 45.0 / std::pow(v, 0.8))) / 10.0;
  };
  const double target = stair(1.3) + 0.04;
  const SpeedMatchResult r = MatchVMax(stair, target, 0.5, 3.0, 0.01, 10);
  EXPECT_TRUE(r.converged) << r.note;
  EXPECT_LE(std::abs(r.rel_error), 0.01);
  EXPECT_LE(r.flights.size(), 10u);
}

TEST(SpeedMatchTest, IsDeterministic) {
  const auto stair = [](double v) { return std::ceil(10.0 * (4.0 + 45.0 / v)) / 10.0; };
  const SpeedMatchResult a = MatchVMax(stair, 31.0, 0.5, 3.0, 0.005, 12);
  const SpeedMatchResult b = MatchVMax(stair, 31.0, 0.5, 3.0, 0.005, 12);
  EXPECT_EQ(a.v_max_mps, b.v_max_mps);
  EXPECT_EQ(a.flights, b.flights);
  EXPECT_EQ(SpeedMatchJson(a, "x", "y").dump(), SpeedMatchJson(b, "x", "y").dump());
}

TEST(SpeedMatchTest, SaysWhyWhenTheTargetIsNotBracketed) {
  // The base is slower than the target already at its v_max: keep v_max, not converged.
  const SpeedMatchResult slow = MatchVMax(Cruise, Cruise(4.0), 0.5, 3.0, 0.01, 10);
  EXPECT_FALSE(slow.converged);
  EXPECT_EQ(slow.v_max_mps, 3.0);
  EXPECT_EQ(slow.flights.size(), 1u);
  EXPECT_NE(slow.note.find("slower"), std::string::npos) << slow.note;
  // The base does not reach the goal at its v_max: no v_max at all.
  const SpeedMatchResult none =
      MatchVMax([](double) { return std::nan(""); }, 20.0, 0.5, 3.0, 0.01, 10);
  EXPECT_FALSE(none.converged);
  EXPECT_EQ(none.v_max_mps, 0.0);
  // At the tolerance bound it stops at once.
  const SpeedMatchResult exact = MatchVMax(Cruise, Cruise(3.0), 0.5, 3.0, 0.01, 10);
  EXPECT_TRUE(exact.converged);
  EXPECT_EQ(exact.flights.size(), 1u);
}

SweepConfig TwoLevelSweep() {
  SweepConfig s;
  s.trials = 3;
  s.variants = {{"a", {}, 0, {}}, {"b", {}, 0, {}}};
  s.levels = {{"few", {}, 2, {}}, {"many", {}, 5, {}}, {"default", {}, 0, {}}};
  return s;
}

TEST(PerLevelTrialsTest, EnumeratesEveryTrialOnceWithItsLevelsCount) {
  const SweepConfig s = TwoLevelSweep();
  ASSERT_EQ(TotalTrials(s), 2 * (2 + 5 + 3));
  std::set<std::tuple<int, int, int>> seen;
  for (std::int64_t i = 0; i < TotalTrials(s); ++i) {
    const TrialId id = TrialOf(s, i);
    EXPECT_LT(id.trial, s.TrialsAt(static_cast<size_t>(id.variant), static_cast<size_t>(id.level)));
    EXPECT_TRUE(seen.insert({id.variant, id.level, id.trial}).second);
  }
  EXPECT_EQ(seen.size(), static_cast<size_t>(TotalTrials(s)));
  // Variant 0's indices by level: [0, 2) few, [2, 7) many, [7, 10) default.
  const TrialId id = TrialOf(s, 7);
  EXPECT_EQ(id.variant, 0);
  EXPECT_EQ(id.level, 2);
  EXPECT_EQ(id.trial, 0);
  // Without per-level counts the enumeration is the one of earlier versions.
  SweepConfig plain = s;
  for (auto& l : plain.levels) l.trials = 0;
  for (std::int64_t i = 0; i < TotalTrials(plain); ++i) {
    const TrialId p = TrialOf(plain, i);
    EXPECT_EQ(i, (p.variant * 3 + p.level) * 3 + p.trial);
  }
}

TEST(SweepSpeedMatchKeysTest, RefusesAnUnknownBaseAndALevelWithAMatch) {
  SweepConfig s = TwoLevelSweep();
  s.variants.push_back({"arm", {}, 0, {"a", "b", 0.01, 10, 0.5}});
  EXPECT_NO_THROW(s.Validate());
  s.variants.back().speed_matched.base = "nope";
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s.variants.back().speed_matched.base = "arm";  // itself
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s.variants.back().speed_matched.base = "a";
  s.levels[0].speed_matched = {"a", "b", 0.01, 10, 0.5};
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

TEST(PerLevelTrialsTest, AVariantsTrialsCapItsCells) {
  SweepConfig s = TwoLevelSweep();
  s.variants[1].trials = 3;  // b: at most 3 per cell
  EXPECT_EQ(s.TrialsAt(0, 1), 5);
  EXPECT_EQ(s.TrialsAt(1, 0), 2);
  EXPECT_EQ(s.TrialsAt(1, 1), 3);
  EXPECT_EQ(s.TrialsAt(1, 2), 3);
  ASSERT_EQ(TotalTrials(s), (2 + 5 + 3) + (2 + 3 + 3));
  // b's cells follow a's: index 10 is b, level few, trial 0; 12 is b, many, trial 0.
  EXPECT_EQ(TrialOf(s, 10).variant, 1);
  EXPECT_EQ(TrialOf(s, 12).level, 1);
  EXPECT_EQ(TrialOf(s, 12).trial, 0);
  EXPECT_EQ(TrialOf(s, 17).level, 2);
  EXPECT_EQ(TrialOf(s, 17).trial, 2);
}

}  // namespace
}  // namespace quadloop::sim

// Crash-rate regression: a fixed-seed Monte Carlo batch in the shipped corridor sweep's
// `moderate` level (Dryden moderate turbulence on a 2 m/s crosswind), nominal search planner
// against the collision-cost planner, both flying the same seeds (common random numbers).
//
// Measured data (the shipped sweep, config/montecarlo_corridor.yaml, base seed 1, 100 trials
// per cell, `quadloop montecarlo --config config/montecarlo_corridor.yaml --jobs 2`, Dec 2026,
// collision-cost weight rho_c = 50, chosen on other seeds by config/montecarlo_tune_rho_c.yaml):
//   moderate: search 9/100 crashes, search_collision_cost 6/100 (discordant 5 cc-only, 8
//             search-only)
//   severe:   search 45/100, search_collision_cost 38/100   (calm and light: 0/100 for both)
// So in this corridor the collision cost lowers the crash rate, but not by enough for 100 paired
// trials to show it at the 5 % level; the test guards against regressions, it does not claim
// the improvement.
//
// Thresholds, set from those figures before running this batch (held-out seeds: base seed 2024,
// used neither by the sweep nor by the tuning run):
//   1. collision-cost crash rate <= 0.1248 = the upper Wilson 95 % bound of the measured 6/100.
//      With n = 80 it passes at <= 9 crashes: at the true rate 0.06 an unlucky seed set fails
//      it with probability 2.1 %; a doubled rate (0.12) fails it with probability 50 %, a
//      tripled rate (0.18) with probability 93 %.
//   2. no worse than nominal, paired: among the trials where exactly one planner crashes, the
//      collision-cost planner may not crash significantly more often (one-sided sign test,
//      P(X >= b | Binomial(b + c, 1/2)) >= 0.05, b = cc-only crashes, c = search-only crashes).
// This batch (80 trials per planner, base seed 2024) measured, first run with rho_c = 50:
// search 5 crashes, search_collision_cost 5 (0.0625, Wilson [0.027, 0.138]); discordant pairs
// cc-only 2, search-only 2, sign-test p = 0.69 (printed as "[crash-rate] ..."): on these seeds
// the two planners tie. With the earlier rho_c = 10 the same seeds gave search 5, collision cost
// 11. Every trial must be a flight (no "error" outcome). 160 flights, 46 s on 2 cores.
// After the fail-safe loop of issue 13 (plans end at rest, speed bounded by the known free space,
// checked stops; thresholds unchanged): search 2, search_collision_cost 3 (0.037, Wilson
// [0.013, 0.105]), cc-only 2, search-only 1, p = 0.50; the shipped sweep then measured 2/100 and
// 3/100 in moderate wind. The gate now has little to catch in moderate wind; making it two-sided
// and meaningful is issue 16's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <thread>

#include "sim/montecarlo/montecarlo.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

constexpr int kTrials = 80;
constexpr std::uint64_t kSeed = 2024;
constexpr double kMaxCollisionCostCrashRate = 0.1248;  // Wilson upper bound of measured 6/100
constexpr double kSignTestAlpha = 0.05;

// P(X >= b) for X ~ Binomial(n, 1/2).
double UpperTailHalf(int b, int n) {
  double p = 0.0;
  for (int x = b; x <= n; ++x) {
    p += std::exp(std::lgamma(n + 1.0) - std::lgamma(x + 1.0) - std::lgamma(n - x + 1.0) -
                  n * std::log(2.0));
  }
  return p;
}

TEST(CrashRateRegression, SignTestTail) {
  EXPECT_NEAR(UpperTailHalf(0, 10), 1.0, 1e-12);
  EXPECT_NEAR(UpperTailHalf(10, 10), 1.0 / 1024, 1e-12);
  EXPECT_NEAR(UpperTailHalf(8, 10), 56.0 / 1024, 1e-12);
}

TEST(CrashRateRegression, CollisionCostPlannerInModerateWind) {
  SweepConfig sweep =
      LoadSweep(std::string(QUADLOOP_SOURCE_DIR) + "/config/montecarlo_corridor.yaml");
  std::vector<SweepAxisEntry> variants, levels;
  for (const SweepAxisEntry& v : sweep.variants) {
    if (v.name == "search" || v.name == "search_collision_cost") variants.push_back(v);
  }
  // The level and planner limits the thresholds were derived with (the sweep's `moderate` level
  // before its wind levels were redefined by W20 inside the vehicle's authority, issue 14): the
  // same flights as before, MIL-F-8785C moderate turbulence on a 2 m/s crosswind at a_max 3.
  levels.push_back(
      {"moderate", {"wind.model=dryden", "wind.preset=mil_moderate_30kt", "wind.mean=[0,2,0]"}});
  ASSERT_EQ(variants.size(), 2u);
  sweep.sets = {"planner.max_time_ms=60000"};
  sweep.variants = variants;
  sweep.levels = levels;
  sweep.trials = kTrials;
  sweep.seed = kSeed;

  const std::filesystem::path dir = test::TempDir("crash_rate");
  MonteCarloOptions options;
  options.out_dir = dir.string();
  options.jobs = 0;  // all cores
  options.progress = false;
  const MonteCarloStats stats = RunMonteCarlo(sweep, "crash_rate_regression_test", options);
  ASSERT_EQ(stats.ran, 2 * kTrials);
  ASSERT_EQ(stats.errors, 0);

  std::map<int, bool> search_crash, cc_crash;
  for (const nlohmann::json& t : ReadTrials(dir.string())) {
    const bool crash = t["outcome"] == "crash";
    (t["variant"] == "search" ? search_crash : cc_crash)[t["trial"].get<int>()] = crash;
  }
  ASSERT_EQ(search_crash.size(), static_cast<size_t>(kTrials));
  ASSERT_EQ(cc_crash.size(), static_cast<size_t>(kTrials));
  int search_n = 0, cc_n = 0, cc_only = 0, search_only = 0;
  for (int k = 0; k < kTrials; ++k) {
    search_n += search_crash[k];
    cc_n += cc_crash[k];
    cc_only += cc_crash[k] && !search_crash[k];
    search_only += search_crash[k] && !cc_crash[k];
  }
  const double cc_rate = static_cast<double>(cc_n) / kTrials;
  const auto cc_ci = WilsonInterval(cc_n, kTrials);
  const double p_sign = UpperTailHalf(cc_only, cc_only + search_only);
  std::printf(
      "[crash-rate] moderate, %d trials, seed %llu: search %d crashes, "
      "search_collision_cost %d crashes (rate %.3f, Wilson 95%% [%.3f, %.3f]); "
      "discordant: cc-only %d, search-only %d, one-sided sign-test p %.3f\n",
      kTrials, static_cast<unsigned long long>(kSeed), search_n, cc_n, cc_rate, cc_ci.first,
      cc_ci.second, cc_only, search_only, p_sign);
  EXPECT_LE(cc_rate, kMaxCollisionCostCrashRate);
  EXPECT_GE(p_sign, kSignTestAlpha)
      << "the collision-cost planner crashes significantly more often than the nominal one";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace quadloop::sim

#pragma once
// The crash gate's machinery, shared by crash_rate_regression_test.cc (fast) and
// crash_rate_gate_long_test.cc: the derivation's measured counts, the bands and test levels that
// follow from them, their false-fail probabilities, and one batch flown on given seeds. The rule,
// the seed sets and the numbers are in crash_rate_regression_test.cc's header comment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/montecarlo/aggregates.h"
#include "sim/montecarlo/batch_files.h"
#include "sim/montecarlo/montecarlo.h"
#include "sim/montecarlo/paired_stats.h"
#include "test/sim/test_util.h"

namespace quadloop::sim::gate {

/// The derivation sweep: config/montecarlo_gate_derivation.yaml, flown once.
inline std::string DerivationConfig() {
  return std::string(QUADLOOP_SOURCE_DIR) + "/config/montecarlo_gate_derivation.yaml";
}

/// One cell of the derivation: crashes out of n flights.
struct DerivedCell {
  const char* variant;
  const char* level;
  int crashes;
  int n;
};

// The derivation's counts (docs/crash_gate_derivation.md), base seed 16160, 30 trials per cell.
constexpr DerivedCell kDerivation[] = {
    {"search", "severe_2", 7, 30},
    {"search_collision_cost", "severe_2", 11, 30},
    {"path_based", "severe_2", 8, 30},
    {"search", "severe_preset_mean", 30, 30},
    {"search_collision_cost", "severe_preset_mean", 30, 30},
    {"path_based", "severe_preset_mean", 30, 30},
};

/// The discordant pairs of the primary comparison in the derivation: a_only crashes of A where B
/// flew on, b_only the reverse, out of n pairs.
struct DerivedPair {
  int a_only;
  int b_only;
  int n;
};
// severe_2: search_collision_cost (A) against search (B).
constexpr DerivedPair kDerivedPair = {6, 2, 30};

// Per band side, and the paired test's level (the false-fail budget: <= 1 % in all).
constexpr double kAlphaSide = 0.001;
constexpr double kMcNemarAlpha = 0.01;
// The bands are computed at the ends of the derivation's Wilson interval at z = 0.5 (half a
// standard error): a derivation rate off by up to one standard error keeps each band's
// false-fail probability below 0.5 %.
constexpr double kBandZ = 0.5;

/// The gated levels: trials per planner in the fast and the long gate; `two_sided` false: a level
/// where crashes must occur (lower bound only).
struct GateLevel {
  const char* name;
  int fast_trials;
  int long_trials;
  bool two_sided;
};
constexpr GateLevel kLevels[] = {{"severe_2", 34, 100, true}, {"severe_preset_mean", 6, 20, false}};
constexpr const char* kPrimaryLevel = "severe_2";

/// Crashes of a cell pass iff lo <= crashes <= hi.
struct Band {
  int lo = 0;
  int hi = 0;
  bool operator==(const Band& o) const { return lo == o.lo && hi == o.hi; }
};

/// The band of n fresh flights of a cell whose derivation measured `d`: lo is the largest count
/// with P(X < lo) <= alpha_side at the lower end of the derivation's Wilson interval at z
/// (kBandZ), hi the smallest with P(X > hi) <= alpha_side at its upper end, X ~ Binomial(n, p).
/// `upper` false: no upper bound (hi = n; a level where crashes must occur).
inline Band DeriveBand(const DerivedCell& d, int n, double alpha_side, bool upper, double z) {
  const auto [p_lo, p_hi] = WilsonInterval(d.crashes, d.n, z);
  Band b;
  b.lo = 0;
  while (b.lo < n && BinomialCdf(b.lo, n, p_lo) <= alpha_side) ++b.lo;  // P(X < lo + 1)
  b.hi = n;
  if (upper) {
    while (b.hi > 0 && 1.0 - BinomialCdf(b.hi - 1, n, p_hi) <= alpha_side) --b.hi;
  }
  return b;
}

/// P(an unchanged build fails the band) at crash rate p: P(X < lo) + P(X > hi).
inline double BandFailProbability(const Band& b, int n, double p) {
  return BinomialCdf(b.lo - 1, n, p) + (1.0 - BinomialCdf(b.hi, n, p));
}

/// The paired test's verdict on a gate's discordant counts (a_only, b_only): it fails when the
/// exact two-sided McNemar p is below alpha AND the difference points the other way than in the
/// derivation (either way, if the derivation tied). A difference the derivation's way is bounded
/// by the bands already; a significant reversal means the planners changed relative to each other.
inline bool McNemarFails(const DerivedPair& d, int a_only, int b_only, double alpha) {
  if (ExactMcNemarP(a_only, b_only) >= alpha) return false;
  const int derived = (d.a_only > d.b_only) - (d.a_only < d.b_only);
  const int now = (a_only > b_only) - (a_only < b_only);
  return derived == 0 || now == -derived;
}

/// P(McNemarFails) for n pairs whose discordant counts are trinomial with the derivation's
/// proportions: the chance that an unchanged build fails the paired test.
inline double McNemarFailProbability(const DerivedPair& d, int n, double alpha) {
  const double qa = static_cast<double>(d.a_only) / d.n, qb = static_cast<double>(d.b_only) / d.n;
  double fail = 0.0;
  for (int b = 0; b <= n; ++b) {
    for (int c = 0; b + c <= n; ++c) {
      if (!McNemarFails(d, b, c, alpha)) continue;
      // Trinomial P(b, c, n - b - c) in log space.
      const double lp = std::lgamma(n + 1.0) - std::lgamma(b + 1.0) - std::lgamma(c + 1.0) -
                        std::lgamma(n - b - c + 1.0) + (b ? b * std::log(qa) : 0.0) +
                        (c ? c * std::log(qb) : 0.0) +
                        (n - b - c ? (n - b - c) * std::log1p(-qa - qb) : 0.0);
      fail += std::exp(lp);
    }
  }
  return fail;
}

/// Crash (true) or flight to another outcome (false) of each trial k of every (variant, level).
using CrashTable = std::map<std::string, std::map<std::string, std::vector<bool>>>;

/// Flies the derivation's cells `levels` x every variant with `trials` trials per cell and base
/// seed `seed` (jobs: all cores) and returns who crashed. Every trial must be a flight.
inline CrashTable FlyGate(std::uint64_t seed, int trials, const std::vector<std::string>& levels,
                          const std::string& name) {
  SweepConfig sweep = LoadSweep(DerivationConfig());
  std::vector<SweepAxisEntry> kept;
  for (const SweepAxisEntry& l : sweep.levels) {
    if (std::find(levels.begin(), levels.end(), l.name) != levels.end()) kept.push_back(l);
  }
  EXPECT_EQ(kept.size(), levels.size()) << "a gated level is missing from " << DerivationConfig();
  sweep.levels = kept;
  // The sweep's primary comparison names a level; without it in this batch, none.
  if (std::find(levels.begin(), levels.end(), sweep.primary.level) == levels.end()) {
    sweep.primary = SweepPrimary{};
  }
  sweep.trials = trials;
  sweep.seed = seed;
  const std::filesystem::path dir = test::TempDir(name);
  MonteCarloOptions options;
  options.out_dir = dir.string();
  options.jobs = 0;
  options.progress = false;
  const MonteCarloStats stats = RunMonteCarlo(sweep, name, options);
  EXPECT_EQ(stats.ran, static_cast<std::int64_t>(sweep.variants.size() * kept.size() * trials));
  EXPECT_EQ(stats.errors, 0);
  CrashTable table;
  for (const SweepAxisEntry& v : sweep.variants) {
    for (const SweepAxisEntry& l : kept) table[v.name][l.name].assign(trials, false);
  }
  int seen = 0;
  for (const nlohmann::json& t : ReadTrials(dir.string())) {
    EXPECT_NE(t["outcome"], "error") << t.dump();
    table[t["variant"]][t["level"]].at(t["trial"].get<int>()) = t["outcome"] == "crash";
    ++seen;
  }
  EXPECT_EQ(seen, stats.ran);
  std::filesystem::remove_all(dir);
  return table;
}

inline int Count(const std::vector<bool>& v) {
  return static_cast<int>(std::count(v.begin(), v.end(), true));
}

inline const GateLevel* FindLevel(const std::string& name) {
  for (const GateLevel& l : kLevels) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

/// One band of the gate.
struct GatedBand {
  std::string variant;
  std::string level;
  Band band;
};

/// The bands of the fast (or long) gate from kDerivation, in its order, printed with their
/// false-fail probabilities; returns P(an unchanged build fails the gate), the sum over the bands
/// and the paired test at the derivation's rates (a union bound: the cells share seeds).
inline double DeriveGate(bool fast, std::vector<GatedBand>* bands) {
  double fail = 0.0;
  for (const DerivedCell& d : kDerivation) {
    const GateLevel* l = FindLevel(d.level);
    EXPECT_NE(l, nullptr) << d.level;
    if (l == nullptr) continue;
    const int n = fast ? l->fast_trials : l->long_trials;
    const Band b = DeriveBand(d, n, kAlphaSide, l->two_sided, kBandZ);
    bands->push_back({d.variant, d.level, b});
    // A band must be able to fail both ways (a level where crashes must occur: from below).
    EXPECT_GE(b.lo, 1) << d.variant << "/" << d.level << ": no lower bound";
    if (l->two_sided) {
      EXPECT_LT(b.hi, n) << d.variant << "/" << d.level << ": no upper bound";
    }
    const double p = static_cast<double>(d.crashes) / d.n;
    const double f = BandFailProbability(b, n, p);
    const auto [p_lo, p_hi] = WilsonInterval(d.crashes, d.n, kBandZ);
    const auto [se_lo, se_hi] = WilsonInterval(d.crashes, d.n, 1.0);
    std::printf(
        "[crash-gate] %s/%s: derived %d/%d, z=%.1f interval [%.3f, %.3f]; band [%d, %d] of %d; "
        "P(fail) at p = %.3f: %.2e, at the z=1 interval's ends %.2e / %.2e\n",
        d.variant, d.level, d.crashes, d.n, kBandZ, p_lo, p_hi, b.lo, b.hi, n, p, f,
        BandFailProbability(b, n, se_lo), BandFailProbability(b, n, se_hi));
    fail += f;
  }
  const int n_pairs =
      fast ? FindLevel(kPrimaryLevel)->fast_trials : FindLevel(kPrimaryLevel)->long_trials;
  const double f_mcnemar = McNemarFailProbability(kDerivedPair, n_pairs, kMcNemarAlpha);
  std::printf(
      "[crash-gate] McNemar (%s, derived %d/%d discordant) at alpha %.4f over %d pairs: "
      "P(fail) = %.2e\n",
      kPrimaryLevel, kDerivedPair.a_only, kDerivedPair.b_only, kMcNemarAlpha, n_pairs, f_mcnemar);
  fail += f_mcnemar;
  std::printf("[crash-gate] P(an unchanged build fails the %s gate) <= %.4f\n",
              fast ? "fast" : "long", fail);
  return fail;
}

/// The primary comparison, paired by seed, collision cost (A) vs search (B): true if it passes.
inline bool PrimaryComparisonPasses(const CrashTable& crashes, int trials) {
  const std::vector<bool>& cc = crashes.at("search_collision_cost").at(kPrimaryLevel);
  const std::vector<bool>& nominal = crashes.at("search").at(kPrimaryLevel);
  int cc_only = 0, search_only = 0;
  for (int k = 0; k < trials; ++k) {
    cc_only += cc[k] && !nominal[k];
    search_only += nominal[k] && !cc[k];
  }
  const bool fails = McNemarFails(kDerivedPair, cc_only, search_only, kMcNemarAlpha);
  std::printf(
      "[crash-gate] primary %s: cc-only %d, search-only %d (derivation %d, %d), exact McNemar p "
      "%.4f: %s\n",
      kPrimaryLevel, cc_only, search_only, kDerivedPair.a_only, kDerivedPair.b_only,
      ExactMcNemarP(cc_only, search_only), fails ? "FAIL" : "pass");
  return !fails;
}

}  // namespace quadloop::sim::gate

// Paired comparisons of Monte Carlo variants: the exact McNemar test and the pairs-needed formula
// against published and independently computed values, the power the formula promises checked
// by exact enumeration, and the pairwise table (primary comparison first) that the aggregates
// write from a hand-written batch.
#include "sim/montecarlo/paired_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/montecarlo/montecarlo.h"
#include "sim/scenario/errors.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

TEST(ExactMcNemar, MatchesPublishedValues) {
  // Fagerland, Lydersen and Laake (2013, BMC Med Res Methodol 13:91), the airway
  // hyper-responsiveness example (Bentur et al. 2009): b = 1, c = 7, exact conditional
  // p = 0.070. By hand: 2 P(X <= 1 | Bin(8, 1/2)) = 2 (1 + 8) / 256 = 0.0703125.
  EXPECT_NEAR(ExactMcNemarP(1, 7), 0.0703125, 1e-15);
  EXPECT_NEAR(ExactMcNemarP(7, 1), 0.0703125, 1e-15);
  // Agresti (2013, Categorical Data Analysis, 3rd ed., Table 11.1), presidential approval
  // ratings: n12 = 150, n21 = 86 (z = 4.17, asymptotic p < 0.0001); exact p =
  // 2 * scipy.stats.binom.cdf(86, 236, 0.5) = 3.715936139571387e-05 (scipy 1.10.1).
  EXPECT_NEAR(ExactMcNemarP(150, 86) / 3.715936139571387e-05, 1.0, 1e-9);
  // The crash-cause issue's severe-wind pairs, 7 vs 0 discordant: 2 / 2^7 = 0.015625.
  EXPECT_NEAR(ExactMcNemarP(7, 0), 0.015625, 1e-15);
  // 10 vs 0: 2 / 1024; 17 vs 10: scipy 0.24778856337070465.
  EXPECT_NEAR(ExactMcNemarP(10, 0), 2.0 / 1024.0, 1e-15);
  EXPECT_NEAR(ExactMcNemarP(17, 10), 0.24778856337070465, 1e-12);
  // No discordant pair, or as many each way: no evidence at all.
  EXPECT_EQ(ExactMcNemarP(0, 0), 1.0);
  EXPECT_EQ(ExactMcNemarP(5, 5), 1.0);
}

TEST(BinomialCdf, MatchesScipy) {
  // scipy.stats.binom.cdf(k, n, p), scipy 1.10.1.
  EXPECT_NEAR(BinomialCdf(3, 10, 0.3), 0.6496107184000002, 1e-12);
  EXPECT_NEAR(BinomialCdf(0, 20, 0.1), 0.12157665459056925, 1e-12);
  EXPECT_NEAR(BinomialCdf(450, 1000, 0.5) / 0.0008652680424881512, 1.0, 1e-9);
  EXPECT_NEAR(BinomialCdf(12, 2000, 0.01) / 0.03830767761147372, 1.0, 1e-9);
  EXPECT_EQ(BinomialCdf(-1, 5, 0.5), 0.0);
  EXPECT_EQ(BinomialCdf(5, 5, 0.5), 1.0);
}

TEST(McNemarPairsNeeded, ConnorFormula) {
  // scipy.stats.norm.ppf: 0.975 -> 1.959963984540054, 0.8 -> 0.8416212335729143.
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.8), 0.8416212335729143, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-14);
  // psi = 0.2, delta = 0.1 (p10 = 0.15, p01 = 0.05): (1.95996 sqrt(0.2) + 0.84162 sqrt(0.19))^2
  // / 0.01 = (0.876523 + 0.366855)^2 / 0.01 = 154.599 -> 155 pairs (by hand and in python).
  EXPECT_EQ(McNemarPairsNeeded(0.2, 0.1), 155.0);
  EXPECT_EQ(McNemarPairsNeeded(0.2, -0.1), 155.0);  // the sign of the difference does not matter
  // psi = 0.10, delta = 0.06 (p10 = 0.08, p01 = 0.02): 215.65 -> 216; psi = 0.3, delta = 0.05:
  // 939.50 -> 940 (python, the same formula).
  EXPECT_EQ(McNemarPairsNeeded(0.10, 0.06), 216.0);
  EXPECT_EQ(McNemarPairsNeeded(0.3, 0.05), 940.0);
  EXPECT_TRUE(std::isnan(McNemarPairsNeeded(0.2, 0.0)));
}

// Power of the exact McNemar test at level alpha with n pairs whose outcomes are discordant
// one way with probability p10 and the other with p01, by exact enumeration: D ~ Bin(n, psi)
// discordant pairs, of which B ~ Bin(D, p10 / psi) one way.
double ExactPower(int n, double p10, double p01, double alpha) {
  const double psi = p10 + p01, pi = p10 / psi;
  const auto pmf = [](int k, int m, double p) {
    return std::exp(std::lgamma(m + 1.0) - std::lgamma(k + 1.0) - std::lgamma(m - k + 1.0) +
                    k * std::log(p) + (m - k) * std::log1p(-p));
  };
  double power = 0.0;
  for (int d = 0; d <= n; ++d) {
    double reject = 0.0;
    for (int b = 0; b <= d; ++b) {
      if (ExactMcNemarP(b, d - b) <= alpha) reject += pmf(b, d, pi);
    }
    power += pmf(d, n, psi) * reject;
  }
  return power;
}

TEST(McNemarPairsNeeded, GivesAboutTheRequestedPowerToTheExactTest) {
  // The normal approximation aims at 80 %; the exact test is conservative, so a little less
  // (python: 0.762 at 155 pairs, 0.770 at 216), and clearly less with a fifth fewer pairs.
  for (const auto& [p10, p01] : {std::pair{0.15, 0.05}, std::pair{0.08, 0.02}}) {
    const int n = static_cast<int>(McNemarPairsNeeded(p10 + p01, p10 - p01));
    const double at_n = ExactPower(n, p10, p01, 0.05);
    EXPECT_GT(at_n, 0.72) << n;
    EXPECT_LT(at_n, 0.85) << n;
    EXPECT_LT(ExactPower(n * 4 / 5, p10, p01, 0.05), 0.70) << n;
    EXPECT_GT(ExactPower(n * 5 / 4, p10, p01, 0.05), 0.84) << n;
  }
}

// A batch of two levels and three variants with the given crash pattern: crashed(v, l, k).
fs::path WriteBatch(const std::string& name, int trials, bool (*crashed)(int, int, int)) {
  const fs::path dir = test::TempDir(name);
  const std::vector<std::string> variants = {"search", "cc", "path"}, levels = {"calm", "windy"};
  nlohmann::ordered_json sweep;
  sweep["format"] = "quadloop-montecarlo-1";
  sweep["sweep"] = {{"primary", {{"a", "cc"}, {"b", "search"}, {"level", "windy"}}}};
  sweep["sweep_hash"] = "0123";
  sweep["total_trials"] = trials * 6;
  sweep["cells"] = nlohmann::ordered_json::array();
  std::string lines;
  int index = 0;
  for (int v = 0; v < 3; ++v) {
    for (int l = 0; l < 2; ++l) {
      sweep["cells"].push_back({{"variant", variants[v]}, {"level", levels[l]}});
      for (int k = 0; k < trials; ++k) {
        nlohmann::ordered_json t;
        t["index"] = index++;
        t["variant"] = variants[v];
        t["level"] = levels[l];
        t["trial"] = k;
        // Trial 0 of path at windy failed to run: it pairs with nothing.
        const bool error = v == 2 && l == 1 && k == 0;
        t["outcome"] = error ? "error" : crashed(v, l, k) ? "crash" : "goal";
        if (!error && crashed(v, l, k)) t["crash_cause"] = "tracking";
        t["sim_time_s"] = 10.0;
        t["tracking_error_rms_m"] = 0.05;
        t["tracking_error_max_m"] = 0.1;
        t["min_clearance_m"] = 0.5;
        t["funnel_bound_m"] = 0.12;
        t["funnel_tracking_max_m"] = nlohmann::ordered_json::array();
        t["funnel_ref_clearance_min_m"] = nlohmann::ordered_json::array();
        lines += t.dump() + "\n";
      }
    }
  }
  test::WriteFile(dir / "sweep.json", sweep.dump(2));
  test::WriteFile(dir / "trials.jsonl", lines);
  return dir;
}

TEST(PairedAggregates, EveryPairPerLevelThePrimaryFirst) {
  // windy: search crashes at k < 8, cc at k in [6, 9), path at even k; calm: nobody.
  const auto crashed = [](int v, int l, int k) {
    if (l == 0) return false;
    if (v == 0) return k < 8;
    if (v == 1) return k >= 6 && k < 9;
    return k % 2 == 0;
  };
  const fs::path dir = WriteBatch("paired_aggregates", 20, crashed);
  WriteAggregates(dir.string());
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  ASSERT_EQ(s["pairs"].size(), 6u);  // 3 pairs of variants x 2 levels
  // The primary (cc vs search at windy, in that order): cc alone crashed at k = 8, search alone
  // at k < 6: b = 1, c = 6, p = 2 (1 + 7) / 128 = 0.125.
  const nlohmann::json& p = s["primary"];
  EXPECT_EQ(s["pairs"][0], p);
  EXPECT_EQ(p["a"], "cc");
  EXPECT_EQ(p["b"], "search");
  EXPECT_EQ(p["level"], "windy");
  EXPECT_EQ(p["primary"], true);
  EXPECT_EQ(p["pairs"], 20);
  EXPECT_EQ(p["crashes_a"], 3);
  EXPECT_EQ(p["crashes_b"], 8);
  EXPECT_EQ(p["only_a_crashed"], 1);
  EXPECT_EQ(p["only_b_crashed"], 6);
  EXPECT_NEAR(p["mcnemar_exact_p"].get<double>(), 0.125, 1e-15);
  // psi = 7/20, delta = -5/20: (1.95996 sqrt(0.35) + 0.84162 sqrt(0.2875))^2 / 0.0625 = 41.5
  EXPECT_EQ(p["pairs_needed_80pct"], 42);
  int primaries = 0;
  for (const auto& q : s["pairs"]) primaries += q["primary"].get<bool>();
  EXPECT_EQ(primaries, 1);  // not listed twice
  for (const auto& q : s["pairs"]) {
    if (q["level"] == "calm") {
      EXPECT_EQ(q["only_a_crashed"], 0);
      EXPECT_EQ(q["mcnemar_exact_p"], 1.0);
      EXPECT_TRUE(q["pairs_needed_80pct"].is_null());
    }
    // search vs path at windy: the error trial (k = 0) drops out; search alone at k = 1, 3, 5,
    // 7, path alone at k = 8, 10, ..., 18.
    if (q["level"] == "windy" && q["a"] == "search" && q["b"] == "path") {
      EXPECT_EQ(q["pairs"], 19);
      EXPECT_EQ(q["only_a_crashed"], 4);
      EXPECT_EQ(q["only_b_crashed"], 6);
      EXPECT_NEAR(q["mcnemar_exact_p"].get<double>(), ExactMcNemarP(4, 6), 1e-15);
    }
  }
  // pairs.csv: a header and the same rows, the primary first.
  std::ifstream csv(dir / "pairs.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header,
            "level,a,b,primary,pairs,crashes_a,crashes_b,only_a_crashed,only_b_crashed,"
            "mcnemar_exact_p,pairs_needed_80pct");
  EXPECT_EQ(first, "windy,cc,search,1,20,3,8,1,6,0.125,42");
  int rows = 1;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 6);
}

TEST(SweepPrimary, NamesMustExist) {
  SweepConfig s;
  s.variants = {{"search", {}, 0, {}}, {"cc", {}, 0, {}}};
  s.levels = {{"calm", {}, 0, {}}};
  s.Validate();  // no primary: fine
  s.primary = {"cc", "search", "calm"};
  s.Validate();
  const auto fails = [&](SweepPrimary p, const std::string& key) {
    s.primary = p;
    try {
      s.Validate();
      ADD_FAILURE() << "accepted " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  fails({"nope", "search", "calm"}, "primary.a");
  fails({"cc", "cc", "calm"}, "primary.b");
  fails({"cc", "", "calm"}, "primary.b");
  fails({"cc", "search", "windy"}, "primary.level");
}

TEST(SweepPrimary, ReadFromTheSweepFile) {
  const fs::path dir = test::TempDir("sweep_primary");
  const std::string body =
      "scenario: config/default.yaml\n"
      "variants:\n  - {name: search, sets: []}\n  - {name: cc, sets: []}\n"
      "levels:\n  - {name: calm, sets: []}\n";
  test::WriteFile(dir / "ok.yaml", body + "primary: {a: cc, b: search, level: calm}\n");
  const SweepConfig s = LoadSweep((dir / "ok.yaml").string());
  EXPECT_EQ(s.primary.a, "cc");
  EXPECT_EQ(s.primary.b, "search");
  EXPECT_EQ(s.primary.level, "calm");
  test::WriteFile(dir / "bad.yaml", body + "primary: {a: cc, b: search, level: severe}\n");
  try {
    LoadSweep((dir / "bad.yaml").string());
    ADD_FAILURE() << "accepted an unknown level";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("primary.level"), std::string::npos) << m;
    EXPECT_NE(m.find("severe"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace quadloop::sim

namespace quadloop::sim {
namespace {

TEST(StudentTQuantile, MatchesPublishedTables) {
  // t_{0.975, df} (e.g. NIST/SEMATECH e-Handbook, table 1.3.6.7.2; scipy.stats.t.ppf).
  EXPECT_NEAR(StudentTQuantile(0.975, 5), 2.570581835636314, 1e-3);
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.2281388519649385, 2e-4);
  EXPECT_NEAR(StudentTQuantile(0.975, 30), 2.0422724563012373, 1e-5);
  EXPECT_NEAR(StudentTQuantile(0.975, 100), 1.9839715184496334, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.975, 799), 1.9629, 1e-4);
  EXPECT_NEAR(StudentTQuantile(0.5, 10), 0.0, 1e-14);
}

TEST(PairedMeanInterval, ByHand) {
  // d = 1, 2, 3, 4, 5: mean 3, sd sqrt(2.5), half width t_{0.975,4} sd / sqrt(5) = 2.776 * 0.7071.
  const PairedMean m = PairedMeanInterval({1, 2, 3, 4, 5});
  EXPECT_EQ(m.n, 5);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.sd, std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(m.hi95 - m.mean, 2.7764451051977987 * std::sqrt(2.5) / std::sqrt(5.0), 5e-3);
  EXPECT_NEAR(m.mean - m.lo95, m.hi95 - m.mean, 1e-12);
  // ((1.95996 + 0.84162) * 0.2 / 0.05)^2 = 125.6 -> 126
  EXPECT_EQ(PairedTPairsNeeded(0.05, 0.2), 126.0);
  EXPECT_EQ(PairedTPairsNeeded(-0.05, 0.2), 126.0);
  EXPECT_TRUE(std::isnan(PairedTPairsNeeded(0.0, 0.2)));
}

// Two variants, one level, 6 trials: the restricted mean time (failures at tau = max_time) and
// the paired clearance difference of the aggregates.
TEST(PairedAggregates, RestrictedMeanTimeAndClearanceDifference) {
  const fs::path dir = test::TempDir("restricted_mean");
  nlohmann::ordered_json sweep;
  sweep["format"] = "quadloop-montecarlo-1";
  sweep["sweep"] = nlohmann::ordered_json::object();
  sweep["sweep_hash"] = "0123";
  sweep["total_trials"] = 12;
  sweep["cells"] = nlohmann::ordered_json::array();
  std::string lines;
  int index = 0;
  for (const std::string v : {"a", "b"}) {
    nlohmann::ordered_json cell = {{"variant", v}, {"level", "l"}};
    cell["config"] = {
        {"mission", {{"max_time", 60.0}}},
        {"planner",
         {{"v_max", 2.0}, {"collision_cost", {{"d_thr", 0.4}, {"tunnel_radius", 0.8}}}}}};
    sweep["cells"].push_back(cell);
    for (int k = 0; k < 6; ++k) {
      nlohmann::ordered_json t;
      t["index"] = index++;
      t["variant"] = v;
      t["level"] = "l";
      t["trial"] = k;
      // a: goals in 20 s but a crash at k = 5; b: goals in 18 s, a timeout at k = 4.
      const bool fail = (v == "a" && k == 5) || (v == "b" && k == 4);
      t["outcome"] = !fail ? "goal" : v == "a" ? "crash" : "timeout";
      if (v == "a" && fail) t["crash_cause"] = "tracking";
      t["sim_time_s"] = fail ? (v == "a" ? 7.0 : 60.0) : (v == "a" ? 20.0 : 18.0);
      t["tracking_error_rms_m"] = 0.05;
      t["tracking_error_max_m"] = 0.1;
      // a - b = 0.1 + 0.01 k
      t["min_clearance_m"] = v == "a" ? 0.6 + 0.01 * k : 0.5;
      t["funnel_bound_m"] = 0.12;
      t["funnel_tracking_max_m"] = nlohmann::ordered_json::array();
      t["funnel_ref_clearance_min_m"] = nlohmann::ordered_json::array();
      lines += t.dump() + "\n";
    }
  }
  test::WriteFile(dir / "sweep.json", sweep.dump(2));
  test::WriteFile(dir / "trials.jsonl", lines);
  WriteAggregates(dir.string());
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  const nlohmann::json& a = s["cells"][0];
  const nlohmann::json& b = s["cells"][1];
  EXPECT_DOUBLE_EQ(a["time_to_goal_mean_s"].get<double>(), 20.0);  // goals only
  EXPECT_DOUBLE_EQ(a["time_to_goal_restricted_mean_s"].get<double>(), (5 * 20.0 + 60.0) / 6);
  EXPECT_DOUBLE_EQ(b["time_to_goal_restricted_mean_s"].get<double>(), (5 * 18.0 + 60.0) / 6);
  EXPECT_DOUBLE_EQ(a["time_to_goal_restricted_tau_s"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(a["collision_cost_d_thr_m"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(a["planner_v_max_mps"].get<double>(), 2.0);
  const nlohmann::json& p = s["pairs"][0];
  EXPECT_NEAR(p["min_clearance_diff_mean_m"].get<double>(), 0.125, 1e-12);
  const PairedMean m = PairedMeanInterval({0.1, 0.11, 0.12, 0.13, 0.14, 0.15});
  EXPECT_NEAR(p["min_clearance_diff_ci95_m"][0].get<double>(), m.lo95, 1e-12);
  EXPECT_NEAR(p["min_clearance_diff_ci95_m"][1].get<double>(), m.hi95, 1e-12);
  EXPECT_GT(m.lo95, 0.1);
}

}  // namespace
}  // namespace quadloop::sim

// The Monte Carlo aggregates (sim/montecarlo/aggregates.h) of a small hand-written batch against
// values worked out by hand here: per cell the trial, error, crash and goal counts, the rates
// with Wilson 95 % intervals (one cell reproduces Newcombe's 1998 example, 81 of 263 ->
// [0.2553, 0.3662]), the per-cause counts, the mean time to goal, the tracking and clearance
// statistics (type-7 quantiles), the funnel bound, the outcome counts, the smoothness means over
// the goal trials, and every row of funnels.csv; errors and trials of cells outside sweep.json
// count nowhere.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/montecarlo/aggregates.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

const ojson kNull = nullptr;

// The smoothness keys of a trial line (sim/loop/smoothness.h). Cell A's line i carries
// 0.3 (k + 1) (i + 1) for key k; the goal lines are 0, 1 and 6, so the mean is k + 1 (exact in
// summary.csv's %.6g).
// Cell B's lines carry none (an older version's): its means are null.
const std::vector<std::string> kSmoothness = {
    "ref_jerk_sq_integral_m2ps5",   "ref_accel_max_mps2",   "ref_curvature_max_per_m",
    "flown_jerk_sq_integral_m2ps5", "flown_accel_max_mps2", "flown_curvature_max_per_m",
    "ref_accel_step_max_mps2"};

// One trial line of cell (variant, level).
struct Line {
  std::string variant, level, outcome, cause;  // cause "" : no crash_cause key
  double sim_time_s, rms_m, max_m, clearance_m, funnel_bound_m;
  ojson funnel_te = ojson::array(), funnel_rc = ojson::array();
};

// Cell "A/calm": six flights and one error.
//   trial  outcome  cause             time  rms   max   clear  bound  funnel bins 0..2 (te | rc)
//   0      goal                       10    0.02  0.05  0.80   0.10   .01 .02 -  | 1.0 .9 .7
//   1      goal                       14    0.04  0.09  0.60   0.12   .03 .04 .05| .5  .6 -
//   2      crash    tracking           7    0.06  0.30  0.30   0.11
//   3      crash    reference_unsafe   5    0.05  0.20  0.31   0.11
//   4      timeout                    60    0.03  0.07  0.90   0.10
//   5      error    (its values would change every figure if counted)
//   6      goal                       12    0.01  0.06  0.70   0.10
// Cell "B/gusty": 81 crashes (overpowered) and 182 goals in 263 flights (Newcombe's example).
// One more line of a cell that sweep.json does not hold.
std::vector<Line> Lines() {
  std::vector<Line> v;
  v.push_back({"A",
               "calm",
               "goal",
               "none",
               10,
               0.02,
               0.05,
               0.80,
               0.10,
               {0.01, 0.02, kNull},
               {1.0, 0.9, 0.7}});
  v.push_back(
      {"A", "calm", "goal", "none", 14, 0.04, 0.09, 0.60, 0.12, {0.03, 0.04, 0.05}, {0.5, 0.6}});
  v.push_back({"A", "calm", "crash", "tracking", 7, 0.06, 0.30, 0.30, 0.11});
  v.push_back({"A", "calm", "crash", "reference_unsafe", 5, 0.05, 0.20, 0.31, 0.11});
  v.push_back({"A", "calm", "timeout", "none", 60, 0.03, 0.07, 0.90, 0.10});
  v.push_back(
      {"A", "calm", "error", "", 99, 9.0, 9.0, -9.0, 9.0, {9.0, 9.0, 9.0}, {-9.0, -9.0, -9.0}});
  v.push_back({"A", "calm", "goal", "none", 12, 0.01, 0.06, 0.70, 0.10});
  for (int i = 0; i < 263; ++i) {
    const bool crash = i % 3 == 0 && i < 243;  // 81 of them
    v.push_back({"B", "gusty", crash ? "crash" : "goal", crash ? "overpowered" : "none", 20, 0.1,
                 0.2, 0.5, 0.2});
  }
  v.push_back({"C", "calm", "crash", "tracking", 1, 9.0, 9.0, -9.0, 9.0, {9.0}, {-9.0}});
  return v;
}

fs::path WriteBatch() {
  const fs::path dir = test::TempDir("aggregates_by_hand");
  const std::vector<Line> lines = Lines();
  ojson sweep;
  sweep["format"] = "quadloop-montecarlo-1";
  sweep["sweep"] = ojson::object();
  sweep["sweep_hash"] = "feed";
  sweep["total_trials"] = 270;
  sweep["cells"] = {{{"variant", "A"}, {"level", "calm"}}, {{"variant", "B"}, {"level", "gusty"}}};
  test::WriteFile(dir / "sweep.json", sweep.dump(2));
  std::string text;
  for (size_t i = 0; i < lines.size(); ++i) {
    const Line& l = lines[i];
    ojson t;
    t["index"] = i;
    t["variant"] = l.variant;
    t["level"] = l.level;
    t["trial"] = i;
    t["outcome"] = l.outcome;
    if (!l.cause.empty()) t["crash_cause"] = l.cause;
    t["sim_time_s"] = l.sim_time_s;
    t["tracking_error_rms_m"] = l.rms_m;
    t["tracking_error_max_m"] = l.max_m;
    t["min_clearance_m"] = l.clearance_m;
    t["funnel_bound_m"] = l.funnel_bound_m;
    t["funnel_tracking_max_m"] = l.funnel_te;
    t["funnel_ref_clearance_min_m"] = l.funnel_rc;
    if (l.variant != "B") {
      for (size_t k = 0; k < kSmoothness.size(); ++k)
        t[kSmoothness[k]] = 0.3 * (k + 1.0) * (i + 1.0);
    }
    text += t.dump() + "\n";
  }
  test::WriteFile(dir / "trials.jsonl", text);
  return dir;
}

// The rows of a CSV file as header -> field maps.
std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& path) {
  std::ifstream in(path);
  std::string header_line;
  std::getline(in, header_line);
  const std::vector<std::string> header = test::CsvFields(header_line);
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> f = test::CsvFields(line);
    EXPECT_EQ(f.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

// Wilson's score interval from its formula (Wilson 1927; Newcombe 1998, method 3), z = 1.96.
std::pair<double, double> Wilson(double k, double n) {
  const double z = 1.959963984540054, p = k / n;
  const double centre = (2 * n * p + z * z) / (2 * (n + z * z));
  const double half = z * std::sqrt(z * z + 4 * n * p * (1 - p)) / (2 * (n + z * z));
  return {k == 0 ? 0.0 : centre - half, k == n ? 1.0 : centre + half};
}

// A CSV number (%.6g) close to `want`.
void ExpectCsvNear(const std::map<std::string, std::string>& row, const std::string& key,
                   double want) {
  const auto it = row.find(key);
  ASSERT_NE(it, row.end()) << key;
  ASSERT_FALSE(it->second.empty()) << key;
  EXPECT_NEAR(std::stod(it->second), want, 1e-6 * std::max(1.0, std::abs(want))) << key;
}

TEST(AggregatesByHand, SummaryJsonOfTwoCells) {
  const fs::path dir = WriteBatch();
  WriteAggregates(dir.string());
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["sweep_hash"], "feed");
  EXPECT_EQ(summary["trials_recorded"], 7 + 263 + 1);
  EXPECT_EQ(summary["total_trials"], 270);
  ASSERT_EQ(summary["cells"].size(), 2u);

  const nlohmann::json& a = summary["cells"][0];
  EXPECT_EQ(a["variant"], "A");
  EXPECT_EQ(a["level"], "calm");
  EXPECT_EQ(a["trials"], 6);
  EXPECT_EQ(a["errors"], 1);
  EXPECT_EQ(a["crashes"], 2);
  EXPECT_EQ(a["goals"], 3);
  EXPECT_DOUBLE_EQ(a["crash_rate"].get<double>(), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(a["goal_rate"].get<double>(), 0.5);
  // Wilson by hand: 2/6 -> [0.0968, 0.7000], 3/6 -> [0.1876, 0.8124], 1/6 -> [0.0301, 0.5635],
  // 0/6 -> [0, 0.3903].
  const auto near_ci = [](const nlohmann::json& ci, double lo, double hi, const char* what) {
    EXPECT_NEAR(ci[0].get<double>(), lo, 5e-5) << what;
    EXPECT_NEAR(ci[1].get<double>(), hi, 5e-5) << what;
  };
  near_ci(a["crash_rate_ci95"], 0.0968, 0.7000, "crash 2/6");
  near_ci(a["goal_rate_ci95"], 0.1876, 0.8124, "goal 3/6");
  for (const auto& [key, k] : std::map<std::string, int>{
           {"crash_rate", 2}, {"goal_rate", 3}, {"crash_tracking_rate", 1}}) {
    const auto w = Wilson(k, 6);
    EXPECT_NEAR(a[key + "_ci95"][0].get<double>(), w.first, 1e-12) << key;
    EXPECT_NEAR(a[key + "_ci95"][1].get<double>(), w.second, 1e-12) << key;
  }
  EXPECT_EQ(a["crash_tracking"], 1);
  EXPECT_EQ(a["crash_reference_unsafe"], 1);
  EXPECT_EQ(a["crash_overpowered"], 0);
  EXPECT_EQ(a["crash_fallback"], 0);
  EXPECT_EQ(a["crash_unclassified"], 0);
  EXPECT_DOUBLE_EQ(a["crash_tracking_rate"].get<double>(), 1.0 / 6.0);
  near_ci(a["crash_reference_unsafe_rate_ci95"], 0.0301, 0.5635, "reference_unsafe 1/6");
  near_ci(a["crash_overpowered_rate_ci95"], 0.0, 0.3903, "overpowered 0/6");
  EXPECT_EQ(a["crash_overpowered_rate_ci95"][0].get<double>(), 0.0);
  // Means over the goals (10, 14, 12 s) and over the six flights.
  EXPECT_NEAR(a["time_to_goal_mean_s"].get<double>(), 12.0, 1e-12);
  EXPECT_NEAR(a["tracking_rms_mean_m"].get<double>(), 0.21 / 6.0, 1e-12);
  // Max errors sorted .05 .06 .07 .09 .20 .30: p95 at h = 5 * .95 = 4.75 -> .20 + .75 * .10.
  EXPECT_NEAR(a["tracking_max_p95_m"].get<double>(), 0.275, 1e-12);
  // Clearances sorted .30 .31 .60 .70 .80 .90: p5 at h = .25, p50 at 2.5, p95 at 4.75.
  EXPECT_NEAR(a["min_clearance_m"]["min"].get<double>(), 0.30, 1e-12);
  EXPECT_NEAR(a["min_clearance_m"]["p5"].get<double>(), 0.3025, 1e-12);
  EXPECT_NEAR(a["min_clearance_m"]["p50"].get<double>(), 0.65, 1e-12);
  EXPECT_NEAR(a["min_clearance_m"]["p95"].get<double>(), 0.875, 1e-12);
  EXPECT_NEAR(a["funnel_bound_m"].get<double>(), 0.12, 1e-12);
  EXPECT_EQ(a["outcomes"],
            nlohmann::json({{"crash", 2}, {"error", 1}, {"goal", 3}, {"timeout", 1}}));

  const nlohmann::json& b = summary["cells"][1];
  EXPECT_EQ(b["trials"], 263);
  EXPECT_EQ(b["crashes"], 81);
  EXPECT_EQ(b["crash_overpowered"], 81);
  EXPECT_EQ(b["goals"], 182);
  // Newcombe (1998), Stat. Med. 17:857, the example 81/263: Wilson interval 0.2553 to 0.3662.
  near_ci(b["crash_rate_ci95"], 0.2553, 0.3662, "crash 81/263");
  near_ci(b["crash_overpowered_rate_ci95"], 0.2553, 0.3662, "overpowered 81/263");
  near_ci(b["goal_rate_ci95"], 1 - 0.3662, 1 - 0.2553, "goal 182/263");
  EXPECT_NEAR(b["time_to_goal_mean_s"].get<double>(), 20.0, 1e-12);
  // Smoothness: means over A's goal lines 0, 1, 6 (not the crashes, the timeout, the error);
  // B's lines have none.
  for (size_t k = 0; k < kSmoothness.size(); ++k) {
    const std::string key = kSmoothness[k] + "_mean";
    ASSERT_TRUE(a[key].is_number()) << key;
    EXPECT_NEAR(a[key].get<double>(), k + 1.0, 1e-12) << key;
    EXPECT_TRUE(b[key].is_null()) << key;
  }
  fs::remove_all(dir);
}

TEST(AggregatesByHand, SummaryCsvAgreesWithTheHandValues) {
  const fs::path dir = WriteBatch();
  WriteAggregates(dir.string());
  const auto rows = ReadCsv(dir / "summary.csv");
  ASSERT_EQ(rows.size(), 2u);
  const auto& a = rows[0];
  EXPECT_EQ(a.at("variant"), "A");
  EXPECT_EQ(a.at("trials"), "6");
  EXPECT_EQ(a.at("errors"), "1");
  EXPECT_EQ(a.at("crashes"), "2");
  EXPECT_EQ(a.at("goals"), "3");
  EXPECT_EQ(a.at("outcomes"), "crash=2 error=1 goal=3 timeout=1");
  ExpectCsvNear(a, "crash_rate", 2.0 / 6.0);
  ExpectCsvNear(a, "crash_rate_lo95", Wilson(2, 6).first);
  ExpectCsvNear(a, "crash_rate_hi95", Wilson(2, 6).second);
  ExpectCsvNear(a, "goal_rate_lo95", Wilson(3, 6).first);
  ExpectCsvNear(a, "goal_rate_hi95", Wilson(3, 6).second);
  ExpectCsvNear(a, "time_to_goal_mean_s", 12.0);
  ExpectCsvNear(a, "tracking_rms_mean_m", 0.035);
  ExpectCsvNear(a, "tracking_max_p95_m", 0.275);
  ExpectCsvNear(a, "min_clearance_min_m", 0.30);
  ExpectCsvNear(a, "min_clearance_p5_m", 0.3025);
  ExpectCsvNear(a, "min_clearance_p50_m", 0.65);
  ExpectCsvNear(a, "min_clearance_p95_m", 0.875);
  ExpectCsvNear(a, "funnel_bound_m", 0.12);
  EXPECT_EQ(a.at("crash_tracking"), "1");
  EXPECT_EQ(a.at("crash_reference_unsafe"), "1");
  ExpectCsvNear(a, "crash_reference_unsafe_rate_hi95", Wilson(1, 6).second);
  const auto& b = rows[1];
  EXPECT_EQ(b.at("crashes"), "81");
  EXPECT_EQ(b.at("crash_overpowered"), "81");
  EXPECT_NEAR(std::stod(b.at("crash_rate_lo95")), 0.2553, 5e-5);
  EXPECT_NEAR(std::stod(b.at("crash_rate_hi95")), 0.3662, 5e-5);
  EXPECT_NEAR(std::stod(b.at("crash_overpowered_rate_lo95")), 0.2553, 5e-5);
  for (size_t k = 0; k < kSmoothness.size(); ++k) {
    ExpectCsvNear(a, kSmoothness[k] + "_mean", k + 1.0);
    EXPECT_EQ(b.at(kSmoothness[k] + "_mean"), "") << kSmoothness[k];
  }
  fs::remove_all(dir);
}

TEST(AggregatesByHand, FunnelsCsvPerBin) {
  const fs::path dir = WriteBatch();
  WriteAggregates(dir.string());
  const auto rows = ReadCsv(dir / "funnels.csv");
  ASSERT_EQ(rows.size(), 2u * 50u);  // kFunnelBins rows per cell
  for (size_t b = 0; b < 50; ++b) {
    const auto& r = rows[b];
    EXPECT_EQ(r.at("variant"), "A");
    EXPECT_EQ(r.at("bin"), std::to_string(b));
    ExpectCsvNear(r, "s_lo", b / 50.0);
    ExpectCsvNear(r, "s_hi", (b + 1) / 50.0);
    ExpectCsvNear(r, "funnel_bound_m", 0.12);
    if (b >= 3) {
      EXPECT_EQ(r.at("trials"), "0") << b;
      EXPECT_EQ(r.at("tracking_p50_m"), "") << b;
      EXPECT_EQ(r.at("ref_clearance_min_m"), "") << b;
    }
  }
  // Bin 0: errors .01 .03 (type 7: p at .01 + q * .02), ref clearances 1.0 and .5.
  ExpectCsvNear(rows[0], "tracking_p50_m", 0.02);
  ExpectCsvNear(rows[0], "tracking_p90_m", 0.028);
  ExpectCsvNear(rows[0], "tracking_p95_m", 0.029);
  ExpectCsvNear(rows[0], "tracking_p99_m", 0.0298);
  ExpectCsvNear(rows[0], "ref_clearance_mean_m", 0.75);
  ExpectCsvNear(rows[0], "ref_clearance_min_m", 0.5);
  EXPECT_EQ(rows[0].at("trials"), "2");
  // Bin 1: .02 .04; .9 and .6.
  ExpectCsvNear(rows[1], "tracking_p50_m", 0.03);
  ExpectCsvNear(rows[1], "tracking_p99_m", 0.0398);
  ExpectCsvNear(rows[1], "ref_clearance_mean_m", 0.75);
  ExpectCsvNear(rows[1], "ref_clearance_min_m", 0.6);
  // Bin 2: one error (.05; the other trial's is null), one clearance (.7).
  EXPECT_EQ(rows[2].at("trials"), "1");
  ExpectCsvNear(rows[2], "tracking_p50_m", 0.05);
  ExpectCsvNear(rows[2], "tracking_p99_m", 0.05);
  ExpectCsvNear(rows[2], "ref_clearance_mean_m", 0.7);
  ExpectCsvNear(rows[2], "ref_clearance_min_m", 0.7);
  // Cell B has no funnel data; its bound is its trials' 0.2.
  EXPECT_EQ(rows[50].at("variant"), "B");
  EXPECT_EQ(rows[50].at("trials"), "0");
  ExpectCsvNear(rows[50], "funnel_bound_m", 0.2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadloop::sim

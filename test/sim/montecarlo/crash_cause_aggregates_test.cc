// Crash causes in the Monte Carlo records: per-cause counts, rates and Wilson intervals in
// summary.json and summary.csv from a hand-written trials.jsonl, and the trial-line checks of
// the code that reads trials back (aggregates, resume, merge).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sim/montecarlo/montecarlo.h"
#include "sim/scenario/errors.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

// A batch directory of one cell (v, l) whose trials have these outcomes and crash causes
// ("" : a crash line without crash_cause, as older versions wrote).
fs::path WriteBatch(const std::string& name,
                    const std::vector<std::pair<std::string, std::string>>& trials) {
  const fs::path dir = test::TempDir(name);
  nlohmann::ordered_json sweep;
  sweep["format"] = "quadloop-montecarlo-1";
  sweep["sweep"] = nlohmann::ordered_json::object();
  sweep["sweep_hash"] = "0123";
  sweep["total_trials"] = trials.size();
  sweep["cells"] = {{{"variant", "v"}, {"level", "l"}}};
  test::WriteFile(dir / "sweep.json", sweep.dump(2));
  std::string lines;
  for (size_t i = 0; i < trials.size(); ++i) {
    nlohmann::ordered_json t;
    t["index"] = i;
    t["variant"] = "v";
    t["level"] = "l";
    t["trial"] = i;
    t["outcome"] = trials[i].first;
    if (!trials[i].second.empty()) t["crash_cause"] = trials[i].second;
    t["sim_time_s"] = 10.0;
    t["tracking_error_rms_m"] = 0.05;
    t["tracking_error_max_m"] = 0.1;
    t["min_clearance_m"] = 0.5;
    t["funnel_bound_m"] = 0.12;
    t["funnel_tracking_max_m"] = nlohmann::ordered_json::array();
    t["funnel_ref_clearance_min_m"] = nlohmann::ordered_json::array();
    lines += t.dump() + "\n";
  }
  test::WriteFile(dir / "trials.jsonl", lines);
  return dir;
}

TEST(CrashCauseAggregates, CountsRatesAndWilsonIntervalsPerCause) {
  // 10 flights: 3 reference_unsafe, 2 overpowered, 1 tracking, 1 crash of an older line, 3 goals.
  const fs::path dir = WriteBatch("cause_aggregates", {{"crash", "reference_unsafe"},
                                                       {"goal", "none"},
                                                       {"crash", "overpowered"},
                                                       {"crash", "reference_unsafe"},
                                                       {"crash", "tracking"},
                                                       {"goal", "none"},
                                                       {"crash", "overpowered"},
                                                       {"crash", ""},
                                                       {"crash", "reference_unsafe"},
                                                       {"goal", "none"}});
  WriteAggregates(dir.string());
  std::ifstream in(dir / "summary.json");
  const nlohmann::json cell = nlohmann::json::parse(in)["cells"][0];
  EXPECT_EQ(cell["trials"], 10);
  EXPECT_EQ(cell["crashes"], 7);
  const std::map<std::string, int> expected = {
      {"fallback", 0}, {"reference_unsafe", 3}, {"overpowered", 2}, {"tracking", 1}};
  for (const auto& [cause, n] : expected) {
    const std::string key = "crash_" + cause;
    EXPECT_EQ(cell[key], n) << key;
    EXPECT_DOUBLE_EQ(cell[key + "_rate"].get<double>(), n / 10.0) << key;
    const auto ci = WilsonInterval(n, 10);
    EXPECT_DOUBLE_EQ(cell[key + "_rate_ci95"][0].get<double>(), ci.first) << key;
    EXPECT_DOUBLE_EQ(cell[key + "_rate_ci95"][1].get<double>(), ci.second) << key;
  }
  EXPECT_EQ(cell["crash_unclassified"], 1);
  // The total is unchanged by the causes.
  EXPECT_DOUBLE_EQ(cell["crash_rate"].get<double>(), 0.7);

  // summary.csv: the old columns first, in their old places, then the per-cause columns.
  std::ifstream csv(dir / "summary.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  const std::vector<std::string> h = test::CsvFields(header), r = test::CsvFields(row);
  ASSERT_EQ(h.size(), r.size()) << header << "\n" << row;
  ASSERT_GE(h.size(), 21u);
  EXPECT_EQ(h[4], "crashes");
  EXPECT_EQ(h[20], "outcomes");
  std::map<std::string, std::string> at;
  for (size_t i = 0; i < h.size(); ++i) at[h[i]] = r[i];
  EXPECT_EQ(at["crashes"], "7");
  EXPECT_EQ(at["crash_reference_unsafe"], "3");
  EXPECT_EQ(at["crash_reference_unsafe_rate"], "0.3");
  EXPECT_EQ(at["crash_overpowered"], "2");
  EXPECT_EQ(at["crash_tracking"], "1");
  EXPECT_EQ(at["crash_fallback"], "0");
  EXPECT_EQ(at["crash_fallback_rate"], "0");
  EXPECT_EQ(at["crash_fallback_rate_lo95"], "0");
  EXPECT_NEAR(std::stod(at["crash_fallback_rate_hi95"]), WilsonInterval(0, 10).second, 1e-6);
  EXPECT_NEAR(std::stod(at["crash_overpowered_rate_lo95"]), WilsonInterval(2, 10).first, 1e-6);
  EXPECT_NEAR(std::stod(at["crash_tracking_rate_hi95"]), WilsonInterval(1, 10).second, 1e-6);
  EXPECT_EQ(at["crash_unclassified"], "1");
  for (const char* cause : {"fallback", "reference_unsafe", "overpowered", "tracking"}) {
    for (const char* suffix : {"", "_rate", "_rate_lo95", "_rate_hi95"}) {
      EXPECT_TRUE(at.count(std::string("crash_") + cause + suffix)) << cause << suffix;
    }
  }
  fs::remove_all(dir);
}

// A trial line with an unknown cause, or a cause that contradicts its outcome, is refused by
// name (file and line) wherever trials are read back; lines without a cause (older) are not.
TEST(CrashCauseAggregates, TrialLinesWithABadCauseAreRefused) {
  const auto refused = [](const fs::path& dir, const std::string& what) {
    try {
      ReadTrials(dir.string());
      ADD_FAILURE() << "no error for " << what;
    } catch (const UserError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("trials.jsonl:2"), std::string::npos) << msg;
      EXPECT_NE(msg.find("crash_cause"), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
    EXPECT_THROW(WriteAggregates(dir.string()), UserError);
    EXPECT_THROW(MergeMonteCarlo({dir.string()}, (dir / "merged").string()), UserError);
    fs::remove_all(dir);
  };
  refused(WriteBatch("cause_unknown", {{"goal", "none"}, {"crash", "gremlins"}, {"goal", "none"}}),
          "gremlins");
  refused(WriteBatch("cause_goal", {{"goal", "none"}, {"goal", "tracking"}}), "tracking");
  refused(WriteBatch("cause_missing", {{"goal", "none"}, {"crash", "none"}}), "none");
  // Older lines without any crash_cause read as before.
  const fs::path old = WriteBatch("cause_old", {{"crash", ""}, {"goal", ""}});
  EXPECT_EQ(ReadTrials(old.string()).size(), 2u);
  fs::remove_all(old);
}

}  // namespace
}  // namespace quadloop::sim

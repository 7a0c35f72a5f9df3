// The planning-time table of a batch (timing.csv, timing.json; thesis Table 4.2): per cell the
// mean, population standard deviation and maximum over every re-plan, pooled from each flight's
// count, mean and standard deviation, against the same figures computed directly from the
// re-plans' own times, on a small hand-written batch. An older line without planning_ms_std and
// an error line count nowhere; a flight without re-plans counts as a flight only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/montecarlo/aggregates.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

struct Flight {
  std::string variant, outcome;
  std::vector<double> plans_ms;  // every re-plan's wall time
  int overruns = 0;
  bool has_std = true;  // false: an older line (no planning_ms_std)
};

double MeanOf(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / v.size();
}

double PopulationStd(const std::vector<double>& v) {
  const double m = MeanOf(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / v.size());
}

const std::vector<Flight>& Flights() {
  static const std::vector<Flight> flights = {
      {"acc", "goal", {10.0, 20.0, 30.0}, 1},
      {"acc", "crash", {5.0}, 0},
      {"acc", "stuck", {}, 0},                          // no re-plan: a flight, no figure
      {"acc", "goal", {1000.0, 2000.0}, 2, false},      // older line: left out
      {"acc", "error", {4000.0}, 9},                    // error line: left out
      {"jrk", "goal", {100.0, 140.0, 90.0, 400.0}, 3},  // the other cell
      {"jrk", "timeout", {60.0, 61.0}, 0}};
  return flights;
}

fs::path WriteBatch() {
  const fs::path dir = test::TempDir("timing_aggregates");
  ojson sweep;
  sweep["format"] = "quadloop-montecarlo-1";
  sweep["sweep"] = ojson::object();
  sweep["sweep_hash"] = "7ab1e42";
  sweep["total_trials"] = Flights().size();
  sweep["cells"] = {{{"variant", "acc"}, {"level", "still"}},
                    {{"variant", "jrk"}, {"level", "still"}}};
  test::WriteFile(dir / "sweep.json", sweep.dump(2));
  std::string text;
  for (size_t i = 0; i < Flights().size(); ++i) {
    const Flight& f = Flights()[i];
    ojson t;
    t["index"] = i;
    t["variant"] = f.variant;
    t["level"] = "still";
    t["trial"] = i;
    t["outcome"] = f.outcome;
    if (f.outcome == "crash") t["crash_cause"] = "tracking";
    t["sim_time_s"] = 10.0;
    t["tracking_error_rms_m"] = 0.02;
    t["tracking_error_max_m"] = 0.05;
    t["min_clearance_m"] = 0.5;
    t["funnel_bound_m"] = 0.1;
    t["funnel_tracking_max_m"] = ojson::array();
    t["funnel_ref_clearance_min_m"] = ojson::array();
    t["replans"] = f.plans_ms.size();
    ojson& tm = t["timing"];
    tm["wall_time_s"] = 2.0 + i;
    tm["real_time_factor"] = 10.0 / (2.0 + i);
    tm["planning_ms_mean"] = f.plans_ms.empty() ? 0.0 : MeanOf(f.plans_ms);
    if (f.has_std) tm["planning_ms_std"] = f.plans_ms.empty() ? 0.0 : PopulationStd(f.plans_ms);
    tm["planning_ms_max"] =
        f.plans_ms.empty() ? 0.0 : *std::max_element(f.plans_ms.begin(), f.plans_ms.end());
    tm["deadline_overruns"] = f.overruns;
    if (f.outcome == "error") t["error"] = "a flight that threw";
    text += t.dump() + "\n";
  }
  test::WriteFile(dir / "trials.jsonl", text);
  return dir;
}

TEST(TimingAggregatesTest, PooledPlanningTimeEqualsTheFiguresOfAllReplans) {
  const fs::path dir = WriteBatch();
  WriteAggregates(dir.string());
  std::ifstream in(dir / "timing.json");
  ASSERT_TRUE(in) << "no timing.json";
  const nlohmann::json timing = nlohmann::json::parse(in);
  ASSERT_EQ(timing["cells"].size(), 2u);
  // Every re-plan of the lines that count, cell by cell.
  const std::vector<double> acc = {10.0, 20.0, 30.0, 5.0};
  const std::vector<double> jrk = {100.0, 140.0, 90.0, 400.0, 60.0, 61.0};
  struct Expected {
    const std::vector<double>* ms;
    int flights, overruns;
    double wall_s;
  };
  const Expected expected[] = {{&acc, 3, 1, 2.0 + 3.0 + 4.0}, {&jrk, 2, 3, 7.0 + 8.0}};
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json& c = timing["cells"][k];
    const Expected& e = expected[k];
    SCOPED_TRACE(c["variant"].get<std::string>());
    EXPECT_EQ(c["flights"], e.flights);
    EXPECT_EQ(c["replans"], e.ms->size());
    EXPECT_NEAR(c["planning_ms_mean"].get<double>(), MeanOf(*e.ms), 1e-9);
    EXPECT_NEAR(c["planning_ms_std"].get<double>(), PopulationStd(*e.ms), 1e-9);
    EXPECT_EQ(c["planning_ms_max"].get<double>(), *std::max_element(e.ms->begin(), e.ms->end()));
    EXPECT_EQ(c["deadline_overruns"], e.overruns);
    EXPECT_NEAR(c["wall_time_s"].get<double>(), e.wall_s, 1e-12);
  }
  // By hand for the first cell: mean 65 / 4, variance (100 + 400 + 900 + 25) / 4 - 16.25^2.
  EXPECT_NEAR(timing["cells"][0]["planning_ms_mean"].get<double>(), 16.25, 1e-12);
  EXPECT_NEAR(timing["cells"][0]["planning_ms_std"].get<double>(), std::sqrt(92.1875), 1e-9);

  // timing.csv says the same; summary.json carries none of it.
  std::ifstream csv(dir / "timing.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(header.rfind("variant,level,flights,replans,planning_ms_mean,planning_ms_std,", 0), 0u)
      << header;
  EXPECT_EQ(row.rfind("acc,still,3,4,16.25,9.60143,30,1,", 0), 0u) << row;
  std::ifstream s(dir / "summary.json");
  const std::string summary((std::istreambuf_iterator<char>(s)), std::istreambuf_iterator<char>());
  EXPECT_EQ(summary.find("planning_ms"), std::string::npos);
}

}  // namespace
}  // namespace quadloop::sim

// The seen-before-entered metric (sim/loop/field_of_view.h) in the Monte Carlo aggregates: per cell
// the mean and min over the trials with a flight outcome of each trial's seen_fraction and
// seen_fast_fraction, worked out by hand on a small hand-written batch. A null fraction (no path
// flown fast), a line without the keys (an older version's) and an error line count nowhere.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/montecarlo/aggregates.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

// Cell fixed/fov90: seen 1.0, 0.8, 0.6 (fast 1.0, null, 0.5), an older line without the keys,
// and an error line carrying values that would change every figure. Cell velocity/fov90: no line
// has the keys, so its figures are null.
fs::path WriteBatch() {
  const fs::path dir = test::TempDir("seen_aggregates");
  ojson sweep;
  sweep["format"] = "quadloop-montecarlo-1";
  sweep["sweep"] = ojson::object();
  sweep["sweep_hash"] = "5eed";
  sweep["total_trials"] = 7;
  sweep["cells"] = {{{"variant", "fixed"}, {"level", "fov90"}},
                    {{"variant", "velocity"}, {"level", "fov90"}}};
  test::WriteFile(dir / "sweep.json", sweep.dump(2));
  const ojson null = nullptr;
  struct Line {
    std::string variant, outcome;
    ojson seen, fast;  // absent: the key is left out
    bool has_keys;
  };
  const std::vector<Line> lines = {
      {"fixed", "stuck", 1.0, 1.0, true},      {"fixed", "goal", 0.8, null, true},
      {"fixed", "crash", 0.6, 0.5, true},      {"fixed", "timeout", null, null, false},
      {"fixed", "error", 0.0, 0.0, true},      {"velocity", "goal", null, null, false},
      {"velocity", "stuck", null, null, false}};
  std::string text;
  for (size_t i = 0; i < lines.size(); ++i) {
    const Line& l = lines[i];
    ojson t;
    t["index"] = i;
    t["variant"] = l.variant;
    t["level"] = "fov90";
    t["trial"] = i;
    t["outcome"] = l.outcome;
    if (l.outcome == "crash") t["crash_cause"] = "tracking";
    t["sim_time_s"] = 10.0;
    t["tracking_error_rms_m"] = 0.02;
    t["tracking_error_max_m"] = 0.05;
    t["min_clearance_m"] = 0.5;
    t["funnel_bound_m"] = 0.1;
    t["funnel_tracking_max_m"] = ojson::array();
    t["funnel_ref_clearance_min_m"] = ojson::array();
    if (l.has_keys) {
      t["seen_fraction"] = l.seen;
      t["seen_fast_fraction"] = l.fast;
    }
    text += t.dump() + "\n";
  }
  test::WriteFile(dir / "trials.jsonl", text);
  return dir;
}

std::map<std::string, std::string> CsvRow(const fs::path& path, size_t row) {
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  for (size_t i = 0; i <= row; ++i) std::getline(in, line);
  const std::vector<std::string> h = test::CsvFields(header), f = test::CsvFields(line);
  EXPECT_EQ(h.size(), f.size()) << line;
  std::map<std::string, std::string> out;
  for (size_t i = 0; i < h.size() && i < f.size(); ++i) out[h[i]] = f[i];
  return out;
}

TEST(SeenAggregatesTest, MeanAndMinOverTheFlightsThatCarryThem) {
  const fs::path dir = WriteBatch();
  WriteAggregates(dir.string());
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  ASSERT_EQ(summary["cells"].size(), 2u);
  const nlohmann::json& fixed = summary["cells"][0];
  EXPECT_EQ(fixed["trials"], 4);
  EXPECT_EQ(fixed["errors"], 1);
  EXPECT_NEAR(fixed["seen_fraction_mean"].get<double>(), 0.8, 1e-12);  // (1 + .8 + .6) / 3
  EXPECT_NEAR(fixed["seen_fraction_min"].get<double>(), 0.6, 1e-12);
  EXPECT_NEAR(fixed["seen_fast_fraction_mean"].get<double>(), 0.75, 1e-12);  // (1 + .5) / 2
  EXPECT_NEAR(fixed["seen_fast_fraction_min"].get<double>(), 0.5, 1e-12);
  const nlohmann::json& velocity = summary["cells"][1];
  for (const char* key : {"seen_fraction_mean", "seen_fraction_min", "seen_fast_fraction_mean",
                          "seen_fast_fraction_min"}) {
    EXPECT_TRUE(velocity[key].is_null()) << key;
  }
  EXPECT_TRUE(summary["definitions"].contains("seen_fraction_mean"));

  const auto a = CsvRow(dir / "summary.csv", 0);
  EXPECT_EQ(a.at("seen_fraction_mean"), "0.8");
  EXPECT_EQ(a.at("seen_fraction_min"), "0.6");
  EXPECT_EQ(a.at("seen_fast_fraction_mean"), "0.75");
  EXPECT_EQ(a.at("seen_fast_fraction_min"), "0.5");
  const auto b = CsvRow(dir / "summary.csv", 1);
  EXPECT_EQ(b.at("seen_fraction_mean"), "");
  EXPECT_EQ(b.at("seen_fast_fraction_min"), "");
}

}  // namespace
}  // namespace quadloop::sim

// Monte Carlo batches: Wilson interval and quantiles against published values, sweep parsing,
// trial enumeration, and the reproducibility properties of a batch: identical trials (timing
// aside) for 1 and 2 jobs, for one run and two merged shards, for a run killed midway and
// resumed, on a loaded machine, and for a trial re-flown from its cell's scenario record.
#include "sim/montecarlo/montecarlo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "sim/loop/flight_io.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

TEST(WilsonInterval, MatchesPublishedValues) {
  // Wilson score intervals at 95 % (z = 1.96), e.g. Newcombe (1998) Table I / Brown, Cai and
  // DasGupta (2001); values to 4 decimals.
  struct Case {
    int k, n;
    double lo, hi;
  };
  for (const Case& c :
       {Case{0, 10, 0.0, 0.2775}, Case{1, 10, 0.0179, 0.4042}, Case{5, 10, 0.2366, 0.7634},
        Case{10, 10, 0.7225, 1.0}, Case{50, 100, 0.4038, 0.5962}, Case{0, 100, 0.0, 0.0370}}) {
    const auto [lo, hi] = WilsonInterval(c.k, c.n);
    EXPECT_NEAR(lo, c.lo, 1e-4) << c.k << "/" << c.n;
    EXPECT_NEAR(hi, c.hi, 1e-4) << c.k << "/" << c.n;
  }
  const auto [lo, hi] = WilsonInterval(0, 0);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

TEST(Quantile, LinearInterpolationLikeNumpy) {
  // numpy.quantile([4, 1, 3, 2], q) with the default (linear) method.
  const std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 2.5);
  EXPECT_NEAR(Quantile(v, 0.9), 3.7, 1e-12);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 4.0);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

// The error histogram's quantile is within its 2 % bins of the exact quantile of the samples.
TEST(ErrorHist, QuantileWithinOneBin) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(std::log(0.03), 0.8);
  std::vector<double> v;
  std::vector<std::int64_t> counts;
  for (int k = 0; k < 200000; ++k) {
    v.push_back(dist(rng));
    const int b = ErrorHistBin(v.back());
    if (b >= static_cast<int>(counts.size())) counts.resize(b + 1, 0);
    ++counts[b];
    EXPECT_LE(ErrorHistEdge(b), v.back());
    EXPECT_GT(ErrorHistEdge(b + 1), v.back());
  }
  for (double q : {0.5, 0.9, 0.997}) {
    const double exact = Quantile(v, q);
    EXPECT_NEAR(ErrorHistQuantile(counts, q), exact, (kErrorHistRatio - 1.0) * exact) << q;
  }
  EXPECT_TRUE(std::isnan(ErrorHistQuantile({}, 0.5)));
}

TEST(Shard, ParsesAndValidates) {
  EXPECT_EQ(ParseShard("1/1"), std::make_pair(1, 1));
  EXPECT_EQ(ParseShard("3/8"), std::make_pair(3, 8));
  for (const char* bad : {"0/2", "3/2", "1/0", "1", "a/b", "-1/2", "1/2/3", ""}) {
    EXPECT_THROW(ParseShard(bad), UserError) << bad;
  }
}

SweepConfig SmallSweep(int trials) {
  SweepConfig s;
  s.scenario = "config/default.yaml";
  // A short corridor mission (through the first gate) keeps each flight well under a second.
  s.sets = {"mission.goal=[12,0,1.5]", "mission.max_time=20", "planner.max_time_ms=60000"};
  s.trials = trials;
  s.seed = 7;
  s.variants = {{"search", {"planner.variant=search"}, 0, {}},
                {"cc", {"planner.variant=search_collision_cost"}, 0, {}}};
  s.levels = {{"gusty",
               {"wind.model=dryden", "wind.preset=mil_moderate_30kt", "wind.mean=[0,1,0]"},
               0,
               {}}};
  return s;
}

TEST(Sweep, EnumerationUsesCommonRandomNumbers) {
  SweepConfig s = SmallSweep(5);
  s.levels.push_back({"calm", {"wind.model=none"}, 0, {}});
  EXPECT_EQ(TotalTrials(s), 2 * 2 * 5);
  std::set<std::uint64_t> seeds;
  for (std::int64_t i = 0; i < TotalTrials(s); ++i) {
    const TrialId id = TrialOf(s, i);
    EXPECT_EQ((id.variant * 2 + id.level) * 5 + id.trial, i);
    EXPECT_EQ(id.seed, TrialOf(s, id.trial).seed);  // same k: same seed in every cell
    seeds.insert(id.seed);
  }
  EXPECT_EQ(seeds.size(), 5u);
}

TEST(Sweep, ShippedSweepsLoadAndResolve) {
  const std::string root = QUADLOOP_SOURCE_DIR;
  const SweepConfig corridor = LoadSweep(root + "/config/montecarlo_corridor.yaml");
  EXPECT_EQ(corridor.trials, 100);
  EXPECT_EQ(corridor.variants.size(), 3u);
  EXPECT_EQ(corridor.levels.size(), 4u);
  const std::vector<SweepCell> cells = ResolveCells(corridor, {});
  ASSERT_EQ(cells.size(), 12u);
  EXPECT_EQ(cells[1 * 4 + 0].config.planner.variant, planner::PlannerVariant::kSearchCollisionCost);
  EXPECT_EQ(cells[2 * 4 + 3].config.wind.preset, WindPreset::kGentleBreeze);
  EXPECT_EQ(cells[2 * 4 + 2].config.wind.w20_mps, 2.5);
  EXPECT_EQ(cells[0].config.planner.a_max, 2.0);
  EXPECT_EQ(cells[0].config.wind.model, WindModelKind::kNone);
  const SweepConfig ci = LoadSweep(root + "/config/montecarlo_ci.yaml", {"trials=3"});
  EXPECT_EQ(ci.trials, 3);
  // Table 4.2 in the loop: 2-D and 3-D x acc and jrk, on the corridor and the windows world.
  const SweepConfig t42 = LoadSweep(root + "/config/montecarlo_table42.yaml");
  const std::vector<SweepCell> t42_cells = ResolveCells(t42, {});
  ASSERT_EQ(t42_cells.size(), 8u);
  for (int v = 0; v < 4; ++v) {
    for (int l = 0; l < 2; ++l) {
      const ScenarioConfig& c = t42_cells[v * 2 + l].config;
      SCOPED_TRACE(t42_cells[v * 2 + l].variant_name + "/" + t42_cells[v * 2 + l].level_name);
      EXPECT_EQ(c.loop.planning_dim, v < 2 ? 2 : 3);
      EXPECT_EQ(c.planner.control,
                v % 2 == 0 ? planner::ControlOrder::kAcc : planner::ControlOrder::kJrk);
      EXPECT_NE(c.world.find(l == 0 ? "corridor.xml" : "windows.xml"), std::string::npos)
          << c.world;
      EXPECT_EQ(c.wind.model, WindModelKind::kNone);
      EXPECT_EQ(t42_cells[v * 2 + l].resolve_error, "");
    }
  }
  // Every shipped sweep parses (resolving them all would fly the speed matches of some).
  int shipped = 0;
  for (const auto& entry : fs::directory_iterator(root + "/config")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("montecarlo_", 0) != 0 || entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(LoadSweep(entry.path().string()));
    ++shipped;
  }
  EXPECT_GE(shipped, 7);
}

TEST(Sweep, StrictParsingNamesFileKeyValue) {
  const fs::path dir = test::TempDir("mc_parse");
  const auto expect_error = [&](const std::string& text, const std::vector<std::string>& parts) {
    const std::string path = test::WriteFile(dir / "s.yaml", text);
    try {
      LoadSweep(path);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
    }
  };
  const std::string axes =
      "variants: [{name: a, sets: [planner.variant=search]}]\n"
      "levels: [{name: calm, sets: [wind.model=none]}]\n";
  expect_error("trails: 3\n" + axes, {"trails", "unknown key"});
  expect_error("trials: 0\n" + axes, {"trials", "0", "[1, 1000000]"});
  expect_error("trials: many\n" + axes, {"trials", "many", "integer"});
  expect_error("variants: []\nlevels: [{name: calm, sets: []}]\n", {"variants"});
  expect_error(
      "variants: [{name: a, sets: []}, {name: a, sets: []}]\n"
      "levels: [{name: calm, sets: []}]\n",
      {"variants[1].name", "a"});
  expect_error("variants: [{name: a, sets: [nonsense]}]\nlevels: [{name: c, sets: []}]\n",
               {"variants[0].sets[0]", "nonsense", "key.path=value"});
  // A bad scenario override names the cell.
  const std::string path = test::WriteFile(dir / "cell.yaml",
                                           "variants: [{name: a, sets: [planner.variant=magic]}]\n"
                                           "levels: [{name: calm, sets: []}]\n");
  try {
    ResolveCells(LoadSweep(path), {});
    ADD_FAILURE() << "no error for planner.variant=magic";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("variant a"), std::string::npos) << msg;
    EXPECT_NE(msg.find("planner.variant"), std::string::npos) << msg;
    EXPECT_NE(msg.find("magic"), std::string::npos) << msg;
  }
}

// Sorted trial lines without their timing object (what the machine measured).
std::vector<std::string> Canonical(const std::string& dir) {
  std::vector<std::string> out;
  for (const nlohmann::json& t : ReadTrials(dir)) out.push_back(WithoutTiming(t).dump());
  std::sort(out.begin(), out.end());
  return out;
}

MonteCarloOptions Options(const fs::path& dir, int jobs) {
  MonteCarloOptions o;
  o.out_dir = dir.string();
  o.jobs = jobs;
  o.progress = false;
  return o;
}

class Batch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(test::TempDir("mc_batch"));
    const MonteCarloStats st = RunMonteCarlo(SmallSweep(3), "test", Options(*root_ / "j1", 1));
    ASSERT_EQ(st.total, 6);
    ASSERT_EQ(st.ran, 6);
    reference_ = new std::vector<std::string>(Canonical((*root_ / "j1").string()));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
    delete reference_;
  }
  static fs::path* root_;
  static std::vector<std::string>* reference_;
};
fs::path* Batch::root_ = nullptr;
std::vector<std::string>* Batch::reference_ = nullptr;

TEST_F(Batch, RecordsEveryTrialWithFunnelAndPath) {
  ASSERT_EQ(reference_->size(), 6u);
  const std::vector<nlohmann::json> trials = ReadTrials((*root_ / "j1").string());
  std::set<std::int64_t> seen;
  for (const nlohmann::json& t : trials) {
    seen.insert(t["index"].get<std::int64_t>());
    EXPECT_NE(t["outcome"].get<std::string>(), "error") << t["outcome_detail"];
    EXPECT_EQ(t["funnel_tracking_max_m"].size(), static_cast<size_t>(kFunnelBins));
    EXPECT_EQ(t["funnel_ref_clearance_min_m"].size(), static_cast<size_t>(kFunnelBins));
    EXPECT_TRUE(t["funnel_tracking_max_m"][0].is_number());  // the start bin is always visited
    EXPECT_GT(t["path_xy"].size(), 5u);
    // The error histogram holds every logged sample: 500 Hz over the flight.
    std::int64_t samples = 0;
    for (const auto& c : t["tracking_error_hist"]["counts"]) samples += c.get<std::int64_t>();
    EXPECT_NEAR(static_cast<double>(samples), 500.0 * t["sim_time_s"].get<double>(), 2.0);
    EXPECT_TRUE(t["funnel_bound_valid"].is_boolean());
    EXPECT_GT(t["funnel_predicted_3sigma_m"].get<double>(), 0.0);
    // Every flight names its crash cause: "none" exactly when it did not crash.
    ASSERT_TRUE(t.contains("crash_cause"));
    EXPECT_EQ(t["outcome"] == "crash", t["crash_cause"] != "none") << t["crash_cause"];
    // The flight's smoothness, reference and flown (sim/loop/smoothness.h).
    for (const char* k :
         {"ref_jerk_sq_integral_m2ps5", "ref_accel_max_mps2", "ref_curvature_max_per_m",
          "flown_jerk_sq_integral_m2ps5", "flown_accel_max_mps2", "flown_curvature_max_per_m",
          "ref_accel_step_max_mps2"}) {
      ASSERT_TRUE(t.contains(k) && t[k].is_number()) << k;
      EXPECT_GE(t[k].get<double>(), 0.0) << k;
    }
    EXPECT_GT(t["ref_accel_max_mps2"].get<double>(), 0.0);
    EXPECT_GT(t["flown_jerk_sq_integral_m2ps5"].get<double>(), 0.0);
    // What the machine measured is in the timing object, and only there.
    ASSERT_TRUE(t.contains(kTimingKey));
    for (const char* k : {"wall_time_s", "real_time_factor", "planning_ms_mean", "planning_ms_max",
                          "deadline_overruns"}) {
      EXPECT_TRUE(t[kTimingKey].contains(k)) << k;
      EXPECT_FALSE(t.contains(k)) << k;
    }
    EXPECT_GT(t[kTimingKey]["wall_time_s"].get<double>(), 0.0);
    EXPECT_EQ(t["seed"].get<std::uint64_t>(), TrialOf(SmallSweep(3), t["index"]).seed);
  }
  EXPECT_EQ(seen.size(), 6u);
  for (const char* f : {"sweep.json", "summary.json", "summary.csv", "funnels.csv"}) {
    EXPECT_TRUE(fs::is_regular_file(*root_ / "j1" / f)) << f;
  }
  // Predicted vs empirical per cell: the p99.7 over all samples lies below the largest error.
  std::ifstream summary_in(*root_ / "j1" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_in);
  for (const auto& c : summary["cells"]) {
    EXPECT_GT(c["funnel_predicted_3sigma_m"].get<double>(), 0.0);
    EXPECT_GT(c["tracking_p997_m"].get<double>(), 0.0);
    EXPECT_LE(c["tracking_p997_m"].get<double>(), c["tracking_max_m"].get<double>() * 1.02);
    EXPECT_TRUE(c["funnel_bound_valid"].is_boolean());
  }
  std::ifstream funnels(*root_ / "j1" / "funnels.csv");
  int lines = 0;
  for (std::string l; std::getline(funnels, l);) ++lines;
  EXPECT_EQ(lines, 1 + 2 * kFunnelBins);
}

TEST_F(Batch, TwoJobsGiveIdenticalTrials) {
  RunMonteCarlo(SmallSweep(3), "test", Options(*root_ / "j2", 2));
  EXPECT_EQ(Canonical((*root_ / "j2").string()), *reference_);
}

TEST_F(Batch, MergedShardsEqualOneRun) {
  for (int k = 1; k <= 2; ++k) {
    MonteCarloOptions o = Options(*root_ / ("shard" + std::to_string(k)), 1);
    o.shard_index = k;
    o.shard_count = 2;
    const MonteCarloStats st = RunMonteCarlo(SmallSweep(3), "test", o);
    EXPECT_EQ(st.total, 3);
  }
  std::int64_t missing = -1;
  const std::int64_t n =
      MergeMonteCarlo({(*root_ / "shard1").string(), (*root_ / "shard2").string()},
                      (*root_ / "merged").string(), &missing);
  EXPECT_EQ(n, 6);
  EXPECT_EQ(missing, 0);
  EXPECT_EQ(Canonical((*root_ / "merged").string()), *reference_);
  // Aggregates of the merge equal those of the single run (they derive from the same trials;
  // wall-clock fields do not enter them).
  std::ifstream a(*root_ / "merged" / "summary.csv"), b(*root_ / "j1" / "summary.csv");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  // Duplicates are refused: the same shard twice.
  EXPECT_THROW(MergeMonteCarlo({(*root_ / "shard1").string(), (*root_ / "shard1").string()},
                               (*root_ / "dup").string()),
               UserError);
}

// The record of each cell re-flies its trials: the cell's scenario.yaml plus the trial's seed
// gives the trial's line (timing aside), through RunTrial and through `quadloop run`.
TEST_F(Batch, ATrialReFliesFromItsCellRecordAndSeed) {
  const SweepConfig sweep = SmallSweep(3);
  const std::string dir = (*root_ / "j1").string();
  const std::vector<SweepCell> cells = ResolveCells(sweep, {});
  std::map<std::int64_t, nlohmann::json> recorded;
  for (const nlohmann::json& t : ReadTrials(dir)) recorded[t["index"].get<std::int64_t>()] = t;
  // Trial 1 of the second cell: neither the first cell nor the seed the record carries (trial 0's).
  const TrialId id = TrialOf(sweep, 4);
  ASSERT_EQ(id.variant, 1);
  ASSERT_EQ(id.trial, 1);
  const nlohmann::json& line = recorded.at(id.index);
  ASSERT_EQ(line["seed"].get<std::uint64_t>(), id.seed);
  const SweepCell& cell = cells[static_cast<size_t>(id.variant * sweep.levels.size() + id.level)];
  const std::string record = CellScenarioPath(dir, cell);
  ASSERT_TRUE(fs::is_regular_file(record)) << record;
  const ScenarioConfig from_file = LoadScenario(record);
  EXPECT_NE(from_file.seed, id.seed);
  EXPECT_EQ(from_file.planner.variant, planner::PlannerVariant::kSearchCollisionCost);
  EXPECT_EQ(from_file.mission.start, Eigen::Vector3d(1, 0, 1.5));  // the corridor's, resolved

  SweepCell from_record = cell;
  from_record.config = LoadScenario(record, {"seed=" + std::to_string(id.seed)});
  EXPECT_EQ(WithoutTiming(RunTrial(sweep, from_record, id)), WithoutTiming(line));

  // The command the record's comment gives: its summary equals the trial line's fields.
  const fs::path out = *root_ / "refly";
  const test::CommandResult r =
      test::RunQuadloop("run --config '" + record + "' --seed " + std::to_string(id.seed) +
                        " --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out / "summary.json");
  const nlohmann::json summary = WithoutTiming(nlohmann::json::parse(in));
  int compared = 0;
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    if (it.key() == "config") continue;
    EXPECT_EQ(it.value(), line[it.key()]) << it.key();
    ++compared;
  }
  EXPECT_GT(compared, 15);
}

TEST_F(Batch, KilledAndResumedLosesAndDuplicatesNothing) {
  const fs::path dir = *root_ / "resume";
  MonteCarloOptions o = Options(dir, 2);
  o.max_new_trials = 3;  // the "kill": stop after three trials
  EXPECT_EQ(RunMonteCarlo(SmallSweep(3), "test", o).ran, 3);
  // A kill in the middle of a write leaves a truncated last line.
  const std::string line = reference_->front();
  std::ofstream(dir / "trials.jsonl", std::ios::app) << line.substr(0, line.size() / 2);
  o.max_new_trials = -1;
  o.resume = true;
  const MonteCarloStats st = RunMonteCarlo(SmallSweep(3), "test", o);
  EXPECT_EQ(st.skipped, 3);
  EXPECT_EQ(st.ran, 3);
  EXPECT_EQ(Canonical(dir.string()), *reference_);
  // Resuming a complete batch flies nothing.
  EXPECT_EQ(RunMonteCarlo(SmallSweep(3), "test", o).ran, 0);
}

TEST_F(Batch, ARunStoppedEarlyHoldsWholePairs) {
  // Trial k of every cell runs before trial k + 1 of any: two new trials are trial 0 of both
  // variants, a pair, not trials 0 and 1 of one variant.
  const fs::path dir = *root_ / "kmajor";
  MonteCarloOptions o = Options(dir, 1);
  o.max_new_trials = 2;
  EXPECT_EQ(RunMonteCarlo(SmallSweep(3), "test", o).ran, 2);
  std::set<std::pair<std::string, int>> got;
  for (const nlohmann::json& t : ReadTrials(dir.string())) {
    got.insert({t["variant"].get<std::string>(), t["trial"].get<int>()});
  }
  EXPECT_EQ(got, (std::set<std::pair<std::string, int>>{{"search", 0}, {"cc", 0}}));
}

TEST_F(Batch, RefusesMismatchedOrExistingBatches) {
  // Without --resume an existing batch is not overwritten.
  EXPECT_THROW(RunMonteCarlo(SmallSweep(3), "test", Options(*root_ / "j1", 1)), UserError);
  // --resume with another sweep (more trials) is refused, and so is another shard.
  MonteCarloOptions o = Options(*root_ / "j1", 1);
  o.resume = true;
  EXPECT_THROW(RunMonteCarlo(SmallSweep(4), "test", o), UserError);
  o.sets = {"wind.preset=mil_severe_45kt"};
  EXPECT_THROW(RunMonteCarlo(SmallSweep(3), "test", o), UserError);
  o.sets.clear();
  o.shard_count = 2;
  EXPECT_THROW(RunMonteCarlo(SmallSweep(3), "test", o), UserError);
  // merge refuses batches of different sweeps.
  MonteCarloOptions other = Options(*root_ / "other", 1);
  other.shard_index = 2;
  other.shard_count = 2;
  other.max_new_trials = 0;
  RunMonteCarlo(SmallSweep(4), "test", other);
  EXPECT_THROW(MergeMonteCarlo({(*root_ / "j1").string(), (*root_ / "other").string()},
                               (*root_ / "bad_merge").string()),
               UserError);
}

// Threads that keep the cores busy while they live: load beside a batch.
class BusyThreads {
 public:
  explicit BusyThreads(int n) {
    for (int i = 0; i < n; ++i) {
      threads_.emplace_back([this] {
        volatile double x = 1.0;
        while (!stop_.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
      });
    }
  }
  ~BusyThreads() {
    stop_ = true;
    for (std::thread& t : threads_) t.join();
  }
  BusyThreads(const BusyThreads&) = delete;
  BusyThreads& operator=(const BusyThreads&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

// A loaded machine changes what it measures (the timing object), never the flights: 1 job,
// 2 jobs and two merged shards, all beside 3 spinning threads, give the trials of an unloaded run.
// The planning budget is 17 ms (it sets the charged latency in sim time, not the flights'
// dependence on wall time), inside the spread of planning wall times (0.2 to 700 ms seen here), so
// the measured deadline overruns vary from run to run.
TEST(BatchUnderLoad, OneJobTwoJobsAndMergedShardsGiveIdenticalTrials) {
  SweepConfig sweep = SmallSweep(1);
  sweep.sets.push_back("loop.planning_budget_s=0.017");
  const fs::path dir = test::TempDir("mc_load");
  RunMonteCarlo(sweep, "test", Options(dir / "idle", 2));
  const std::vector<std::string> reference = Canonical((dir / "idle").string());
  ASSERT_EQ(reference.size(), 2u);
  {
    const BusyThreads load(3);
    RunMonteCarlo(sweep, "test", Options(dir / "j1", 1));
    RunMonteCarlo(sweep, "test", Options(dir / "j2", 2));
    for (int k = 1; k <= 2; ++k) {
      MonteCarloOptions o = Options(dir / ("shard" + std::to_string(k)), 1);
      o.shard_index = k;
      o.shard_count = 2;
      RunMonteCarlo(sweep, "test", o);
    }
  }
  MergeMonteCarlo({(dir / "shard1").string(), (dir / "shard2").string()},
                  (dir / "merged").string());
  EXPECT_EQ(Canonical((dir / "j1").string()), reference);
  EXPECT_EQ(Canonical((dir / "j2").string()), reference);
  EXPECT_EQ(Canonical((dir / "merged").string()), reference);
  // The timing objects are there and differ (the comparison above ignored something real).
  std::set<std::string> timings;
  for (const char* run : {"idle", "j1", "j2", "merged"}) {
    int overruns = 0;
    for (const nlohmann::json& t : ReadTrials((dir / run).string())) {
      overruns += t[kTimingKey]["deadline_overruns"].get<int>();
      timings.insert(t[kTimingKey].dump());
    }
    std::printf("%s: %d deadline overruns\n", run, overruns);
  }
  EXPECT_EQ(timings.size(), 4u * reference.size());
  // The merge carries the cells' scenario records.
  EXPECT_TRUE(fs::is_regular_file(dir / "merged" / "cells" / "cc" / "gusty" / "scenario.yaml"));
  fs::remove_all(dir);
}

TEST(MonteCarlo, AFailingTrialIsRecordedAndTheBatchGoesOn) {
  const fs::path dir = test::TempDir("mc_error");
  SweepConfig s = SmallSweep(1);
  // The world file is only opened when the flight is built: those trials throw.
  s.levels.push_back({"broken", {"world=/nonexistent/world.xml"}, 0, {}});
  const MonteCarloStats st = RunMonteCarlo(s, "test", Options(dir, 2));
  EXPECT_EQ(st.ran, 4);
  EXPECT_EQ(st.errors, 2);
  int errors = 0;
  for (const nlohmann::json& t : ReadTrials(dir.string())) {
    if (t["level"] == "broken") {
      EXPECT_EQ(t["outcome"], "error");
      EXPECT_NE(t["error"].get<std::string>().find("nonexistent"), std::string::npos);
      ++errors;
    } else {
      EXPECT_NE(t["outcome"], "error") << t["outcome_detail"];
    }
  }
  EXPECT_EQ(errors, 2);
  // A cell whose world does not load has no scenario record; sweep.json says why.
  EXPECT_TRUE(fs::is_regular_file(dir / "cells" / "search" / "gusty" / "scenario.yaml"));
  EXPECT_FALSE(fs::exists(dir / "cells" / "search" / "broken"));
  std::ifstream sweep_in(dir / "sweep.json");
  const nlohmann::json sweep_json = nlohmann::json::parse(sweep_in);
  EXPECT_NE(sweep_json["cells"][1]["resolve_error"].get<std::string>().find("nonexistent"),
            std::string::npos);
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["cells"][1]["errors"], 1);
  EXPECT_EQ(summary["cells"][1]["trials"], 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadloop::sim

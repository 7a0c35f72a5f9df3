#pragma once
// Files of one flight: scenario.yaml (the effective scenario, every key resolved: `quadloop run
// --config DIR/scenario.yaml` flies the flight again), summary.json, log.csv (a row per
// controller step), plans.csv (a row per re-plan), timing.csv (the planning wall time of each
// re-plan), and on request plan_trajectories.csv (the trajectory each re-plan queued). log.csv,
// plans.csv and plan_trajectories.csv hold only what the flight is, so two runs of one scenario
// give byte-identical files; what the machine measured (wall times) goes to timing.csv and to the
// `timing` object of summary.json. Writers flush as they go, so a killed run keeps what it wrote.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/loop/closed_loop.h"
#include "sim/scenario/scenario.h"

namespace quadloop::sim {

/// The key of the measured part (FlightTiming) in summary.json and in a Monte Carlo trial line.
constexpr const char* kTimingKey = "timing";

/// The summary fields of `quadloop run` (without the config); FlightTiming under kTimingKey.
nlohmann::ordered_json SummaryToJson(const FlightSummary& s);

/// `record` without its kTimingKey object: what determinism comparisons compare (everything
/// else must be equal between two runs of one flight).
nlohmann::json WithoutTiming(nlohmann::json record);

/// `config` as a YAML scenario file that LoadScenario reads back to the same values (doubles in
/// shortest round-trip form, strings quoted), with `comment` (lines prefixed "# ") on top.
std::string ScenarioToYaml(const ScenarioConfig& config, const std::string& comment = "");

/// CSV writer of log rows. Throws UserError if the file cannot be opened.
class LogWriter {
 public:
  explicit LogWriter(const std::string& path);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;
  void Write(const LogRow& r);

 private:
  std::FILE* f_ = nullptr;
};

/// CSV writer of plan records (what the flight is; no wall time).
class PlanWriter {
 public:
  explicit PlanWriter(const std::string& path);
  ~PlanWriter();
  PlanWriter(const PlanWriter&) = delete;
  PlanWriter& operator=(const PlanWriter&) = delete;
  void Write(const PlanRecord& r);

 private:
  std::FILE* f_ = nullptr;
};

/// CSV writer of the measured planning wall time of each plan record: `plan` (row of plans.csv,
/// from 0), `time` (s, as in plans.csv), `planning_ms` (0 where the cycle did not plan).
class TimingWriter {
 public:
  explicit TimingWriter(const std::string& path);
  ~TimingWriter();
  TimingWriter(const TimingWriter&) = delete;
  TimingWriter& operator=(const TimingWriter&) = delete;
  void Write(const PlanRecord& r);

 private:
  std::FILE* f_ = nullptr;
  long rows_ = 0;
};

/// CSV writer of the trajectory each re-planning cycle queued (PlanRecord::queued; `quadloop run
/// --plan-trajectories`): a row every `sample_s` of it and its end, columns `plan` (row of
/// plans.csv, from 0), `action` (as in plans.csv), `t0` (s, when it takes over), `t` (s, sim time
/// of the sample), px,py,pz (m), vx,vy,vz (m/s), as ClosedLoop::ReferenceAt gives them (2-D
/// flights at the flight altitude). Cycles that queued nothing write no row.
class PlanTrajectoryWriter {
 public:
  PlanTrajectoryWriter(const std::string& path, const ClosedLoop& loop, double sample_s = 0.05);
  ~PlanTrajectoryWriter();
  PlanTrajectoryWriter(const PlanTrajectoryWriter&) = delete;
  PlanTrajectoryWriter& operator=(const PlanTrajectoryWriter&) = delete;
  void Write(const PlanRecord& r);

 private:
  std::FILE* f_ = nullptr;
  const ClosedLoop& loop_;
  double sample_s_;
  long rows_ = 0;
};

/// Writes `text` to `path` atomically (temp file + rename). Throws UserError on failure.
void WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace quadloop::sim

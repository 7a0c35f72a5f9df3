#pragma once
// Files of one flight: scenario.yaml (the effective scenario, every key resolved: `quadloop run
// --config DIR/scenario.yaml` flies the flight again), summary.json, log.csv (a row per
// controller step), plans.csv (a row per re-plan), timing.csv (the planning wall time of each
// re-plan). log.csv and plans.csv hold only what the flight is, so two runs of one scenario give
// byte-identical files; what the machine measured (wall times) goes to timing.csv and to the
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

/// Writes `text` to `path` atomically (temp file + rename). Throws UserError on failure.
void WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace quadloop::sim

#pragma once
// One trial of a batch: the flight of a cell's scenario with the trial's seed, recorded as one
// trials.jsonl line with the funnel data and the decimated path collected during the flight.
#include <array>
#include <nlohmann/json.hpp>
#include <vector>

#include "sim/core/simulator.h"
#include "sim/montecarlo/cells.h"
#include "sim/scenario/sweep_config.h"

namespace quadloop::sim {

/// Number of progress bins of the funnel data (s in [0, 1] along start -> goal).
constexpr int kFunnelBins = 50;

/// Per-trial funnel data and the decimated path, collected from the log rows of one flight.
struct TrialTrace {
  std::vector<double> tracking_max_m;          // kFunnelBins, NaN: bin not visited
  std::vector<double> ref_clearance_min_m;     // kFunnelBins, NaN: bin not visited
  std::vector<std::array<double, 2>> path_xy;  // every path_sample_s, plus the last point
};

/// A trial line's outcome: the flight's Outcome, or `error` (the trial threw before its flight
/// ended; RunTrial writes "error").
struct TrialOutcome {
  bool error = false;
  Outcome outcome = Outcome::kRunning;  // when !error
  bool Is(Outcome o) const { return !error && outcome == o; }
};

/// line["outcome"] parsed; false for a missing, non-string or unknown name.
bool ParseTrialOutcome(const nlohmann::json& line, TrialOutcome* out);

/// The outcome of a line already checked (ReadTrials, or RunTrial's own); an always-on check
/// fails for an unknown name.
TrialOutcome TrialOutcomeOf(const nlohmann::json& line);

/// Flies trial `id` of `cell` and returns its jsonl record (never throws for a failing flight:
/// a std::exception becomes outcome "error" with its message).
nlohmann::ordered_json RunTrial(const SweepConfig& sweep, const SweepCell& cell, const TrialId& id);

}  // namespace quadloop::sim

#pragma once
// One trial of a batch: the flight of a cell's scenario with the trial's seed, recorded as one
// trials.jsonl line with the funnel data and the decimated path collected during the flight.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "sim/core/simulator.h"
#include "sim/montecarlo/cells.h"
#include "sim/scenario/sweep_config.h"

namespace quadloop::sim {

/// Number of progress bins of the funnel data (s in [0, 1] along start -> goal).
constexpr int kFunnelBins = 50;

/// Histogram of the tracking error |p - p_ref| over every logged sample of a flight, in
/// logarithmic bins: bin k >= 1 holds [kErrorHistMin_m r^(k-1), kErrorHistMin_m r^k) with
/// r = kErrorHistRatio, bin 0 everything below kErrorHistMin_m. Histograms of trials add up, so
/// the aggregates take quantiles over all samples of a cell (resolution 2 %).
constexpr double kErrorHistMin_m = 1e-4;
constexpr double kErrorHistRatio = 1.02;
int ErrorHistBin(double error_m);
/// Lower and upper edge of bin k, m (bin 0: [0, kErrorHistMin_m)).
double ErrorHistEdge(int k);
/// The q-quantile of the samples of `counts` (bin k at index k), linear within its bin; NaN if
/// empty.
double ErrorHistQuantile(const std::vector<std::int64_t>& counts, double q);

/// Per-trial funnel data and the decimated path, collected from the log rows of one flight.
struct TrialTrace {
  std::vector<std::int64_t> error_hist;        // ErrorHistBin counts, trailing zeros trimmed
  std::vector<double> tracking_max_m;          // kFunnelBins, NaN: bin not visited
  std::vector<double> ref_clearance_min_m;     // kFunnelBins, NaN: bin not visited
  std::vector<double> clearance_min_m;         // kFunnelBins, flown clearance, NaN: not visited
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

#pragma once
// The speed-matched control arm of a sweep (SweepSpeedMatch, sim/scenario/sweep_config.h): the
// nominal planner with planner.v_max set so that its calm-air time to goal equals another
// variant's, so that a comparison against it cannot be won by flying slower.
//
// MatchVMax bisects v_max on the calm time to goal T(v), which falls as v rises. It flies v_max
// of base first, then v_max T / T_target (time as 1 / v) until the target is bracketed; then
// each step fits T = a + b / v (a cruise at v plus fixed costs) through the bracket's ends and
// flies the v where the fit meets the target, kept at least 10 % of the bracket away from its
// ends (so the bracket shrinks even where the fit is poor). A flight that does not reach the
// goal counts as too slow (the midpoint is flown next). No flight goes below v_lo. Candidates are
// rounded to 1 mm/s, so the record reads back as the same number. Deterministic: the flights are
// seeded.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace quadloop::sim {

struct SpeedMatchResult {
  double target_time_s = 0.0;  // the matched variant's calm time to goal
  double v_max_mps = 0.0;      // the chosen v_max (the best flight)
  double time_s = 0.0;         // the base variant's calm time to goal at v_max_mps
  double rel_error = 0.0;      // (time_s - target_time_s) / target_time_s
  bool converged = false;      // |rel_error| <= tolerance
  std::string note;            // why not converged (not bracketed, failed flight), else empty
  std::vector<std::pair<double, double>> flights;  // (v_max, time to goal; NaN: no goal)
};

/// time_of(v): the calm time to goal of the base variant at planner.v_max = v (NaN if the flight
/// did not reach the goal). Flies at most max_flights times in [v_lo, v_hi] (v_hi first).
SpeedMatchResult MatchVMax(const std::function<double(double)>& time_of, double target_time_s,
                           double v_lo, double v_hi, double tolerance, int max_flights);

/// The record of `r` (sweep.json and summary.json cells: `speed_match`).
nlohmann::ordered_json SpeedMatchJson(const SpeedMatchResult& r, const std::string& base,
                                      const std::string& match);

}  // namespace quadloop::sim

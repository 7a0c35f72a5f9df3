#include "sim/montecarlo/speed_match.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "config/check.h"

namespace quadloop::sim {
namespace {

double RoundMmps(double v) { return std::round(v * 1000.0) / 1000.0; }

}  // namespace

SpeedMatchResult MatchVMax(const std::function<double(double)>& time_of, double target_time_s,
                           double v_lo, double v_hi, double tolerance, int max_flights) {
  QUADLOOP_CHECK(
      v_lo > 0.0 && v_hi >= v_lo && target_time_s > 0.0 && tolerance > 0.0 && max_flights >= 2,
      "MatchVMax: needs 0 < v_lo <= v_hi, a target time > 0, tolerance > 0 and at "
      "least 2 flights");
  SpeedMatchResult r;
  r.target_time_s = target_time_s;
  double best_err = std::numeric_limits<double>::infinity();
  const double inf = std::numeric_limits<double>::infinity();
  // A flight without the goal (timeout at a low speed) counts as infinitely slow.
  const auto fly = [&](double v) {
    double t = time_of(v);
    r.flights.emplace_back(v, t);
    if (!std::isfinite(t)) return inf;
    const double err = (t - target_time_s) / target_time_s;
    if (std::abs(err) < best_err) {
      best_err = std::abs(err);
      r.v_max_mps = v;
      r.time_s = t;
      r.rel_error = err;
    }
    return t;
  };
  const auto done = [&]() { return best_err <= tolerance; };
  v_lo = RoundMmps(v_lo);
  v_hi = RoundMmps(v_hi);
  const double t_top = fly(v_hi);
  if (!std::isfinite(t_top)) {
    r.note = "the base variant did not reach the goal at its v_max";
    return r;
  }
  if (done()) {
    r.converged = true;
    return r;
  }
  if (t_top > target_time_s) {
    r.note = "the base variant is slower than the matched one already at its v_max";
    return r;
  }
  // fast: the slowest v known to arrive before the target; slow: the fastest known to arrive
  // after it (or not at all), once one is known.
  double fast_v = v_hi, fast_t = t_top;
  double slow_v = 0.0, slow_t = inf;
  // First guess: the time scales as 1 / v.
  double v = RoundMmps(std::clamp(v_hi * t_top / target_time_s, v_lo, v_hi));
  while (static_cast<int>(r.flights.size()) < max_flights) {
    const double t = fly(v);
    if (done()) {
      r.converged = true;
      return r;
    }
    if (t < target_time_s) {
      fast_v = v;
      fast_t = t;
    } else {
      slow_v = v;
      slow_t = t;
    }
    if (slow_v > 0.0) {
      // Bracketed: T = a + b / v through both ends (midpoint if the slow end did not arrive),
      // kept 10 % of the bracket inside it.
      double next = 0.5 * (slow_v + fast_v);
      if (std::isfinite(slow_t)) {
        const double b = (slow_t - fast_t) / (1.0 / slow_v - 1.0 / fast_v);
        const double a = fast_t - b / fast_v;
        if (b > 0.0 && target_time_s > a) next = b / (target_time_s - a);
      }
      const double margin = 0.1 * (fast_v - slow_v);
      next = RoundMmps(std::clamp(next, slow_v + margin, fast_v - margin));
      if (next <= slow_v || next >= fast_v) break;  // the bracket is below 1 mm/s
      v = next;
    } else {
      // Still faster than the target: scale as 1 / v again, at least 1 cm/s slower.
      if (v <= v_lo) {
        r.note = "the base variant is faster than the matched one at v_min_mps";
        return r;
      }
      const double next = v * t / target_time_s;
      v = RoundMmps(std::clamp(std::min(next, v - 0.01), v_lo, v_hi));
    }
  }
  r.note = "not within the tolerance after " + std::to_string(r.flights.size()) + " flights";
  return r;
}

nlohmann::ordered_json SpeedMatchJson(const SpeedMatchResult& r, const std::string& base,
                                      const std::string& match) {
  nlohmann::ordered_json j;
  j["base"] = base;
  j["match"] = match;
  j["v_max_mps"] = r.v_max_mps;
  j["calm_time_to_goal_s"] = r.time_s;
  j["matched_calm_time_to_goal_s"] = r.target_time_s;
  j["rel_error"] = r.rel_error;
  j["converged"] = r.converged;
  j["note"] = r.note;
  nlohmann::ordered_json f = nlohmann::ordered_json::array();
  for (const auto& [v, t] : r.flights) {
    f.push_back({v, std::isfinite(t) ? nlohmann::ordered_json(t) : nlohmann::ordered_json()});
  }
  j["flights"] = std::move(f);
  return j;
}

}  // namespace quadloop::sim

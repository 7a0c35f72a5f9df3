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
  const auto fly = [&](double v) {
    const double t = time_of(v);
    r.flights.emplace_back(v, t);
    if (std::isfinite(t)) {
      const double err = (t - target_time_s) / target_time_s;
      if (std::abs(err) < best_err) {
        best_err = std::abs(err);
        r.v_max_mps = v;
        r.time_s = t;
        r.rel_error = err;
      }
    }
    return t;
  };
  const auto done = [&]() { return best_err <= tolerance; };
  v_lo = RoundMmps(v_lo);
  v_hi = RoundMmps(v_hi);
  double t_hi = fly(v_hi);
  if (!std::isfinite(t_hi)) {
    r.note = "the base variant did not reach the goal at its v_max";
    return r;
  }
  if (done()) {
    r.converged = true;
    return r;
  }
  if (t_hi > target_time_s) {
    r.note = "the base variant is slower than the matched one already at its v_max";
    return r;
  }
  double t_lo = fly(v_lo);
  if (done()) {
    r.converged = true;
    return r;
  }
  if (!std::isfinite(t_lo) || t_lo < target_time_s) {
    r.note = std::isfinite(t_lo) ? "the base variant is faster than the matched one at v_min_mps"
                                 : "the base variant did not reach the goal at v_min_mps";
    return r;
  }
  while (static_cast<int>(r.flights.size()) < max_flights) {
    // T = a + b / v through (v_lo, t_lo), (v_hi, t_hi); v where it meets the target.
    const double b = (t_lo - t_hi) / (1.0 / v_lo - 1.0 / v_hi);
    const double a = t_hi - b / v_hi;
    double v = target_time_s > a && b > 0.0 ? b / (target_time_s - a) : 0.5 * (v_lo + v_hi);
    const double margin = 0.1 * (v_hi - v_lo);
    v = RoundMmps(std::clamp(v, v_lo + margin, v_hi - margin));
    if (v <= v_lo || v >= v_hi) break;  // the bracket is below 1 mm/s
    const double t = fly(v);
    if (done()) {
      r.converged = true;
      return r;
    }
    if (!std::isfinite(t)) {
      r.note = "a flight of the bisection did not reach the goal";
      return r;
    }
    if (t < target_time_s) {
      v_hi = v;
      t_hi = t;
    } else {
      v_lo = v;
      t_lo = t;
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

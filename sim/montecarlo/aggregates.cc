#include "sim/montecarlo/aggregates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "sim/loop/crash_cause.h"
#include "sim/loop/flight_io.h"
#include "sim/montecarlo/batch_files.h"
#include "sim/montecarlo/paired_stats.h"
#include "sim/montecarlo/trial.h"

namespace quadloop::sim {
namespace {

using ojson = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ToDouble(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : kNaN; }

// A CSV number: %.6g, empty if not finite.
std::string Fmt(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

ojson NumberOrNull(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

// Mean of the finite values; NaN if there are none.
double Mean(const std::vector<double>& v) {
  double s = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  }
  return n ? s / n : kNaN;
}

// Minimum of `v` (numbers read from JSON, so finite); NaN if empty.
double MinOf(const std::vector<double>& v) {
  double m = kNaN;
  for (double x : v) m = std::isfinite(m) ? std::min(m, x) : x;
  return m;
}

// Planning time of one cell over all its re-plans (thesis Table 4.2: average, standard deviation
// and maximum), pooled exactly from each flight's count n_i, mean m_i and population standard
// deviation s_i: mean = sum n_i m_i / N, variance = sum n_i (s_i^2 + m_i^2) / N - mean^2
// (population), max = the largest m_i's flight maximum. Machine-dependent: timing.csv / timing.json
// only.
struct CellTiming {
  std::int64_t flights = 0, replans = 0, overruns = 0;
  double sum_ms = 0.0, sum_sq_ms2 = 0.0, max_ms = kNaN;
  std::vector<double> real_time_factor;
  double wall_s = 0.0;
  void Add(std::int64_t n, double mean, double std, double max, std::int64_t overrun, double rtf,
           double wall) {
    ++flights;
    replans += n;
    overruns += overrun;
    sum_ms += n * mean;
    sum_sq_ms2 += n * (std * std + mean * mean);
    if (n > 0) max_ms = std::isfinite(max_ms) ? std::max(max_ms, max) : max;
    real_time_factor.push_back(rtf);
    wall_s += wall;
  }
  double mean_ms() const { return replans > 0 ? sum_ms / replans : kNaN; }
  double std_ms() const {
    if (replans <= 0) return kNaN;
    const double m = mean_ms();
    return std::sqrt(std::max(0.0, sum_sq_ms2 / replans - m * m));
  }
};

// The per-trial values of one cell's trials, gathered from trials.jsonl.
struct CellTrials {
  std::string variant, level;
  std::int64_t n = 0, errors = 0, crashes = 0, goals = 0;  // n: trials with a flight outcome
  std::map<std::string, std::int64_t> outcomes;
  std::array<std::int64_t, kCrashCauses.size()> crashes_by_cause{};  // in kCrashCauses' order
  std::int64_t crashes_unclassified = 0;  // crash lines without a known crash_cause (older lines)
  std::vector<double> time_to_goal, rms, max_err, min_clear, funnel_bound;
  std::vector<std::vector<double>> bin_te, bin_rc;  // per funnel bin, over trials
  // Funnels: predicted 3-sigma radius and bound validity per trial, the error histogram summed
  // over all samples of all trials (trial.h).
  std::vector<double> predicted_3sigma;
  std::int64_t bound_valid = 0, bound_known = 0;
  std::vector<std::int64_t> error_hist;
  std::map<std::int64_t, bool> crashed;      // trial k -> crashed (flight outcomes only)
  std::map<std::int64_t, double> clearance;  // trial k -> its min clearance (flight outcomes)
  // Time to goal with the failures counted: min(T, tau) over every flight, T = infinity for a
  // flight that did not reach the goal, tau = the cell's mission.max_time.
  double tau_s = kNaN;
  std::vector<double> time_restricted;
  // From sweep.json: the cell's resolved collision-cost keys and its speed match (null: none).
  double d_thr_m = kNaN, tunnel_radius_m = kNaN, v_max_mps = kNaN;
  nlohmann::json speed_match;
  // Smoothness of the trials that reached the goal, per kSmoothnessKeys entry (lines of older
  // versions lack them).
  std::vector<std::vector<double>> smoothness;
  // Limited field of view (sim/loop/field_of_view.h): each flight's share of its path through
  // cells the map knew free at entry, all of it and the part flown fast (null: no such path).
  std::vector<double> seen, seen_fast;
  // What the machine measured (each line's `timing` object): re-plans pooled over the trials
  // whose line has the planning-time fields (older lines lack planning_ms_std).
  CellTiming timing;
};

// The smoothness fields of a trial line (sim/loop/smoothness.h, summary.json), aggregated as
// the mean over the trials that reached the goal: summary.json `<key>_mean`, summary.csv
// `<key>_mean` (a crashed or timed-out flight's figures cover only part of the route).
constexpr std::array<const char*, 7> kSmoothnessKeys = {
    "ref_jerk_sq_integral_m2ps5",   "ref_accel_max_mps2",   "ref_curvature_max_per_m",
    "flown_jerk_sq_integral_m2ps5", "flown_accel_max_mps2", "flown_curvature_max_per_m",
    "ref_accel_step_max_mps2"};

// Paired crash comparison of variants a and b at one level: trial k of a against trial k of b
// (the same seed), over the k where both flew (errors excluded).
struct PairedCrashes {
  std::string a, b, level;
  bool primary = false;
  std::int64_t pairs = 0, crashes_a = 0, crashes_b = 0;
  std::int64_t only_a = 0, only_b = 0;  // discordant pairs: McNemar's b and c
  double p_exact = 1.0;                 // ExactMcNemarP(only_a, only_b)
  double pairs_needed = kNaN;           // McNemarPairsNeeded at the observed psi, delta
  // Secondary, continuous: min clearance of a minus b over the same pairs, mean and its 95 %
  // interval (t), and the pairs needed for a paired t test to detect the observed mean
  // difference at 80 % power, alpha 0.05 (normal approximation).
  double clearance_diff_mean = kNaN, clearance_diff_lo = kNaN, clearance_diff_hi = kNaN;
  double clearance_diff_sd = kNaN, clearance_pairs_needed = kNaN;
};

// What summary.json and summary.csv say of one cell.
struct CellRates {
  double crash_rate = kNaN, goal_rate = kNaN;
  std::pair<double, double> crash_ci, goal_ci;
  std::array<double, kCrashCauses.size()> cause_rate{};  // in kCrashCauses' order
  std::array<std::pair<double, double>, kCrashCauses.size()> cause_ci{};
  double time_to_goal_mean = kNaN, rms_mean = kNaN, max_p95 = kNaN;
  double clear_min = kNaN, clear_p5 = kNaN, clear_p50 = kNaN, clear_p95 = kNaN;
  double funnel_bound = kNaN;      // the largest over trials
  double predicted_3sigma = kNaN;  // mean over trials (one scenario: the same in every trial)
  double tracking_p997 = kNaN;     // p99.7 of |p - p_ref| over all samples of the cell
  double tracking_max = kNaN;      // the largest over trials of each trial's maximum
  std::array<double, kSmoothnessKeys.size()> smoothness_mean{};  // over goal trials; NaN: none
  double seen_mean = kNaN, seen_min = kNaN, seen_fast_mean = kNaN, seen_fast_min = kNaN;
};

// The crash cause of crash line `t` into `c`'s counts.
void CountCause(const nlohmann::json& t, CellTrials* c) {
  CrashCause cause = CrashCause::kNone;
  const auto it = t.find("crash_cause");
  if (it != t.end() && it->is_string()) ParseCrashCause(it->get<std::string>(), &cause);
  for (size_t k = 0; k < kCrashCauses.size(); ++k) {
    if (cause == kCrashCauses[k]) {
      ++c->crashes_by_cause[k];
      return;
    }
  }
  ++c->crashes_unclassified;
}

// The funnel fields of trial line `t` into `c` (lines of older versions lack some).
void AddFunnelFields(const nlohmann::json& t, CellTrials* c) {
  if (t.contains("funnel_predicted_3sigma_m")) {
    c->predicted_3sigma.push_back(ToDouble(t["funnel_predicted_3sigma_m"]));
  }
  if (t.contains("funnel_bound_valid") && t["funnel_bound_valid"].is_boolean()) {
    ++c->bound_known;
    c->bound_valid += t["funnel_bound_valid"].get<bool>();
  }
  const auto it = t.find("tracking_error_hist");
  if (it == t.end() || !it->is_object()) return;
  const size_t first = it->value("first_bin", 0);
  const auto& counts = (*it)["counts"];
  if (c->error_hist.size() < first + counts.size()) c->error_hist.resize(first + counts.size(), 0);
  for (size_t k = 0; k < counts.size(); ++k)
    c->error_hist[first + k] += counts[k].get<std::int64_t>();
}

// The planning-time fields of trial line `t` (its `timing` object and `replans`) into `c`; lines
// without planning_ms_std (older versions) are left out of the pooled figures.
void AddTimingFields(const nlohmann::json& t, CellTrials* c) {
  const auto it = t.find(kTimingKey);
  if (it == t.end() || !it->is_object() || !it->contains("planning_ms_std")) return;
  const nlohmann::json& tm = *it;
  const auto n = t.value("replans", std::int64_t{0});
  c->timing.Add(n, ToDouble(tm["planning_ms_mean"]), ToDouble(tm["planning_ms_std"]),
                ToDouble(tm.value("planning_ms_max", nlohmann::json())),
                tm.value("deadline_overruns", std::int64_t{0}),
                ToDouble(tm.value("real_time_factor", nlohmann::json())),
                ToDouble(tm.value("wall_time_s", nlohmann::json())));
}

// One CellTrials per cell of sweep.json, in its order; trials of other cells are ignored.
std::vector<CellTrials> GroupByCell(const nlohmann::json& sweep,
                                    const std::vector<nlohmann::json>& trials) {
  std::vector<CellTrials> cells;
  std::map<std::pair<std::string, std::string>, size_t> at;
  for (const auto& c : sweep["cells"]) {
    CellTrials cell;
    cell.variant = c["variant"].get<std::string>();
    cell.level = c["level"].get<std::string>();
    cell.bin_te.resize(kFunnelBins);
    cell.bin_rc.resize(kFunnelBins);
    if (c.contains("config") && c["config"].is_object()) {
      const auto& cfg = c["config"];
      const auto num = [](const nlohmann::json& j) {
        return j.is_number() ? j.get<double>() : kNaN;
      };
      if (cfg.contains("mission"))
        cell.tau_s = num(cfg["mission"].value("max_time", nlohmann::json()));
      if (cfg.contains("planner")) {
        const auto& pl = cfg["planner"];
        cell.v_max_mps = num(pl.value("v_max", nlohmann::json()));
        if (pl.contains("collision_cost")) {
          cell.d_thr_m = num(pl["collision_cost"].value("d_thr", nlohmann::json()));
          cell.tunnel_radius_m = num(pl["collision_cost"].value("tunnel_radius", nlohmann::json()));
        }
      }
    }
    if (c.contains("speed_match")) cell.speed_match = c["speed_match"];
    cell.smoothness.resize(kSmoothnessKeys.size());
    at[{cell.variant, cell.level}] = cells.size();
    cells.push_back(std::move(cell));
  }
  for (const nlohmann::json& t : trials) {
    const auto it = at.find({t.value("variant", ""), t.value("level", "")});
    if (it == at.end()) continue;
    CellTrials& c = cells[it->second];
    const TrialOutcome outcome = TrialOutcomeOf(t);
    c.outcomes[outcome.error ? "error" : ToString(outcome.outcome)]++;
    if (outcome.error) {
      ++c.errors;
      continue;
    }
    ++c.n;
    c.crashes += outcome.Is(Outcome::kCrash);
    if (t.contains("trial") && t["trial"].is_number_integer()) {
      c.crashed[t["trial"].get<std::int64_t>()] = outcome.Is(Outcome::kCrash);
      c.clearance[t["trial"].get<std::int64_t>()] = ToDouble(t["min_clearance_m"]);
    }
    if (std::isfinite(c.tau_s)) {
      c.time_restricted.push_back(
          outcome.Is(Outcome::kGoal) ? std::min(ToDouble(t["sim_time_s"]), c.tau_s) : c.tau_s);
    }
    if (outcome.Is(Outcome::kCrash)) CountCause(t, &c);
    if (outcome.Is(Outcome::kGoal)) {
      ++c.goals;
      c.time_to_goal.push_back(ToDouble(t["sim_time_s"]));
      for (size_t k = 0; k < kSmoothnessKeys.size(); ++k) {
        const auto it = t.find(kSmoothnessKeys[k]);
        if (it != t.end() && it->is_number()) c.smoothness[k].push_back(it->get<double>());
      }
    }
    for (const auto& [key, values] :
         {std::pair{"seen_fraction", &c.seen}, std::pair{"seen_fast_fraction", &c.seen_fast}}) {
      const auto it = t.find(key);
      if (it != t.end() && it->is_number()) values->push_back(it->get<double>());
    }
    c.rms.push_back(ToDouble(t["tracking_error_rms_m"]));
    c.max_err.push_back(ToDouble(t["tracking_error_max_m"]));
    c.min_clear.push_back(ToDouble(t["min_clearance_m"]));
    c.funnel_bound.push_back(ToDouble(t["funnel_bound_m"]));
    AddFunnelFields(t, &c);
    AddTimingFields(t, &c);
    const auto& te = t["funnel_tracking_max_m"];
    const auto& rc = t["funnel_ref_clearance_min_m"];
    for (int b = 0; b < kFunnelBins && b < static_cast<int>(te.size()); ++b) {
      if (te[b].is_number()) c.bin_te[b].push_back(te[b].get<double>());
      if (b < static_cast<int>(rc.size()) && rc[b].is_number()) {
        c.bin_rc[b].push_back(rc[b].get<double>());
      }
    }
  }
  return cells;
}

CellRates Rates(const CellTrials& c) {
  CellRates r;
  const double n = static_cast<double>(c.n);
  r.crash_ci = WilsonInterval(c.crashes, c.n);
  r.goal_ci = WilsonInterval(c.goals, c.n);
  r.crash_rate = c.n ? c.crashes / n : kNaN;
  for (size_t k = 0; k < kCrashCauses.size(); ++k) {
    r.cause_rate[k] = c.n ? c.crashes_by_cause[k] / n : kNaN;
    r.cause_ci[k] = WilsonInterval(c.crashes_by_cause[k], c.n);
  }
  r.goal_rate = c.n ? c.goals / n : kNaN;
  r.time_to_goal_mean = Mean(c.time_to_goal);
  r.rms_mean = Mean(c.rms);
  r.max_p95 = Quantile(c.max_err, 0.95);
  r.clear_min = Quantile(c.min_clear, 0.0);
  r.clear_p5 = Quantile(c.min_clear, 0.05);
  r.clear_p50 = Quantile(c.min_clear, 0.5);
  r.clear_p95 = Quantile(c.min_clear, 0.95);
  for (double b : c.funnel_bound) {
    if (!std::isfinite(b)) continue;
    r.funnel_bound = std::isfinite(r.funnel_bound) ? std::max(r.funnel_bound, b) : b;
  }
  r.predicted_3sigma = Mean(c.predicted_3sigma);
  r.tracking_p997 = ErrorHistQuantile(c.error_hist, 0.997);
  r.tracking_max = Quantile(c.max_err, 1.0);
  for (size_t k = 0; k < kSmoothnessKeys.size(); ++k) r.smoothness_mean[k] = Mean(c.smoothness[k]);
  r.seen_mean = Mean(c.seen);
  r.seen_min = MinOf(c.seen);
  r.seen_fast_mean = Mean(c.seen_fast);
  r.seen_fast_min = MinOf(c.seen_fast);
  return r;
}

PairedCrashes ComparePair(const CellTrials& a, const CellTrials& b) {
  PairedCrashes r;
  r.a = a.variant;
  r.b = b.variant;
  r.level = a.level;
  for (const auto& [k, crashed_a] : a.crashed) {
    const auto it = b.crashed.find(k);
    if (it == b.crashed.end()) continue;
    const bool crashed_b = it->second;
    ++r.pairs;
    r.crashes_a += crashed_a;
    r.crashes_b += crashed_b;
    r.only_a += crashed_a && !crashed_b;
    r.only_b += crashed_b && !crashed_a;
  }
  r.p_exact = ExactMcNemarP(r.only_a, r.only_b);
  std::vector<double> diff;
  for (const auto& [k, clear_a] : a.clearance) {
    const auto it = b.clearance.find(k);
    if (it != b.clearance.end() && std::isfinite(clear_a) && std::isfinite(it->second)) {
      diff.push_back(clear_a - it->second);
    }
  }
  if (diff.size() >= 2) {
    const PairedMean m = PairedMeanInterval(diff);
    r.clearance_diff_mean = m.mean;
    r.clearance_diff_lo = m.lo95;
    r.clearance_diff_hi = m.hi95;
    r.clearance_diff_sd = m.sd;
    r.clearance_pairs_needed = PairedTPairsNeeded(m.mean, m.sd);
  }
  if (r.pairs > 0) {
    const double n = static_cast<double>(r.pairs);
    r.pairs_needed = McNemarPairsNeeded((r.only_a + r.only_b) / n, (r.only_a - r.only_b) / n);
  }
  return r;
}

// Every pair of variants at every level (sweep order), the primary comparison (its own a, b
// order) first.
std::vector<PairedCrashes> PairedComparisons(const nlohmann::json& sweep,
                                             const std::vector<CellTrials>& cells) {
  std::string pa, pb, plevel;
  const auto& sw = sweep["sweep"];
  if (sw.is_object() && sw.contains("primary") && sw["primary"].is_object()) {
    pa = sw["primary"].value("a", "");
    pb = sw["primary"].value("b", "");
    plevel = sw["primary"].value("level", "");
  }
  std::map<std::pair<std::string, std::string>, const CellTrials*> at;
  std::vector<std::string> variants, levels;
  for (const CellTrials& c : cells) {
    at[{c.variant, c.level}] = &c;
    if (std::find(variants.begin(), variants.end(), c.variant) == variants.end()) {
      variants.push_back(c.variant);
    }
    if (std::find(levels.begin(), levels.end(), c.level) == levels.end()) {
      levels.push_back(c.level);
    }
  }
  std::vector<PairedCrashes> out;
  const auto cell = [&](const std::string& v, const std::string& l) -> const CellTrials* {
    const auto it = at.find({v, l});
    return it == at.end() ? nullptr : it->second;
  };
  if (!pa.empty() && cell(pa, plevel) != nullptr && cell(pb, plevel) != nullptr) {
    out.push_back(ComparePair(*cell(pa, plevel), *cell(pb, plevel)));
    out.back().primary = true;
  }
  for (const std::string& l : levels) {
    for (size_t i = 0; i < variants.size(); ++i) {
      for (size_t j = i + 1; j < variants.size(); ++j) {
        const CellTrials* a = cell(variants[i], l);
        const CellTrials* b = cell(variants[j], l);
        if (a == nullptr || b == nullptr) continue;
        const bool is_primary =
            !out.empty() && out.front().primary && l == plevel &&
            ((a->variant == pa && b->variant == pb) || (a->variant == pb && b->variant == pa));
        if (!is_primary) out.push_back(ComparePair(*a, *b));
      }
    }
  }
  return out;
}

ojson PairJson(const PairedCrashes& p) {
  ojson j;
  j["level"] = p.level;
  j["a"] = p.a;
  j["b"] = p.b;
  j["primary"] = p.primary;
  j["pairs"] = p.pairs;
  j["crashes_a"] = p.crashes_a;
  j["crashes_b"] = p.crashes_b;
  j["only_a_crashed"] = p.only_a;
  j["only_b_crashed"] = p.only_b;
  j["mcnemar_exact_p"] = p.p_exact;
  j["pairs_needed_80pct"] = NumberOrNull(p.pairs_needed);
  j["min_clearance_diff_mean_m"] = NumberOrNull(p.clearance_diff_mean);
  j["min_clearance_diff_ci95_m"] = {NumberOrNull(p.clearance_diff_lo),
                                    NumberOrNull(p.clearance_diff_hi)};
  j["min_clearance_diff_sd_m"] = NumberOrNull(p.clearance_diff_sd);
  j["min_clearance_pairs_needed_80pct"] = NumberOrNull(p.clearance_pairs_needed);
  return j;
}

std::string PairsCsv(const std::vector<PairedCrashes>& pairs) {
  std::string csv =
      "level,a,b,primary,pairs,crashes_a,crashes_b,only_a_crashed,only_b_crashed,"
      "mcnemar_exact_p,pairs_needed_80pct\n";
  for (const PairedCrashes& p : pairs) {
    csv += p.level + "," + p.a + "," + p.b + "," + (p.primary ? "1" : "0") + "," +
           std::to_string(p.pairs) + "," + std::to_string(p.crashes_a) + "," +
           std::to_string(p.crashes_b) + "," + std::to_string(p.only_a) + "," +
           std::to_string(p.only_b) + "," + Fmt(p.p_exact) + "," + Fmt(p.pairs_needed) + "\n";
  }
  return csv;
}

ojson CellJson(const CellTrials& c, const CellRates& r) {
  ojson j;
  j["variant"] = c.variant;
  j["level"] = c.level;
  j["trials"] = c.n;
  j["errors"] = c.errors;
  j["crashes"] = c.crashes;
  j["crash_rate"] = NumberOrNull(r.crash_rate);
  j["crash_rate_ci95"] = {r.crash_ci.first, r.crash_ci.second};
  for (size_t k = 0; k < kCrashCauses.size(); ++k) {
    const std::string key = std::string("crash_") + ToString(kCrashCauses[k]);
    j[key] = c.crashes_by_cause[k];
    j[key + "_rate"] = NumberOrNull(r.cause_rate[k]);
    j[key + "_rate_ci95"] = {r.cause_ci[k].first, r.cause_ci[k].second};
  }
  j["crash_unclassified"] = c.crashes_unclassified;
  j["goals"] = c.goals;
  j["goal_rate"] = NumberOrNull(r.goal_rate);
  j["goal_rate_ci95"] = {r.goal_ci.first, r.goal_ci.second};
  j["time_to_goal_mean_s"] = NumberOrNull(r.time_to_goal_mean);
  j["time_to_goal_restricted_mean_s"] = NumberOrNull(Mean(c.time_restricted));
  j["time_to_goal_restricted_tau_s"] = NumberOrNull(c.tau_s);
  j["time_to_goal_restricted_p50_s"] = NumberOrNull(Quantile(c.time_restricted, 0.5));
  j["time_to_goal_restricted_p90_s"] = NumberOrNull(Quantile(c.time_restricted, 0.9));
  j["planner_v_max_mps"] = NumberOrNull(c.v_max_mps);
  j["collision_cost_d_thr_m"] = NumberOrNull(c.d_thr_m);
  j["collision_cost_tunnel_radius_m"] = NumberOrNull(c.tunnel_radius_m);
  if (!c.speed_match.is_null()) j["speed_match"] = c.speed_match;
  j["tracking_rms_mean_m"] = NumberOrNull(r.rms_mean);
  j["tracking_max_p95_m"] = NumberOrNull(r.max_p95);
  j["min_clearance_m"] = {{"min", NumberOrNull(r.clear_min)},
                          {"p5", NumberOrNull(r.clear_p5)},
                          {"p50", NumberOrNull(r.clear_p50)},
                          {"p95", NumberOrNull(r.clear_p95)}};
  j["funnel_bound_m"] = NumberOrNull(r.funnel_bound);
  j["funnel_bound_valid"] = c.bound_known > 0 && c.bound_valid == c.bound_known;
  j["funnel_predicted_3sigma_m"] = NumberOrNull(r.predicted_3sigma);
  j["tracking_p997_m"] = NumberOrNull(r.tracking_p997);
  j["tracking_max_m"] = NumberOrNull(r.tracking_max);
  for (size_t k = 0; k < kSmoothnessKeys.size(); ++k) {
    j[std::string(kSmoothnessKeys[k]) + "_mean"] = NumberOrNull(r.smoothness_mean[k]);
  }
  j["seen_fraction_mean"] = NumberOrNull(r.seen_mean);
  j["seen_fraction_min"] = NumberOrNull(r.seen_min);
  j["seen_fast_fraction_mean"] = NumberOrNull(r.seen_fast_mean);
  j["seen_fast_fraction_min"] = NumberOrNull(r.seen_fast_min);
  j["outcomes"] = c.outcomes;
  return j;
}

ojson SummaryJson(const nlohmann::json& sweep, size_t trials_recorded,
                  const std::vector<CellTrials>& cells, const std::vector<CellRates>& rates,
                  const std::vector<PairedCrashes>& pairs) {
  ojson summary;
  summary["sweep_hash"] = sweep["sweep_hash"];
  summary["trials_recorded"] = trials_recorded;
  summary["total_trials"] = sweep["total_trials"];
  summary["definitions"] = {
      {"crash_rate",
       "crashes / trials with a flight outcome (errors excluded); Wilson 95 % "
       "score interval, no continuity correction"},
      {"crash_<cause>_rate",
       "crashes of that cause / trials with a flight outcome, Wilson 95 % interval; causes "
       "(sim/loop/crash_cause.h, first that applies): fallback (brake/stop after a failed plan "
       "active at contact), reference_unsafe (reference within the hull radius of the true "
       "geometry in the last 1 s), overpowered (controller at its tilt/thrust limit in >= half "
       "of the updates of the last 0.5 s), tracking (otherwise)"},
      {"crash_unclassified", "crash lines without a crash_cause (recorded by an older version)"},
      {"time_to_goal_mean_s", "mean sim time of the trials that reached the goal"},
      {"time_to_goal_restricted_mean_s",
       "restricted mean time to goal: mean over every flight of min(T, tau), T = infinity for a "
       "flight that did not reach the goal (crash, timeout), tau = mission.max_time "
       "(time_to_goal_restricted_tau_s); _p50_s, _p90_s: quantiles of the same censored values "
       "(a quantile equal to tau: that share of flights failed)"},
      {"collision_cost_d_thr_m",
       "the cell's resolved planner.collision_cost.d_thr (auto: hull radius + predicted 3-sigma "
       "funnel) and tunnel_radius; planner_v_max_mps: its planner.v_max"},
      {"speed_match",
       "a speed-matched arm's bisection: v_max chosen, its calm time to goal and the matched "
       "variant's, the relative error and every calm flight (v_max, time)"},
      {"min_clearance_diff_mean_m",
       "pairs, secondary outcome: mean over the pairs of min clearance of a minus b, its 95 % "
       "t interval, sd and the pairs a paired t test needs to detect that mean at 80 % power, "
       "alpha 0.05 (n = ((z_0.975 + z_0.8) sd / mean)^2)"},
      {"tracking_rms_mean_m", "mean over trials of each trial's tracking-error RMS"},
      {"tracking_max_p95_m", "95th percentile over trials of each trial's maximum tracking error"},
      {"funnel_bound_m",
       "worst-case bound on the tracking error (largest over trials), applicable only where "
       "funnel_bound_valid (every trial's command inside the tilt/thrust authority; "
       "sim/loop/funnel_analysis.h)"},
      {"funnel_predicted_3sigma_m",
       "predicted radius holding the tracking error with probability 0.9973 (linearised loop "
       "driven by the Dryden filters, bias of the mean drag at cruise)"},
      {"tracking_p997_m",
       "99.7th percentile of the tracking error over all logged samples of all trials (2 % "
       "histogram bins)"},
      {"tracking_max_m", "largest tracking error of any trial"},
      {"min_clearance",
       "distribution over trials of each trial's minimum clearance (vehicle "
       "centre to obstacle surface); quantiles by linear interpolation (type 7)"},
      {"pairs",
       "per level, every pair of variants a, b: trial k of a against trial k of b (the same "
       "seed), over the k both flew; only_a_crashed / only_b_crashed are the discordant pairs "
       "b, c; mcnemar_exact_p = min(1, 2 P(X <= min(b, c))), X ~ Binomial(b + c, 1/2) (exact "
       "two-sided McNemar test); pairs_needed_80pct: pairs (trials per variant) for McNemar's "
       "test to detect the observed difference at 80 % power, two-sided alpha 0.05, n = "
       "(z_0.975 sqrt(psi) + z_0.8 sqrt(psi - delta^2))^2 / delta^2 with psi = (b + c) / pairs, "
       "delta = (b - c) / pairs (Connor 1987; null if b == c)"},
      {"primary", "the sweep's pre-registered comparison (sweep primary), also first in pairs"},
      {"<smoothness>_mean",
       "mean over the trials that reached the goal of each trial's smoothness figure "
       "(sim/loop/smoothness.h): ref_ = the reference given to the controller, flown_ = the true "
       "state; jerk_sq_integral = integral of |jerk|^2 dt, jerk the second difference of the "
       "velocity sampled every 20 ms; accel_max = largest |a| (reference: its own; flown: "
       "central difference of that velocity); curvature_max = largest |v x a| / |v|^3 at "
       "|v| >= 0.5 m/s; ref_accel_step_max = largest change of the reference acceleration "
       "between two controller updates"},
      {"seen_fraction_mean",
       "limited field of view (sim/loop/field_of_view.h): mean and min over the trials with a "
       "flight outcome of each flight's seen_fraction, the share of its path flown through map "
       "cells known free when the vehicle entered them; seen_fast_fraction_*: the same over the "
       "path flown faster than loop.seen_speed_mps (flights with none left out)"}};
  ojson jcells = ojson::array();
  for (size_t i = 0; i < cells.size(); ++i) jcells.push_back(CellJson(cells[i], rates[i]));
  summary["cells"] = std::move(jcells);
  ojson jpairs = ojson::array();
  ojson primary = nullptr;
  for (const PairedCrashes& p : pairs) {
    if (p.primary) primary = PairJson(p);
    jpairs.push_back(PairJson(p));
  }
  summary["primary"] = std::move(primary);
  summary["pairs"] = std::move(jpairs);
  return summary;
}

std::string SummaryCsv(const std::vector<CellTrials>& cells, const std::vector<CellRates>& rates) {
  std::string csv =
      "variant,level,trials,errors,crashes,crash_rate,crash_rate_lo95,crash_rate_hi95,goals,"
      "goal_rate,goal_rate_lo95,goal_rate_hi95,time_to_goal_mean_s,tracking_rms_mean_m,"
      "tracking_max_p95_m,min_clearance_min_m,min_clearance_p5_m,min_clearance_p50_m,"
      "min_clearance_p95_m,funnel_bound_m,outcomes";
  for (CrashCause cause : kCrashCauses) {
    const std::string key = std::string("crash_") + ToString(cause);
    csv += "," + key + "," + key + "_rate," + key + "_rate_lo95," + key + "_rate_hi95";
  }
  csv +=
      ",crash_unclassified,funnel_bound_valid,funnel_predicted_3sigma_m,tracking_p997_m,"
      "tracking_max_m";
  for (const char* key : kSmoothnessKeys) csv += std::string(",") + key + "_mean";
  csv += ",seen_fraction_mean,seen_fraction_min,seen_fast_fraction_mean,seen_fast_fraction_min\n";
  for (size_t i = 0; i < cells.size(); ++i) {
    const CellTrials& c = cells[i];
    const CellRates& r = rates[i];
    std::string outcomes;
    for (const auto& [k, v] : c.outcomes) {
      outcomes += (outcomes.empty() ? "" : " ") + k + "=" + std::to_string(v);
    }
    csv += c.variant + "," + c.level + "," + std::to_string(c.n) + "," + std::to_string(c.errors) +
           "," + std::to_string(c.crashes) + "," + Fmt(r.crash_rate) + "," + Fmt(r.crash_ci.first) +
           "," + Fmt(r.crash_ci.second) + "," + std::to_string(c.goals) + "," + Fmt(r.goal_rate) +
           "," + Fmt(r.goal_ci.first) + "," + Fmt(r.goal_ci.second) + "," +
           Fmt(r.time_to_goal_mean) + "," + Fmt(r.rms_mean) + "," + Fmt(r.max_p95) + "," +
           Fmt(r.clear_min) + "," + Fmt(r.clear_p5) + "," + Fmt(r.clear_p50) + "," +
           Fmt(r.clear_p95) + "," + Fmt(r.funnel_bound) + "," + outcomes;
    for (size_t k = 0; k < kCrashCauses.size(); ++k) {
      csv += "," + std::to_string(c.crashes_by_cause[k]) + "," + Fmt(r.cause_rate[k]) + "," +
             Fmt(r.cause_ci[k].first) + "," + Fmt(r.cause_ci[k].second);
    }
    csv += "," + std::to_string(c.crashes_unclassified) + "," +
           (c.bound_known > 0 && c.bound_valid == c.bound_known ? "true" : "false") + "," +
           Fmt(r.predicted_3sigma) + "," + Fmt(r.tracking_p997) + "," + Fmt(r.tracking_max);
    for (double m : r.smoothness_mean) csv += "," + Fmt(m);
    csv += "," + Fmt(r.seen_mean) + "," + Fmt(r.seen_min) + "," + Fmt(r.seen_fast_mean) + "," +
           Fmt(r.seen_fast_min) + "\n";
  }
  return csv;
}

std::string FunnelsCsv(const std::vector<CellTrials>& cells, const std::vector<CellRates>& rates) {
  std::string csv =
      "variant,level,bin,s_lo,s_hi,trials,tracking_p50_m,tracking_p90_m,tracking_p95_m,"
      "tracking_p99_m,ref_clearance_mean_m,ref_clearance_min_m,funnel_bound_m\n";
  for (size_t i = 0; i < cells.size(); ++i) {
    const CellTrials& c = cells[i];
    for (int b = 0; b < kFunnelBins; ++b) {
      csv += c.variant + "," + c.level + "," + std::to_string(b) + "," +
             Fmt(static_cast<double>(b) / kFunnelBins) + "," +
             Fmt(static_cast<double>(b + 1) / kFunnelBins) + "," +
             std::to_string(c.bin_te[b].size()) + "," + Fmt(Quantile(c.bin_te[b], 0.5)) + "," +
             Fmt(Quantile(c.bin_te[b], 0.9)) + "," + Fmt(Quantile(c.bin_te[b], 0.95)) + "," +
             Fmt(Quantile(c.bin_te[b], 0.99)) + "," + Fmt(Mean(c.bin_rc[b])) + "," +
             Fmt(MinOf(c.bin_rc[b])) + "," + Fmt(rates[i].funnel_bound) + "\n";
    }
  }
  return csv;
}

// timing.csv: per cell what the machine measured, apart from the flights' results (thesis Table
// 4.2's planning time per cell: average, standard deviation and maximum over every re-plan).
std::string TimingCsv(const std::vector<CellTrials>& cells) {
  std::string csv =
      "variant,level,flights,replans,planning_ms_mean,planning_ms_std,planning_ms_max,"
      "deadline_overruns,real_time_factor_mean,real_time_factor_min,wall_time_s\n";
  for (const CellTrials& c : cells) {
    const CellTiming& t = c.timing;
    csv += c.variant + "," + c.level + "," + std::to_string(t.flights) + "," +
           std::to_string(t.replans) + "," + Fmt(t.mean_ms()) + "," + Fmt(t.std_ms()) + "," +
           Fmt(t.max_ms) + "," + std::to_string(t.overruns) + "," + Fmt(Mean(t.real_time_factor)) +
           "," + Fmt(MinOf(t.real_time_factor)) + "," + Fmt(t.wall_s) + "\n";
  }
  return csv;
}

ojson TimingJson(const std::vector<CellTrials>& cells) {
  ojson j;
  j["note"] =
      "measured on the machine that flew the trials (wall time): not a result of the flights, "
      "which do not depend on it (latency is charged in sim time, loop.planning_budget_s)";
  j["keys"] = {
      {"replans", "re-plans of the cell's flights (those whose line has planning_ms_std)"},
      {"planning_ms_mean", "wall time of Planner::Plan, mean over every re-plan of the cell"},
      {"planning_ms_std", "its population standard deviation over the same re-plans"},
      {"planning_ms_max", "the longest re-plan of the cell"},
      {"deadline_overruns", "re-plans longer than the charged latency loop.planning_budget_s"},
      {"real_time_factor_mean", "sim time / wall time of a flight, mean over flights"}};
  ojson jc = ojson::array();
  for (const CellTrials& c : cells) {
    const CellTiming& t = c.timing;
    jc.push_back({{"variant", c.variant},
                  {"level", c.level},
                  {"flights", t.flights},
                  {"replans", t.replans},
                  {"planning_ms_mean", NumberOrNull(t.mean_ms())},
                  {"planning_ms_std", NumberOrNull(t.std_ms())},
                  {"planning_ms_max", NumberOrNull(t.max_ms)},
                  {"deadline_overruns", t.overruns},
                  {"real_time_factor_mean", NumberOrNull(Mean(t.real_time_factor))},
                  {"real_time_factor_min", NumberOrNull(MinOf(t.real_time_factor))},
                  {"wall_time_s", t.wall_s}});
  }
  j["cells"] = std::move(jc);
  return j;
}

}  // namespace

void WriteAggregates(const std::string& dir) {
  const nlohmann::json sweep = ReadSweepJson(dir);
  const std::vector<nlohmann::json> trials = ReadTrials(dir);
  const std::vector<CellTrials> cells = GroupByCell(sweep, trials);
  std::vector<CellRates> rates;
  for (const CellTrials& c : cells) rates.push_back(Rates(c));
  const std::vector<PairedCrashes> pairs = PairedComparisons(sweep, cells);
  WriteFileAtomic(dir + "/summary.json",
                  SummaryJson(sweep, trials.size(), cells, rates, pairs).dump(2) + "\n");
  WriteFileAtomic(dir + "/pairs.csv", PairsCsv(pairs));
  WriteFileAtomic(dir + "/summary.csv", SummaryCsv(cells, rates));
  WriteFileAtomic(dir + "/funnels.csv", FunnelsCsv(cells, rates));
  WriteFileAtomic(dir + "/timing.csv", TimingCsv(cells));
  WriteFileAtomic(dir + "/timing.json", TimingJson(cells).dump(2) + "\n");
}

std::pair<double, double> WilsonInterval(std::int64_t successes, std::int64_t n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  // Exact ends at k = 0 and k = n (the formula gives them up to rounding).
  return {successes <= 0 ? 0.0 : std::max(0.0, centre - half),
          successes >= n ? 1.0 : std::min(1.0, centre + half)};
}

double Quantile(std::vector<double> values, double q) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

bool PlotMonteCarlo(const std::string& dir) {
  const std::string script = std::string(QUADLOOP_SOURCE_DIR) + "/tools/plot_montecarlo.py";
  const auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  const std::string cmd = "/usr/bin/python3 " + quote(script) + " " + quote(dir);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::fprintf(stderr,
                 "quadloop: warning: plotting failed (%s, status %d); the results in %s "
                 "are complete\n",
                 cmd.c_str(), rc, dir.c_str());
    return false;
  }
  return true;
}

}  // namespace quadloop::sim

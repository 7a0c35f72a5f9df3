#include "sim/montecarlo/trial.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include "config/check.h"
#include "sim/loop/closed_loop.h"
#include "sim/loop/flight_io.h"

namespace quadloop::sim {
namespace {

using ojson = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Rounds for compact, still deterministic, jsonl arrays (0.1 mm).
double Round4(double v) { return std::isfinite(v) ? std::round(v * 1e4) / 1e4 : v; }

ojson NumberOrNull(double v) { return std::isfinite(v) ? ojson(Round4(v)) : ojson(nullptr); }

// Serialises construction of flights: MuJoCo's XML loader is not documented as thread-safe in
// 2.2.2; construction takes milliseconds of a flight's seconds, so this costs nothing.
std::mutex& ConstructionMutex() {
  static std::mutex m;
  return m;
}

// Collects a flight's TrialTrace row by row: the funnel bins over the progress s along the
// straight line start -> goal, and the path every `sample_s` of sim time.
class TraceCollector {
 public:
  explicit TraceCollector(double sample_s) : sample_s_(sample_s) {
    trace_.tracking_max_m.assign(kFunnelBins, kNaN);
    trace_.ref_clearance_min_m.assign(kFunnelBins, kNaN);
    trace_.clearance_min_m.assign(kFunnelBins, kNaN);
  }

  // The route of the progress s (the world's numerics unless the scenario gives them).
  void SetRoute(const Eigen::Vector3d& start, const Eigen::Vector3d& goal) {
    s0_ = start.head<2>();
    route_ = (goal - start).head<2>();
    route2_ = std::max(route_.squaredNorm(), 1e-12);
  }

  void Add(const LogRow& r) {
    const Eigen::Vector2d p = r.state.p_W.head<2>();
    const double progress = std::clamp((p - s0_).dot(route_) / route2_, 0.0, 1.0);
    const int bin = std::min(kFunnelBins - 1, static_cast<int>(progress * kFunnelBins));
    double& te = trace_.tracking_max_m[bin];
    if (!(te >= r.tracking_error_m)) te = r.tracking_error_m;
    const int k = ErrorHistBin(r.tracking_error_m);
    if (k >= static_cast<int>(trace_.error_hist.size())) trace_.error_hist.resize(k + 1, 0);
    ++trace_.error_hist[k];
    double& rc = trace_.ref_clearance_min_m[bin];
    if (!(rc <= r.ref_clearance_m)) rc = r.ref_clearance_m;
    double& fc = trace_.clearance_min_m[bin];
    if (!(fc <= r.clearance_m)) fc = r.clearance_m;
    if (r.t >= next_sample_t_) {
      trace_.path_xy.push_back({p.x(), p.y()});
      next_sample_t_ += sample_s_;
      while (next_sample_t_ <= r.t) next_sample_t_ += sample_s_;
    }
    last_xy_ = p;
  }

  // The last position flown (NaN: no row arrived).
  const Eigen::Vector2d& last_xy() const { return last_xy_; }

  // The trace, its path ending at the last position.
  const TrialTrace& Finish() {
    if (std::isfinite(last_xy_.x()) &&
        (trace_.path_xy.empty() || trace_.path_xy.back()[0] != last_xy_.x() ||
         trace_.path_xy.back()[1] != last_xy_.y())) {
      trace_.path_xy.push_back({last_xy_.x(), last_xy_.y()});
    }
    return trace_;
  }

 private:
  double sample_s_;
  TrialTrace trace_;
  Eigen::Vector2d s0_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d route_ = Eigen::Vector2d::Zero();
  double route2_ = 1e-12;
  double next_sample_t_ = 0.0;
  Eigen::Vector2d last_xy_ = Eigen::Vector2d(kNaN, kNaN);
};

// What identifies the trial, first on its line.
ojson TrialHeader(const SweepCell& cell, const TrialId& id) {
  ojson j;
  j["index"] = id.index;
  j["variant"] = cell.variant_name;
  j["level"] = cell.level_name;
  j["trial"] = id.trial;
  j["seed"] = id.seed;
  return j;
}

std::unique_ptr<ClosedLoop> ConstructFlight(const SweepCell& cell, const TrialId& id) {
  ScenarioConfig config = cell.config;
  config.seed = id.seed;
  std::lock_guard<std::mutex> lock(ConstructionMutex());
  return std::make_unique<ClosedLoop>(config);
}

void AppendSummary(const FlightSummary& s, const TrialId& id, ojson* j) {
  const ojson summary = SummaryToJson(s);
  for (auto it = summary.begin(); it != summary.end(); ++it) (*j)[it.key()] = it.value();
  (*j)["seed"] = id.seed;
  (*j)["time_to_goal_s"] = s.outcome == Outcome::kGoal ? ojson(s.sim_time_s) : ojson(nullptr);
}

void AppendError(const std::exception& e, ojson* j) {
  (*j)["outcome"] = "error";
  (*j)["outcome_detail"] = e.what();
  (*j)["error"] = e.what();
}

// final_xy, the funnel arrays (0.1 mm) and the path (1 mm).
void AppendTrace(const TrialTrace& trace, const Eigen::Vector2d& last_xy, ojson* j) {
  if (std::isfinite(last_xy.x())) {
    (*j)["final_xy"] = {Round4(last_xy.x()), Round4(last_xy.y())};
  } else {
    (*j)["final_xy"] = nullptr;
  }
  ojson te = ojson::array(), rc = ojson::array(), fc = ojson::array(), path = ojson::array();
  for (int b = 0; b < kFunnelBins; ++b) {
    te.push_back(NumberOrNull(trace.tracking_max_m[b]));
    rc.push_back(NumberOrNull(trace.ref_clearance_min_m[b]));
    fc.push_back(NumberOrNull(trace.clearance_min_m[b]));
  }
  for (const auto& xy : trace.path_xy) {
    path.push_back({std::round(xy[0] * 1e3) / 1e3, std::round(xy[1] * 1e3) / 1e3});
  }
  // Sparse: the index of the first non-zero bin and the counts from there.
  size_t first = 0;
  while (first < trace.error_hist.size() && trace.error_hist[first] == 0) ++first;
  ojson counts = ojson::array();
  for (size_t k = first; k < trace.error_hist.size(); ++k) counts.push_back(trace.error_hist[k]);
  (*j)["tracking_error_hist"] = {{"first_bin", first}, {"counts", std::move(counts)}};
  (*j)["funnel_tracking_max_m"] = std::move(te);
  (*j)["funnel_ref_clearance_min_m"] = std::move(rc);
  (*j)["funnel_clearance_min_m"] = std::move(fc);
  (*j)["path_xy"] = std::move(path);
}

}  // namespace

int ErrorHistBin(double error_m) {
  if (!(error_m >= kErrorHistMin_m)) return 0;
  // Capped far beyond any flight (1e4 m), so a diverged flight does not allocate without end.
  const double k = std::floor(std::log(error_m / kErrorHistMin_m) / std::log(kErrorHistRatio));
  return 1 + static_cast<int>(std::min(k, 1200.0));
}

double ErrorHistEdge(int k) {
  return k <= 0 ? 0.0 : kErrorHistMin_m * std::pow(kErrorHistRatio, k - 1);
}

double ErrorHistQuantile(const std::vector<std::int64_t>& counts, double q) {
  std::int64_t total = 0;
  for (std::int64_t c : counts) total += c;
  if (total == 0) return kNaN;
  const double target = std::clamp(q, 0.0, 1.0) * static_cast<double>(total);
  double below = 0.0;
  for (size_t k = 0; k < counts.size(); ++k) {
    const double c = static_cast<double>(counts[k]);
    if (c > 0.0 && below + c >= target) {
      const double lo = ErrorHistEdge(static_cast<int>(k)),
                   hi = ErrorHistEdge(static_cast<int>(k) + 1);
      return lo + (hi - lo) * (target - below) / c;
    }
    below += c;
  }
  return ErrorHistEdge(static_cast<int>(counts.size()));
}

ojson RunTrial(const SweepConfig& sweep, const SweepCell& cell, const TrialId& id) {
  ojson j = TrialHeader(cell, id);
  TraceCollector trace(sweep.path_sample_s);
  try {
    const std::unique_ptr<ClosedLoop> loop = ConstructFlight(cell, id);
    trace.SetRoute(loop->simulator().mission_start(), loop->simulator().mission_goal());
    const FlightSummary s = loop->Run([&](const LogRow& r) { trace.Add(r); });
    AppendSummary(s, id, &j);
  } catch (const std::exception& e) {
    AppendError(e, &j);
  }
  const TrialTrace& finished = trace.Finish();
  AppendTrace(finished, trace.last_xy(), &j);
  return j;
}

bool ParseTrialOutcome(const nlohmann::json& line, TrialOutcome* out) {
  const auto it = line.find("outcome");
  if (it == line.end() || !it->is_string()) return false;
  const std::string name = it->get<std::string>();
  *out = TrialOutcome{};
  if (name == "error") {
    out->error = true;
    return true;
  }
  return ParseOutcome(name, &out->outcome) && out->outcome != Outcome::kRunning;
}

TrialOutcome TrialOutcomeOf(const nlohmann::json& line) {
  TrialOutcome out;
  QUADLOOP_CHECK(ParseTrialOutcome(line, &out), "a trial line with an unchecked outcome");
  return out;
}

}  // namespace quadloop::sim

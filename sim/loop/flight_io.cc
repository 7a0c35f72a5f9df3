#include "sim/loop/flight_io.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

std::FILE* Open(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw UserError(path + ": cannot open for writing");
  return f;
}

}  // namespace

nlohmann::ordered_json SummaryToJson(const FlightSummary& s) {
  nlohmann::ordered_json j;
  j["outcome"] = ToString(s.outcome);
  j["outcome_detail"] = s.outcome_detail;
  // Why a crash happened and its evidence (sim/loop/crash_cause.h); "none" and nulls otherwise,
  // and a null clearance where clearances were not computed.
  j["crash_cause"] = ToString(s.crash_cause);
  j["crash_ref_clearance_m"] = std::isfinite(s.crash_ref_clearance_m)
                                   ? nlohmann::ordered_json(s.crash_ref_clearance_m)
                                   : nlohmann::ordered_json(nullptr);
  j["crash_saturated_fraction"] = std::isfinite(s.crash_saturated_fraction)
                                      ? nlohmann::ordered_json(s.crash_saturated_fraction)
                                      : nlohmann::ordered_json(nullptr);
  j["sim_time_s"] = s.sim_time_s;
  j["path_length_m"] = s.path_length_m;
  j["min_clearance_m"] = s.min_clearance_m;
  j["min_ref_clearance_m"] = s.min_ref_clearance_m;
  j["tracking_error_rms_m"] = s.tracking_error_rms_m;
  j["tracking_error_max_m"] = s.tracking_error_max_m;
  j["funnel_bound_m"] = s.funnel_bound_m;
  j["funnel_bound_valid"] = s.funnel_bound_valid;
  j["funnel_bound_invalid_reason"] = s.funnel_bound_invalid_reason;
  j["funnel_predicted_sigma_m"] = {s.funnel_predicted_sigma_m.x(), s.funnel_predicted_sigma_m.y(),
                                   s.funnel_predicted_sigma_m.z()};
  j["funnel_predicted_bias_m"] = {s.funnel_predicted_bias_m.x(), s.funnel_predicted_bias_m.y(),
                                  s.funnel_predicted_bias_m.z()};
  j["funnel_predicted_3sigma_m"] = s.funnel_predicted_3sigma_m;
  j["replans"] = s.replans;
  j["plan_failures"] = s.plan_failures;
  j["plan_keeps"] = s.keeps;
  j["plan_brakes"] = s.brakes;
  j["plan_stops"] = s.stops;
  j["plan_stops_in_unknown"] = s.stops_in_unknown;
  j["unchecked_brakes"] = s.unchecked_brakes;
  j["escapes"] = s.escapes;
  j["known_space_plans"] = s.known_space_plans;
  j["plans_outrunning_known_free"] = s.outruns;
  j["known_free_ahead_min_m"] = s.known_free_ahead_min_m;
  j["known_free_ahead_mean_m"] = s.known_free_ahead_mean_m;
  j["starts_unable_to_stop_in_known_free"] = s.stops_outside_known_free;
  j["switches"] = s.switches;
  j["switch_jump_p_max_m"] = s.switch_jump_p_max_m;
  j["switch_jump_v_max_mps"] = s.switch_jump_v_max_mps;
  j["seed"] = s.seed;
  // Smoothness (sim/loop/smoothness.h): reference given to the controller, then the flown path.
  const auto smoothness = [&j](const std::string& prefix, const Smoothness& m) {
    j[prefix + "jerk_sq_integral_m2ps5"] = m.jerk_sq_integral;
    j[prefix + "accel_max_mps2"] = m.accel_max;
    j[prefix + "curvature_max_per_m"] = m.curvature_max;
  };
  smoothness("ref_", s.ref_smoothness);
  smoothness("flown_", s.flown_smoothness);
  j["ref_accel_step_max_mps2"] = s.ref_smoothness.accel_step_max;
  // Limited field of view (sim/loop/field_of_view.h): the path flown through cells the map knew
  // free when they were entered; fractions null where no path (or none fast) was flown.
  const auto number_or_null = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  };
  j["seen_fraction"] = number_or_null(s.seen.fraction());
  j["seen_fast_fraction"] = number_or_null(s.seen.fast_fraction());
  j["seen_path_m"] = s.seen.seen_m;
  j["fast_path_m"] = s.seen.fast_path_m;
  j["unseen_cell_entries"] = s.seen.unseen_entries;
  j["unseen_fast_cell_entries"] = s.seen.unseen_fast_entries;
  nlohmann::ordered_json& t = j[kTimingKey];
  t["wall_time_s"] = s.timing.wall_time_s;
  t["real_time_factor"] = s.timing.real_time_factor;
  t["planning_ms_mean"] = s.timing.planning_ms_mean;
  t["planning_ms_std"] = s.timing.planning_ms_std;
  t["planning_ms_max"] = s.timing.planning_ms_max;
  t["deadline_overruns"] = s.timing.deadline_overruns;
  return j;
}

nlohmann::json WithoutTiming(nlohmann::json record) {
  record.erase(kTimingKey);
  return record;
}

namespace {

// A JSON value in YAML flow style: JSON's own number and string forms (nlohmann writes doubles
// in a form that reads back to the same double; JSON string escapes are YAML's too).
std::string YamlFlow(const nlohmann::ordered_json& v) {
  if (v.is_array()) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + YamlFlow(v[i]);
    return out + "]";
  }
  if (v.is_object()) {
    std::string out = "{";
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      out += (first ? "" : ", ") + it.key() + ": " + YamlFlow(it.value());
      first = false;
    }
    return out + "}";
  }
  return v.dump();
}

// Block mappings for the sections, flow style for values.
void EmitYaml(const nlohmann::ordered_json& obj, int indent, std::string* out) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    out->append(static_cast<size_t>(indent), ' ');
    *out += it.key() + ":";
    if (it->is_object() && !it->empty()) {
      *out += "\n";
      EmitYaml(it.value(), indent + 2, out);
    } else {
      *out += " " + YamlFlow(it.value()) + "\n";
    }
  }
}

}  // namespace

std::string ScenarioToYaml(const ScenarioConfig& config, const std::string& comment) {
  std::string out;
  size_t pos = 0;
  while (!comment.empty() && pos <= comment.size()) {
    const size_t nl = comment.find('\n', pos);
    out +=
        "# " + comment.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos) + "\n";
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  EmitYaml(ScenarioToJson(config), 0, &out);
  return out;
}

LogWriter::LogWriter(const std::string& path) : f_(Open(path)) {
  std::fprintf(f_,
               "t,px,py,pz,vx,vy,vz,qw,qx,qy,qz,roll,pitch,yaw,ref_px,ref_py,ref_pz,ref_vx,ref_vy,"
               "ref_vz,ref_ax,ref_ay,ref_az,tracking_error_m,clearance_m,ref_clearance_m,air_vx,"
               "air_vy,air_vz,thrust0,thrust1,thrust2,thrust3,ref_yaw,ref_yaw_rate\n");
}

LogWriter::~LogWriter() {
  if (f_) std::fclose(f_);
}

void LogWriter::Write(const LogRow& r) {
  const auto& s = r.state;
  const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  std::fprintf(f_,
               "%.4f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.6f,%.6f,"
               "%.6f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.6f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
               "%.4f,%.5f,%.5f\n",
               r.t, s.p_W.x(), s.p_W.y(), s.p_W.z(), s.v_W.x(), s.v_W.y(), s.v_W.z(), s.q_WB.w(),
               s.q_WB.x(), s.q_WB.y(), s.q_WB.z(), roll, pitch, yaw, r.ref.p_W.x(), r.ref.p_W.y(),
               r.ref.p_W.z(), r.ref.v_W.x(), r.ref.v_W.y(), r.ref.v_W.z(), r.ref.a_W.x(),
               r.ref.a_W.y(), r.ref.a_W.z(), r.tracking_error_m, r.clearance_m, r.ref_clearance_m,
               r.air_W.x(), r.air_W.y(), r.air_W.z(), r.thrust_N[0], r.thrust_N[1], r.thrust_N[2],
               r.thrust_N[3], r.ref.yaw, r.ref.yaw_rate);
}

PlanWriter::PlanWriter(const std::string& path) : f_(Open(path)) {
  std::fprintf(f_,
               "time,status,action,expanded,cost,collision_cost,min_clearance_m,target_x,target_y,"
               "target_z,known_free_ahead_m,stop_known_free,start_yaw\n");
}

PlanWriter::~PlanWriter() {
  if (f_) std::fclose(f_);
}

void PlanWriter::Write(const PlanRecord& r) {
  std::fprintf(f_, "%.4f,%s,%s,%lld,%.6g,%.6g,%.4f,%.3f,%.3f,%.3f,%.3f,%d,%.5f\n", r.time,
               StatusText(r), ToString(r.action), static_cast<long long>(r.expanded), r.cost,
               r.collision_cost, r.min_clearance_m, r.target.x(), r.target.y(), r.target.z(),
               r.known_free_ahead_m, r.stop_known_free ? 1 : 0, r.start_yaw);
  std::fflush(f_);
}

TimingWriter::TimingWriter(const std::string& path) : f_(Open(path)) {
  std::fprintf(f_, "plan,time,planning_ms\n");
}

TimingWriter::~TimingWriter() {
  if (f_) std::fclose(f_);
}

void TimingWriter::Write(const PlanRecord& r) {
  std::fprintf(f_, "%ld,%.4f,%.4f\n", rows_++, r.time, r.planning_ms);
  std::fflush(f_);
}

PlanTrajectoryWriter::PlanTrajectoryWriter(const std::string& path, const ClosedLoop& loop,
                                           double sample_s)
    : f_(Open(path)), loop_(loop), sample_s_(sample_s) {
  std::fprintf(f_, "plan,action,t0,t,px,py,pz,vx,vy,vz\n");
}

PlanTrajectoryWriter::~PlanTrajectoryWriter() {
  if (f_) std::fclose(f_);
}

void PlanTrajectoryWriter::Write(const PlanRecord& r) {
  const long plan = rows_++;
  if (r.queued == nullptr) return;
  const double duration = r.queued->duration();
  const long n = static_cast<long>(std::floor(duration / sample_s_ + 1e-9));
  for (long i = 0; i <= n + 1; ++i) {
    const double tau = std::min(static_cast<double>(i) * sample_s_, duration);
    const controller::Reference ref = loop_.ReferenceAt(*r.queued, r.queued_t0, r.queued_t0 + tau);
    std::fprintf(f_, "%ld,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", plan, ToString(r.action),
                 r.queued_t0, r.queued_t0 + tau, ref.p_W.x(), ref.p_W.y(), ref.p_W.z(), ref.v_W.x(),
                 ref.v_W.y(), ref.v_W.z());
    if (tau >= duration) break;
  }
  std::fflush(f_);
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw UserError(path + ": cannot open for writing");
    out << text;
    if (!out) throw UserError(path + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw UserError(path + ": cannot rename " + tmp + ": " + ec.message());
}

}  // namespace quadloop::sim

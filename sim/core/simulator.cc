#include "sim/core/simulator.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include <mujoco/mujoco.h>

#include "sim/scenario/config.h"
#include "sim/core/drag.h"
#include "sim/core/seed.h"

namespace quadloop::sim {
namespace {

const char* kRotorNames[4] = {"rotor0", "rotor1", "rotor2", "rotor3"};

// Reads a custom numeric of `n` values; returns false if absent.
bool ReadNumeric(const mjModel* m, const char* name, int n, double* out, const std::string& file) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name);
  if (id < 0) return false;
  if (m->numeric_size[id] != n) {
    throw WorldError(file + ": custom numeric " + name + ": " + std::to_string(m->numeric_size[id]) +
                     " values: allowed exactly " + std::to_string(n));
  }
  for (int i = 0; i < n; ++i) out[i] = m->numeric_data[m->numeric_adr[id] + i];
  return true;
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

}  // namespace

const char* ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRunning: return "running";
    case Outcome::kGoal: return "goal";
    case Outcome::kCrash: return "crash";
    case Outcome::kFlyAway: return "fly_away";
    case Outcome::kDiverged: return "diverged";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kStuck: return "stuck";
  }
  return "unknown";
}

Simulator::Simulator(const ScenarioConfig& config) : config_(config) {
  const std::string model_path = ResolveDataPath(config.model, "model");
  const std::string world_path = ResolveDataPath(config.world, "world");

  // Compose: a wrapper MJCF in a private VFS that includes the world, then the vehicle.
  const std::string xml = "<mujoco model=\"quadloop\"><include file=\"" + world_path +
                          "\"/><include file=\"" + model_path + "\"/></mujoco>";
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* kWrapper = "quadloop_scenario.xml";
  mj_makeEmptyFileVFS(&vfs, kWrapper, static_cast<int>(xml.size()));
  std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, kWrapper)], xml.data(), xml.size());
  char error[1024] = "";
  model_ = mj_loadXML(kWrapper, &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  if (!model_) {
    throw WorldError("world " + world_path + " with model " + model_path +
                     ": MuJoCo could not load them: " + error);
  }
  data_ = mj_makeData(model_);

  // The vehicle: one free joint, the only one; the world must be static.
  vehicle_body_ = mj_name2id(model_, mjOBJ_BODY, "pelican");
  const int root_joint = mj_name2id(model_, mjOBJ_JOINT, "pelican_root");
  lidar_site_ = mj_name2id(model_, mjOBJ_SITE, "lidar");
  if (vehicle_body_ < 0 || root_joint < 0 || model_->jnt_type[root_joint] != mjJNT_FREE) {
    throw WorldError("model " + model_path +
                     ": needs a body 'pelican' with a free joint 'pelican_root'");
  }
  if (model_->njnt != 1) {
    throw WorldError("world " + world_path + ": has " + std::to_string(model_->njnt - 1) +
                     " joint(s): allowed only static geoms (a world may not move)");
  }
  if (model_->nu != 4) {
    throw WorldError("world " + world_path + " with model " + model_path + ": " +
                     std::to_string(model_->nu) + " actuators: allowed exactly the 4 rotors");
  }
  qpos_adr_ = model_->jnt_qposadr[root_joint];
  qvel_adr_ = model_->jnt_dofadr[root_joint];
  if (lidar_site_ < 0) throw WorldError("model " + model_path + ": needs a site 'lidar'");

  model_->opt.timestep = config.sim.timestep;
  model_->opt.integrator = config.sim.integrator == "rk4" ? mjINT_RK4 : mjINT_EULER;

  // World description (custom numerics) and the mission defaults it gives.
  double v[6];
  if (ReadNumeric(model_, "quadloop_start", 3, v, world_path)) world_.start = {v[0], v[1], v[2]};
  if (ReadNumeric(model_, "quadloop_goal", 3, v, world_path)) world_.goal = {v[0], v[1], v[2]};
  if (ReadNumeric(model_, "quadloop_bounds", 6, v, world_path)) {
    world_.bounds_min = {v[0], v[1], v[2]};
    world_.bounds_max = {v[3], v[4], v[5]};
    if ((world_.bounds_max - world_.bounds_min).minCoeff() <= 0.0) {
      throw WorldError(world_path + ": custom numeric quadloop_bounds: min corner " +
                       Vec(world_.bounds_min) + " not below max corner " + Vec(world_.bounds_max));
    }
  }
  start_ = config.IsGiven("mission.start") ? config.mission.start : world_.start;
  goal_ = config.IsGiven("mission.goal") ? config.mission.goal : world_.goal;
  auto inside = [&](const Eigen::Vector3d& p) {
    return (p.array() > world_.bounds_min.array()).all() &&
           (p.array() < world_.bounds_max.array()).all();
  };
  if (!inside(start_)) {
    throw ConfigError(config.source + ": mission.start: " + Vec(start_) +
                      ": allowed inside the world's bounds " + Vec(world_.bounds_min) + " .. " +
                      Vec(world_.bounds_max) + " (" + world_path + ")");
  }
  if (!inside(goal_)) {
    throw ConfigError(config.source + ": mission.goal: " + Vec(goal_) +
                      ": allowed inside the world's bounds " + Vec(world_.bounds_min) + " .. " +
                      Vec(world_.bounds_max) + " (" + world_path + ")");
  }

  // Rotors: thrust actuators on sites rotor0..3, gear (0 0 1 0 0 km).
  for (int i = 0; i < 4; ++i) {
    const int act = mj_name2id(model_, mjOBJ_ACTUATOR, kRotorNames[i]);
    if (act < 0 || model_->actuator_trntype[act] != mjTRN_SITE) {
      throw WorldError("model " + model_path + ": needs a site actuator '" + kRotorNames[i] + "'");
    }
    rotor_actuator_[i] = act;
  }

  // Vehicle parameters from the model at identity attitude: mass, CoM, inertia about the CoM,
  // rotor positions relative to the CoM, thrust range and yaw moment per thrust.
  mj_resetData(model_, data_);
  mj_forward(model_, data_);
  const mjtNum* body_origin = data_->xpos + 3 * vehicle_body_;
  Eigen::Vector3d com_W(data_->subtree_com + 3 * vehicle_body_);
  com_B_ = com_W - Eigen::Vector3d(body_origin);
  vehicle_.mass_kg = model_->body_subtreemass[vehicle_body_];
  vehicle_.gravity = -model_->opt.gravity[2];
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int b = 0; b < model_->nbody; ++b) {
    int a = b;
    while (a > 0 && a != vehicle_body_) a = model_->body_parentid[a];
    if (a != vehicle_body_) continue;
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(data_->ximat + 9 * b);
    Eigen::Vector3d d = Eigen::Vector3d(data_->xipos + 3 * b) - com_W;
    Eigen::Vector3d diag(model_->body_inertia + 3 * b);
    const double m = model_->body_mass[b];
    inertia += R * diag.asDiagonal() * R.transpose() +
               m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  vehicle_.inertia_B = inertia;
  for (int i = 0; i < 4; ++i) {
    const int act = rotor_actuator_[i];
    const int site = model_->actuator_trnid[2 * act];
    vehicle_.rotor_p_B[i] = Eigen::Vector3d(data_->site_xpos + 3 * site) - com_W;
    const mjtNum* gear = model_->actuator_gear + 6 * act;
    if (std::abs(gear[2] - 1.0) > 1e-12 || gear[0] != 0 || gear[1] != 0 || gear[3] != 0 ||
        gear[4] != 0) {
      throw WorldError("model " + model_path + ": actuator " + kRotorNames[i] +
                       ": gear must be (0 0 1 0 0 km): thrust along the rotor axis");
    }
    vehicle_.yaw_moment_per_thrust[i] = gear[5];
    if (!model_->actuator_ctrllimited[act]) {
      throw WorldError("model " + model_path + ": actuator " + kRotorNames[i] +
                       ": needs a ctrlrange (thrust range, N)");
    }
    const double lo = model_->actuator_ctrlrange[2 * act];
    const double hi = model_->actuator_ctrlrange[2 * act + 1];
    if (i == 0) {
      vehicle_.thrust_min_N = lo;
      vehicle_.thrust_max_N = hi;
    } else if (lo != vehicle_.thrust_min_N || hi != vehicle_.thrust_max_N) {
      throw WorldError("model " + model_path + ": rotors must share one thrust range");
    }
  }
  Reset(start_, config.IsGiven("mission.start_velocity") ? config.mission.start_velocity
                                                         : Eigen::Vector3d::Zero(),
        config.mission.start_yaw, true);
}

Simulator::~Simulator() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void Simulator::Reset(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W, double yaw,
                      bool rotors_at_hover) {
  mj_resetData(model_, data_);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d origin = p_W - q * com_B_;
  mjtNum* qpos = data_->qpos + qpos_adr_;
  qpos[0] = origin.x();
  qpos[1] = origin.y();
  qpos[2] = origin.z();
  qpos[3] = q.w();
  qpos[4] = q.x();
  qpos[5] = q.y();
  qpos[6] = q.z();
  mjtNum* qvel = data_->qvel + qvel_adr_;
  for (int i = 0; i < 3; ++i) qvel[i] = v_W[i];
  const double hover = vehicle_.mass_kg * vehicle_.gravity / 4.0;
  thrust_.setConstant(rotors_at_hover ? hover : 0.0);
  command_ = thrust_;
  for (int i = 0; i < 4; ++i) data_->ctrl[rotor_actuator_[i]] = thrust_[i];
  wind_ = MakeWindModel(config_.wind, DeriveSeed(config_.seed, kSeedWind));
  air_W_.setZero();
  applied_force_W_.setZero();
  outcome_ = Outcome::kRunning;
  outcome_time_ = 0.0;
  outcome_detail_.clear();
  warnings_seen_ = 0;
  mj_forward(model_, data_);
}

void Simulator::SetRotorThrustCommand(const Eigen::Vector4d& thrust_N) {
  for (int i = 0; i < 4; ++i) {
    const double t = std::isfinite(thrust_N[i]) ? thrust_N[i] : 0.0;
    command_[i] = std::min(std::max(t, vehicle_.thrust_min_N), vehicle_.thrust_max_N);
  }
}

double Simulator::time() const { return data_->time; }
double Simulator::timestep() const { return model_->opt.timestep; }

controller::VehicleState Simulator::TrueState() const {
  const mjtNum* qpos = data_->qpos + qpos_adr_;
  const mjtNum* qvel = data_->qvel + qvel_adr_;
  controller::VehicleState s;
  s.q_WB = Eigen::Quaterniond(qpos[3], qpos[4], qpos[5], qpos[6]).normalized();
  s.w_B = Eigen::Vector3d(qvel[3], qvel[4], qvel[5]);
  s.p_W = Eigen::Vector3d(qpos[0], qpos[1], qpos[2]) + s.q_WB * com_B_;
  // Free joint: linear velocity of the body origin in world, angular velocity in body frame.
  s.v_W = Eigen::Vector3d(qvel[0], qvel[1], qvel[2]) + s.q_WB * s.w_B.cross(com_B_);
  return s;
}

bool Simulator::IsVehicleGeom(int g) const {
  int b = model_->geom_bodyid[g];
  while (b > 0 && b != vehicle_body_) b = model_->body_parentid[b];
  return b == vehicle_body_;
}

void Simulator::Step() {
  const double dt = model_->opt.timestep;
  const controller::VehicleState s = TrueState();

  // 1-2. Wind, drag on the air-relative velocity, disturbance force.
  const WindSample wind = wind_->Step(data_->time, dt, s.p_W, s.v_W);
  air_W_ = wind.v_air_W;
  const Eigen::Matrix3d R_WB = s.q_WB.toRotationMatrix();
  applied_force_W_ = DragForce_W(R_WB, s.v_W - air_W_, config_.vehicle) + wind.force_W +
                     extra_force_W_;
  mjtNum* xfrc = data_->xfrc_applied + 6 * vehicle_body_;
  for (int i = 0; i < 3; ++i) {
    xfrc[i] = applied_force_W_[i];
    xfrc[3 + i] = 0.0;
  }

  // 3. Rotor lag, exact first-order step with the up or down time constant.
  for (int i = 0; i < 4; ++i) {
    const double tau = command_[i] >= thrust_[i] ? kRotorTauUp : kRotorTauDown;
    thrust_[i] += (command_[i] - thrust_[i]) * (1.0 - std::exp(-dt / tau));
    data_->ctrl[rotor_actuator_[i]] = thrust_[i];
  }

  // 4. Physics.
  mj_step(model_, data_);

  // 5. Outcomes.
  CheckOutcome();
}

void Simulator::Latch(Outcome outcome, const std::string& detail) {
  if (outcome_ != Outcome::kRunning) return;
  outcome_ = outcome;
  outcome_time_ = data_->time;
  outcome_detail_ = detail;
}

void Simulator::DeclareOutcome(Outcome outcome, const std::string& detail) {
  Latch(outcome, detail);
}

void Simulator::CheckOutcome() {
  if (outcome_ != Outcome::kRunning) return;
  // Contacts found in this step's collision pass (the state at the step's start).
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    const bool v1 = IsVehicleGeom(c.geom1), v2 = IsVehicleGeom(c.geom2);
    if (v1 != v2) {
      const int other = v1 ? c.geom2 : c.geom1;
      const char* name = mj_id2name(model_, mjOBJ_GEOM, other);
      Latch(Outcome::kCrash, std::string("contact with geom ") +
                                 (name ? name : std::to_string(other).c_str()));
      return;
    }
  }
  int warnings = 0;
  for (int w = 0; w < mjNWARNING; ++w) warnings += data_->warning[w].number;
  if (warnings > warnings_seen_) {
    warnings_seen_ = warnings;
    Latch(Outcome::kDiverged, "MuJoCo warning");
    return;
  }
  for (int i = 0; i < model_->nq; ++i) {
    if (!std::isfinite(data_->qpos[i])) return Latch(Outcome::kDiverged, "non-finite qpos");
  }
  for (int i = 0; i < model_->nv; ++i) {
    if (!std::isfinite(data_->qvel[i])) return Latch(Outcome::kDiverged, "non-finite qvel");
  }
  const Eigen::Vector3d p = TrueState().p_W;
  if ((p.array() < world_.bounds_min.array()).any() ||
      (p.array() > world_.bounds_max.array()).any()) {
    return Latch(Outcome::kFlyAway, "left the world's bounds at " + Vec(p));
  }
  if (data_->time >= config_.mission.max_time - 1e-12) {
    Latch(Outcome::kTimeout, "mission.max_time reached");
  }
}

}  // namespace quadloop::sim

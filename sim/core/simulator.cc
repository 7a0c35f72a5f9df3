#include "sim/core/simulator.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/core/drag.h"
#include "sim/core/seed.h"
#include "sim/scenario/config.h"

namespace quadloop::sim {
namespace {

const char* kRotorNames[4] = {"rotor0", "rotor1", "rotor2", "rotor3"};

// Reads a custom numeric of `n` values; returns false if absent.
bool ReadNumeric(const mjModel* m, const char* name, int n, double* out, const std::string& file) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name);
  if (id < 0) return false;
  if (m->numeric_size[id] != n) {
    throw WorldError(file + ": custom numeric " + name + ": " +
                     std::to_string(m->numeric_size[id]) + " values: allowed exactly " +
                     std::to_string(n));
  }
  for (int i = 0; i < n; ++i) out[i] = m->numeric_data[m->numeric_adr[id] + i];
  return true;
}

// MJCF's name of a geom type (mjtGeom order).
std::string GeomTypeName(int type) {
  static const char* kNames[] = {"plane",     "hfield",   "sphere", "capsule",
                                 "ellipsoid", "cylinder", "box",    "mesh"};
  return type >= 0 && type < 8 ? kNames[type] : std::to_string(type);
}

const char* kWorldNumerics[3] = {"quadloop_start", "quadloop_goal", "quadloop_bounds"};

// 1-based line of offset `pos` in `text`.
int LineAt(const std::string& text, std::size_t pos) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

// Blanks `<!--...-->` and `<![CDATA[...]]>` (newlines kept, so offsets and lines stay put).
std::string WithoutComments(std::string text) {
  const std::pair<const char*, const char*> spans[] = {{"<!--", "-->"}, {"<![CDATA[", "]]>"}};
  for (const auto& [open, close] : spans) {
    for (std::size_t p = text.find(open); p != std::string::npos; p = text.find(open, p)) {
      const std::size_t e = text.find(close, p);
      const std::size_t end = e == std::string::npos ? text.size() : e + std::strlen(close);
      for (std::size_t i = p; i < end; ++i) text[i] = text[i] == '\n' ? '\n' : ' ';
      p = end;
    }
  }
  return text;
}

// What MuJoCo cannot say well about a world, checked on its text before it is composed: the root
// element must be <mujoco>, and the world may not <include> files (it is itself included into
// the scenario, so MuJoCo would look for them in the working directory, not beside the world).
// Malformed XML is left to MuJoCo's parser.
void CheckWorldText(const std::string& world_path) {
  std::ifstream in(world_path, std::ios::binary);
  if (!in) throw WorldError("world " + world_path + ": cannot be read");
  std::ostringstream raw;
  raw << in.rdbuf();
  const std::string text = WithoutComments(raw.str());
  const auto is_name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':' ||
           c == '.';
  };
  // Root element: past blanks, <?xml ...?> and <!DOCTYPE ...>.
  std::size_t p = 0;
  while (p < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[p]))) {
      ++p;
    } else if (text.compare(p, 2, "<?") == 0 || text.compare(p, 2, "<!") == 0) {
      const std::size_t e = text.find('>', p);
      p = e == std::string::npos ? text.size() : e + 1;
    } else {
      break;
    }
  }
  if (p < text.size() && text[p] == '<') {
    std::size_t e = p + 1;
    while (e < text.size() && is_name_char(text[e])) ++e;
    const std::string root = text.substr(p + 1, e - p - 1);
    if (!root.empty() && root != "mujoco") {
      throw WorldError("world " + world_path + ": line " + std::to_string(LineAt(text, p)) +
                       ": root element <" + root + ">: allowed <mujoco> (an MJCF file)");
    }
    const std::size_t close = text.find('>', e);
    if (root == "mujoco" && close != std::string::npos && text[close - 1] == '/') {
      throw WorldError("world " + world_path + ": line " + std::to_string(LineAt(text, p)) +
                       ": empty <mujoco/>: allowed a world of at least one static geom");
    }
  }
  for (std::size_t i = text.find("<include"); i != std::string::npos;
       i = text.find("<include", i + 1)) {
    const std::size_t after = i + std::strlen("<include");
    if (after < text.size() && is_name_char(text[after])) continue;  // e.g. <includes>
    const std::size_t close = text.find('>', after);
    const std::string tag = text.substr(i, close == std::string::npos ? 60 : close + 1 - i);
    throw WorldError("world " + world_path + ": line " + std::to_string(LineAt(text, i)) + ": " +
                     tag + ": allowed a self-contained world without <include> (the world is " +
                     "itself included, so MuJoCo would look for the file in the working " +
                     "directory)");
  }
}

// `value` as the text of a double-quoted XML attribute.
std::string XmlAttribute(const std::string& value) {
  std::string out;
  for (const char c : value) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The world and the vehicle composed by a wrapper MJCF in a private VFS that includes both.
ModelPtr LoadComposed(const std::string& world_path, const std::string& model_path) {
  const std::string xml = "<mujoco model=\"quadloop\"><include file=\"" + XmlAttribute(world_path) +
                          "\"/><include file=\"" + XmlAttribute(model_path) + "\"/></mujoco>";
  const VfsPtr vfs = MakeVfs();
  const char* kWrapper = "quadloop_scenario.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kWrapper, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("Simulator: mj_makeEmptyFileVFS failed");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), kWrapper)], xml.data(), xml.size());
  char error[1024] = "";
  ModelPtr model(mj_loadXML(kWrapper, vfs.get(), error, sizeof(error)));
  if (!model) {
    std::string reason = error;
    while (!reason.empty() && std::isspace(static_cast<unsigned char>(reason.back()))) {
      reason.pop_back();
    }
    throw WorldError("world " + world_path + " with model " + model_path +
                     ": MuJoCo could not load them: " + reason);
  }
  return model;
}

// "<type> joint '<name>' of body '<name>'" (ids where unnamed).
std::string JointText(const mjModel* m, int j) {
  static const char* kTypes[] = {"free", "ball", "slide", "hinge"};
  const int type = m->jnt_type[j];
  const int body = m->jnt_bodyid[j];
  const char* joint_name = mj_id2name(m, mjOBJ_JOINT, j);
  const char* body_name = mj_id2name(m, mjOBJ_BODY, body);
  const auto named = [](const char* name, int id) {
    return name ? "'" + std::string(name) + "'" : "#" + std::to_string(id);
  };
  return std::string(type >= 0 && type < 4 ? kTypes[type] : "unknown") + " joint " +
         named(joint_name, j) + " of body " + named(body_name, body);
}

// " (first not a rotor: '<name>')" for the first actuator not named rotor0..3, else "".
std::string ExtraActuatorText(const mjModel* m) {
  for (int a = 0; a < m->nu; ++a) {
    const char* name = mj_id2name(m, mjOBJ_ACTUATOR, a);
    const bool rotor =
        name && std::find_if(std::begin(kRotorNames), std::end(kRotorNames), [&](const char* r) {
                  return std::strcmp(r, name) == 0;
                }) != std::end(kRotorNames);
    if (!rotor) {
      return " (first not a rotor: " +
             (name ? "'" + std::string(name) + "'" : "#" + std::to_string(a)) + ")";
    }
  }
  return "";
}

// Custom numerics named quadloop_* must be ones quadloop reads (a misspelt one would be ignored).
void CheckCustomNumericNames(const mjModel* m, const std::string& world_path) {
  for (int i = 0; i < m->nnumeric; ++i) {
    const char* name = mj_id2name(m, mjOBJ_NUMERIC, i);
    if (name == nullptr || std::strncmp(name, "quadloop_", 9) != 0) continue;
    const bool known = std::find_if(std::begin(kWorldNumerics), std::end(kWorldNumerics),
                                    [&](const char* k) { return std::strcmp(k, name) == 0; }) !=
                       std::end(kWorldNumerics);
    if (!known) {
      throw WorldError(world_path + ": custom numeric " + name +
                       ": unknown: allowed quadloop_start, quadloop_goal, quadloop_bounds");
    }
  }
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

}  // namespace

const char* ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRunning:
      return "running";
    case Outcome::kGoal:
      return "goal";
    case Outcome::kCrash:
      return "crash";
    case Outcome::kFlyAway:
      return "fly_away";
    case Outcome::kDiverged:
      return "diverged";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kStuck:
      return "stuck";
    case Outcome::kGoalUnreachable:
      return "goal_unreachable";
  }
  return "unknown";
}

bool ParseOutcome(const std::string& name, Outcome* outcome) {
  for (Outcome o :
       {Outcome::kRunning, Outcome::kGoal, Outcome::kCrash, Outcome::kFlyAway, Outcome::kDiverged,
        Outcome::kTimeout, Outcome::kStuck, Outcome::kGoalUnreachable}) {
    if (name == ToString(o)) {
      *outcome = o;
      return true;
    }
  }
  return false;
}

Simulator::Simulator(const ScenarioConfig& config) : config_(config) {
  const std::string model_path = ResolveDataPath(config.model, "model");
  const std::string world_path = ResolveDataPath(config.world, "world");
  // The world's text is checked before MuJoCo sees it (MuJoCo's errors there are poor).
  ComposeModel(model_path, world_path);
  // Ids of the vehicle's parts; the world must be static and add no actuators.
  FindVehicle(model_path, world_path);
  ApplyNumerics();
  // The world's start, goal and box, and the mission's start and goal they default.
  const WorldNumericsGiven given = ReadWorldNumerics(world_path);
  ResolveMission(given, world_path);
  CheckWorldHasGeoms(world_path);
  FindRotors(model_path);
  // Mass, inertia and rotor layout come from the model, not the config (one source of truth).
  ExtractVehicleParams(model_path);
  ReadHullRadius(model_path);
  // Start at the mission start at rest, rotors at hover; Reset also makes the wind.
  Reset(start_,
        config.IsGiven("mission.start_velocity") ? config.mission.start_velocity
                                                 : Eigen::Vector3d::Zero(),
        config.mission.start_yaw, true);
}

void Simulator::ComposeModel(const std::string& model_path, const std::string& world_path) {
  CheckWorldText(world_path);
  model_ = LoadComposed(world_path, model_path);
  data_.reset(mj_makeData(model_.get()));
  if (!data_) throw std::runtime_error("Simulator: mj_makeData failed");
}

void Simulator::FindVehicle(const std::string& model_path, const std::string& world_path) {
  // The vehicle: one free joint, the only one; the world must be static.
  vehicle_body_ = mj_name2id(model_.get(), mjOBJ_BODY, "pelican");
  const int root_joint = mj_name2id(model_.get(), mjOBJ_JOINT, "pelican_root");
  lidar_site_ = mj_name2id(model_.get(), mjOBJ_SITE, "lidar");
  if (vehicle_body_ < 0 || root_joint < 0 || model_->jnt_type[root_joint] != mjJNT_FREE) {
    throw WorldError("model " + model_path +
                     ": needs a body 'pelican' with a free joint 'pelican_root'");
  }
  if (model_->njnt != 1) {
    const int j = root_joint == 0 ? 1 : 0;  // the world's first joint
    throw WorldError("world " + world_path + ": has " + std::to_string(model_->njnt - 1) +
                     " joint(s) (first: " + JointText(model_.get(), j) +
                     "): allowed only static geoms (a world may not move)");
  }
  if (model_->nu != 4) {
    throw WorldError("world " + world_path + " with model " + model_path + ": " +
                     std::to_string(model_->nu) + " actuators" + ExtraActuatorText(model_.get()) +
                     ": allowed exactly the 4 rotors");
  }
  CheckCustomNumericNames(model_.get(), world_path);
  qpos_adr_ = model_->jnt_qposadr[root_joint];
  qvel_adr_ = model_->jnt_dofadr[root_joint];
  if (lidar_site_ < 0) throw WorldError("model " + model_path + ": needs a site 'lidar'");
}

void Simulator::ApplyNumerics() {
  model_->opt.timestep = config_.sim.timestep;
  model_->opt.integrator = config_.sim.integrator == Integrator::kRk4 ? mjINT_RK4 : mjINT_EULER;
}

Simulator::WorldNumericsGiven Simulator::ReadWorldNumerics(const std::string& world_path) {
  // World description (custom numerics) and the mission defaults it gives.
  WorldNumericsGiven given;
  double v[6];
  given.start = ReadNumeric(model_.get(), "quadloop_start", 3, v, world_path);
  if (given.start) world_.start = {v[0], v[1], v[2]};
  given.goal = ReadNumeric(model_.get(), "quadloop_goal", 3, v, world_path);
  if (given.goal) world_.goal = {v[0], v[1], v[2]};
  if (ReadNumeric(model_.get(), "quadloop_bounds", 6, v, world_path)) {
    world_.bounds_min = {v[0], v[1], v[2]};
    world_.bounds_max = {v[3], v[4], v[5]};
    if ((world_.bounds_max - world_.bounds_min).minCoeff() <= 0.0) {
      throw WorldError(world_path + ": custom numeric quadloop_bounds: min corner " +
                       Vec(world_.bounds_min) + " not below max corner " + Vec(world_.bounds_max));
    }
  }
  return given;
}

void Simulator::ResolveMission(const WorldNumericsGiven& given, const std::string& world_path) {
  start_ = config_.IsGiven("mission.start") ? config_.mission.start : world_.start;
  goal_ = config_.IsGiven("mission.goal") ? config_.mission.goal : world_.goal;
  CheckInsideBounds(start_, "mission.start", "quadloop_start", given.start, world_path);
  CheckInsideBounds(goal_, "mission.goal", "quadloop_goal", given.goal, world_path);
}

void Simulator::CheckInsideBounds(const Eigen::Vector3d& p, const std::string& key,
                                  const std::string& numeric, bool in_world,
                                  const std::string& world_path) const {
  if ((p.array() > world_.bounds_min.array()).all() &&
      (p.array() < world_.bounds_max.array()).all()) {
    return;
  }
  // A start or goal outside the box is the config's fault if it gave them, else the world's.
  const std::string box = Vec(world_.bounds_min) + " .. " + Vec(world_.bounds_max);
  if (config_.IsGiven(key)) {
    throw ConfigError(config_.source + ": " + key + ": " + Vec(p) +
                      ": allowed inside the world's bounds " + box + " (" + world_path + ")");
  }
  throw WorldError(world_path + ": " +
                   (in_world ? "custom numeric " + numeric
                             : "no custom numeric " + numeric + " (nor " + key + "), default") +
                   ": " + Vec(p) + ": allowed inside the world's bounds " + box);
}

void Simulator::CheckWorldHasGeoms(const std::string& world_path) const {
  int world_geoms = 0;
  for (int g = 0; g < model_->ngeom; ++g) world_geoms += IsVehicleGeom(g) ? 0 : 1;
  if (world_geoms == 0) {
    throw WorldError("world " + world_path +
                     ": no geoms: allowed a world of at least one static geom");
  }
}

void Simulator::FindRotors(const std::string& model_path) {
  // Rotors: thrust actuators on sites rotor0..3, gear (0 0 1 0 0 km).
  for (int i = 0; i < 4; ++i) {
    const int act = mj_name2id(model_.get(), mjOBJ_ACTUATOR, kRotorNames[i]);
    if (act < 0 || model_->actuator_trntype[act] != mjTRN_SITE) {
      throw WorldError("model " + model_path + ": needs a site actuator '" + kRotorNames[i] + "'");
    }
    rotor_actuator_[i] = act;
  }
}

void Simulator::ExtractVehicleParams(const std::string& model_path) {
  // Vehicle parameters from the model at identity attitude: mass, CoM, inertia about the CoM,
  // rotor positions relative to the CoM, thrust range and yaw moment per thrust.
  mj_resetData(model_.get(), data_.get());
  mj_forward(model_.get(), data_.get());
  const mjtNum* body_origin = data_->xpos + 3 * vehicle_body_;
  Eigen::Vector3d com_W(data_->subtree_com + 3 * vehicle_body_);
  com_B_ = com_W - Eigen::Vector3d(body_origin);
  vehicle_.mass_kg = model_->body_subtreemass[vehicle_body_];
  vehicle_.gravity = -model_->opt.gravity[2];
  vehicle_.inertia_B = InertiaAbout(com_W);
  ReadRotors(com_W, model_path);
}

Eigen::Matrix3d Simulator::InertiaAbout(const Eigen::Vector3d& com_W) const {
  // Sum over the vehicle's bodies: each one's rotated principal inertia plus parallel axis.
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
  return inertia;
}

void Simulator::ReadRotors(const Eigen::Vector3d& com_W, const std::string& model_path) {
  // Per rotor: position from the CoM, yaw moment per thrust (gear), and one shared thrust range.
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
}

// Each collision geom's largest horizontal distance from the body origin, from its pose in the
// data of ExtractVehicleParams (model at rest, identity attitude): exact for spheres, capsules and
// boxes (the farthest point of a convex shape is an end sphere or a corner); for a cylinder the
// distance of its farther end centre plus the radius, exact for an upright one and an upper
// bound for a tilted one.
void Simulator::ReadHullRadius(const std::string& model_path) {
  const Eigen::Vector2d origin(data_->xpos[3 * vehicle_body_], data_->xpos[3 * vehicle_body_ + 1]);
  const Eigen::Vector3d origin3(data_->xpos + 3 * vehicle_body_);
  hull_radius_m_ = 0.0;
  body_parts_.clear();
  bool any = false;
  for (int g = 0; g < model_->ngeom; ++g) {
    if (!IsVehicleGeom(g) || (model_->geom_contype[g] == 0 && model_->geom_conaffinity[g] == 0)) {
      continue;
    }
    const Eigen::Vector3d c(data_->geom_xpos + 3 * g);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(data_->geom_xmat +
                                                                           9 * g);
    const mjtNum* size = model_->geom_size + 3 * g;
    const auto horizontal = [&](const Eigen::Vector3d& p) { return (p.head<2>() - origin).norm(); };
    double extent = 0.0;
    planner::BodyPart part;
    part.offset_m = c - origin3;
    switch (model_->geom_type[g]) {
      case mjGEOM_SPHERE:
        extent = horizontal(c) + size[0];
        part.round = true;
        part.half_extents_m = Eigen::Vector3d::Constant(size[0]);
        break;
      case mjGEOM_CAPSULE:
      case mjGEOM_CYLINDER: {
        const Eigen::Vector3d half = size[1] * R.col(2);
        extent = std::max(horizontal(c + half), horizontal(c - half)) + size[0];
        // Upright (as at rest for models/pelican.xml): a vertical cylinder.
        part.round = true;
        part.half_extents_m = Eigen::Vector3d(
            size[0], size[0],
            std::abs(half.z()) + (model_->geom_type[g] == mjGEOM_CAPSULE ? size[0] : 0.0));
        break;
      }
      case mjGEOM_BOX:
        part.half_extents_m = R.cwiseAbs() * Eigen::Vector3d(size[0], size[1], size[2]);
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d local((corner & 1 ? 1 : -1) * size[0],
                                      (corner & 2 ? 1 : -1) * size[1],
                                      (corner & 4 ? 1 : -1) * size[2]);
          extent = std::max(extent, horizontal(c + R * local));
        }
        break;
      default: {
        const char* name = mj_id2name(model_.get(), mjOBJ_GEOM, g);
        throw WorldError("model " + model_path + ": collision geom " +
                         (name ? std::string("'") + name + "'" : "#" + std::to_string(g)) +
                         " of type " + GeomTypeName(model_->geom_type[g]) +
                         ": allowed sphere, capsule, cylinder or box for the vehicle's hull "
                         "radius (or contype=conaffinity=0 for a visual-only geom)");
      }
    }
    hull_radius_m_ = std::max(hull_radius_m_, extent);
    body_parts_.push_back(part);
    any = true;
  }
  if (!any) {
    throw WorldError("model " + model_path +
                     ": the vehicle has no collision geom (contype or conaffinity != 0): allowed a "
                     "vehicle that can touch the world");
  }
}

Simulator::~Simulator() = default;

void Simulator::Reset(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W, double yaw,
                      bool rotors_at_hover) {
  mj_resetData(model_.get(), data_.get());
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
  // A spatial wind (dryden_field) covers the world's box, parameters at the start's altitude.
  wind_ = MakeWindModel(config_.wind, DeriveSeed(config_.seed, kSeedWind),
                        WindDomain{world_.bounds_min, world_.bounds_max, start_.z()});
  air_W_.setZero();
  applied_force_W_.setZero();
  outcome_ = Outcome::kRunning;
  outcome_time_ = 0.0;
  outcome_detail_.clear();
  warnings_seen_ = 0;
  mj_forward(model_.get(), data_.get());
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
  applied_force_W_ =
      DragForce_W(R_WB, s.v_W - air_W_, config_.vehicle) + wind.force_W + extra_force_W_;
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
  mj_step(model_.get(), data_.get());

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
      const char* name = mj_id2name(model_.get(), mjOBJ_GEOM, other);
      Latch(Outcome::kCrash,
            std::string("contact with geom ") + (name ? name : std::to_string(other).c_str()));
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

#pragma once
// ScenarioConfig: everything one scenario YAML holds, one struct per module. Each key is declared
// once: its default in the field, its unit, range and help in Serialize (config/param.h).
// config/default.yaml is generated from them (`quadloop config --defaults`, checked by
// test/sim/config_defaults_test.cc).
#include <Eigen/Core>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "config/param.h"
#include "controller/controller_config.h"
#include "planner/map_config.h"
#include "planner/planner_config.h"
#include "sim/scenario/drag_config.h"
#include "sim/scenario/lidar_config.h"
#include "sim/scenario/loop_config.h"
#include "sim/scenario/render_config.h"
#include "sim/scenario/wind_config.h"

namespace quadloop::sim {

/// `sim.integrator`: MuJoCo's integrator.
enum class Integrator { kEuler, kRk4 };
inline const auto& EnumNames(Integrator) {
  static constexpr config::EnumName<Integrator> kNames[] = {{Integrator::kEuler, "euler"},
                                                            {Integrator::kRk4, "rk4"}};
  return kNames;
}

/// `sim:` physics settings.
struct SimConfig {
  double timestep = 0.001;
  Integrator integrator = Integrator::kEuler;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("timestep", &timestep, {"s", "(0, 0.01]", "physics step"});
    a->Visit("integrator", &integrator, {"", "", "MuJoCo's semi-implicit Euler or RK4"});
  }
  void Validate() const;
};

/// `mission:` where the flight starts and ends. start/goal default to the world's
/// quadloop_start/quadloop_goal numerics when the scenario does not give them.
struct MissionConfig {
  Eigen::Vector3d start{0.0, 0.0, 1.5};
  Eigen::Vector3d goal{10.0, 0.0, 1.5};
  Eigen::Vector3d start_velocity{Eigen::Vector3d::Zero()};
  double start_yaw = 0.0;
  double max_time = 60.0;
  double goal_radius = 0.5;
  double goal_speed = 0.5;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("start", &start,
             {"m", "",
              "[x, y, z] world; default: the world's quadloop_start numeric (corridor: [1, 0, "
              "1.5]); must lie inside the world's bounds",
              true});
    a->Visit("goal", &goal,
             {"m", "",
              "[x, y, z] world; default: the world's quadloop_goal numeric (corridor: [39, 0, "
              "1.5]); must lie inside the world's bounds",
              true});
    a->Visit("start_velocity", &start_velocity,
             {"m/s", "", "world; a moving start (also for `quadloop plan`)"});
    a->Visit("start_yaw", &start_yaw, {"rad", "", "heading at the start"});
    a->Visit("max_time", &max_time, {"s", "(0, 36000]", "the flight times out after this"});
    a->Visit("goal_radius", &goal_radius,
             {"m", "(0, 10]", "goal reached within this distance ..."});
    a->Visit("goal_speed", &goal_speed, {"m/s", "(0, 10]", "... at no more than this speed"});
  }
  void Validate() const;
};

struct ScenarioConfig {
  std::string model = "models/pelican.xml";
  std::string world = "worlds/corridor.xml";
  std::uint64_t seed = 1;
  SimConfig sim;
  MissionConfig mission;
  DragConfig vehicle;
  WindConfig wind;
  LidarConfig lidar;
  SpinningLidarConfig lidar3d;
  controller::ControllerConfig controller;
  planner::PlannerConfig planner;
  planner::MapConfig map;
  LoopConfig loop;
  RenderConfig render;

  /// Dotted key paths that the YAML file or a --set gave explicitly (e.g. "mission.start").
  std::set<std::string> given;
  /// Where the config came from, for messages: the file, or "<defaults>".
  std::string source = "<defaults>";

  bool IsGiven(const std::string& key_path) const { return given.count(key_path) > 0; }

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("model", &model, {"", "", "MJCF of the vehicle (mass, inertia, rotors come from it)"});
    a->Visit("world", &world,
             {"", "", "MJCF of the static world (worlds/empty.xml, single_obstacle.xml, ...)"});
    a->Visit("seed", &seed, {"", "", "base seed of every random part, an integer >= 0"});
    a->Visit("sim", &sim);
    a->Visit("mission", &mission);
    a->Visit("vehicle", &vehicle, {"", "", "drag on the air-relative velocity (sim/core/drag.h)"});
    a->Visit("wind", &wind,
             {"", "",
              "air velocity = mean + gusts + turbulence, plus a direct force (sim/core/wind.h)"});
    a->Visit("lidar", &lidar,
             {"", "", "Hokuyo UTM-30LX-class planar scanner on top (sim/sensors/lidar.h)"});
    a->Visit("lidar3d", &lidar3d,
             {"", "",
              "Velodyne VLP-16-class spinning lidar, used when lidar.model selects it "
              "(sim/sensors/spinning_lidar.h)"});
    a->Visit("controller", &controller,
             {"", "", "PD position loop + SO(3) attitude loop (controller/controller_config.h)"});
    a->Visit("planner", &planner,
             {"", "", "search-based motion planner (planner/planner_config.h)"});
    a->Visit("map", &map, {"", "", "occupancy grid built from the lidar (planner/map_config.h)"});
    a->Visit("loop", &loop,
             {"", "", "receding-horizon navigation loop (sim/scenario/loop_config.h)"});
    a->Visit(
        "render", &render,
        {"", "", "off-screen videos (sim/scenario/render_config.h); used by run --video/--frames"});
  }
  /// Validates every section; throws std::invalid_argument "<section>.<key>: <value>: <allowed>".
  void Validate() const;
};

}  // namespace quadloop::sim

// quadloop bench lidar: the fast lidar scan against one mj_ray per beam, in one run over random
// poses at 1.5 m altitude in a world; prints one JSON object with both costs, their ratio and the
// largest range difference before noise.
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "sim/app/commands.h"
#include "sim/scenario/errors.h"
#include "sim/sensors/lidar.h"
#include "sim/sensors/spinning_lidar.h"

namespace quadloop::app {
namespace {

namespace fs = std::filesystem;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

constexpr const char* kVehicleBody = "quadloop_bench_vehicle";
constexpr const char* kLidarSite = "quadloop_bench_lidar";

// A stand-in for the vehicle: one free body, a hull disc and arms around the sensor, the sensor
// 0.13 m above the body origin (as in models/pelican.xml).
constexpr const char* kVehicleXml = R"(
  <worldbody>
    <body name="quadloop_bench_vehicle" pos="0 0 1.5">
      <freejoint/>
      <geom type="cylinder" size="0.35 0.04" rgba="0.2 0.2 0.25 0.35" mass="1"/>
      <geom type="box" size="0.21 0.012 0.012" pos="0 0 0.13" mass="0.01"/>
      <geom type="box" size="0.012 0.21 0.012" pos="0 0 0.13" mass="0.01"/>
      <geom type="box" size="0.03 0.03 0.04" pos="0 0 0.08" mass="0.27"/>
      <site name="quadloop_bench_lidar" pos="0 0 0.13"/>
    </body>
  </worldbody>)";

std::unique_ptr<mjModel, ModelDeleter> LoadOrThrow(const std::string& path,
                                                   const std::string& what) {
  char error[1024] = "";
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  if (m == nullptr) throw sim::WorldError(what + ": MuJoCo: " + error);
  return m;
}

// World + stand-in vehicle, through an include in a temporary file. MuJoCo 2.2.2 resolves include
// paths relative to the including file (absolute ones too), so the path is made relative to it.
std::unique_ptr<mjModel, ModelDeleter> Compose(const fs::path& world) {
  const fs::path dir =
      fs::temp_directory_path() / ("quadloop_bench_lidar_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path main = dir / "composed.xml";
  {
    std::ofstream out(main);
    out << "<mujoco model=\"quadloop_bench_lidar\">\n  <include file=\""
        << fs::relative(world, dir).string() << "\"/>" << kVehicleXml << "\n</mujoco>\n";
  }
  try {
    auto m = LoadOrThrow(main.string(), "world " + world.string() + " with the bench vehicle");
    fs::remove_all(dir);
    return m;
  } catch (...) {
    fs::remove_all(dir);
    throw;
  }
}

// The xy extent of a world's geom centres (planes excluded); zero when there are none.
struct Extent {
  Eigen::Vector2d lo{Eigen::Vector2d::Zero()};
  Eigen::Vector2d hi{Eigen::Vector2d::Zero()};
};

Extent WorldExtent(const mjModel* world_model) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  std::unique_ptr<mjData, DataDeleter> wd(mj_makeData(world_model));
  mj_kinematics(world_model, wd.get());
  for (int g = 0; g < world_model->ngeom; ++g) {
    if (world_model->geom_type[g] == mjGEOM_PLANE) continue;
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], wd->geom_xpos[3 * g + k]);
      hi[k] = std::max(hi[k], wd->geom_xpos[3 * g + k]);
    }
  }
  if (lo.x() > hi.x()) lo = hi = Eigen::Vector2d::Zero();
  return {lo, hi};
}

// A random pose over the extent at 1.5 m: any heading, roll and pitch up to 10 deg, written to
// the vehicle's free joint (qpos from qadr) and propagated by mj_kinematics.
void PlaceRandomly(const Extent& e, std::mt19937_64* rng, const mjModel* m, mjData* d, int qadr) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double kPi = 3.14159265358979323846;
  const Eigen::Vector3d p(e.lo.x() + (e.hi.x() - e.lo.x()) * u(*rng),
                          e.lo.y() + (e.hi.y() - e.lo.y()) * u(*rng), 1.5);
  const double roll = (2 * u(*rng) - 1) * 10 * kPi / 180;
  const double pitch = (2 * u(*rng) - 1) * 10 * kPi / 180;
  const double yaw = (2 * u(*rng) - 1) * kPi;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  for (int k = 0; k < 3; ++k) d->qpos[qadr + k] = p[k];
  d->qpos[qadr + 3] = q.w();
  d->qpos[qadr + 4] = q.x();
  d->qpos[qadr + 5] = q.y();
  d->qpos[qadr + 6] = q.z();
  mj_kinematics(m, d);
}

// Both scans' costs and how far apart they came out, summed over the scans.
struct ScanComparison {
  double fast_us = 0.0, ray_us = 0.0, max_diff = 0.0;
  long hit_mismatch = 0, geom_mismatch = 0, hits = 0;
};

// One scan with mj_ray per beam, then the fast one, from the current pose (sim::Lidar or
// sim::SpinningLidar).
template <typename Sensor>
void CompareOneScan(Sensor* lidar, mjData* d, ScanComparison* c) {
  using Clock = std::chrono::steady_clock;
  sim::LidarScan fast, ref;
  const auto t0 = Clock::now();
  lidar->ScanWithMjRay(d, &ref);
  const auto t1 = Clock::now();
  lidar->Scan(d, &fast);
  const auto t2 = Clock::now();
  c->ray_us += std::chrono::duration<double, std::micro>(t1 - t0).count();
  c->fast_us += std::chrono::duration<double, std::micro>(t2 - t1).count();
  for (std::size_t i = 0; i < fast.beams.size(); ++i) {
    c->max_diff =
        std::max(c->max_diff, std::abs(fast.beams[i].range_true - ref.beams[i].range_true));
    c->hit_mismatch += fast.beams[i].hit != ref.beams[i].hit;
    c->geom_mismatch += fast.beams[i].geom_id != ref.beams[i].geom_id;
    c->hits += ref.beams[i].hit;
  }
}

// `scans` random poses over the world's extent, both scans at each.
template <typename Sensor, typename Config>
ScanComparison CompareScans(const fs::path& world, const Extent& extent, const Config& config,
                            int scans, std::uint64_t seed) {
  auto model = Compose(world);
  mjModel* m = model.get();
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(m));
  mjData* d = data.get();
  const int vehicle = mj_name2id(m, mjOBJ_BODY, kVehicleBody);
  const int site = mj_name2id(m, mjOBJ_SITE, kLidarSite);
  const int qadr = m->jnt_qposadr[m->body_jntadr[vehicle]];
  Sensor lidar(m, config, site, vehicle, seed);
  std::mt19937_64 rng(seed);
  ScanComparison c;
  for (int s = 0; s < scans; ++s) {
    PlaceRandomly(extent, &rng, m, d, qadr);
    CompareOneScan(&lidar, d, &c);
  }
  return c;
}

nlohmann::ordered_json Row(int beams, int scans, const ScanComparison& c) {
  nlohmann::ordered_json out;
  out["beams"] = beams;
  out["scans"] = scans;
  out["mj_ray_us_per_scan"] = c.ray_us / scans;
  out["fast_us_per_scan"] = c.fast_us / scans;
  out["speedup"] = c.ray_us / std::max(c.fast_us, 1e-9);
  out["max_abs_range_diff_m"] = c.max_diff;
  out["hit_mismatches"] = c.hit_mismatch;
  out["geom_mismatches"] = c.geom_mismatch;
  out["hit_fraction"] = static_cast<double>(c.hits) / (static_cast<double>(scans) * beams);
  return out;
}

// The planar lidar's row at the top level (as before the 3-D lidar), the VLP-16's under "vlp16".
void PrintResult(const std::string& world_arg, int geoms, std::uint64_t seed,
                 const nlohmann::ordered_json& planar, const nlohmann::ordered_json& vlp16) {
  nlohmann::ordered_json out;
  out["world"] = world_arg;
  out["geoms"] = geoms;
  for (const auto& [key, value] : planar.items()) out[key] = value;
  out["altitude_m"] = 1.5;
  out["seed"] = seed;
  out["vlp16"] = vlp16;
  std::cout << out.dump() << std::endl;
}

void Run(const std::string& world_arg, int scans, int scans_3d, std::uint64_t seed) {
  if (scans < 1) throw sim::UserError("--scans: " + std::to_string(scans) + ": allowed >= 1");
  if (scans_3d < 1) {
    throw sim::UserError("--scans-3d: " + std::to_string(scans_3d) + ": allowed >= 1");
  }
  fs::path world(world_arg);
  if (!fs::exists(world)) throw sim::WorldError("--world " + world_arg + ": no such file");
  world = fs::absolute(world);
  // the world alone first: its own errors, its geom count and extent
  auto world_model = LoadOrThrow(world.string(), "--world " + world_arg);
  const Extent extent = WorldExtent(world_model.get());
  const sim::LidarConfig config;
  const ScanComparison c = CompareScans<sim::Lidar>(world, extent, config, scans, seed);
  const sim::SpinningLidarConfig config_3d;  // VLP-16 defaults
  const ScanComparison c3 =
      CompareScans<sim::SpinningLidar>(world, extent, config_3d, scans_3d, seed);
  PrintResult(world_arg, world_model->ngeom, seed, Row(config.beams, scans, c),
              Row(config_3d.channels * config_3d.azimuth_beams(), scans_3d, c3));
}

std::string DefaultWorld() {
  const std::string relative = "worlds/forest.xml";
  if (fs::exists(relative)) return relative;
  return std::string(QUADLOOP_SOURCE_DIR) + "/" + relative;
}

}  // namespace

void RegisterBenchLidarCommand(CLI::App& bench) {
  struct Options {
    std::string world = DefaultWorld();
    int scans = 200;
    int scans_3d = 10;
    std::uint64_t seed = 1;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = bench.add_subcommand(
      "lidar",
      "Fast lidar scan vs one mj_ray per beam, planar lidar and (\"vlp16\") the VLP-16 spinning "
      "lidar: cost per scan, speed-up, max range difference before noise (JSON)");
  cmd->add_option("--world", opts->world, "MJCF world file (the vehicle is a stand-in free body)")
      ->capture_default_str();
  cmd->add_option("--scans", opts->scans, "Number of scans (random poses at 1.5 m altitude)")
      ->capture_default_str();
  cmd->add_option("--scans-3d", opts->scans_3d,
                  "Number of VLP-16 scans (16 x 1800 beams each; the \"vlp16\" row)")
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the poses and the range noise")
      ->capture_default_str();
  cmd->callback([opts] { Run(opts->world, opts->scans, opts->scans_3d, opts->seed); });
}

}  // namespace quadloop::app

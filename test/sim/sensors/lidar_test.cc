// Tests of sim::Lidar: analytic ranges, agreement of the fast scan with one-mj_ray-per-beam,
// own-body exclusion, tilt, no-return flags, noise statistics and determinism.
#include "sim/sensors/lidar.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Compiles an inline MJCF string through MuJoCo's virtual file system.
ModelPtr LoadXml(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "lidar_test_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) return nullptr;
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  ModelPtr m(mj_loadXML(name, vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  EXPECT_NE(m, nullptr) << error << "\n" << xml.substr(0, 2000);
  return m;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A vehicle of three bodies whose geoms surround the sensor: a sphere and a box containing it, a
// ring around it in the scan plane, an arm through the plane and a child body ahead of it. The
// sensor (site `lidar`) sits 0.1 m above the root body's origin.
std::string VehicleXml(double z = 1.5) {
  std::ostringstream s;
  s << R"(<body name="vehicle" pos="0 0 )" << z << R"(">
      <freejoint/>
      <geom name="v_hull" type="cylinder" size="0.35 0.04" rgba="0.2 0.2 0.2 0.35" mass="1"/>
      <geom name="v_shell" type="sphere" size="0.25" pos="0 0 0.1" mass="0.01"/>
      <geom name="v_arm" type="capsule" fromto="-0.3 0 0.1 0.3 0 0.1" size="0.02" mass="0.01"/>
      <body name="v_lidar" pos="0 0 0.1">
        <geom name="v_case" type="box" size="0.03 0.03 0.04" mass="0.01"/>
        <geom name="v_ring" type="cylinder" size="0.15 0.01" mass="0.01"/>
        <site name="lidar"/>
        <body name="v_tip" pos="0.2 0 0">
          <geom name="v_tip" type="sphere" size="0.05" mass="0.01"/>
        </body>
      </body>
    </body>)";
  return s.str();
}

std::string Wrap(const std::string& worldbody, const std::string& extra = "") {
  return "<mujoco model=\"lidar_test\">\n" + extra + "\n<worldbody>\n" + worldbody +
         "\n</worldbody>\n</mujoco>\n";
}

LidarConfig NoiseFree() {
  LidarConfig c;
  c.noise_sigma_near = 0.0;
  c.noise_sigma_far = 0.0;
  return c;
}

// Fails a test on any MuJoCo warning, as MuJoCo's own tests do.
std::vector<std::string>* g_warnings = nullptr;
void RecordWarning(const char* msg) {
  if (g_warnings != nullptr) g_warnings->push_back(msg);
}

class LidarTest : public ::testing::Test {
 protected:
  void SetUp() override {
    g_warnings = &warnings_;
    previous_ = mju_user_warning;
    mju_user_warning = RecordWarning;
  }
  void TearDown() override {
    mju_user_warning = previous_;
    g_warnings = nullptr;
    for (const std::string& w : warnings_) ADD_FAILURE() << "MuJoCo warning: " << w;
    if (d_ != nullptr) {
      for (int i = 0; i < mjNWARNING; ++i) EXPECT_EQ(d_->warning[i].number, 0) << "warning " << i;
    }
  }

  // Loads xml (which must contain VehicleXml()) and builds a lidar on site `lidar`.
  void Build(const std::string& xml, const LidarConfig& config = NoiseFree(),
             std::uint64_t seed = 1) {
    lidar_.reset();
    d_.reset();
    m_ = LoadXml(xml);
    ASSERT_NE(m_, nullptr);
    d_.reset(mj_makeData(m_.get()));
    vehicle_ = mj_name2id(m_.get(), mjOBJ_BODY, "vehicle");
    const int site = mj_name2id(m_.get(), mjOBJ_SITE, "lidar");
    ASSERT_GT(vehicle_, 0);
    ASSERT_GE(site, 0);
    lidar_ = std::make_unique<Lidar>(m_.get(), config, site, vehicle_, seed);
    mj_kinematics(m_.get(), d_.get());
  }

  // Places the vehicle's root body at p with body-to-world rotation q (w, x, y, z).
  void Pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    const int adr = m_->jnt_qposadr[m_->body_jntadr[vehicle_]];
    for (int k = 0; k < 3; ++k) d_->qpos[adr + k] = p[k];
    d_->qpos[adr + 3] = q.w();
    d_->qpos[adr + 4] = q.x();
    d_->qpos[adr + 5] = q.y();
    d_->qpos[adr + 6] = q.z();
    // positions of bodies, geoms and sites: all a scan reads
    mj_kinematics(m_.get(), d_.get());
  }

  // Compares the fast scan with the mj_ray scan at the current pose; returns the hit count.
  int ExpectScansAgree(const std::string& what) {
    LidarScan fast, ref;
    lidar_->Scan(d_.get(), &fast);
    lidar_->ScanWithMjRay(d_.get(), &ref);
    int hits = 0;
    for (std::size_t i = 0; i < fast.beams.size(); ++i) {
      const LidarBeam& a = fast.beams[i];
      const LidarBeam& b = ref.beams[i];
      EXPECT_NEAR(a.range_true, b.range_true, 1e-9) << what << " beam " << i;
      EXPECT_EQ(a.hit, b.hit) << what << " beam " << i;
      EXPECT_EQ(a.geom_id, b.geom_id) << what << " beam " << i;
      EXPECT_FALSE(lidar_->IsVehicleGeom(a.geom_id)) << what << " beam " << i;
      if (::testing::Test::HasFailure()) return hits;  // one bad pose is enough to read
      hits += a.hit;
    }
    return hits;
  }

  ModelPtr m_;
  DataPtr d_;
  int vehicle_ = -1;
  std::unique_ptr<Lidar> lidar_;
  std::vector<std::string> warnings_;
  void (*previous_)(const char*) = nullptr;
};

Eigen::Quaterniond Rpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

// ---------------------------------------------------------------------------------------------
TEST(LidarConfigTest, DefaultsAreTheUtm30lxAndValid) {
  LidarConfig c;
  EXPECT_EQ(c.rate_hz, 40.0);
  EXPECT_EQ(c.fov_deg, 270.0);
  EXPECT_EQ(c.beams, 1081);
  EXPECT_EQ(c.range_min, 0.1);
  EXPECT_EQ(c.range_max, 30.0);
  EXPECT_EQ(c.noise_sigma_near, 0.01);
  EXPECT_EQ(c.noise_sigma_far, 0.03);
  EXPECT_EQ(c.noise_switch_range, 10.0);
  EXPECT_TRUE(c.enabled);
  EXPECT_NO_THROW(c.Validate());
}

TEST(LidarConfigTest, ValidateNamesKeyValueAndRange) {
  auto message = [](LidarConfig c) {
    try {
      c.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  LidarConfig c;
  c.beams = 0;
  EXPECT_EQ(message(c), "beams: 0: allowed [1, 100000]");
  c = LidarConfig();
  c.rate_hz = -1;
  EXPECT_EQ(message(c), "rate_hz: -1: allowed (0, 1000]");
  c = LidarConfig();
  c.range_min = 40;
  EXPECT_EQ(message(c), "range_min: 40: allowed [0, range_max)");
  c = LidarConfig();
  c.fov_deg = 400;
  EXPECT_EQ(message(c), "fov_deg: 400: allowed (0, 360]");
  c = LidarConfig();
  c.noise_sigma_far = -0.1;
  EXPECT_EQ(message(c), "noise_sigma_far: -0.1: allowed [0, 1]");
}

TEST_F(LidarTest, ConstructorRejectsBadIds) {
  Build(Wrap(VehicleXml()));
  EXPECT_THROW(Lidar(m_.get(), LidarConfig(), m_->nsite, vehicle_, 1), std::invalid_argument);
  EXPECT_THROW(Lidar(m_.get(), LidarConfig(), 0, 0, 1), std::invalid_argument);
  LidarConfig bad;
  bad.beams = -3;
  EXPECT_THROW(Lidar(m_.get(), bad, 0, vehicle_, 1), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Sensor at the centre of a rectangular room: every beam ends on a wall at the analytic range.
TEST_F(LidarTest, RoomRangesAreAnalytic) {
  const double hx = 4.0, hy = 3.0;  // inner half sizes
  std::ostringstream w;
  w << "<geom type=\"box\" pos=\"" << hx + 0.5 << " 0 1.6\" size=\"0.5 10 5\"/>\n"
    << "<geom type=\"box\" pos=\"" << -hx - 0.5 << " 0 1.6\" size=\"0.5 10 5\"/>\n"
    << "<geom type=\"box\" pos=\"0 " << hy + 0.5 << " 1.6\" size=\"10 0.5 5\"/>\n"
    << "<geom type=\"box\" pos=\"0 " << -hy - 0.5 << " 1.6\" size=\"10 0.5 5\"/>\n"
    << VehicleXml();
  Build(Wrap(w.str()));
  LidarScan fast, ref;
  for (double yaw : {0.0, 0.3, -2.0}) {
    Pose(Eigen::Vector3d(0, 0, 1.5), Rpy(0, 0, yaw));
    lidar_->Scan(d_.get(), &fast);
    lidar_->ScanWithMjRay(d_.get(), &ref);
    ASSERT_EQ(fast.beams.size(), 1081u);
    EXPECT_NEAR(fast.p_WS.z(), 1.6, 1e-12);
    for (std::size_t i = 0; i < fast.beams.size(); ++i) {
      const double world_angle = fast.beams[i].angle + yaw;
      const double c = std::abs(std::cos(world_angle)), s = std::abs(std::sin(world_angle));
      const double expected = std::min(c > 1e-12 ? hx / c : 1e9, s > 1e-12 ? hy / s : 1e9);
      EXPECT_NEAR(fast.beams[i].range_true, expected, 1e-9) << "yaw " << yaw << " beam " << i;
      EXPECT_NEAR(ref.beams[i].range_true, expected, 1e-9) << "yaw " << yaw << " beam " << i;
      EXPECT_TRUE(fast.beams[i].hit);
      EXPECT_EQ(fast.beams[i].range, fast.beams[i].range_true);  // noise-free config
      EXPECT_NEAR((fast.beams[i].point_W - fast.p_WS).norm(), expected, 1e-9);
    }
    EXPECT_EQ(fast.num_hits, 1081);
  }
}

// A cylinder of radius 0.5 at 3 m ahead: range 3 cos(a) - sqrt(r^2 - 9 sin^2(a)) where the beam
// meets it, no return elsewhere.
TEST_F(LidarTest, CylinderRangesAreAnalytic) {
  Build(Wrap("<geom name=\"post\" type=\"cylinder\" pos=\"3 0 1.6\" size=\"0.5 3\"/>\n" +
             VehicleXml()));
  const int post = mj_name2id(m_.get(), mjOBJ_GEOM, "post");
  LidarScan scan;
  lidar_->Scan(d_.get(), &scan);
  int hits = 0;
  for (const LidarBeam& beam : scan.beams) {
    const double a = beam.angle, r = 0.5, dist = 3.0;
    const double disc = r * r - dist * dist * std::sin(a) * std::sin(a);
    if (disc > 1e-9 && std::cos(a) > 0) {
      ++hits;
      EXPECT_TRUE(beam.hit) << beam.angle;
      EXPECT_EQ(beam.geom_id, post);
      EXPECT_NEAR(beam.range_true, dist * std::cos(a) - std::sqrt(disc), 1e-9) << beam.angle;
    } else if (disc < -1e-9) {
      EXPECT_FALSE(beam.hit) << beam.angle;
    }
  }
  // asin(0.5 / 3) = 9.59 deg each side at 0.25 deg spacing
  EXPECT_EQ(hits, 77);
  EXPECT_EQ(scan.num_hits, 77);
}

// ---------------------------------------------------------------------------------------------
// A forest-like world of every primitive type, including invisible geoms (alpha 0, material
// alpha 0: mj_ray skips them), other geom groups, a finite tilted plane, an infinite ground,
// geoms on a free body, a mocap body and a static child body.
std::string RandomWorldXml(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double a, double b) { return a + (b - a) * u(rng); };
  const char* types[] = {"sphere", "capsule", "cylinder", "box", "ellipsoid"};
  std::ostringstream w;
  w << "<geom name=\"ground\" type=\"plane\" size=\"0 0 1\"/>\n"
    << "<geom name=\"wall_plane\" type=\"plane\" pos=\"9 0 1.5\" size=\"3 2 0.1\" "
       "euler=\"0 -90 0\"/>\n";
  for (int i = 0; i < n; ++i) {
    const char* type = types[static_cast<int>(U(0, 5)) % 5];
    const double big = u(rng) < 0.1 ? 4.0 : 1.0;
    w << "<geom type=\"" << type << "\" size=\"" << U(0.05, 0.8) * big << " " << U(0.05, 1.2) << " "
      << U(0.05, 1.2) << "\" pos=\"" << U(-10, 10) << " " << U(-10, 10) << " " << U(0.0, 3.0)
      << "\" euler=\"" << U(-180, 180) << " " << U(-180, 180) << " " << U(-180, 180) << "\"";
    const double r = u(rng);
    if (r < 0.05) {
      w << " rgba=\"1 0 0 0\"";
    } else if (r < 0.10) {
      w << " material=\"glass\"";
    } else if (r < 0.15) {
      w << " material=\"paint\"";
    } else if (r < 0.25) {
      w << " group=\"" << static_cast<int>(U(1, 6)) << "\"";
    }
    w << "/>\n";
  }
  w << "<body name=\"crate\" pos=\"2 2 1.5\"><freejoint/>"
       "<geom type=\"box\" size=\"0.4 0.3 0.5\" euler=\"10 20 30\"/></body>\n"
    << "<body name=\"drone\" mocap=\"true\" pos=\"-2 1 1.6\">"
       "<geom type=\"sphere\" size=\"0.3\"/><geom type=\"capsule\" size=\"0.1 0.6\" "
       "euler=\"90 0 0\"/></body>\n"
    << "<body name=\"hut\" pos=\"-4 -4 0\"><geom type=\"box\" size=\"1 1 2\" pos=\"0 0 1\"/>"
       "</body>\n"
    << VehicleXml();
  return Wrap(w.str(),
              "<asset><material name=\"glass\" rgba=\"1 1 1 0\"/>"
              "<material name=\"paint\" rgba=\"0 0 1 1\"/></asset>");
}

// Random poses: positions in the world, some inside geoms; roll and pitch up to 60 deg.
TEST_F(LidarTest, FastScanEqualsMjRayInRandomWorlds) {
  int beams = 0, hits = 0;
  for (std::uint64_t world_seed = 1; world_seed <= 4; ++world_seed) {
    Build(RandomWorldXml(world_seed, 200));
    std::mt19937_64 rng(100 + world_seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int pose = 0; pose < 40; ++pose) {
      Eigen::Vector3d p(10 * u(rng), 10 * u(rng), 1.5 + 1.2 * u(rng));
      if (pose % 8 == 0) {
        // the sensor inside (or at the surface of) a world geom
        const int g = 2 + static_cast<int>((u(rng) + 1) * 0.5 * 199);
        for (int k = 0; k < 3; ++k) p[k] = d_->geom_xpos[3 * g + k];
        p.z() -= 0.1;
      }
      const Eigen::Quaterniond q = Rpy(u(rng) * kPi / 3, u(rng) * kPi / 3, u(rng) * kPi);
      Pose(p, q);
      hits +=
          ExpectScansAgree("world " + std::to_string(world_seed) + " pose " + std::to_string(pose));
      beams += lidar_->config().beams;
      if (HasFailure()) return;
    }
  }
  // enough beams end on something for the comparison to mean anything
  EXPECT_GT(hits, beams / 4) << hits << " of " << beams;
}

// Other scan patterns: a full circle (first and last beam coincide), a narrow fan, one beam.
TEST_F(LidarTest, FastScanEqualsMjRayForOtherFieldsOfView) {
  for (const auto& [fov, beams] :
       {std::pair{360.0, 720}, std::pair{30.0, 101}, std::pair{359.0, 37}, std::pair{90.0, 1}}) {
    LidarConfig config = NoiseFree();
    config.fov_deg = fov;
    config.beams = beams;
    config.range_max = 12.0;
    Build(RandomWorldXml(9, 200), config);
    std::mt19937_64 rng(beams);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int hits = 0;
    for (int pose = 0; pose < 40; ++pose) {
      Pose(Eigen::Vector3d(10 * u(rng), 10 * u(rng), 1.5 + u(rng)),
           Rpy(u(rng) * kPi / 4, u(rng) * kPi / 4, u(rng) * kPi));
      hits += ExpectScansAgree("fov " + std::to_string(fov) + " pose " + std::to_string(pose));
      if (HasFailure()) return;
    }
    EXPECT_GT(hits, 0);
  }
}

// Geoms close behind and around the sensor, swept through every yaw: each crosses the +-135 deg
// edges of the field of view and the +-180 deg wrap of atan2.
TEST_F(LidarTest, FastScanEqualsMjRayAcrossTheWrapAngle) {
  Build(
      Wrap("<geom type=\"sphere\" pos=\"-1 0 1.6\" size=\"0.8\"/>\n"
           "<geom type=\"box\" pos=\"0.6 -0.6 1.6\" size=\"0.1 0.4 0.3\" euler=\"0 0 20\"/>\n"
           "<geom type=\"capsule\" fromto=\"-3 -3 1.6 -3 3 1.6\" size=\"0.2\"/>\n"
           "<geom type=\"cylinder\" pos=\"0 0.5 1.6\" size=\"0.1 1\"/>\n"
           "<geom type=\"ellipsoid\" pos=\"0 0 1.6\" size=\"6 7 0.5\"/>\n" +
           VehicleXml()));
  for (int deg = -180; deg < 180; ++deg) {
    Pose(Eigen::Vector3d(0, 0, 1.5), Rpy(0, 0, deg * kPi / 180));
    EXPECT_EQ(ExpectScansAgree("yaw " + std::to_string(deg)), 1081);
    if (HasFailure()) return;
  }
}

// lidar.yaw_offset_deg turns the fan about the sensor's z axis: beam i lies at offset - fov/2 +
// fov i / (n - 1) from sensor +x, a box to the left is seen and one ahead is not, and the fast
// scan still equals mj_ray's (the culling's fan starts at the offset), also past the +-180 deg
// wrap and for a single beam.
TEST_F(LidarTest, YawOffsetTurnsTheFieldOfView) {
  LidarConfig config = NoiseFree();
  config.fov_deg = 60.0;
  config.beams = 61;
  config.yaw_offset_deg = 90.0;
  Build(Wrap("<geom name=\"ahead\" type=\"box\" pos=\"3 0 1.6\" size=\"0.2 1 1\"/>\n"
             "<geom name=\"left\" type=\"box\" pos=\"0 4 1.6\" size=\"1 0.2 1\"/>\n" +
             VehicleXml()),
        config);
  Pose(Eigen::Vector3d(0, 0, 1.5), Rpy(0, 0, 0));
  LidarScan scan;
  lidar_->Scan(d_.get(), &scan);
  ASSERT_EQ(scan.beams.size(), 61u);
  const int left = mj_name2id(m_.get(), mjOBJ_GEOM, "left");
  for (int i = 0; i < 61; ++i) {
    const LidarBeam& b = scan.beams[i];
    const double angle = (60.0 + i) * kPi / 180.0;  // 90 - 30 + i degrees
    EXPECT_NEAR(b.angle, angle, 1e-12) << i;
    EXPECT_NEAR(b.dir_W.x(), std::cos(angle), 1e-12) << i;
    EXPECT_NEAR(b.dir_W.y(), std::sin(angle), 1e-12) << i;
  }
  // The beam straight to the left ends on the box 3.8 m away; nothing sees the box ahead.
  EXPECT_TRUE(scan.beams[30].hit);
  EXPECT_EQ(scan.beams[30].geom_id, left);
  EXPECT_NEAR(scan.beams[30].range_true, 3.8, 1e-9);
  const int ahead = mj_name2id(m_.get(), mjOBJ_GEOM, "ahead");
  for (const LidarBeam& b : scan.beams) EXPECT_NE(b.geom_id, ahead);
  // The same geoms seen through the pruned and the reference scan, at any heading and offset.
  for (const auto& [offset, fov, beams] :
       {std::tuple{90.0, 60.0, 61}, std::tuple{-150.0, 120.0, 241}, std::tuple{180.0, 90.0, 91},
        std::tuple{45.0, 10.0, 1}}) {
    config.yaw_offset_deg = offset;
    config.fov_deg = fov;
    config.beams = beams;
    Build(RandomWorldXml(3, 200), config);
    int hits = 0;
    for (int deg = -180; deg < 180; deg += 15) {
      Pose(Eigen::Vector3d(0.5, -0.5, 1.5), Rpy(0.1, -0.05, deg * kPi / 180));
      hits += ExpectScansAgree("offset " + std::to_string(offset) + " yaw " + std::to_string(deg));
      if (HasFailure()) return;
    }
    EXPECT_GT(hits, 0) << offset;
  }
}

TEST_F(LidarTest, FastScanEqualsMjRayInForestWorld) {
  const std::string path = std::string(QUADLOOP_SOURCE_DIR) + "/worlds/forest.xml";
  std::string xml = ReadFile(path);
  ASSERT_FALSE(xml.empty()) << path;
  const std::size_t end = xml.rfind("</worldbody>");
  ASSERT_NE(end, std::string::npos);
  xml.insert(end, VehicleXml() + "\n");
  Build(xml);
  EXPECT_GE(m_->ngeom, 200);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int beams = 0, hits = 0;
  for (int pose = 0; pose < 60; ++pose) {
    Pose(Eigen::Vector3d(20 * u(rng), 20 * u(rng), 1.5),
         Rpy(0.3 * u(rng), 0.3 * u(rng), kPi * u(rng)));
    hits += ExpectScansAgree("forest pose " + std::to_string(pose));
    beams += 1081;
    if (HasFailure()) return;
  }
  EXPECT_GT(hits, beams / 4);
}

// The lead's vehicle model (one free body with a child `lidar` body) in the forest.
TEST_F(LidarTest, FastScanEqualsMjRayWithPelicanModel) {
  const std::string dir = std::string(QUADLOOP_SOURCE_DIR);
  std::string vehicle = ReadFile(dir + "/models/pelican.xml");
  if (vehicle.empty()) GTEST_SKIP() << "models/pelican.xml not there";
  // Compose through includes in a temporary file, paths relative to it (MuJoCo 2.2.2 resolves
  // include files relative to the main file, even absolute ones).
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() /
                                    ("quadloop_lidar_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  const std::filesystem::path main = tmp / "composed.xml";
  {
    std::ofstream out(main);
    out << "<mujoco model=\"composed\">\n  <include file=\""
        << std::filesystem::relative(dir + "/models/pelican.xml", tmp).string()
        << "\"/>\n  <include file=\""
        << std::filesystem::relative(dir + "/worlds/forest.xml", tmp).string()
        << "\"/>\n</mujoco>\n";
  }
  char error[1000] = "";
  m_.reset(mj_loadXML(main.string().c_str(), nullptr, error, sizeof(error)));
  std::filesystem::remove_all(tmp);
  ASSERT_NE(m_, nullptr) << error;
  d_.reset(mj_makeData(m_.get()));
  vehicle_ = mj_name2id(m_.get(), mjOBJ_BODY, "pelican");
  const int site = mj_name2id(m_.get(), mjOBJ_SITE, "lidar");
  ASSERT_GT(vehicle_, 0);
  ASSERT_GE(site, 0);
  lidar_ = std::make_unique<Lidar>(m_.get(), NoiseFree(), site, vehicle_, 1);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int pose = 0; pose < 30; ++pose) {
    Pose(Eigen::Vector3d(20 * u(rng), 20 * u(rng), 1.5),
         Rpy(0.3 * u(rng), 0.3 * u(rng), kPi * u(rng)));
    ExpectScansAgree("pelican pose " + std::to_string(pose));
    if (HasFailure()) return;
  }
}

// Coincident surfaces: mj_ray keeps the lower geom id (strict comparison in id order); so must
// the fast scan.
TEST_F(LidarTest, TiesGoToTheLowerGeomIdAsInMjRay) {
  Build(
      Wrap("<geom name=\"first\" type=\"box\" pos=\"3 0 1.6\" size=\"0.5 2 1\"/>\n"
           "<geom name=\"second\" type=\"box\" pos=\"3 0 1.6\" size=\"0.5 2 1\"/>\n" +
           VehicleXml()));
  const int first = mj_name2id(m_.get(), mjOBJ_GEOM, "first");
  EXPECT_GT(ExpectScansAgree("coincident boxes"), 100);
  LidarScan scan;
  lidar_->Scan(d_.get(), &scan);
  EXPECT_EQ(scan.beams[540].geom_id, first);
  EXPECT_NEAR(scan.beams[540].range_true, 2.5, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// With nothing but the vehicle, every beam starts inside vehicle geoms and nothing is hit; mj_ray
// without the exclusion would hit them.
TEST_F(LidarTest, OwnBodyIsNeverHit) {
  Build(Wrap(VehicleXml() + "\n<geom type=\"box\" pos=\"6 0 1.6\" size=\"0.5 10 3\"/>"));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int pose = 0; pose < 50; ++pose) {
    Pose(Eigen::Vector3d(u(rng), u(rng), 1.5), Rpy(u(rng), u(rng), kPi * u(rng)));
    LidarScan fast, ref;
    lidar_->Scan(d_.get(), &fast);
    lidar_->ScanWithMjRay(d_.get(), &ref);
    for (std::size_t i = 0; i < fast.beams.size(); ++i) {
      EXPECT_FALSE(lidar_->IsVehicleGeom(fast.beams[i].geom_id));
      EXPECT_FALSE(lidar_->IsVehicleGeom(ref.beams[i].geom_id));
      EXPECT_EQ(fast.beams[i].geom_id, ref.beams[i].geom_id);
      // any hit is on the wall, at least 4.5 m away
      if (fast.beams[i].hit) {
        EXPECT_GT(fast.beams[i].range_true, 4.0);
      }
    }
    // the vehicle is there to be excluded: an unexcluded ray hits it right at the sensor
    int geom = -1;
    const double t = mj_ray(m_.get(), d_.get(), d_->site_xpos + 3 * lidar_->site_id(),
                            fast.beams[540].dir_W.data(), nullptr, 1, -1, &geom);
    EXPECT_TRUE(lidar_->IsVehicleGeom(geom));
    EXPECT_LT(t, 0.5);
  }
}

// ---------------------------------------------------------------------------------------------
// A pitched (nose-down) sensor at height h sees the floor at h / (cos(a) sin(pitch)) on beam a;
// a rolled one at h / (sin(a) sin(roll)).
TEST_F(LidarTest, TiltingTheBodyTiltsTheBeams) {
  Build(Wrap("<geom type=\"plane\" size=\"0 0 1\"/>\n" + VehicleXml()));
  for (double pitch : {0.1, 0.3, 0.7}) {
    Pose(Eigen::Vector3d(1, 2, 1.5), Rpy(0, pitch, 0.4));
    LidarScan scan;
    lidar_->Scan(d_.get(), &scan);
    const double h = scan.p_WS.z();
    EXPECT_NEAR(h, 1.5 + 0.1 * std::cos(pitch), 1e-12);
    int hits = 0;
    for (const LidarBeam& beam : scan.beams) {
      const double down = std::cos(beam.angle) * std::sin(pitch);
      const double expected = down > 0 ? h / down : 1e9;
      if (expected <= 30.0 - 1e-6) {
        ++hits;
        EXPECT_TRUE(beam.hit) << beam.angle;
        EXPECT_NEAR(beam.range_true, expected, 1e-9) << "pitch " << pitch << " " << beam.angle;
        EXPECT_NEAR(beam.point_W.z(), 0.0, 1e-9);
      } else if (expected > 30.0 + 1e-6) {
        EXPECT_FALSE(beam.hit) << beam.angle;
      }
    }
    EXPECT_GT(hits, 100);
    // straight ahead
    EXPECT_NEAR(scan.beams[540].range_true, h / std::sin(pitch), 1e-9);
  }
  const double roll = 0.5;
  Pose(Eigen::Vector3d(0, 0, 1.5), Rpy(roll, 0, 0));
  LidarScan scan;
  lidar_->Scan(d_.get(), &scan);
  const double h = scan.p_WS.z();
  // rolled by +roll about x, beam -90 deg (right, index 180) points down, +90 deg up
  EXPECT_NEAR(scan.beams[180].angle, -kPi / 2, 1e-12);
  EXPECT_NEAR(scan.beams[180].range_true, h / std::sin(roll), 1e-9);
  EXPECT_FALSE(scan.beams[900].hit);
}

// ---------------------------------------------------------------------------------------------
TEST_F(LidarTest, NoReturnIsMaxRangeAndFlagged) {
  // one wall beyond range; one narrow box whose face, 4 cm left of the sensor, catches the beams
  // from 38.7 deg to 135 deg at less than range_min
  Build(
      Wrap("<geom type=\"box\" pos=\"40 0 1.6\" size=\"0.5 50 5\"/>\n"
           "<geom name=\"near\" type=\"box\" pos=\"0 0.54 1.6\" size=\"0.05 0.5 0.5\"/>\n" +
           VehicleXml()));
  const int near = mj_name2id(m_.get(), mjOBJ_GEOM, "near");
  LidarScan fast, ref;
  lidar_->Scan(d_.get(), &fast);
  lidar_->ScanWithMjRay(d_.get(), &ref);
  int too_near = 0;
  for (std::size_t i = 0; i < fast.beams.size(); ++i) {
    const LidarBeam& b = fast.beams[i];
    EXPECT_FALSE(b.hit) << i;
    EXPECT_EQ(b.range, 30.0) << i;
    EXPECT_NEAR((b.point_W - fast.p_WS).norm(), 30.0, 1e-9);
    if (b.too_near) {
      ++too_near;
      EXPECT_EQ(b.geom_id, near);
      EXPECT_LT(b.range_true, 0.1);
    } else {
      EXPECT_EQ(b.geom_id, -1) << i;
      EXPECT_EQ(b.range_true, 30.0) << i;
    }
    EXPECT_EQ(b.too_near, ref.beams[i].too_near);
    EXPECT_EQ(b.range_true, ref.beams[i].range_true);
  }
  EXPECT_EQ(too_near, 386);  // beams at 38.75 ... 135 deg
  EXPECT_EQ(fast.num_hits, 0);
}

// ---------------------------------------------------------------------------------------------
// A world sphere centred on the sensor: every beam leaves it at exactly its radius.
double NoiseSigma(Lidar* lidar, mjData* d, double radius, int scans) {
  double sum = 0, sum2 = 0;
  int n = 0;
  LidarScan scan;
  for (int s = 0; s < scans; ++s) {
    lidar->Scan(d, &scan);
    for (const LidarBeam& b : scan.beams) {
      EXPECT_TRUE(b.hit);
      EXPECT_NEAR(b.range_true, radius, 1e-9);
      const double e = b.range - b.range_true;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  EXPECT_LT(std::abs(mean), 5 * std::sqrt(sum2 / n) / std::sqrt(n));
  return std::sqrt(sum2 / n - mean * mean);
}

TEST_F(LidarTest, NoiseSigmaNearAndFarWithin5Percent) {
  for (double radius : {5.0, 20.0}) {
    std::ostringstream w;
    w << "<geom type=\"sphere\" pos=\"0 0 1.6\" size=\"" << radius << "\"/>\n" << VehicleXml();
    Build(Wrap(w.str()), LidarConfig(), 42);
    const double sigma = NoiseSigma(lidar_.get(), d_.get(), radius, 40);
    const double expected = radius <= 10.0 ? 0.01 : 0.03;
    EXPECT_NEAR(sigma, expected, 0.05 * expected) << "radius " << radius;
  }
}

TEST_F(LidarTest, NoiseIsDeterministicBySeed) {
  Build(Wrap("<geom type=\"sphere\" pos=\"0 0 1.6\" size=\"8\"/>\n" + VehicleXml()), LidarConfig(),
        5);
  const int site = lidar_->site_id();
  Lidar same(m_.get(), LidarConfig(), site, vehicle_, 5);
  Lidar other(m_.get(), LidarConfig(), site, vehicle_, 6);
  LidarScan a, b, c;
  int differ = 0;
  for (int s = 0; s < 3; ++s) {
    lidar_->Scan(d_.get(), &a);
    same.Scan(d_.get(), &b);
    other.Scan(d_.get(), &c);
    for (std::size_t i = 0; i < a.beams.size(); ++i) {
      EXPECT_EQ(a.beams[i].range, b.beams[i].range);
      differ += a.beams[i].range != c.beams[i].range;
    }
  }
  EXPECT_GT(differ, 3000);
}

TEST_F(LidarTest, ScanGeometryAndPeriod) {
  Build(Wrap(VehicleXml()));
  EXPECT_DOUBLE_EQ(lidar_->period(), 0.025);
  Pose(Eigen::Vector3d(1, 2, 3), Rpy(0.1, -0.2, 0.3));
  d_->time = 1.25;
  LidarScan scan;
  lidar_->Scan(d_.get(), &scan);
  EXPECT_EQ(scan.time, 1.25);
  ASSERT_EQ(scan.beams.size(), 1081u);
  EXPECT_NEAR(scan.beams.front().angle, -0.75 * kPi, 1e-12);
  EXPECT_NEAR(scan.beams.back().angle, 0.75 * kPi, 1e-12);
  EXPECT_NEAR(scan.beams[1].angle - scan.beams[0].angle, 0.25 * kPi / 180, 1e-12);
  const Eigen::Matrix3d R = Rpy(0.1, -0.2, 0.3).toRotationMatrix();
  EXPECT_TRUE(scan.R_WS.isApprox(R, 1e-12));
  EXPECT_TRUE(scan.p_WS.isApprox(Eigen::Vector3d(1, 2, 3) + R * Eigen::Vector3d(0, 0, 0.1), 1e-12));
  for (const LidarBeam& b : scan.beams) {
    const Eigen::Vector3d expected = R * Eigen::Vector3d(std::cos(b.angle), std::sin(b.angle), 0);
    EXPECT_TRUE(b.dir_W.isApprox(expected, 1e-12));
  }
}

}  // namespace
}  // namespace quadloop::sim

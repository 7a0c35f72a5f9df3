// Tests of sim::SpinningLidar: VLP-16 defaults, beam layout, analytic ranges, agreement of the
// fast scan with one mj_ray per beam (forest world and random worlds), own-body exclusion, noise.
#include "sim/sensors/spinning_lidar.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

ModelPtr LoadXml(const std::string& xml) {
  VfsPtr vfs = MakeVfs();
  const char* name = "spinning_lidar_test_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) return nullptr;
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1000] = "";
  ModelPtr m(mj_loadXML(name, vfs.get(), error, sizeof(error)));
  EXPECT_NE(m, nullptr) << error;
  return m;
}

// A vehicle with a child body around the sensor (site `lidar`, 0.1 m above the root).
std::string VehicleXml() {
  return R"(<body name="vehicle" pos="0 0 1.5">
      <freejoint/>
      <geom type="cylinder" size="0.35 0.04" mass="1"/>
      <geom type="capsule" fromto="-0.3 0 0.1 0.3 0 0.1" size="0.02" mass="0.01"/>
      <body name="v_lidar" pos="0 0 0.1">
        <geom type="box" size="0.05 0.05 0.05" mass="0.01"/>
        <geom type="cylinder" size="0.15 0.01" mass="0.01"/>
        <site name="lidar"/>
      </body>
    </body>)";
}

std::string Wrap(const std::string& worldbody) {
  return "<mujoco model=\"spinning_lidar_test\">\n<worldbody>\n" + worldbody +
         "\n</worldbody>\n</mujoco>\n";
}

SpinningLidarConfig NoiseFree() {
  SpinningLidarConfig c;
  c.noise_sigma = 0.0;
  return c;
}

Eigen::Quaterniond Rpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

class SpinningLidarTest : public ::testing::Test {
 protected:
  void Build(const std::string& xml, const SpinningLidarConfig& config = NoiseFree(),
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
    lidar_ = std::make_unique<SpinningLidar>(m_.get(), config, site, vehicle_, seed);
    mj_kinematics(m_.get(), d_.get());
  }
  void Pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    const int adr = m_->jnt_qposadr[m_->body_jntadr[vehicle_]];
    for (int k = 0; k < 3; ++k) d_->qpos[adr + k] = p[k];
    d_->qpos[adr + 3] = q.w();
    d_->qpos[adr + 4] = q.x();
    d_->qpos[adr + 5] = q.y();
    d_->qpos[adr + 6] = q.z();
    mj_kinematics(m_.get(), d_.get());
  }
  bool IsVehicleGeom(int g) const {
    if (g < 0) return false;
    for (int b = m_->geom_bodyid[g]; b > 0; b = m_->body_parentid[b]) {
      if (b == vehicle_) return true;
    }
    return false;
  }
  // Fast scan vs one mj_ray per beam at the current pose; returns the hit count.
  int ExpectScansAgree(const std::string& what) {
    LidarScan fast, ref;
    lidar_->Scan(d_.get(), &fast);
    lidar_->ScanWithMjRay(d_.get(), &ref);
    EXPECT_EQ(fast.beams.size(), static_cast<std::size_t>(lidar_->num_beams()));
    int hits = 0;
    for (std::size_t i = 0; i < fast.beams.size(); ++i) {
      const LidarBeam& a = fast.beams[i];
      const LidarBeam& b = ref.beams[i];
      EXPECT_NEAR(a.range_true, b.range_true, 1e-9) << what << " beam " << i;
      EXPECT_EQ(a.hit, b.hit) << what << " beam " << i;
      EXPECT_EQ(a.geom_id, b.geom_id) << what << " beam " << i;
      EXPECT_FALSE(IsVehicleGeom(a.geom_id)) << what << " beam " << i;
      if (::testing::Test::HasFailure()) return hits;
      hits += a.hit;
    }
    return hits;
  }

  ModelPtr m_;
  DataPtr d_;
  int vehicle_ = -1;
  std::unique_ptr<SpinningLidar> lidar_;
};

TEST(SpinningLidarConfigTest, DefaultsAreTheVlp16DataSheetsAndValid) {
  const SpinningLidarConfig c;
  EXPECT_EQ(c.channels, 16);
  EXPECT_EQ(c.elevation_min_deg, -15.0);
  EXPECT_EQ(c.elevation_max_deg, 15.0);
  EXPECT_EQ(c.azimuth_resolution_deg, 0.2);
  EXPECT_EQ(c.rate_hz, 10.0);
  EXPECT_EQ(c.range_max, 100.0);
  EXPECT_EQ(c.noise_sigma, 0.03);
  EXPECT_EQ(c.azimuth_beams(), 1800);
  EXPECT_NO_THROW(c.Validate());
}

TEST(SpinningLidarConfigTest, ValidateNamesKeyValueAndRange) {
  auto message = [](const SpinningLidarConfig& c) {
    try {
      c.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  SpinningLidarConfig c;
  c.channels = 0;
  EXPECT_EQ(message(c), "channels: 0: allowed [1, 256]");
  c = SpinningLidarConfig();
  c.elevation_max_deg = -20;
  EXPECT_EQ(message(c),
            "elevation_max_deg: -20: allowed (elevation_min_deg, 90] when channels > 1");
  c = SpinningLidarConfig();
  c.range_min = 200;
  EXPECT_EQ(message(c), "range_min: 200: allowed [0, range_max)");
}

TEST_F(SpinningLidarTest, BeamLayoutIsChannelsTimesAzimuths) {
  Build(Wrap(VehicleXml()));
  ASSERT_EQ(lidar_->num_beams(), 16 * 1800);
  for (int c = 0; c < 16; ++c)
    EXPECT_NEAR(lidar_->elevation(c), (-15.0 + 2.0 * c) * kPi / 180, 1e-12);
  LidarScan scan;
  lidar_->Scan(d_.get(), &scan);  // level pose: dir_W has the beam's elevation and azimuth
  for (int i = 0; i < lidar_->num_beams(); i += 97) {
    const LidarBeam& b = scan.beams[i];
    EXPECT_NEAR(b.angle, -kPi + (i % 1800) * 0.2 * kPi / 180, 1e-12);
    EXPECT_NEAR(b.elevation, lidar_->elevation(i / 1800), 0.0);
    EXPECT_NEAR(std::asin(b.dir_W.z()), b.elevation, 1e-12);
    EXPECT_NEAR(std::atan2(b.dir_W.y(), b.dir_W.x()), b.angle, 1e-9);
    EXPECT_FALSE(b.hit);  // nothing but the vehicle
  }
  EXPECT_EQ(scan.num_hits, 0);
  EXPECT_DOUBLE_EQ(lidar_->period(), 0.1);
}

// Floor plane, ceiling plane 3 m above the sensor and a wall of boxes 9.5 m ahead: every beam's
// range is the nearest of the three analytic distances.
TEST_F(SpinningLidarTest, RangesAreAnalytic) {
  SpinningLidarConfig config = NoiseFree();
  config.range_max = 1000.0;  // every beam meets a plane within range
  Build(Wrap("<geom type=\"plane\" size=\"0 0 1\"/>\n"
             "<geom type=\"plane\" pos=\"0 0 4.6\" size=\"0 0 1\" euler=\"180 0 0\"/>\n"
             "<geom type=\"box\" pos=\"10 0 2\" size=\"0.5 1000 10\"/>\n" +
             VehicleXml()),
        config);
  Pose(Eigen::Vector3d(0, 0, 1.5), Rpy(0, 0, 0));
  LidarScan fast, ref;
  lidar_->Scan(d_.get(), &fast);
  lidar_->ScanWithMjRay(d_.get(), &ref);
  const double h = 1.6;  // sensor height
  for (int i = 0; i < lidar_->num_beams(); ++i) {
    const LidarBeam& b = fast.beams[i];
    const double e = b.elevation, a = b.angle;
    double expected = 1e300;
    if (e < 0) expected = std::min(expected, h / std::sin(-e));
    if (e > 0) expected = std::min(expected, 3.0 / std::sin(e));
    if (std::cos(a) > 1e-9) expected = std::min(expected, 9.5 / (std::cos(e) * std::cos(a)));
    ASSERT_NEAR(b.range_true, expected, 1e-9) << "beam " << i;
    ASSERT_NEAR(ref.beams[i].range_true, expected, 1e-9) << "beam " << i;
  }
  EXPECT_EQ(fast.num_hits, lidar_->num_beams());
}

TEST_F(SpinningLidarTest, FastScanEqualsMjRayInForestWorld) {
  const std::string path = std::string(QUADLOOP_SOURCE_DIR) + "/worlds/forest.xml";
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  std::string xml = s.str();
  const std::size_t end = xml.rfind("</worldbody>");
  ASSERT_NE(end, std::string::npos) << path;
  xml.insert(end, VehicleXml() + "\n");
  Build(xml);
  EXPECT_GE(m_->ngeom, 300);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long hits = 0, beams = 0;
  for (int pose = 0; pose < 5; ++pose) {
    Pose(Eigen::Vector3d(18 * u(rng), 18 * u(rng), 1.5 + 1.0 * u(rng)),
         Rpy(0.4 * u(rng), 0.4 * u(rng), kPi * u(rng)));
    hits += ExpectScansAgree("forest pose " + std::to_string(pose));
    beams += lidar_->num_beams();
    if (HasFailure()) return;
  }
  EXPECT_GT(hits, beams / 4);  // the ground and the trees: most beams return
}

// Random primitives of every type and orientation, some around the sensor, a coarse layout with
// one channel and a few azimuths too (the single-channel and single-azimuth paths).
TEST_F(SpinningLidarTest, FastScanEqualsMjRayInRandomWorlds) {
  const char* types[] = {"sphere", "capsule", "cylinder", "box", "ellipsoid"};
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto U = [&](double a, double b) { return a + (b - a) * u(rng); };
    std::ostringstream w;
    w << "<geom type=\"plane\" size=\"0 0 1\"/>\n";
    for (int i = 0; i < 150; ++i) {
      w << "<geom type=\"" << types[i % 5] << "\" size=\"" << U(0.05, 1.5) << " " << U(0.05, 2)
        << " " << U(0.05, 2) << "\" pos=\"" << U(-8, 8) << " " << U(-8, 8) << " " << U(0, 4)
        << "\" euler=\"" << U(-180, 180) << " " << U(-180, 180) << " " << U(-180, 180) << "\"/>\n";
    }
    SpinningLidarConfig config = NoiseFree();
    if (seed == 3) {
      config.channels = 1;
      config.elevation_min_deg = config.elevation_max_deg = 5.0;
      config.azimuth_resolution_deg = 360.0;
    } else if (seed == 2) {
      config.channels = 32;
      config.elevation_min_deg = -60;
      config.elevation_max_deg = 45;
      config.azimuth_resolution_deg = 0.5;
    }
    Build(Wrap(w.str() + VehicleXml()), config);
    for (int pose = 0; pose < 5; ++pose) {
      Pose(Eigen::Vector3d(U(-6, 6), U(-6, 6), U(0.5, 3)), Rpy(U(-1, 1), U(-1, 1), U(-kPi, kPi)));
      ExpectScansAgree("world " + std::to_string(seed) + " pose " + std::to_string(pose));
      if (HasFailure()) return;
    }
  }
}

TEST_F(SpinningLidarTest, NoiseHasSigmaAndIsDeterministicBySeed) {
  SpinningLidarConfig config;  // sigma 0.03 m
  Build(Wrap("<geom type=\"plane\" size=\"0 0 1\"/>\n<geom type=\"box\" pos=\"10 0 2\" "
             "size=\"0.5 30 10\"/>\n" +
             VehicleXml()),
        config, 5);
  LidarScan a, b;
  lidar_->Scan(d_.get(), &a);
  double sum2 = 0.0;
  for (const LidarBeam& beam : a.beams) {
    if (beam.hit) sum2 += (beam.range - beam.range_true) * (beam.range - beam.range_true);
  }
  ASSERT_GT(a.num_hits, 10000);
  EXPECT_NEAR(std::sqrt(sum2 / a.num_hits), 0.03, 0.03 * 0.05);
  Build(Wrap("<geom type=\"plane\" size=\"0 0 1\"/>\n<geom type=\"box\" pos=\"10 0 2\" "
             "size=\"0.5 30 10\"/>\n" +
             VehicleXml()),
        config, 5);
  lidar_->Scan(d_.get(), &b);
  for (std::size_t i = 0; i < a.beams.size(); ++i) ASSERT_EQ(a.beams[i].range, b.beams[i].range);
}

}  // namespace
}  // namespace quadloop::sim

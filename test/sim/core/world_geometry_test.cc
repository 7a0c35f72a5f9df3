// World geometry: exact signed distances per primitive, pruning against brute force, the corridor
// raster, and inside tests.
#include "sim/core/world_geometry.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

#include "sim/core/simulator.h"
#include "sim/scenario/errors.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

using Eigen::Vector3d;
using planner::kFree;
using planner::kOccupied;

constexpr double kTol = 1e-9;

// A bare MJCF world (no vehicle) loaded from text, kinematics computed.
class RawWorld {
 public:
  explicit RawWorld(const std::string& worldbody, const std::string& extra = "") {
    const auto dir = test::TempDir("world_geometry_raw");
    const std::string path =
        test::WriteFile(dir / "w.xml", "<mujoco model=\"raw\">" + extra + "<worldbody>" +
                                           worldbody + "</worldbody></mujoco>");
    char error[1024] = "";
    m_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    std::filesystem::remove_all(dir);
    if (!m_) throw std::runtime_error(std::string("mj_loadXML: ") + error);
    d_ = mj_makeData(m_);
    mj_forward(m_, d_);
  }
  ~RawWorld() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  RawWorld(const RawWorld&) = delete;
  RawWorld& operator=(const RawWorld&) = delete;

  WorldGeometry Geometry(const WorldGeometryOptions& options = {}) const {
    return WorldGeometry(m_, d_, nullptr, Vector3d::Constant(-20), Vector3d::Constant(20), options);
  }

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

// Checks pruned and brute-force answers agree with `expected` at p.
void ExpectDistance(const WorldGeometry& geometry, const Vector3d& p, double expected) {
  SCOPED_TRACE("p = " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
               std::to_string(p.z()));
  EXPECT_NEAR(geometry.Distance(p), expected, kTol);
  EXPECT_NEAR(geometry.NearestBruteForce(p).distance, expected, kTol);
  EXPECT_EQ(geometry.Inside(p), expected <= 0.0);
}

TEST(WorldGeometryTest, Sphere) {
  RawWorld w("<geom name=\"s\" type=\"sphere\" pos=\"1 2 3\" size=\"0.5\"/>");
  const WorldGeometry g = w.Geometry();
  ASSERT_EQ(g.geoms().size(), 1u);
  EXPECT_EQ(g.geoms()[0].name, "s");
  ExpectDistance(g, {1, 2, 5}, 1.5);
  ExpectDistance(g, {1.5, 2, 3}, 0.0);
  ExpectDistance(g, {1, 2, 3}, -0.5);
  ExpectDistance(g, {1, 2.2, 3}, -0.3);
  ExpectDistance(g, {4, 6, 3}, 4.5);
  EXPECT_EQ(g.NearestGeom({0, 0, 0}), 0);
}

TEST(WorldGeometryTest, BoxFacesEdgesCornersInside) {
  RawWorld w("<geom type=\"box\" pos=\"0 0 0\" size=\"1 2 3\"/>");
  const WorldGeometry g = w.Geometry();
  ExpectDistance(g, {3, 0, 0}, 2.0);             // face
  ExpectDistance(g, {0, -2.5, 0}, 0.5);          // face
  ExpectDistance(g, {2, 3, 0}, std::sqrt(2.0));  // edge
  ExpectDistance(g, {2, 3, 4}, std::sqrt(3.0));  // corner
  ExpectDistance(g, {1, 2, 3}, 0.0);             // on the corner
  ExpectDistance(g, {1, 0, 0}, 0.0);             // on a face
  ExpectDistance(g, {0.5, 0, 0}, -0.5);          // inside, nearest face x
  ExpectDistance(g, {0, 0, 0}, -1.0);            // centre
  ExpectDistance(g, {0.2, 1.9, 2.95}, -0.05);    // inside near a corner
}

TEST(WorldGeometryTest, RotatedBox) {
  // 90 degrees about z: local x (half 1) along world y, local y (half 2) along world -x.
  RawWorld w("<geom type=\"box\" pos=\"1 1 1\" size=\"1 2 3\" euler=\"0 0 90\"/>");
  const WorldGeometry g = w.Geometry();
  ExpectDistance(g, {4, 1, 1}, 1.0);
  ExpectDistance(g, {1, 4, 1}, 2.0);
  ExpectDistance(g, {4, 3, 1}, std::sqrt(2.0));
  // 45 degrees about z, cube of half 1: the corner points along world x at sqrt(2).
  RawWorld w45("<geom type=\"box\" size=\"1 1 1\" euler=\"0 0 45\"/>");
  const WorldGeometry g45 = w45.Geometry();
  ExpectDistance(g45, {3, 0, 0}, std::hypot(3.0 - std::sqrt(2.0), 0.0));
  ExpectDistance(g45, {2, 2, 0}, 2 * std::sqrt(2.0) - 1.0);  // face normal along (1,1)/sqrt2
  EXPECT_NEAR(g45.geoms()[0].aabb_max_W.x(), std::sqrt(2.0), 1e-12);
}

TEST(WorldGeometryTest, CylinderSideCapsRimInside) {
  RawWorld w("<geom type=\"cylinder\" size=\"1 2\"/>");
  const WorldGeometry g = w.Geometry();
  ExpectDistance(g, {3, 0, 0}, 2.0);              // side
  ExpectDistance(g, {0, 0, 5}, 3.0);              // cap
  ExpectDistance(g, {0.5, 0.5, -2.5}, 0.5);       // below the cap, over its disc
  ExpectDistance(g, {2, 0, 3}, std::sqrt(2.0));   // off the rim
  ExpectDistance(g, {0, 3, -4}, std::sqrt(8.0));  // off the bottom rim
  ExpectDistance(g, {1, 0, 2}, 0.0);              // on the rim
  ExpectDistance(g, {0, 0, 1.5}, -0.5);           // inside, nearest the cap
  ExpectDistance(g, {0.8, 0, 0}, -0.2);           // inside, nearest the side
  ExpectDistance(g, {0, 0, 0}, -1.0);             // centre
}

TEST(WorldGeometryTest, RotatedCylinderAndCapsule) {
  // 90 degrees about x: the axis (local z) points along world -y.
  RawWorld w(
      "<geom type=\"cylinder\" pos=\"0 0 5\" size=\"1 2\" euler=\"90 0 0\"/>"
      "<geom type=\"capsule\" pos=\"10 0 5\" size=\"0.5 1\" euler=\"0 90 0\"/>");
  const WorldGeometry g = w.Geometry();
  ExpectDistance(g, {0, 5, 5}, 3.0);              // beyond the cap, along the axis
  ExpectDistance(g, {0, 0, 8}, 2.0);              // side
  ExpectDistance(g, {0, -3, 7}, std::sqrt(2.0));  // rim
  // Capsule axis along world x, segment x in [9, 11].
  ExpectDistance(g, {13, 0, 5}, 1.5);    // beyond the end cap
  ExpectDistance(g, {10.5, 0, 7}, 1.5);  // side
  ExpectDistance(g, {11, 0, 5}, -0.5);   // on the segment end
  ExpectDistance(g, {12, 1, 6}, std::sqrt(3.0) - 0.5);
}

TEST(WorldGeometryTest, CapsuleUpright) {
  RawWorld w("<geom type=\"capsule\" size=\"0.5 1\"/>");
  const WorldGeometry g = w.Geometry();
  ExpectDistance(g, {0, 0, 3}, 1.5);
  ExpectDistance(g, {2, 0, 0.5}, 1.5);
  ExpectDistance(g, {0, 0, 0}, -0.5);
  ExpectDistance(g, {0, 0, 1.5}, 0.0);
}

TEST(WorldGeometryTest, EllipsoidAxesAndAgainstSampledSurface) {
  RawWorld w(
      "<geom type=\"ellipsoid\" size=\"3 2 1\"/>"
      "<geom type=\"ellipsoid\" pos=\"10 0 0\" size=\"0.5 1.5 1\" euler=\"30 20 10\"/>");
  const WorldGeometry g = w.Geometry();
  ExpectDistance(g, {5, 0, 0}, 2.0);
  ExpectDistance(g, {0, -4, 0}, 2.0);
  ExpectDistance(g, {0, 0, 3}, 2.0);
  ExpectDistance(g, {0, 0, 0}, -1.0);
  ExpectDistance(g, {0, 0, 0.5}, -0.5);
  ExpectDistance(g, {4, 0, 0}, 1.0);
  // Reference: the minimum over a dense sampling of each surface (world frame, via the cache's
  // pose) refined by a local search; the exact distance must not exceed it and be close to it.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t k = 0; k < g.geoms().size(); ++k) {
    const auto& geom = g.geoms()[k];
    auto surface = [&](double theta, double phi) {
      const Vector3d q(geom.size[0] * std::sin(theta) * std::cos(phi),
                       geom.size[1] * std::sin(theta) * std::sin(phi),
                       geom.size[2] * std::cos(theta));
      return Vector3d(geom.p_W + geom.R_WG * q);
    };
    for (int trial = 0; trial < 20; ++trial) {
      const Vector3d p = geom.p_W + 4.0 * Vector3d(u(rng), u(rng), u(rng));
      double best = 1e9, bt = 0, bp = 0;
      const int n = 400;
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j < 2 * n; ++j) {
          const double t = M_PI * i / n, ph = M_PI * j / n;
          const double dist = (surface(t, ph) - p).norm();
          if (dist < best) best = dist, bt = t, bp = ph;
        }
      }
      for (double step = M_PI / n; step > 1e-10; step *= 0.5) {
        for (int iter = 0; iter < 8; ++iter) {
          for (const auto& [dt, dp] :
               {std::pair{step, 0.0}, {-step, 0.0}, {0.0, step}, {0.0, -step}}) {
            const double dist = (surface(bt + dt, bp + dp) - p).norm();
            if (dist < best) best = dist, bt += dt, bp += dp;
          }
        }
      }
      const Vector3d q = geom.R_WG.transpose() * (p - geom.p_W);
      const bool inside = q.cwiseQuotient(geom.size).squaredNorm() < 1.0;
      const double d = g.GeomSignedDistance(k, p);
      EXPECT_NEAR(d, inside ? -best : best, 1e-5) << "geom " << k << " trial " << trial;
    }
  }
}

TEST(WorldGeometryTest, PlaneOnlyWhenAsked) {
  const std::string body =
      "<geom name=\"ground\" type=\"plane\" size=\"10 10 0.1\"/>"
      "<geom name=\"tilted\" type=\"plane\" pos=\"0 0 5\" size=\"10 10 0.1\" euler=\"180 0 0\"/>";
  RawWorld w(body);
  EXPECT_TRUE(w.Geometry().geoms().empty());
  EXPECT_TRUE(std::isinf(w.Geometry().Distance({0, 0, 1})));
  WorldGeometryOptions options;
  options.include_planes = true;
  const WorldGeometry g = w.Geometry(options);
  ASSERT_EQ(g.geoms().size(), 2u);
  ExpectDistance(g, {3, 4, 2}, 2.0);    // above the ground, below the flipped ceiling at 5
  ExpectDistance(g, {3, 4, 4.5}, 0.5);  // nearer the ceiling
  ExpectDistance(g, {0, 0, -1}, -1.0);  // under the ground: inside its half-space
  ExpectDistance(g, {0, 0, 6}, -1.0);   // above the ceiling: inside its half-space
}

TEST(WorldGeometryTest, MeshAndHfieldUseTheirBoundingBoxes) {
  const std::string assets =
      "<asset><mesh name=\"cube\" vertex=\"-1 -1 -1  1 -1 -1  -1 1 -1  1 1 -1  -1 -1 1  1 -1 1  "
      "-1 1 1  1 1 1\" scale=\"0.5 1 1.5\"/>"
      "<hfield name=\"terrain\" nrow=\"2\" ncol=\"2\" size=\"1 2 0.5 0.1\"/></asset>";
  RawWorld w(
      "<geom type=\"mesh\" mesh=\"cube\" pos=\"5 0 0\"/>"
      "<geom type=\"hfield\" hfield=\"terrain\" pos=\"-5 0 0\"/>",
      assets);
  const WorldGeometry g = w.Geometry();
  ASSERT_EQ(g.geoms().size(), 2u);
  EXPECT_TRUE(g.geoms()[0].bounding_box_only);
  EXPECT_TRUE(g.geoms()[1].bounding_box_only);
  // Mesh box: x in [4.5, 5.5], y in [-1, 1], z in [-1.5, 1.5].
  ExpectDistance(g, {7, 0, 0}, 1.5);
  ExpectDistance(g, {5, 0, 2}, 0.5);
  // Hfield box: x in [-6, -4], y in [-2, 2], z in [-0.1, 0.5].
  ExpectDistance(g, {-5, 0, 1.5}, 1.0);
  ExpectDistance(g, {-5, 0, -1.1}, 1.0);
  ExpectDistance(g, {-5, 3, 0}, 1.0);
}

TEST(WorldGeometryTest, NonStaticGeomIsAWorldErrorNamingIt) {
  RawWorld w(
      "<body name=\"door\"><joint type=\"hinge\"/>"
      "<geom name=\"panel\" type=\"box\" size=\"1 1 1\"/></body>");
  try {
    w.Geometry();
    FAIL() << "expected WorldError";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("'panel'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("static"), std::string::npos) << e.what();
  }
}

TEST(WorldGeometryTest, VisualOnlyGeomsSkippedUnlessAsked) {
  RawWorld w("<geom type=\"sphere\" size=\"1\" contype=\"0\" conaffinity=\"0\"/>");
  EXPECT_TRUE(w.Geometry().geoms().empty());
  WorldGeometryOptions options;
  options.include_non_colliding = true;
  EXPECT_EQ(w.Geometry(options).geoms().size(), 1u);
}

// ---- A world of 100 random geoms loaded with the Simulator.
struct RandomGeom {
  std::string type;
  Vector3d pos;
  Eigen::Quaterniond quat;
  Vector3d size;
};

std::vector<RandomGeom> MakeRandomGeoms(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(-10.0, 10.0), z(0.0, 5.0), s(0.1, 1.0);
  std::normal_distribution<double> gauss;
  const char* types[] = {"sphere", "capsule", "cylinder", "box", "ellipsoid"};
  std::vector<RandomGeom> geoms;
  for (int i = 0; i < n; ++i) {
    RandomGeom g;
    g.type = types[i % 5];
    g.pos = {xy(rng), xy(rng), z(rng)};
    g.quat = Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
    g.size = {s(rng), s(rng), s(rng)};
    geoms.push_back(g);
  }
  return geoms;
}

std::string RandomWorldXml(const std::vector<RandomGeom>& geoms) {
  std::ostringstream xml;
  xml.precision(17);
  xml << "<geom name=\"ground\" type=\"plane\" size=\"30 30 0.1\"/>";
  for (std::size_t i = 0; i < geoms.size(); ++i) {
    const RandomGeom& g = geoms[i];
    xml << "<geom name=\"g" << i << "\" type=\"" << g.type << "\" pos=\"" << g.pos.x() << " "
        << g.pos.y() << " " << g.pos.z() << "\" quat=\"" << g.quat.w() << " " << g.quat.x() << " "
        << g.quat.y() << " " << g.quat.z() << "\" size=\"";
    if (g.type == "sphere") {
      xml << g.size.x();
    } else if (g.type == "capsule" || g.type == "cylinder") {
      xml << g.size.x() << " " << g.size.y();
    } else {
      xml << g.size.x() << " " << g.size.y() << " " << g.size.z();
    }
    xml << "\"/>";
  }
  return test::WorldXml(xml.str(), "-12 -12 -1 12 12 7");
}

// Independent inside test from the generating parameters (not from the cache).
bool InsideRandomGeom(const RandomGeom& g, const Vector3d& p) {
  const Vector3d q = g.quat.toRotationMatrix().transpose() * (p - g.pos);
  const double r = g.size.x(), h = g.size.y();
  if (g.type == "sphere") return q.norm() < r;
  if (g.type == "capsule") {
    return (q - Vector3d(0, 0, std::clamp(q.z(), -h, h))).norm() < r;
  }
  if (g.type == "cylinder") return std::hypot(q.x(), q.y()) < r && std::abs(q.z()) < h;
  if (g.type == "box") return (q.cwiseAbs().array() < g.size.array()).all();
  return q.cwiseQuotient(g.size).squaredNorm() < 1.0;  // ellipsoid
}

class WorldGeometryRandomTest : public ::testing::Test {
 protected:
  void SetUp() override {
    geoms_ = MakeRandomGeoms(11, 100);
    const auto dir = test::TempDir("world_geometry_random");
    path_ = test::WriteFile(dir / "random.xml", RandomWorldXml(geoms_));
    sim_ = std::make_unique<Simulator>(LoadScenario("", {"world=\"" + path_ + "\""}));
    std::filesystem::remove_all(dir);
  }
  std::vector<RandomGeom> geoms_;
  std::string path_;
  std::unique_ptr<Simulator> sim_;
};

TEST_F(WorldGeometryRandomTest, PrunedEqualsBruteForceOnRandomPoints) {
  const WorldGeometry pruned(*sim_);
  WorldGeometryOptions off;
  off.prune = false;
  const WorldGeometry brute(*sim_, off);
  // 100 obstacles; the ground plane and the vehicle are excluded.
  ASSERT_EQ(pruned.geoms().size(), 100u);
  for (const auto& g : pruned.geoms()) EXPECT_FALSE(sim_->IsVehicleGeom(g.id)) << g.name;
  EXPECT_GT(pruned.prune_grid_size().prod(), 0);
  std::printf("[ info ] pruning grid %d x %d x %d, %.2f candidates per cell\n",
              pruned.prune_grid_size().x(), pruned.prune_grid_size().y(),
              pruned.prune_grid_size().z(), pruned.mean_candidates_per_cell());

  std::mt19937_64 rng(5);
  // Inside the bounds (grid) and beyond them (best-first path).
  std::uniform_real_distribution<double> xy(-14.0, 14.0), z(-3.0, 9.0);
  int inside_count = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vector3d p(xy(rng), xy(rng), z(rng));
    const GeomDistance a = pruned.Nearest(p), b = pruned.NearestBruteForce(p);
    ASSERT_EQ(a.distance, b.distance) << "point " << p.transpose();
    ASSERT_EQ(a.distance, brute.Distance(p)) << "point " << p.transpose();
    bool inside = false;
    for (const RandomGeom& g : geoms_) inside = inside || InsideRandomGeom(g, p);
    ASSERT_EQ(inside, a.distance < 0.0) << "point " << p.transpose() << " d " << a.distance;
    ASSERT_EQ(pruned.Inside(p), a.distance <= 0.0);
    inside_count += inside;
  }
  EXPECT_GT(inside_count, 20);  // the inside branch is exercised
}

// The pruning grid is memoised per process (every Monte Carlo trial flies the same world): a
// second WorldGeometry of the same world builds no grid and answers as the first; a world with
// other geoms builds its own, which answers as brute force does.
TEST_F(WorldGeometryRandomTest, PruningGridMemoReusesOnlyTheSameWorld) {
  const WorldGeometry first(*sim_);
  const long builds = WorldGeometry::PruningGridBuilds();
  const WorldGeometry second(*sim_);
  EXPECT_EQ(WorldGeometry::PruningGridBuilds(), builds);
  EXPECT_EQ(second.prune_grid_size(), first.prune_grid_size());
  EXPECT_EQ(second.mean_candidates_per_cell(), first.mean_candidates_per_cell());

  const std::vector<RandomGeom> other_geoms = MakeRandomGeoms(12, 100);
  const auto dir = test::TempDir("world_geometry_memo");
  const std::string other_path = test::WriteFile(dir / "other.xml", RandomWorldXml(other_geoms));
  const Simulator other_sim(LoadScenario("", {"world=\"" + other_path + "\""}));
  std::filesystem::remove_all(dir);
  const WorldGeometry other(other_sim);
  EXPECT_EQ(WorldGeometry::PruningGridBuilds(), builds + 1);

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> xy(-12.0, 12.0), z(-1.0, 7.0);
  for (int i = 0; i < 5000; ++i) {
    const Vector3d p(xy(rng), xy(rng), z(rng));
    ASSERT_EQ(second.Nearest(p).distance, first.Nearest(p).distance) << p.transpose();
    ASSERT_EQ(second.Nearest(p).distance, first.NearestBruteForce(p).distance) << p.transpose();
    ASSERT_EQ(other.Nearest(p).distance, other.NearestBruteForce(p).distance) << p.transpose();
  }
}

TEST_F(WorldGeometryRandomTest, PrunedEqualsBruteForceNearSurfaces) {
  const WorldGeometry pruned(*sim_);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const RandomGeom& g = geoms_[static_cast<std::size_t>(i) % geoms_.size()];
    const Vector3d p = g.pos + 1.5 * Vector3d(u(rng), u(rng), u(rng));
    ASSERT_EQ(pruned.Distance(p), pruned.NearestBruteForce(p).distance) << p.transpose();
  }
}

TEST_F(WorldGeometryRandomTest, DistanceIsOneLipschitzAndRasterIsConservative) {
  const WorldGeometry geometry(*sim_);
  const double res = 0.25;
  const planner::OccupancyGrid g3 = geometry.Rasterize3D(res);
  ASSERT_EQ(g3.dim(), 3);
  EXPECT_EQ(g3.size(), Eigen::Vector3i(96, 96, 32));
  int occupied = 0;
  for (std::int64_t i = 0; i < g3.num_cells(); ++i) {
    const Eigen::Vector3i c = g3.CellOfIndex(i);
    const double d = geometry.Distance(g3.CenterOf(c));
    if (g3.At(c) == kOccupied) {
      ++occupied;
      ASSERT_LE(d, 0.5 * std::sqrt(3.0) * res + kTol);
    } else {
      // A free cube holds no geom point, so its inscribed ball is free too.
      ASSERT_GT(d, 0.5 * res - kTol);
    }
  }
  EXPECT_GT(occupied, 1000);
  // 2-D slice: occupied iff some sample of the square is inside (up to the refinement margin).
  const planner::OccupancyGrid g2 = geometry.Rasterize2D(2.0, res);
  const double margin = res * std::sqrt(2.0) / (1 << (WorldGeometry::kRefineLevels + 1));
  for (std::int64_t i = 0; i < g2.num_cells(); ++i) {
    const Eigen::Vector3i c = g2.CellOfIndex(i);
    const Vector3d centre = g2.CenterOf(c);
    ASSERT_DOUBLE_EQ(centre.z(), 2.0);
    double min_d = 1e9;
    for (int a = 0; a <= 8; ++a) {
      for (int b = 0; b <= 8; ++b) {
        const Vector3d q = centre + Vector3d((a - 4) * res / 8, (b - 4) * res / 8, 0.0);
        min_d = std::min(min_d, geometry.Distance(q));
      }
    }
    if (min_d <= 0.0) {
      ASSERT_EQ(g2.At(c), kOccupied) << c.transpose();
    }
    // Sample spacing res/8: every point of the square is within res/16*sqrt2 of a sample.
    if (g2.At(c) == kOccupied) {
      ASSERT_LE(min_d, margin + res * std::sqrt(2.0) / 16 + kTol) << c.transpose();
    }
  }
}

// ---- The corridor world (default scenario).
class WorldGeometryCorridorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim_ = std::make_unique<Simulator>(LoadScenario("", {"world=worlds/corridor.xml"}));
  }
  std::unique_ptr<Simulator> sim_;
};

TEST_F(WorldGeometryCorridorTest, RasterAt1p5mHasWallsOccupiedAndGateGapsFree) {
  const WorldGeometry geometry(*sim_);
  const planner::OccupancyGrid grid = geometry.Rasterize2D(1.5, 0.1);
  ASSERT_EQ(grid.dim(), 2);
  EXPECT_EQ(grid.size(), Eigen::Vector3i(430, 70, 1));  // bounds -1.5..41.5 x -3.5..3.5
  EXPECT_DOUBLE_EQ(grid.origin().z(), 1.5);
  auto at = [&](double x, double y) { return grid.At(grid.CellOf({x, y, 1.5})); };
  // Side walls (y in [3.0, 3.2] and [-3.2, -3.0]) along the whole corridor, end walls.
  for (double x = -1.15; x < 41.2; x += 0.1) {
    EXPECT_EQ(at(x, 3.1), kOccupied) << x;
    EXPECT_EQ(at(x, -3.1), kOccupied) << x;
  }
  for (double y = -3.15; y < 3.2; y += 0.1) {
    EXPECT_EQ(at(-1.1, y), kOccupied) << y;
    EXPECT_EQ(at(41.1, y), kOccupied) << y;
  }
  // The free corridor between the walls at the start.
  // (Cells whose edge touches a wall face, y = +-3.0 here, count as occupied: conservative.)
  for (double y = -2.85; y < 2.9; y += 0.1) EXPECT_EQ(at(0.5, y), kFree) << y;
  EXPECT_EQ(at(0.5, 2.95), kOccupied);
  // Gate 1 at x = 9.5 (x in [9.35, 9.65]): blocked below y = -0.25 and above 1.05, gap between.
  for (double x = 9.36; x < 9.65; x += 0.05) {
    for (double y = -2.95; y < -0.3; y += 0.1) EXPECT_EQ(at(x, y), kOccupied) << x << " " << y;
    for (double y = 1.15; y < 3.0; y += 0.1) EXPECT_EQ(at(x, y), kOccupied) << x << " " << y;
    int free_cells = 0;
    for (double y = -0.15; y < 1.0; y += 0.1) {
      EXPECT_EQ(at(x, y), kFree) << x << " " << y;
      free_cells += at(x, y) == kFree;
    }
    EXPECT_EQ(free_cells, 12);
  }
  // Cells straddling the gap edges (y = -0.25, 1.05 fall inside cells) are occupied.
  EXPECT_EQ(at(9.5, -0.25), kOccupied);
  EXPECT_EQ(at(9.5, 1.05), kOccupied);
  // Gate 2 at x = 29: gap y in [-2.2, -0.8] (both edges on cell boundaries: those cells touch).
  for (double y = -2.05; y < -0.9; y += 0.1) EXPECT_EQ(at(29.0, y), kFree) << y;
  EXPECT_EQ(at(29.0, 0.0), kOccupied);
  EXPECT_EQ(at(29.0, -2.5), kOccupied);
  // Pillar c1 at (5, 1.2), r 0.45; rotated box b_rot1 centre.
  EXPECT_EQ(at(5.0, 1.2), kOccupied);
  EXPECT_EQ(at(5.0, 1.2 + 0.6), kFree);
  EXPECT_EQ(at(24.0, 1.0), kOccupied);
  // Obstacles end at 3 m: a slice at 4 m is free.
  const planner::OccupancyGrid high = geometry.Rasterize2D(4.0, 0.1);
  for (std::int8_t v : high.data()) ASSERT_EQ(v, kFree);
}

TEST_F(WorldGeometryCorridorTest, Raster3DThroughGate1) {
  const WorldGeometry geometry(*sim_);
  const planner::OccupancyGrid grid =
      geometry.Rasterize3D(0.1, Vector3d(9.0, -3.5, -0.5), Vector3d(10.0, 3.5, 3.5));
  EXPECT_EQ(grid.size(), Eigen::Vector3i(10, 70, 40));
  auto at = [&](double x, double y, double z) { return grid.At(grid.CellOf({x, y, z})); };
  for (double z = 0.05; z < 3.0; z += 0.1) {
    EXPECT_EQ(at(9.5, -1.0, z), kOccupied) << z;
    EXPECT_EQ(at(9.5, 0.4, z), kFree) << z;
    EXPECT_EQ(at(9.5, 2.0, z), kOccupied) << z;
    EXPECT_EQ(at(9.5, 3.1, z), kOccupied) << z;
  }
  // Above the obstacles (3 m) and below the ground (no plane) is free.
  EXPECT_EQ(at(9.5, -1.0, 3.25), kFree);
  EXPECT_EQ(at(9.5, -1.0, -0.25), kFree);
}

TEST_F(WorldGeometryCorridorTest, DistanceHandValues) {
  const WorldGeometry geometry(*sim_);
  // Ground plane excluded by default: 4 walls and 20 obstacles.
  EXPECT_EQ(geometry.geoms().size(), 24u);
  // In gate 1's gap centre: 0.65 m to either post.
  EXPECT_NEAR(geometry.Distance({9.5, 0.4, 1.5}), 0.65, 1e-12);
  // Start: 1.0 m... nearest is the wall_start face at x = -1.0: 2 m; side walls at 3 m.
  EXPECT_NEAR(geometry.Distance({1.0, 0.0, 1.5}), 2.0, 1e-12);
  EXPECT_EQ(geometry.geoms()[static_cast<std::size_t>(0)].name, "wall_left");
  const int nearest = geometry.NearestGeom({5.0, 2.0, 1.5});
  EXPECT_STREQ(mj_id2name(sim_->model(), mjOBJ_GEOM, nearest), "c1");
  EXPECT_NEAR(geometry.Distance({5.0, 2.0, 1.5}), 0.8 - 0.45, 1e-12);
  // Above the pillar's top cap (z = 3): distance to the cap.
  EXPECT_NEAR(geometry.Distance({5.0, 1.2, 3.7}), 0.7, 1e-12);
  WorldGeometryOptions planes;
  planes.include_planes = true;
  EXPECT_NEAR(WorldGeometry(*sim_, planes).Distance({1.0, 0.0, 0.5}), 0.5, 1e-12);
}

// Not an assertion: prints the corridor's query and raster times (for the report).
TEST_F(WorldGeometryCorridorTest, PrintsQueryAndRasterTime) {
  const auto t0 = std::chrono::steady_clock::now();
  const WorldGeometry geometry(*sim_);
  const auto t1 = std::chrono::steady_clock::now();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> x(0.0, 40.0), y(-3.0, 3.0), z(0.3, 3.0);
  std::vector<Vector3d> points(100000);
  for (auto& p : points) p = {x(rng), y(rng), z(rng)};
  double sum = 0.0;
  const auto t2 = std::chrono::steady_clock::now();
  for (const auto& p : points) sum += geometry.Distance(p);
  const auto t3 = std::chrono::steady_clock::now();
  for (const auto& p : points) sum += geometry.NearestBruteForce(p).distance;
  const auto t4 = std::chrono::steady_clock::now();
  const planner::OccupancyGrid grid = geometry.Rasterize2D(1.5, 0.1);
  const auto t5 = std::chrono::steady_clock::now();
  EXPECT_TRUE(std::isfinite(sum));
  using Ns = std::chrono::duration<double, std::nano>;
  using Ms = std::chrono::duration<double, std::milli>;
  std::printf(
      "[ info ] corridor (%zu geoms): build %.1f ms (%.2f candidates per cell), Distance "
      "%.0f ns/call pruned, %.0f ns/call brute force, Rasterize2D(1.5 m, 0.1 m) %.1f ms "
      "for %lld cells\n",
      geometry.geoms().size(), Ms(t1 - t0).count(), geometry.mean_candidates_per_cell(),
      Ns(t3 - t2).count() / points.size(), Ns(t4 - t3).count() / points.size(), Ms(t5 - t4).count(),
      static_cast<long long>(grid.num_cells()));
}

TEST(WorldGeometryRasterTest, BadArgumentsThrow) {
  RawWorld w("<geom type=\"sphere\" size=\"1\"/>");
  const WorldGeometry g = w.Geometry();
  EXPECT_THROW(g.Rasterize2D(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(g.Rasterize2D(NAN, 0.1), std::invalid_argument);
  EXPECT_THROW(g.Rasterize3D(0.1, Vector3d(0, 0, 0), Vector3d(1, 1, 0)), std::invalid_argument);
  EXPECT_NO_THROW(g.Rasterize2D(1.0, 0.1, Vector3d(0, 0, 5), Vector3d(1, 1, 0)));  // z ignored
}

// Not an assertion: prints the query time per call (for the report).
TEST_F(WorldGeometryRandomTest, PrintsQueryTime) {
  const WorldGeometry pruned(*sim_);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> xy(-10.0, 10.0), z(0.5, 4.0);
  std::vector<Vector3d> points(100000);
  for (auto& p : points) p = {xy(rng), xy(rng), z(rng)};
  auto time_ns = [&](auto&& query) {
    double sum = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& p : points) sum += query(p);
    const auto t1 = std::chrono::steady_clock::now();
    EXPECT_TRUE(std::isfinite(sum));
    return std::chrono::duration<double, std::nano>(t1 - t0).count() /
           static_cast<double>(points.size());
  };
  const double grid_ns = time_ns([&](const Vector3d& p) { return pruned.Distance(p); });
  const double brute_ns =
      time_ns([&](const Vector3d& p) { return pruned.NearestBruteForce(p).distance; });
  std::printf(
      "[ info ] 100 random geoms: Distance %.0f ns/call pruned, %.0f ns/call brute force "
      "(ratio %.1f)\n",
      grid_ns, brute_ns, brute_ns / grid_ns);
  const auto t0 = std::chrono::steady_clock::now();
  const WorldGeometry rebuilt(*sim_);
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("[ info ] build (grid %d cells) %.1f ms\n", rebuilt.prune_grid_size().prod(),
              std::chrono::duration<double, std::milli>(t1 - t0).count());
}

}  // namespace
}  // namespace quadloop::sim

// Tests of sim::GeomRay: bit for bit mju_rayGeom on random boxes, cylinders and planes, for
// random rays, rays aimed at corners, edges and rims (grazing), rays parallel to faces and axes,
// and rays starting inside the geom; other geom types pass through to mju_rayGeom.
#include "sim/sensors/ray_geom.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace quadloop::sim {
namespace {

// The distances' bits: -1 == -1, and 0.0 is not -0.0.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

struct Geom {
  int type = mjGEOM_BOX;
  double pos[3] = {0, 0, 0}, mat[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, size[3] = {1, 1, 1};
};

// A random pose: axis-aligned (a third of them, where rays parallel to faces occur) or rotated.
Geom RandomGeom(int type, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.05, 2.0);
  Geom g;
  g.type = type;
  for (double& p : g.pos) p = 3.0 * u(*rng);
  for (double& z : g.size) z = s(*rng);
  if (type == mjGEOM_PLANE && (*rng)() % 3 == 0) g.size[0] = 0.0;  // infinite in x
  if ((*rng)() % 3 != 0) {
    double q[4] = {u(*rng), u(*rng), u(*rng), u(*rng)};
    mju_normalize4(q);
    mju_quat2Mat(g.mat, q);
  }
  return g;
}

// A point of the geom's surface features in world: a box corner or edge point, a cylinder rim
// point or a point on its round side, a plane's rectangle corner or edge.
void FeaturePoint(const Geom& g, std::mt19937_64* rng, double out[3]) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double local[3] = {0, 0, 0};
  const int pick = static_cast<int>((*rng)() % 3);
  if (g.type == mjGEOM_BOX) {
    for (int i = 0; i < 3; ++i) local[i] = ((*rng)() % 2 ? 1.0 : -1.0) * g.size[i];
    if (pick > 0) local[(*rng)() % 3] *= u(*rng);  // on an edge
  } else if (g.type == mjGEOM_CYLINDER) {
    const double a = 3.14159265358979 * u(*rng);
    local[0] = g.size[0] * std::cos(a);
    local[1] = g.size[0] * std::sin(a);
    local[2] = ((*rng)() % 2 ? 1.0 : -1.0) * g.size[1];
    if (pick == 2) local[2] *= u(*rng);  // on the round side
  } else {
    local[0] = ((*rng)() % 2 ? 1.0 : -1.0) * g.size[0];
    local[1] = ((*rng)() % 2 ? 1.0 : -1.0) * g.size[1];
    if (pick > 0) local[(*rng)() % 2] *= u(*rng);
  }
  mju_rotVecMat(out, local, g.mat);
  for (int i = 0; i < 3; ++i) out[i] += g.pos[i];
}

// Compares GeomRay with mju_rayGeom for `rays` rays from each of several points per geom;
// returns the number of hits among them (so a test can check that hits were compared).
int ExpectSameAsMuJoCo(int type, int geoms, int rays, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> nrm(0.0, 1.0);
  int hits = 0, mismatches = 0;
  for (int k = 0; k < geoms; ++k) {
    const Geom g = RandomGeom(type, &rng);
    for (int start = 0; start < 4; ++start) {
      // from outside, from near the geom, or (start 3) from its centre
      double pnt[3];
      for (int i = 0; i < 3; ++i) pnt[i] = start == 3 ? g.pos[i] : g.pos[i] + 5.0 * u(rng);
      const GeomRay ray(g.pos, g.mat, g.size, g.type, pnt);
      for (int j = 0; j < rays; ++j) {
        double vec[3];
        const int kind = j % 4;
        if (kind == 0) {
          for (double& v : vec) v = nrm(rng);  // any direction
        } else {
          // toward a feature point: exactly (grazing), or nudged by ~1e-15 to 1e-9
          double f[3];
          FeaturePoint(g, &rng, f);
          for (int i = 0; i < 3; ++i) vec[i] = f[i] - pnt[i];
          if (kind == 2) vec[j % 3] *= 1.0 + 1e-15 * static_cast<double>(1 + j % 7);
          if (kind == 3) vec[(j / 4) % 3] += 1e-9 * u(rng);
        }
        if (j % 17 == 0) {
          // parallel to a geom axis, or to a world axis
          const int axis = static_cast<int>(rng() % 3);
          for (int i = 0; i < 3; ++i) vec[i] = j % 2 ? g.mat[3 * i + axis] : (i == axis ? 1 : 0);
        }
        mju_normalize3(vec);
        const double dot = vec[0] * vec[0] + vec[1] * vec[1] + vec[2] * vec[2];
        const double want = mju_rayGeom(g.pos, g.mat, g.size, pnt, vec, g.type);
        const double got = ray.Distance(vec, dot);
        if (!SameBits(want, got)) {
          if (++mismatches <= 5) {
            ADD_FAILURE() << "type " << type << " geom " << k << " ray " << j << ": mju_rayGeom "
                          << want << ", GeomRay " << got;
          }
        }
        hits += want >= 0.0;
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
  return hits;
}

TEST(GeomRayTest, ReplicatesThisMuJoCo) {
  // The library the project is built against is MuJoCo 2.2.2 (libmujoco-dev of bookworm); on it
  // the replicated arithmetic is what runs, so the tests below test it and not a pass-through.
  EXPECT_EQ(mj_version(), 222);
  EXPECT_TRUE(GeomRayReplicatesMuJoCo());
  const double pos[3] = {0, 0, 0}, mat[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, size[3] = {1, 1, 1};
  const double pnt[3] = {5, 0, 0};
  EXPECT_TRUE(GeomRay(pos, mat, size, mjGEOM_BOX, pnt).replicated());
  EXPECT_TRUE(GeomRay(pos, mat, size, mjGEOM_CYLINDER, pnt).replicated());
  EXPECT_TRUE(GeomRay(pos, mat, size, mjGEOM_PLANE, pnt).replicated());
  EXPECT_FALSE(GeomRay(pos, mat, size, mjGEOM_SPHERE, pnt).replicated());
}

TEST(GeomRayTest, BoxBitForBit) { EXPECT_GT(ExpectSameAsMuJoCo(mjGEOM_BOX, 300, 400, 1), 50000); }

TEST(GeomRayTest, CylinderBitForBit) {
  EXPECT_GT(ExpectSameAsMuJoCo(mjGEOM_CYLINDER, 300, 400, 2), 50000);
}

TEST(GeomRayTest, PlaneBitForBit) {
  EXPECT_GT(ExpectSameAsMuJoCo(mjGEOM_PLANE, 300, 400, 3), 30000);
}

TEST(GeomRayTest, OtherTypesPassThrough) {
  EXPECT_GT(ExpectSameAsMuJoCo(mjGEOM_SPHERE, 50, 100, 4), 1000);
  EXPECT_GT(ExpectSameAsMuJoCo(mjGEOM_CAPSULE, 50, 100, 5), 1000);
  EXPECT_GT(ExpectSameAsMuJoCo(mjGEOM_ELLIPSOID, 50, 100, 6), 1000);
}

TEST(GeomRayTest, ExactCornerAndAxisCases) {
  // A unit box at the origin, axis-aligned: rays along its faces and through its corners and
  // edges, from outside and from on its surface.
  const double pos[3] = {0, 0, 0}, mat[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, size[3] = {1, 1, 1};
  const double starts[][3] = {{3, 0, 0}, {3, 1, 0}, {3, 1, 1}, {1, 1, 1}, {1, 0, 0}, {-3, -3, -3}};
  const double dirs[][3] = {{-1, 0, 0},   {0, -1, 0}, {-1, -1, 0},
                            {-1, -1, -1}, {1, 0, 0},  {0, 0, 1}};
  int hits = 0;
  for (const int type : {mjGEOM_BOX, mjGEOM_CYLINDER, mjGEOM_PLANE}) {
    for (const auto& s : starts) {
      const GeomRay ray(pos, mat, size, type, s);
      for (const auto& d0 : dirs) {
        double vec[3] = {d0[0], d0[1], d0[2]};
        mju_normalize3(vec);
        const double dot = vec[0] * vec[0] + vec[1] * vec[1] + vec[2] * vec[2];
        const double want = mju_rayGeom(pos, mat, size, s, vec, type);
        EXPECT_TRUE(SameBits(want, ray.Distance(vec, dot)))
            << "type " << type << " from (" << s[0] << ", " << s[1] << ", " << s[2] << ") along ("
            << d0[0] << ", " << d0[1] << ", " << d0[2] << "): mju_rayGeom " << want;
        hits += want >= 0.0;
      }
    }
  }
  EXPECT_GT(hits, 20);
}

}  // namespace
}  // namespace quadloop::sim

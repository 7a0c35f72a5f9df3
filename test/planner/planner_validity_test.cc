// Independent checks of what every planner variant returns (MakePlanner: search under acc and
// jrk control, search_collision_cost, path_based), on maps rasterised here from known shapes
// (discs, spheres, boxes). Nothing the planners accept a trajectory with is used: the trajectory
// is sampled every millimetre of arc length, each sample's cell is looked up here and tested
// against an inflation of the raw grid computed here by brute force (centre-to-centre distances,
// the definition in planner/distance_field.h), and against the shapes themselves; the limits,
// the start state, the rest at the goal and the continuity are checked on the same samples. The
// collision cost Jc the planners report is compared with a fine-step integral of
// U(d) = f_max (1 - d / d_thr)^k |v| along the trajectory (d: the inflated distance field at the
// sample's cell), within the error bound of a Riemann sum on the planner's documented pieces
// (N = ceil(v_max dt / res) per primitive), bounded from the same fine samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "planner/lattice_search.h"
#include "planner/planner.h"
#include "planner/search_planner.h"

namespace quadloop::planner {
namespace {

// An obstacle of the true world: a disc (2-D) or sphere (3-D), or an axis-aligned box.
struct Shape {
  bool ball;
  Eigen::Vector3d c;  // centre (ball) or min corner (box)
  Eigen::Vector3d h;  // radius in x (ball) or max corner (box)
};

// Euclidean distance from p to the shape (0 inside), first `dim` axes.
double DistanceTo(const Shape& s, const Eigen::Vector3d& p, int dim) {
  double d2 = 0.0;
  if (s.ball) {
    for (int i = 0; i < dim; ++i) d2 += (p[i] - s.c[i]) * (p[i] - s.c[i]);
    return std::max(0.0, std::sqrt(d2) - s.h.x());
  }
  for (int i = 0; i < dim; ++i) {
    const double e = std::max({s.c[i] - p[i], 0.0, p[i] - s.h[i]});
    d2 += e * e;
  }
  return std::sqrt(d2);
}

// Distance from the shape to the closed cell box [lo, hi] (0 if they meet).
double ShapeToCell(const Shape& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int dim) {
  double d2 = 0.0;
  if (s.ball) {
    for (int i = 0; i < dim; ++i) {
      const double e = std::max({lo[i] - s.c[i], 0.0, s.c[i] - hi[i]});
      d2 += e * e;
    }
    return std::max(0.0, std::sqrt(d2) - s.h.x());
  }
  for (int i = 0; i < dim; ++i) {
    const double e = std::max({s.c[i] - hi[i], 0.0, lo[i] - s.h[i]});
    d2 += e * e;
  }
  return std::sqrt(d2);
}

// A map of shapes: the grid (a cell is occupied iff its closed box meets a shape), and the
// brute-force inflation (free iff every occupied cell centre is farther than r, in cells
// squared with the inclusive slack of InflateGrid).
struct World {
  std::vector<Shape> shapes;
  OccupancyGrid grid;
  std::vector<char> free_inflated;
  double radius = 0.0;
};

World MakeWorld(int dim, const Eigen::Vector3d& origin, const Eigen::Vector3i& size, double res,
                std::vector<Shape> shapes, double radius) {
  World w;
  w.shapes = std::move(shapes);
  w.radius = radius;
  w.grid = OccupancyGrid(dim, origin, size, res, kFree);
  std::vector<Eigen::Vector3i> occupied;
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        const Eigen::Vector3d lo = origin + res * c.cast<double>();
        const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(res);
        for (const Shape& s : w.shapes) {
          if (ShapeToCell(s, lo, hi, dim) <= 0.0) {
            w.grid.Set(c, kOccupied);
            occupied.push_back(c);
            break;
          }
        }
      }
  const double r2 = (radius / res) * (radius / res) + 1e-9;
  w.free_inflated.assign(static_cast<size_t>(w.grid.num_cells()), 1);
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        for (const Eigen::Vector3i& o : occupied) {
          if ((c - o).cast<double>().squaredNorm() <= r2) {
            w.free_inflated[static_cast<size_t>(w.grid.Index(c))] = 0;
            break;
          }
        }
      }
  return w;
}

// The cell of p, computed here; false if outside the grid.
bool CellHere(const OccupancyGrid& g, const Eigen::Vector3d& p, Eigen::Vector3i* c) {
  for (int i = 0; i < 3; ++i) {
    (*c)[i] =
        i < g.dim() ? static_cast<int>(std::floor((p[i] - g.origin()[i]) / g.resolution())) : 0;
  }
  return g.InBounds(*c);
}

// Fine samples of a trajectory: at most `step_m` apart along the path (every segment cut
// evenly, its peak speed bounded from 200 samples plus a margin), with segment ends included.
struct Sample {
  double t;
  TrajectorySample s;
  int segment;
};
std::vector<Sample> FineSamples(const Trajectory& traj, double step_m) {
  std::vector<Sample> out;
  double t0 = 0.0;
  int index = 0;
  for (const PolySegment& seg : traj.segments()) {
    double vmax = 0.0;
    for (int k = 0; k <= 200; ++k) {
      vmax = std::max(vmax, EvaluateSegment(seg, seg.duration * k / 200.0, 1).norm());
    }
    const int n = std::max(1, static_cast<int>(std::ceil(1.5 * vmax * seg.duration / step_m)));
    for (int k = 0; k <= n; ++k) {
      const double tl = seg.duration * k / n;
      TrajectorySample s;
      s.p = EvaluateSegment(seg, tl, 0);
      s.v = EvaluateSegment(seg, tl, 1);
      s.a = EvaluateSegment(seg, tl, 2);
      out.push_back({t0 + tl, s, index});
    }
    t0 += seg.duration;
    ++index;
  }
  return out;
}

struct Query {
  Eigen::Vector3d start, start_v, goal;
};

// Checks `r` (a success) for `q` on `w` with limits of `c`; returns the number of samples.
size_t ExpectValid(const World& w, const PlannerConfig& c, const Query& q, const PlanResult& r,
                   bool goal_at_rest) {
  const int dim = w.grid.dim();
  const double res = w.grid.resolution();
  // A free inflated cell's centre is farther than r from every occupied cell centre, each shape
  // point lies in an occupied cell: every point of a free cell is at least r - sqrt(dim) res
  // from every shape.
  const double true_clearance = w.radius - std::sqrt(static_cast<double>(dim)) * res;
  const std::vector<Sample> samples = FineSamples(r.trajectory, 1e-3);
  int bad_cell = 0, bad_shape = 0, bad_limit = 0;
  double min_shape = std::numeric_limits<double>::infinity();
  for (const Sample& sm : samples) {
    Eigen::Vector3i cell;
    if (!CellHere(w.grid, sm.s.p, &cell) ||
        !w.free_inflated[static_cast<size_t>(w.grid.Index(cell))]) {
      if (bad_cell++ == 0) {
        ADD_FAILURE() << "t " << sm.t << " p " << sm.s.p.transpose() << " in an inflated cell";
      }
    }
    for (const Shape& s : w.shapes) {
      const double d = DistanceTo(s, sm.s.p, dim);
      min_shape = std::min(min_shape, d);
      if (d < true_clearance && bad_shape++ == 0) {
        ADD_FAILURE() << "t " << sm.t << " p " << sm.s.p.transpose() << " " << d
                      << " m from a shape";
      }
    }
    for (int i = 0; i < dim; ++i) {
      if ((std::abs(sm.s.v[i]) > c.v_max + 1e-6 || std::abs(sm.s.a[i]) > c.a_max + 1e-6) &&
          bad_limit++ == 0) {
        ADD_FAILURE() << "t " << sm.t << " axis " << i << " v " << sm.s.v[i] << " a " << sm.s.a[i];
      }
    }
  }
  EXPECT_EQ(bad_cell, 0);
  EXPECT_EQ(bad_shape, 0);
  EXPECT_EQ(bad_limit, 0);
  // The reported clearance is a raw-map figure (cell centres): it cannot exceed the true one by
  // more than a cell diagonal.
  EXPECT_LE(r.min_clearance_m, min_shape + std::sqrt(static_cast<double>(dim)) * res + 1e-9);
  // Starts at the request's state, continuous in position and velocity, ends where asked.
  const TrajectorySample s0 = r.trajectory.Sample(0.0);
  const TrajectorySample se = r.trajectory.Sample(r.trajectory.duration());
  for (int i = 0; i < dim; ++i) {
    EXPECT_NEAR(s0.p[i], q.start[i], 1e-9);
    EXPECT_NEAR(s0.v[i], q.start_v[i], 1e-9);
    EXPECT_LE(std::abs(se.p[i] - q.goal[i]), c.goal_tolerance + 1e-9);
    if (goal_at_rest) {
      EXPECT_NEAR(se.v[i], 0.0, 1e-9);
    }
  }
  for (size_t k = 1; k < samples.size(); ++k) {
    if (samples[k].segment != samples[k - 1].segment) {
      EXPECT_LT((samples[k].s.p - samples[k - 1].s.p).norm(), 1e-9) << "t " << samples[k].t;
      EXPECT_LT((samples[k].s.v - samples[k - 1].s.v).norm(), 1e-9) << "t " << samples[k].t;
    }
  }
  return samples.size();
}

// U(d) = f_max (1 - d / d_thr)^k for d < d_thr (f_max at d <= 0), written here.
double Potential(double d, const CollisionCostConfig& cc) {
  if (d >= cc.d_thr) return 0.0;
  if (d <= 0.0) return cc.f_max;
  return cc.f_max * std::pow(1.0 - d / cc.d_thr, cc.k);
}

// U at p: the inflated distance field at p's cell (looked up here), 0 outside.
double PotentialAt(const PlanningMap& map, const Eigen::Vector3d& p,
                   const CollisionCostConfig& cc) {
  Eigen::Vector3i cell;
  if (!CellHere(map.inflated, p, &cell)) return cc.f_max;
  return Potential(map.inflated_distance_m[static_cast<size_t>(map.inflated.Index(cell))], cc);
}

// The fine integral of U |v| (2-D: horizontal speed) over the trajectory, and the largest error
// a right Riemann sum on `pieces_per_segment` equal pieces of each segment can have against it:
// per piece, U_max |int |v| - |v_end| h| + (U_max - U_min) int |v|, from 2000 samples a piece.
struct Integral {
  double jc = 0.0, bound = 0.0;
};
Integral FineCollisionCost(const Trajectory& traj, const PlanningMap& map,
                           const CollisionCostConfig& cc, int pieces_per_segment) {
  Integral out;
  const int dim = map.dim();
  const auto speed = [dim](const PolySegment& seg, double t) {
    Eigen::Vector3d v = EvaluateSegment(seg, t, 1);
    if (dim == 2) v.z() = 0.0;
    return v.norm();
  };
  constexpr int kFine = 2000;
  for (const PolySegment& seg : traj.segments()) {
    if (seg.duration <= 0.0) continue;
    const double h = seg.duration / pieces_per_segment;
    for (int j = 0; j < pieces_per_segment; ++j) {
      double piece = 0.0, length = 0.0, u_min = 1e300, u_max = 0.0;
      for (int m = 0; m < kFine; ++m) {  // midpoint rule
        const double t = (j + (m + 0.5) / kFine) * h;
        const double u = PotentialAt(map, EvaluateSegment(seg, t, 0), cc);
        const double v = speed(seg, t);
        piece += u * v * h / kFine;
        length += v * h / kFine;
        u_min = std::min(u_min, u);
        u_max = std::max(u_max, u);
      }
      out.jc += piece;
      out.bound +=
          u_max * std::abs(length - speed(seg, (j + 1) * h) * h) + (u_max - u_min) * length + 1e-9;
    }
  }
  return out;
}

// Three 2-D maps and one 3-D map, the origins and resolutions not binary fractions.
struct Case {
  const char* name;
  World world;
  std::vector<Query> queries;
};

std::vector<Case> Cases(double radius) {
  const auto box = [](Eigen::Vector3d lo, Eigen::Vector3d hi) { return Shape{false, lo, hi}; };
  const auto ball = [](Eigen::Vector3d c, double r) {
    return Shape{true, c, Eigen::Vector3d(r, 0, 0)};
  };
  std::vector<Case> cases;
  cases.push_back(
      {"walls",
       MakeWorld(2, {-0.3, -0.2, 0}, {70, 40, 1}, 0.1,
                 {box({1.5, -0.2, 0}, {1.8, 2.3, 0}), box({3.6, 1.3, 0}, {3.9, 3.8, 0})}, radius),
       {{{0.3, 0.5, 0}, {0, 0, 0}, {6.2, 3.1, 0}},
        {{0.3, 3.1, 0}, {0.8, -0.3, 0}, {6.0, 0.4, 0}}}});
  cases.push_back(
      {"discs",
       MakeWorld(2, {0.05, 0.0, 0}, {45, 30, 1}, 0.15,
                 {ball({1.7, 1.2, 0}, 0.45), ball({3.3, 3.1, 0}, 0.6), ball({4.6, 1.4, 0}, 0.35),
                  ball({2.9, 0.0, 0}, 0.3)},
                 radius),
       {{{0.5, 0.6, 0}, {0, 0, 0}, {6.1, 3.9, 0}}, {{0.6, 3.8, 0}, {0.5, 0.5, 0}, {5.9, 0.7, 0}}}});
  cases.push_back({"slalom",
                   MakeWorld(2, {0.0, 0.0, 0}, {60, 35, 1}, 0.1,
                             {box({1.6, 0.0, 0}, {1.75, 2.4, 0}),
                              box({3.1, 1.1, 0}, {3.25, 3.5, 0}), ball({4.5, 1.0, 0}, 0.3)},
                             radius),
                   {{{0.5, 0.5, 0}, {0, 0, 0}, {5.5, 3.0, 0}}}});
  cases.push_back(
      {"3d",
       MakeWorld(3, {0.0, 0.1, 0.0}, {20, 14, 9}, 0.2,
                 {ball({1.9, 1.5, 0.8}, 0.45), box({2.6, 0.1, 0.0}, {2.8, 1.9, 1.8})}, radius),
       {{{0.5, 0.6, 0.9}, {0, 0, 0}, {3.5, 2.2, 0.9}}}});
  return cases;
}

// only_map: the jrk lattice needs more than the budget's expansions to reach rest in the other
// maps' narrow passages, so it flies the disc field only.
struct Variant {
  const char* name;
  PlannerConfig config;
  std::string only_map;
};

std::vector<Variant> Variants() {
  PlannerConfig base;
  base.u_max = 1.5;
  base.dt = 0.5;
  base.v_max = 1.5;
  base.a_max = 1.5;
  base.robot_radius = 0.3;
  base.goal_tolerance = 0.3;
  base.max_expansions = 400000;
  std::vector<Variant> v;
  v.push_back({"search", base, ""});
  PlannerConfig jrk = base;
  jrk.control = ControlOrder::kJrk;
  jrk.u_max = 1.0;
  v.push_back({"search_jrk", jrk, "discs"});
  PlannerConfig cc = base;
  cc.variant = PlannerVariant::kSearchCollisionCost;
  cc.collision_cost.d_thr = 0.6;
  cc.collision_cost.rho_c = 20.0;
  v.push_back({"search_collision_cost", cc, ""});
  PlannerConfig pb = base;
  pb.variant = PlannerVariant::kPathBased;
  v.push_back({"path_based", pb, ""});
  return v;
}

TEST(PlannerValidity, EveryVariantOnDenseSamplesAgainstTheShapes) {
  int solved = 0, total = 0;
  for (const Variant& var : Variants()) {
    for (Case& cs : Cases(var.config.robot_radius)) {
      if (!var.only_map.empty() && var.only_map != cs.name) continue;
      const PlanningMap map = BuildPlanningMap(cs.world.grid, var.config.robot_radius, false);
      std::unique_ptr<Planner> planner = MakePlanner(var.config);
      for (const Query& q : cs.queries) {
        SCOPED_TRACE(std::string(var.name) + " on " + cs.name + " from " +
                     std::to_string(q.start.x()) + "," + std::to_string(q.start.y()));
        PlanRequest rq;
        rq.start_p = q.start;
        rq.start_v = q.start_v;
        rq.goal_p = q.goal;
        rq.goal_at_rest = true;
        const PlanResult r = planner->Plan(rq, map);
        ++total;
        if (!r) {
          ADD_FAILURE() << "no plan: " << ToString(r.status);
          continue;
        }
        ++solved;
        EXPECT_GT(ExpectValid(cs.world, var.config, q, r, true), 1000u);
      }
    }
  }
  EXPECT_EQ(solved, total);
}

// The Jc each planner reports for its trajectory against the fine integral; for the
// search_collision_cost plan also the search's own Jc of the primitives (Jc = (cost - Jq - rho T)
// / rho_c with Jq and T from the primitives' controls, counted here).
TEST(PlannerValidity, CollisionCostIsTheIntegralOfThePotential) {
  int compared = 0, near = 0;
  for (const Variant& var : Variants()) {
    if (var.config.variant == PlannerVariant::kPathBased) continue;  // pieces not primitives
    for (Case& cs : Cases(var.config.robot_radius)) {
      if (!var.only_map.empty() && var.only_map != cs.name) continue;
      const PlanningMap map = BuildPlanningMap(cs.world.grid, var.config.robot_radius, false);
      std::unique_ptr<Planner> planner = MakePlanner(var.config);
      const int pieces = std::max(
          1, static_cast<int>(std::ceil(var.config.v_max * var.config.dt / map.resolution())));
      for (const Query& q : cs.queries) {
        SCOPED_TRACE(std::string(var.name) + " on " + cs.name);
        PlanRequest rq;
        rq.start_p = q.start;
        rq.start_v = q.start_v;
        rq.goal_p = q.goal;
        const PlanResult r = planner->Plan(rq, map);
        ASSERT_TRUE(r) << ToString(r.status);
        const Integral fine =
            FineCollisionCost(r.trajectory, map, var.config.collision_cost, pieces);
        EXPECT_NEAR(r.collision_cost, fine.jc, fine.bound)
            << "fine integral " << fine.jc << " bound " << fine.bound;
        ++compared;
        near += fine.jc > 0.05;  // it passed near obstacles: the check had teeth
      }
    }
  }
  EXPECT_EQ(compared, 6 + 2 + 6);
  EXPECT_GE(near, 8);

  // The lattice search itself, with a potential computed here from the distance field.
  for (Case& cs : Cases(0.3)) {
    if (cs.world.grid.dim() != 2) continue;
    PlannerConfig c = Variants()[2].config;
    const PlanningMap map = BuildPlanningMap(cs.world.grid, c.robot_radius, false);
    std::vector<float> potential(map.inflated_distance_m.size());
    for (size_t i = 0; i < potential.size(); ++i) {
      potential[i] = static_cast<float>(Potential(map.inflated_distance_m[i], c.collision_cost));
    }
    LatticeSearchOptions opt = LatticeOptionsFromConfig(c, map);
    opt.potential = &potential;
    opt.rho_c = c.collision_cost.rho_c;
    const Query& q = cs.queries.front();
    PrimitiveState st;
    st.p = q.start;
    st.v = q.start_v;
    LatticeSearch search;
    const LatticeSearchResult r = search.Search(st, q.goal, map.inflated, opt);
    ASSERT_EQ(r.status, PlanStatus::kSuccess) << cs.name;
    double jq = 0.0, time = 0.0;
    Trajectory traj;
    for (const Primitive& pr : r.primitives) {
      jq += pr.u.squaredNorm() * pr.dt;
      time += pr.dt;
      traj.Append(pr.ToSegment());
    }
    const int pieces = static_cast<int>(std::ceil(c.v_max * c.dt / map.resolution()));
    const Integral fine = FineCollisionCost(traj, map, c.collision_cost, pieces);
    EXPECT_GT(fine.jc, 0.05) << cs.name << ": the plan never came near an obstacle";
    EXPECT_NEAR(r.collision_cost, fine.jc, fine.bound) << cs.name;
    EXPECT_NEAR(r.cost, jq + c.rho * time + c.collision_cost.rho_c * r.collision_cost,
                1e-6 * r.cost)
        << cs.name;
    // The potential is float per cell: the float rounding (1e-7 relative) is all that separates
    // the reported Jc from a Riemann sum in doubles.
    EXPECT_LT(fine.bound, 0.5 * fine.jc + 0.05) << cs.name << ": the bound says nothing";
  }
}

}  // namespace
}  // namespace quadloop::planner

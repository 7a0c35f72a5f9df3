#pragma once
// A* over the lattice of constant-control motion primitives (the core of the search planner).
//
// Lattice: from a state, every control of the per-axis grid (Cartesian product over the map's
// axes) is applied for dt. A successor exists iff its primitive stays within the per-axis
// velocity/acceleration limits (closed-form extrema) and every sample of it lies on a free cell
// of the occupancy grid (and of the tunnel mask, if any), conservatively: the primitive is cut
// at t_j = j dt / N (N = LatticeSamplesPerPrimitive(), so each piece moves at most one cell per
// axis), and for each piece every cell of the box spanned by the per-axis coordinate ranges
// (end points and stationary points, closed form) must be free. The box contains the
// continuous curve, so no sampling of the returned trajectory can find it in an obstacle.
// Edge cost: |u|^2 dt + rho dt + rho_c Jc, Jc = sum_j U(p(t_j)) |v(t_j)| dt / N.
// Duplicate detection: states whose position, velocity (and acceleration) agree after rounding
// to kStateQuantum are the same node (lattice states agree up to floating round-off).
// Goal: the first expanded node inside the L-inf goal box (any velocity, like the reference);
// with goal_at_rest also per-axis |v_i| <= rest_speed (and |a_i| <= rest_acc under jrk), with
// goal_anywhere any node at rest (the stop search). The heuristics stay admissible and
// consistent: they bound the cost to the box, and every goal state at rest lies in the box (the
// stop search's own bound is derived at LatticeSearchOptions::goal_anywhere); consistency is a
// property of h and the edges alone, which do not change. So the first goal node expanded is
// still the optimal one (epsilon = 1).
//
// Stop check (stop_check_s > 0): a successor of a node reached at time t_n <= stop_check_s is
// rejected unless StopInKnownFree (planner/safe_stop.h) holds at the primitive's states at
// local times t_j = j dt / M (M = max(2 N, ceil(dt / kStopCheckMaxStep_s)); the state on the
// primitive, so under acc control a = u) with t_n + t_j <= stop_check_s, and, for a primitive
// that starts before stop_check_s and ends after it, at exactly t_j = stop_check_s - t_n: the
// states over [0, stop_check_s], what the loop checks (PlanRequest::stop_check_s), none after.
// With stop_check_primitive_end such a primitive is checked at its end state instead (stricter:
// a plan cannot start a motion whose braking room it needs only after the horizon, and rests
// through its first primitive instead; the rule of the 2-D studies). (t_n = stop_check_s is
// included so that the plan's state at exactly stop_check_s, whose acceleration is the next
// primitive's, is checked too.) The first layers
// are thereby time-dependent: which successors a state has depends on when it is reached. A*
// stays exact because those layers are made time-invariant: for depth k <= D = floor(
// stop_check_s / dt) the key includes k (the same (p, v, a) reached at two depths are two
// nodes), deeper nodes share one key as before (no check applies to their successors, so their
// validity does not depend on the depth). The search runs on the graph of (state, min(depth,
// D + 1)), whose edges and costs are fixed; the heuristics depend on the state only, so they
// stay admissible and consistent on it. Off (the default), every key has depth part 0 and the
// search is the same as without the check, bit for bit.
//
// Planned yaw (LatticeSearchOptions::yaw_controls non-empty; thesis section 5.2): the state
// gains the heading psi and yaw rate r, a 4th jointly searched dimension with its own primitive
// (constant yaw acceleration w for dt, |w| <= acc_max by the control set, |r| <= yaw_rate_max
// at both ends, hence throughout: r is linear). A successor combines every feasible position
// control with every feasible yaw input and is kept only if PrimitiveKeepsHeading holds (the
// field-of-view constraint, checked in continuous time and conservatively on every piece of the
// primitive). Edge cost + yaw_weight w^2 dt. The key includes the rounded (psi, r) (psi is not
// wrapped: headings 2 pi apart are distinct nodes). The heuristic is still the position one:
// it ignores the yaw cost (>= 0) and the heading constraint (which only removes edges), and
// every 4-D edge projects onto a position edge of the same position cost, so it stays
// admissible and consistent on the 4-D lattice. Without yaw (empty yaw_controls) every key's
// yaw part is 0, the hash is unchanged and the search is the one without yaw, bit for bit.
//
// Speed: the per-axis limit checks and sample cells of the (2 samples + 1) controls of an axis
// are computed once per distinct axis state in a search (cached: many nodes share the state of
// one axis) and combined for the (2s+1)^dim primitives (one add and one load per sample); the
// end states are computed per expansion from the node itself; open-addressing hash with generation
// stamps (no clearing between plans); binary heap with lazy deletion; closed successors are skipped
// before collision checking (the heuristics are consistent); all buffers are reused.
#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <vector>

#include "planner/heuristic.h"
#include "planner/occupancy_grid.h"
#include "planner/planner.h"
#include "planner/primitive.h"

namespace quadloop::planner {

constexpr double kStateQuantum = 1e-6;  // m, m/s, m/s^2: duplicate-detection rounding

/// Samples per primitive: ceil(v_max dt / resolution), at least 1.
int LatticeSamplesPerPrimitive(double v_max, double dt, double resolution);

/// One axis of a primitive cut into n_samples pieces: for piece j (t in [t_j, t_{j+1}]) the
/// lowest and highest cell index the coordinate reaches, and the cell of x(t_{j+1}). Returns
/// false (tables incomplete) if some piece leaves [0, size). Shared by the fast search and the
/// reference check so that both round identically.
/// With sweep == false only the sample points x(t_{j+1}) are used (lo = hi = end cell): the
/// point-sampling test of the reference implementation, which can clip obstacle corners.
bool AxisSweepCells(double p, double v, double a, double u, double dt, ControlOrder order,
                    int n_samples, double origin, double res, int size, bool sweep, int* lo,
                    int* hi, int* end_cell);

/// Reference (slow, straightforward) version of the search's collision test of a primitive on
/// the first `dim` axes: every cell of every piece's box is kFree in `grid` (and nonzero in
/// `allowed` if given).
bool PrimitiveSweepFree(const Primitive& pr, int dim, const OccupancyGrid& grid, int n_samples,
                        bool sweep, const std::vector<std::uint8_t>* allowed = nullptr);

struct LatticeSearchOptions {
  int dim = 2;  // 2 or 3 (from the map)
  ControlOrder order = ControlOrder::kAcc;
  std::vector<double> axis_controls;  // per-axis control values (AxisControlValues)
  double dt = 0.5;                    // s
  double v_max = 3.0;                 // m/s per axis
  double a_max = 3.0;                 // m/s^2 per axis
  double rho = 10.0;                  // time weight
  double goal_tolerance = 0.5;        // m
  double epsilon = 1.0;               // weighted A*, >= 1
  HeuristicKind heuristic = HeuristicKind::kLqmtSteps;
  std::int64_t max_expansions = 500000;  // budget
  double max_time_ms = 250.0;            // budget, ms (<= 0: none)
  bool sweep = true;                     // exact swept-box collision test (else samples)
  // Collision cost: per cell of the grid, U(d) (0 where no cost); empty = no collision cost.
  const std::vector<float>* potential = nullptr;
  double rho_c = 0.0;
  // Velocity term (Eq. 5.7): per cell the gradient of U, 3 floats (x, y, z) per cell, 1/m;
  // the edge cost gains rho_v * sum_j max(0, gradU(p_j) . v_j) |v_j| sample_dt over the same
  // samples as Jc. Needs `potential`; unused if rho_v == 0 or nullptr.
  const std::vector<float>* potential_gradient = nullptr;
  double rho_v = 0.0;
  // Allowed cells (tunnel), per cell of the grid, nonzero = allowed; nullptr = everywhere.
  const std::vector<std::uint8_t>* allowed = nullptr;
  // Optional: per cell, a lower bound on the distance from its centre to the nearest occupied
  // cell centre of `grid`, m, once distance_offset is subtracted: the inflated map's own field
  // (PlanningMap::inflated_distance_m, offset 0) or the raw field with the inflation's reach as
  // offset (PlanningMap::raw_distance_m, PlanningMap::InflationReach()). Only a shortcut: a
  // primitive whose bounding box stays closer to the start cell than that bound (minus one cell
  // diagonal) skips the per-cell test, with the same outcome. Unused with a tunnel or a
  // collision cost.
  const std::vector<double>* distance = nullptr;
  double distance_offset = 0.0;  // m, >= 0
  // Goal at rest (see above): rest tolerances from LatticeRestTolerances.
  bool goal_at_rest = false;
  double rest_speed = 0.0;  // m/s, per axis
  double rest_acc = 0.0;    // m/s^2, per axis (jrk only)
  // With goal_at_rest and heuristic lqmt_steps: bound the effort to the rest box
  // (HeuristicParams::rest_speed, planner/heuristic.h) instead of to a free end state. Both are
  // admissible and consistent, so the cost found is the same; the rest bound is the tighter (a
  // plan to rest from rest 12 m away: 2444 instead of 40721 expansions under jrk), and the order
  // of expansion, so the plan among equal-cost ones, may differ (planner.rest_bound).
  bool rest_bound = true;
  // Stop search: the goal is any state at rest (the goal position is ignored; implies
  // goal_at_rest). Heuristic, instead of `heuristic`: rho dt k with k = max_i ceil((|v_i| -
  // rest_speed) / (a_max dt)) (|a_i| <= a_max on a primitive, so one changes v_i by at most
  // a_max dt: admissible; k drops by at most one per step: consistent).
  bool goal_anywhere = false;
  // Stop check (see above), off if stop_check_s <= 0. known_free: per cell of the grid.
  const std::vector<std::uint8_t>* known_free = nullptr;
  double stop_check_s = 0.0;             // s
  double latency_s = 0.0;                // s
  double a_brake = 0.0;                  // m/s^2
  bool brake_keeps_acceleration = true;  // PlanRequest::brake_keeps_acceleration
  // Also the end state of a primitive that starts before stop_check_s and ends after it, instead
  // of its state at stop_check_s (planner.stop_check_until primitive_end).
  bool stop_check_primitive_end = false;
  // Planned yaw (see above), off if yaw_controls is empty (the start's yaw and yaw rate are
  // then ignored and every node's are 0).
  std::vector<double> yaw_controls;  // yaw accelerations w, rad/s^2 (YawControlValues)
  double yaw_rate_max = 0.0;         // rad/s
  double yaw_weight = 0.0;           // cost weight of int w^2 dt
  HeadingConstraint heading;         // field-of-view constraint (PrimitiveKeepsHeading)
  double rest_yaw_rate = 0.0;        // rad/s: goal_at_rest also asks |r| <= rest_yaw_rate
};

/// Rest tolerances on the lattice of `axis_controls` (per-axis control values; du = the least
/// positive one, 0 if none) and dt, with a 1e-9 slack:
///   acc: rest_speed = du dt / 2. Velocities of one axis move in steps of du dt from the start
///        velocity, so one of them is within half a step of 0; rest_acc = 0 (a is always 0).
///   jrk: rest_acc = du dt / 2 (accelerations move in steps of du dt); rest_speed = du dt^2 / 2.
///        After N steps with inputs m_k du, a_N = a_0 + du dt M (M = sum m_k) and v_N = v_0 +
///        N a_0 dt + (du dt^2 / 2) S, S = sum m_k (2 (N - k) - 1), so S = M mod 2: with M fixed
///        (|a_N| <= du dt / 2) the velocities reachable are spaced du dt^2, one within du dt^2 / 2
///        of 0 (for N large enough that S spans them; the map and the limits permitting).
void LatticeRestTolerances(const std::vector<double>& axis_controls, double dt, ControlOrder order,
                           double* rest_speed, double* rest_acc);

struct LatticeSearchResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Primitive> primitives;  // start to goal box (empty if start is in the box)
  double cost = 0.0;                  // Jq + rho T + rho_c Jc + rho_v Jv
  double control_cost = 0.0;          // Jq
  double collision_cost = 0.0;        // Jc (with the given potential)
  double yaw_cost = 0.0;              // Jy = int w^2 dt (planned yaw; weighted in `cost`)
  std::int64_t expanded = 0;
  std::int64_t stop_rejected = 0;  // successors rejected by the stop check
};

class LatticeSearch {
 public:
  /// Searches from `start` (assumed valid) to the box around `goal` on `grid` (free iff
  /// kFree). 2-D grids ignore z: the plan keeps start.p.z.
  LatticeSearchResult Search(const PrimitiveState& start, const Eigen::Vector3d& goal,
                             const OccupancyGrid& grid, const LatticeSearchOptions& options);

 private:
  struct Key {
    std::int64_t q[9];   // rounded p, v, a per axis
    std::int64_t qy[2];  // rounded yaw, yaw rate (0 without planned yaw)
    std::int32_t layer;  // stop check: depth + 1 for depth <= D, else 0 (always 0 when off)
    bool operator==(const Key& o) const;
  };
  struct Node {
    double p[3], v[3], a[3];
    double psi, r;  // yaw, yaw rate (0 without planned yaw)
    double g, h, jq, jc, jy;
    std::int32_t parent;
    std::int32_t control;   // combo index of the primitive from the parent
    std::int32_t ycontrol;  // yaw input index of the primitive from the parent
    std::int32_t layer;     // Key::layer
    bool closed;
  };
  struct Slot {  // 16 bytes: the key itself lives in the node
    std::uint64_t hash;
    std::int32_t node;
    std::uint32_t generation;
  };
  struct HeapItem {
    double f, g;
    std::int32_t node;
  };

  Key MakeKey(const double* p, const double* v, const double* a, double psi, double r) const;
  static std::uint64_t Hash(const Key& k);
  // Returns the slot holding key (generation current) or the empty slot to insert into.
  Slot& FindSlot(const Key& key, std::uint64_t hash);
  void GrowTable();

  std::vector<Node> nodes_;
  std::vector<Slot> table_;
  std::uint32_t generation_ = 0;
  std::size_t table_used_ = 0;
  std::vector<HeapItem> heap_;
  std::vector<std::uint8_t> blocked_;  // grid cell blocked (occupied or outside tunnel)
  // Per-axis cache: the primitives of one axis depend only on that axis' state (p, v, a) and
  // the control, so their limit checks, end states and sample tables are computed once per
  // distinct axis state (keyed like the search's states, rounded to kStateQuantum) and shared
  // by every node with that axis state. A block holds the nc controls of one axis state;
  // entry ic = block * nc + c.
  struct AxisSlot {
    std::uint64_t hash;
    std::int32_t block;
    std::uint32_t generation;
  };
  // The block of the axis state q = (axis, rounded p, v, a) with hash `hash`; a new block (its
  // index = the number of blocks so far) is registered if absent, and *added says so.
  std::int32_t FindOrAddAxisBlock(const std::int64_t* q, std::uint64_t hash, bool* added);
  std::vector<AxisSlot> axis_table_;
  std::size_t axis_table_used_ = 0;
  std::vector<std::int64_t> axis_block_key_;   // [block][axis, p, v, a] rounded
  std::vector<std::uint8_t> axis_ok_;          // [ic] within the v/a limits
  std::vector<std::int32_t> axis_cells_;       // [ic] sample table index, -1 none yet, -2 outside
  std::vector<double> axis_extent_;            // [ic] max |x(t) - x(0)| on [0, dt]
  std::vector<std::uint8_t> axis_box_inside_;  // [ic] x(0) +- extent inside the grid
  // Per expansion (from the node's own state, so successors do not depend on the cache):
  std::vector<std::int64_t> exp_q_;       // [axis][c][p,v,a] rounded end state (key part)
  std::vector<std::uint64_t> exp_hash_;   // [axis][c] hash of the key part
  std::vector<double> exp_end_;           // [axis][c][p,v,a]
  std::vector<double> exp_yaw_end_;       // [yc][psi, r] end yaw state of yaw input yc
  std::vector<std::int64_t> exp_yaw_q_;   // [yc][psi, r] rounded
  std::vector<std::uint8_t> exp_yaw_ok_;  // [yc] within the yaw rate limit
  // Sample tables, n_samples entries per table.
  std::vector<std::int64_t> axis_lo_;       // [table][j] stride-multiplied lowest cell
  std::vector<std::int32_t> axis_span_;     // [table][j] number of cells - 1 in piece j
  std::vector<std::int64_t> axis_endcell_;  // [table][j] stride-multiplied cell of x(t_j+1)
  std::vector<double> axis_vel_;            // [table][j] velocity at t_j+1
  std::vector<int> sweep_lo_, sweep_hi_, sweep_end_;  // scratch for AxisSweepCells
  struct Candidate {
    Key key;
    std::uint64_t hash;
    double p[3], v[3], a[3];
    double psi, r;
    double jq, jy;  // position effort, yaw effort (unweighted)
    int combo;
    int ci[3];
    int yc;  // yaw input index
  };
  std::vector<Candidate> candidates_;
  std::int64_t stop_rejected_ = 0;  // this search's stop-check rejections

  // The stages of Search (lattice_search.cc), in the order they run.
  struct SearchSetup;  // per-search constants (sampling, usable cells, heuristic, key parts)
  struct Expansion;    // the expanded node's state and what its successors share
  SearchSetup MakeSetup(const PrimitiveState& start, const Eigen::Vector3d& goal,
                        const OccupancyGrid& grid, const LatticeSearchOptions& options,
                        std::chrono::steady_clock::time_point t_begin);
  // Cells to test (0 = usable): the grid itself, or blocked_ built with the tunnel.
  const std::int8_t* UsableCells(const OccupancyGrid& grid,
                                 const std::vector<std::uint8_t>* allowed);
  void ResetWorkspace(const SearchSetup& s);
  void PushStart(const SearchSetup& s, const PrimitiveState& start);
  // The next open node (stale heap entries skipped), now closed; -1 if the open list is empty.
  std::int32_t PopOpen();
  bool OverBudget(const SearchSetup& s, std::int64_t expanded) const;
  void Expand(const SearchSetup& s, std::int32_t index);
  // Axis cache: the block (first entry / nc) of axis i's state, filled on first sight.
  std::int32_t AxisBlock(const SearchSetup& s, const Expansion& e, int i);
  // exp_*: end states, their key parts and hashes for axis i's feasible controls.
  void AxisEndStates(const SearchSetup& s, const Expansion& e, int i);
  double NodeClearance(const SearchSetup& s, const Expansion& e) const;
  // Fills candidates_ with the feasible, state-changing successors; returns their number.
  int CollectCandidates(const SearchSetup& s, const Expansion& e);
  // Look-up, pruning, swept-cell test, collision cost, and the open-list update of one successor.
  void Relax(const SearchSetup& s, const Expansion& e, const Candidate& cd);
  bool FreeByClearance(const SearchSetup& s, const Expansion& e, const Candidate& cd) const;
  // The stop check of cd's primitive from a node of the first layers (see above).
  bool StopCheckPasses(const SearchSetup& s, const Expansion& e, const Candidate& cd) const;
  // Planned yaw: PrimitiveKeepsHeading of cd's primitive.
  bool HeadingCheckPasses(const SearchSetup& s, const Expansion& e, const Candidate& cd) const;
  bool IsGoal(const SearchSetup& s, const Node& n) const;
  double NodeHeuristic(const SearchSetup& s, const Node& n) const;
  // Per axis the offset of cd's sample table in axis_lo_ etc. (built on first use) in base[i];
  // false if the primitive leaves the grid.
  bool AxisSampleTables(const SearchSetup& s, const Expansion& e, const Candidate& cd,
                        std::size_t* base);
  bool SweptCellsFree(const SearchSetup& s, const std::size_t* base) const;
  // rho_c Jc + rho_v Jv of the candidate's samples; Jc alone in *jc.
  double CollisionCost(const SearchSetup& s, const std::size_t* base, double* jc) const;
  // A new node for cd's state, registered in the empty `slot`; returns its index.
  std::int32_t AddNode(const SearchSetup& s, const Candidate& cd, Slot* slot);
  void Reconstruct(const SearchSetup& s, std::int32_t goal_node, LatticeSearchResult* result) const;
};

}  // namespace quadloop::planner

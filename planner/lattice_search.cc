#include "planner/lattice_search.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "config/check.h"
#include "planner/hash_mix.h"
#include "planner/heading_memo.h"
#include "planner/safe_stop.h"

// The search's stages run once per expansion or per candidate: inlined into Search, so that cutting
// it into named stages costs no calls in the hot loop (GCC and Clang).
#define QUADLOOP_STAGE __attribute__((always_inline)) inline

namespace quadloop::planner {

namespace {

constexpr std::size_t kInitialTableSize = std::size_t{1} << 15;

// Planned yaw: the heading check's verdicts, per thread (planner/heading_memo.h).
thread_local HeadingMemo heading_memo;

// Max-heap order: an item is "less" if it has a larger f; among equal f the larger g first.
struct HeapLess {
  template <typename T>
  bool operator()(const T& x, const T& y) const {
    return x.f > y.f || (x.f == y.f && x.g < y.g);
  }
};

inline std::uint64_t Mix(std::uint64_t x) { return SplitMix64Finalize(x); }

// Round half away from zero (as llround), inlined.
inline std::int64_t Round(double x) {
  return static_cast<std::int64_t>(x >= 0.0 ? x + 0.5 : x - 0.5);
}

// floor((x - origin) / res) exactly as OccupancyGrid::CellOf rounds, but with a multiplication
// unless the quotient is within 1e-6 of an integer (where the two could round differently).
inline double CellFloor(double x, double origin, double res, double inv_res) {
  const double f = (x - origin) * inv_res;
  const double k = std::floor(f);
  const double frac = f - k;
  if (frac < 1e-6 || frac > 1.0 - 1e-6) return std::floor((x - origin) / res);
  return k;
}

inline double SampleTime(int j, int n_samples, double dt) {
  return j == n_samples ? dt : j * (dt / n_samples);
}

}  // namespace

int LatticeSamplesPerPrimitive(double v_max, double dt, double resolution) {
  return std::max(1, static_cast<int>(std::ceil(v_max * dt / resolution - 1e-9)));
}

bool AxisSweepCells(double p, double v, double a, double u, double dt, ControlOrder order,
                    int n_samples, double origin, double res, int size, bool sweep, int* lo,
                    int* hi, int* end_cell) {
  const double inv_res = 1.0 / res;
  if (!sweep) {
    for (int j = 0; j < n_samples; ++j) {
      const double x1 = p + AxisOffset(v, a, u, SampleTime(j + 1, n_samples, dt), order);
      const double f = CellFloor(x1, origin, res, inv_res);
      if (!(f >= 0.0 && f < size)) return false;
      lo[j] = hi[j] = end_cell[j] = static_cast<int>(f);
    }
    return true;
  }
  double ts[2];
  const int n_stationary = AxisStationaryTimes(v, a, u, dt, order, ts);
  int s = 0;
  double x_prev = p;
  for (int j = 0; j < n_samples; ++j) {
    const double t0 = SampleTime(j, n_samples, dt);
    const double t1 = SampleTime(j + 1, n_samples, dt);
    const double x1 = p + AxisOffset(v, a, u, t1, order);
    double x_min = std::min(x_prev, x1), x_max = std::max(x_prev, x1);
    while (s < n_stationary && ts[s] <= t0) ++s;
    for (int k = s; k < n_stationary && ts[k] < t1; ++k) {
      const double xs = p + AxisOffset(v, a, u, ts[k], order);
      x_min = std::min(x_min, xs);
      x_max = std::max(x_max, xs);
    }
    const double f_lo = CellFloor(x_min, origin, res, inv_res);
    const double f_hi = CellFloor(x_max, origin, res, inv_res);
    if (!(f_lo >= 0.0 && f_hi < size)) return false;
    lo[j] = static_cast<int>(f_lo);
    hi[j] = static_cast<int>(f_hi);
    end_cell[j] = static_cast<int>(x1 == x_min   ? f_lo
                                   : x1 == x_max ? f_hi
                                                 : CellFloor(x1, origin, res, inv_res));
    x_prev = x1;
  }
  return true;
}

bool PrimitiveSweepFree(const Primitive& pr, int dim, const OccupancyGrid& grid, int n_samples,
                        bool sweep, const std::vector<std::uint8_t>* allowed) {
  std::vector<int> lo[3], hi[3], end[3];
  for (int i = 0; i < 3; ++i) {
    lo[i].assign(static_cast<std::size_t>(n_samples), 0);
    hi[i].assign(static_cast<std::size_t>(n_samples), 0);
    end[i].assign(static_cast<std::size_t>(n_samples), 0);
  }
  for (int i = 0; i < dim; ++i) {
    const double a0 = pr.order == ControlOrder::kAcc ? 0.0 : pr.start.a[i];
    if (!AxisSweepCells(pr.start.p[i], pr.start.v[i], a0, pr.u[i], pr.dt, pr.order, n_samples,
                        grid.origin()[i], grid.resolution(), grid.size()[i], sweep, lo[i].data(),
                        hi[i].data(), end[i].data())) {
      return false;
    }
  }
  for (int j = 0; j < n_samples; ++j) {
    for (int z = lo[2][j]; z <= hi[2][j]; ++z) {
      for (int y = lo[1][j]; y <= hi[1][j]; ++y) {
        for (int x = lo[0][j]; x <= hi[0][j]; ++x) {
          const Eigen::Vector3i c(x, y, z);
          if (grid.At(c) != kFree) return false;
          if (allowed != nullptr && (*allowed)[static_cast<std::size_t>(grid.Index(c))] == 0) {
            return false;
          }
        }
      }
    }
  }
  return true;
}

bool LatticeSearch::Key::operator==(const Key& o) const {
  for (int i = 0; i < 9; ++i) {
    if (q[i] != o.q[i]) return false;
  }
  return qy[0] == o.qy[0] && qy[1] == o.qy[1] && layer == o.layer;
}

void LatticeRestTolerances(const std::vector<double>& axis_controls, double dt, ControlOrder order,
                           double* rest_speed, double* rest_acc) {
  double du = 0.0;
  for (double u : axis_controls) {
    if (u > 0.0 && (du == 0.0 || u < du)) du = u;
  }
  constexpr double kSlack = 1e-9;
  if (order == ControlOrder::kAcc) {
    *rest_speed = 0.5 * du * dt + kSlack;
    *rest_acc = 0.0;
  } else {
    *rest_speed = 0.5 * du * dt * dt + kSlack;
    *rest_acc = 0.5 * du * dt + kSlack;
  }
}

LatticeSearch::Key LatticeSearch::MakeKey(const double* p, const double* v, const double* a,
                                          double psi, double r) const {
  Key k;
  for (int i = 0; i < 3; ++i) {
    k.q[3 * i] = Round(p[i] * (1.0 / kStateQuantum));
    k.q[3 * i + 1] = Round(v[i] * (1.0 / kStateQuantum));
    k.q[3 * i + 2] = Round(a[i] * (1.0 / kStateQuantum));
  }
  k.qy[0] = Round(psi * (1.0 / kStateQuantum));
  k.qy[1] = Round(r * (1.0 / kStateQuantum));
  k.layer = 0;
  return k;
}

namespace {
// Hash of one axis' rounded (p, v, a); the state hash combines the three axes.
inline std::uint64_t AxisHash(const std::int64_t* q, int axis) {
  return Mix(static_cast<std::uint64_t>(q[0]) * 0x9e3779b97f4a7c15ULL ^
             static_cast<std::uint64_t>(q[1]) * 0xc2b2ae3d27d4eb4fULL ^
             static_cast<std::uint64_t>(q[2]) * 0x165667b19e3779f9ULL ^
             static_cast<std::uint64_t>(axis + 1));
}
inline std::uint64_t CombineAxisHashes(std::uint64_t hx, std::uint64_t hy, std::uint64_t hz) {
  return Mix(hx ^ (hy * 0xff51afd7ed558ccdULL) ^ (hz * 0xc4ceb9fe1a85ec53ULL));
}
// The state hash with the key's layer (unchanged for layer 0, i.e. always without stop check).
inline std::uint64_t WithLayer(std::uint64_t h, std::int32_t layer) {
  return layer == 0 ? h : Mix(h ^ (static_cast<std::uint64_t>(layer) * 0xd6e8feb86659fd93ULL));
}
// The state hash with the key's yaw part (unchanged when it is 0, i.e. always without yaw).
inline std::uint64_t WithYaw(std::uint64_t h, const std::int64_t* qy) {
  if (qy[0] == 0 && qy[1] == 0) return h;
  return Mix(h ^ (static_cast<std::uint64_t>(qy[0]) * 0x9fb21c651e98df25ULL) ^
             (static_cast<std::uint64_t>(qy[1]) * 0xa0761d6478bd642fULL));
}
}  // namespace

std::uint64_t LatticeSearch::Hash(const Key& k) {
  return WithLayer(
      WithYaw(CombineAxisHashes(AxisHash(&k.q[0], 0), AxisHash(&k.q[3], 1), AxisHash(&k.q[6], 2)),
              k.qy),
      k.layer);
}

LatticeSearch::Slot& LatticeSearch::FindSlot(const Key& key, std::uint64_t hash) {
  const std::size_t mask = table_.size() - 1;
  std::size_t i = static_cast<std::size_t>(hash) & mask;
  while (true) {
    Slot& s = table_[i];
    if (s.generation != generation_) return s;
    if (s.hash == hash) {
      const Node& n = nodes_[static_cast<std::size_t>(s.node)];
      Key nk = MakeKey(n.p, n.v, n.a, n.psi, n.r);
      nk.layer = n.layer;
      if (nk == key) return s;
    }
    i = (i + 1) & mask;
  }
}

namespace {
// Doubles an open-addressing table (linear probing, power-of-two size, at least min_size),
// re-inserting the slots of generation `gen`; the others are empty.
template <typename SlotT>
void GrowSlotTable(std::vector<SlotT>& table, std::uint32_t gen, std::size_t min_size) {
  std::vector<SlotT> old;
  old.swap(table);
  table.assign(std::max(min_size, old.size() * 2), SlotT{});
  const std::size_t mask = table.size() - 1;
  for (const SlotT& s : old) {
    if (s.generation != gen) continue;
    std::size_t i = static_cast<std::size_t>(s.hash) & mask;
    while (table[i].generation == gen) i = (i + 1) & mask;
    table[i] = s;
  }
}
}  // namespace

void LatticeSearch::GrowTable() { GrowSlotTable(table_, generation_, 0); }

std::int32_t LatticeSearch::FindOrAddAxisBlock(const std::int64_t* q, std::uint64_t hash,
                                               bool* added) {
  if (2 * (axis_table_used_ + 1) > axis_table_.size()) {
    GrowSlotTable(axis_table_, generation_, 1024);  // grow (or create) the table
  }
  const std::size_t mask = axis_table_.size() - 1;
  std::size_t i = static_cast<std::size_t>(hash) & mask;
  while (true) {
    AxisSlot& s = axis_table_[i];
    if (s.generation != generation_) {
      const std::int32_t block = static_cast<std::int32_t>(axis_block_key_.size() / 4);
      s.hash = hash;
      s.block = block;
      s.generation = generation_;
      ++axis_table_used_;
      axis_block_key_.insert(axis_block_key_.end(), q, q + 4);
      *added = true;
      return block;
    }
    if (s.hash == hash) {
      const std::int64_t* k = &axis_block_key_[4 * static_cast<std::size_t>(s.block)];
      if (k[0] == q[0] && k[1] == q[1] && k[2] == q[2] && k[3] == q[3]) {
        *added = false;
        return s.block;
      }
    }
    i = (i + 1) & mask;
  }
}

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

// Per-search constants, derived once from the options and the grid; read-only while searching.
struct LatticeSearch::SearchSetup {
  const LatticeSearchOptions* opt = nullptr;
  const OccupancyGrid* grid = nullptr;
  Clock::time_point t_begin;
  int dim = 2;
  bool jrk = false;
  int nc = 0;                          // controls per axis
  int n_samples = 1;                   // pieces per primitive
  double sample_dt = 0.0;              // s, dt / n_samples
  double res = 0.0;                    // m, grid resolution
  double edge_time_cost = 0.0;         // rho dt
  double cell_diagonal = 0.0;          // m
  double clearance_offset = 0.0;       // m: cell diagonal + LatticeSearchOptions::distance_offset
  const double* ctrl = nullptr;        // [nc] per-axis control values
  const std::int8_t* cells = nullptr;  // per cell, 0 = usable
  const float* potential = nullptr;    // per cell U(d); nullptr: no collision cost
  const float* gradient = nullptr;     // per cell grad U (3 floats); nullptr: no velocity term
  const double* distance = nullptr;    // per cell clearance; nullptr: no shortcut
  std::int64_t stride[3] = {0, 0, 0};  // cell index step per axis
  HeuristicParams hp;
  Key fixed_key{};  // 2-D: the z part of every key (start z, v = a = 0)
  std::uint64_t fixed_axis_hash = 0;
  // Goal test (see LatticeSearchOptions).
  bool goal_at_rest = false;
  bool goal_anywhere = false;
  double rest_speed = 0.0, rest_acc = 0.0;
  double stop_h_step = 0.0;  // a_max dt: the stop heuristic's velocity change per step
  // Stop check: on, the deepest checked layer D, states per primitive M.
  bool stop_check = false;
  std::int32_t stop_last_depth = -1;
  int stop_samples = 0;
  const std::vector<std::uint8_t>* known_free = nullptr;
  // Planned yaw: on, the ny yaw inputs (a single 0 when off).
  bool yaw = false;
  int ny = 1;
  const double* yctrl = nullptr;
};

// The expanded node, copied (nodes_ may reallocate while its successors are added), with what
// its expansion shares between successors.
struct LatticeSearch::Expansion {
  std::int32_t index = -1;
  double p[3], v[3], a[3];
  double psi, r;
  double g, jq, jc, jy;
  int block_base[3] = {0, 0, 0};  // block * nc of axis i in the axis cache
  double clearance = 0.0;         // clearance of its cell minus a cell diagonal (or 0)
  std::int32_t layer = 0;         // Node::layer
};

LatticeSearchResult LatticeSearch::Search(const PrimitiveState& start, const Eigen::Vector3d& goal,
                                          const OccupancyGrid& grid,
                                          const LatticeSearchOptions& opt) {
  const Clock::time_point t_begin = Clock::now();  // the time budget includes the setup
  LatticeSearchResult result;
  // Everything the inner loops read, derived once.
  const SearchSetup s = MakeSetup(start, goal, grid, opt, t_begin);
  // Buffers are kept between searches; a new generation empties the hash tables.
  ResetWorkspace(s);
  if (s.yaw) heading_memo.Clear();  // the input sets' addresses may be reused
  PushStart(s, start);
  int goal_node = -1;
  for (std::int32_t index = PopOpen(); index >= 0; index = PopOpen()) {
    ++result.expanded;
    // Goal test on expansion (not on generation): with epsilon = 1 the plan is optimal.
    if (IsGoal(s, nodes_[static_cast<std::size_t>(index)])) {
      goal_node = index;
      break;
    }
    if (OverBudget(s, result.expanded)) {
      result.status = PlanStatus::kBudgetExhausted;
      result.stop_rejected = stop_rejected_;
      return result;
    }
    // Candidates from the axis cache, then the swept-cell test, collision cost and relax.
    Expand(s, index);
  }
  result.stop_rejected = stop_rejected_;
  if (goal_node < 0) {
    result.status = PlanStatus::kNoPath;
    return result;
  }
  // Primitives from the goal node back along the parents.
  Reconstruct(s, goal_node, &result);
  return result;
}

LatticeSearch::SearchSetup LatticeSearch::MakeSetup(const PrimitiveState& start,
                                                    const Eigen::Vector3d& goal,
                                                    const OccupancyGrid& grid,
                                                    const LatticeSearchOptions& opt,
                                                    Clock::time_point t_begin) {
  SearchSetup s;
  s.opt = &opt;
  s.grid = &grid;
  s.t_begin = t_begin;
  s.dim = opt.dim;
  s.jrk = opt.order == ControlOrder::kJrk;
  s.nc = static_cast<int>(opt.axis_controls.size());
  s.n_samples = LatticeSamplesPerPrimitive(opt.v_max, opt.dt, grid.resolution());
  s.sample_dt = opt.dt / s.n_samples;
  s.res = grid.resolution();
  s.edge_time_cost = opt.rho * opt.dt;
  s.cell_diagonal = s.res * std::sqrt(static_cast<double>(s.dim));
  s.clearance_offset = s.cell_diagonal + opt.distance_offset;
  s.ctrl = opt.axis_controls.data();
  s.cells = UsableCells(grid, opt.allowed);
  const bool velocity_term = opt.potential_gradient != nullptr && opt.rho_v > 0.0;
  s.potential = (opt.potential != nullptr && (opt.rho_c > 0.0 || velocity_term))
                    ? opt.potential->data()
                    : nullptr;
  if (s.potential != nullptr && velocity_term) {
    QUADLOOP_CHECK(opt.potential_gradient->size() == 3 * opt.potential->size(),
                   "lattice search: the potential gradient needs 3 values per cell");
    s.gradient = opt.potential_gradient->data();
  }
  // The clearance shortcut only holds where the grid alone decides (no tunnel, no cost).
  s.distance = (opt.distance != nullptr && opt.allowed == nullptr && s.potential == nullptr)
                   ? opt.distance->data()
                   : nullptr;
  if (s.distance != nullptr) {
    QUADLOOP_CHECK(opt.distance->size() == grid.data().size(),
                   "lattice search: the distance field needs one value per cell");
    QUADLOOP_CHECK(opt.distance_offset >= 0.0 && std::isfinite(opt.distance_offset),
                   "lattice search: the distance offset must be finite and >= 0");
  }
  s.stride[0] = 1;
  s.stride[1] = grid.size().x();
  s.stride[2] = static_cast<std::int64_t>(grid.size().x()) * grid.size().y();
  s.hp.dim = s.dim;
  s.hp.order = opt.order;
  s.hp.kind = opt.heuristic;
  s.hp.dt = opt.dt;
  s.hp.v_max = opt.v_max;
  s.hp.rho = opt.rho;
  s.hp.goal_tolerance = opt.goal_tolerance;
  s.hp.goal = goal;
  // Bounds of the relaxed dynamics of the cheap heuristic: the largest |u| of the lattice.
  double u_abs = 0.0;
  for (const double u : opt.axis_controls) u_abs = std::max(u_abs, std::abs(u));
  s.hp.a_bound = s.jrk ? opt.a_max : std::min(u_abs, opt.a_max);
  s.hp.j_bound = s.jrk ? u_abs : 0.0;
  // Goal at rest: lqmt_steps bounds the effort to the rest box (heuristic.h), unless the caller
  // asks for the free-end bound (LatticeSearchOptions::rest_bound).
  if (opt.goal_at_rest && !opt.goal_anywhere && opt.rest_bound &&
      opt.heuristic == HeuristicKind::kLqmtSteps) {
    s.hp.rest_speed = opt.rest_speed;
    s.hp.rest_acc = s.jrk ? opt.rest_acc : 0.0;
  }
  const double pz[3] = {0.0, 0.0, start.p.z()}, zero[3] = {0.0, 0.0, 0.0};
  s.fixed_key = MakeKey(pz, zero, zero, 0.0, 0.0);
  s.fixed_axis_hash = AxisHash(&s.fixed_key.q[6], 2);
  s.goal_anywhere = opt.goal_anywhere;
  s.goal_at_rest = opt.goal_at_rest || opt.goal_anywhere;
  s.rest_speed = opt.rest_speed;
  s.rest_acc = opt.rest_acc;
  s.stop_h_step = opt.a_max * opt.dt;
  static constexpr double kNoYawInput = 0.0;
  s.yaw = !opt.yaw_controls.empty();
  s.ny = s.yaw ? static_cast<int>(opt.yaw_controls.size()) : 1;
  s.yctrl = s.yaw ? opt.yaw_controls.data() : &kNoYawInput;
  s.stop_check = opt.stop_check_s > 0.0;
  if (s.stop_check) {
    QUADLOOP_CHECK(opt.known_free != nullptr &&
                       opt.known_free->size() == static_cast<std::size_t>(grid.num_cells()),
                   "lattice search: the stop check needs a known-free mask of the grid's size");
    QUADLOOP_CHECK(opt.a_brake > 0.0 && opt.latency_s >= 0.0,
                   "lattice search: the stop check needs a_brake > 0 and latency_s >= 0");
    s.known_free = opt.known_free;
    s.stop_last_depth = static_cast<std::int32_t>(std::floor(opt.stop_check_s / opt.dt + 1e-9));
    s.stop_samples =
        std::max(2 * s.n_samples, static_cast<int>(std::ceil(opt.dt / kStopCheckMaxStep_s - 1e-9)));
  }
  return s;
}

const std::int8_t* LatticeSearch::UsableCells(const OccupancyGrid& grid,
                                              const std::vector<std::uint8_t>* allowed) {
  // Without a tunnel the inflated grid is used as is (kFree == 0).
  if (allowed == nullptr) return grid.data().data();
  const std::size_t n = grid.data().size();
  blocked_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    blocked_[i] = (grid.data()[i] != kFree || (*allowed)[i] == 0) ? 1 : 0;
  }
  return reinterpret_cast<const std::int8_t*>(blocked_.data());
}

void LatticeSearch::ResetWorkspace(const SearchSetup& s) {
  // The hash table is invalidated by bumping the generation (no clearing between plans).
  if (table_.empty()) table_.assign(kInitialTableSize, Slot{});
  if (++generation_ == 0) {
    for (Slot& slot : table_) slot.generation = 0;
    generation_ = 1;
  }
  table_used_ = 0;
  nodes_.clear();
  heap_.clear();
  stop_rejected_ = 0;
  // The axis cache lives for one search (a new generation empties its table).
  axis_table_used_ = 0;
  if (generation_ == 1) {
    for (AxisSlot& slot : axis_table_) slot.generation = 0;  // first search, or counter wrapped
  }
  axis_block_key_.clear();
  axis_ok_.clear();
  axis_cells_.clear();
  axis_extent_.clear();
  axis_box_inside_.clear();
  axis_lo_.clear();
  axis_span_.clear();
  axis_endcell_.clear();
  axis_vel_.clear();
  const std::size_t n_axis = static_cast<std::size_t>(3 * s.nc);
  exp_end_.assign(3 * n_axis, 0.0);
  exp_q_.assign(3 * n_axis, 0);
  exp_hash_.assign(n_axis, 0);
  sweep_lo_.assign(static_cast<std::size_t>(s.n_samples), 0);
  sweep_hi_.assign(static_cast<std::size_t>(s.n_samples), 0);
  sweep_end_.assign(static_cast<std::size_t>(s.n_samples), 0);
  candidates_.resize(
      static_cast<std::size_t>((s.dim == 3 ? s.nc * s.nc * s.nc : s.nc * s.nc) * s.ny));
  exp_yaw_end_.assign(2 * static_cast<std::size_t>(s.ny), 0.0);
  exp_yaw_q_.assign(2 * static_cast<std::size_t>(s.ny), 0);
  exp_yaw_ok_.assign(static_cast<std::size_t>(s.ny), 1);
}

void LatticeSearch::PushStart(const SearchSetup& s, const PrimitiveState& start) {
  Node n{};
  for (int i = 0; i < 3; ++i) {
    n.p[i] = start.p[i];
    n.v[i] = i < s.dim ? start.v[i] : 0.0;
    n.a[i] = (s.jrk && i < s.dim) ? start.a[i] : 0.0;
  }
  n.psi = s.yaw ? start.yaw : 0.0;
  n.r = s.yaw ? start.yaw_rate : 0.0;
  n.g = 0.0;
  n.h = NodeHeuristic(s, n);
  n.parent = -1;
  n.control = -1;
  n.ycontrol = -1;
  n.layer = s.stop_check ? 1 : 0;  // depth 0
  n.closed = false;
  Key key = MakeKey(n.p, n.v, n.a, n.psi, n.r);
  key.layer = n.layer;
  const std::uint64_t hash = Hash(key);
  Slot& slot = FindSlot(key, hash);
  slot.hash = hash;
  slot.node = 0;
  slot.generation = generation_;
  ++table_used_;
  nodes_.push_back(n);
  heap_.push_back({s.opt->epsilon * n.h, 0.0, 0});
}

QUADLOOP_STAGE std::int32_t LatticeSearch::PopOpen() {
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), HeapLess{});
    const HeapItem item = heap_.back();
    heap_.pop_back();
    Node& n = nodes_[static_cast<std::size_t>(item.node)];
    if (n.closed || item.g > n.g) continue;  // stale entry (lazy deletion)
    n.closed = true;
    return item.node;
  }
  return -1;
}

bool LatticeSearch::OverBudget(const SearchSetup& s, std::int64_t expanded) const {
  if (expanded >= s.opt->max_expansions) return true;
  // The clock is read every 64 expansions only.
  if (s.opt->max_time_ms > 0.0 && (expanded & 63) == 0) {
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - s.t_begin).count();
    if (ms > s.opt->max_time_ms) return true;
  }
  return false;
}

QUADLOOP_STAGE void LatticeSearch::Expand(const SearchSetup& s, std::int32_t index) {
  Expansion e;
  e.index = index;
  const Node& cur = nodes_[static_cast<std::size_t>(index)];
  for (int i = 0; i < 3; ++i) {
    e.p[i] = cur.p[i];
    e.v[i] = cur.v[i];
    e.a[i] = cur.a[i];
  }
  e.psi = cur.psi;
  e.r = cur.r;
  e.g = cur.g;
  e.jq = cur.jq;
  e.jc = cur.jc;
  e.jy = cur.jy;
  e.layer = cur.layer;
  // Yaw inputs: end yaw states and the rate limit (r is linear: its ends bound it).
  if (s.yaw) {
    constexpr double kRateSlack = 1e-9;
    for (int yc = 0; yc < s.ny; ++yc) {
      const double w = s.yctrl[yc];
      const double psi1 = e.psi + YawOffset(e.r, w, s.opt->dt);
      const double r1 = YawRate(e.r, w, s.opt->dt);
      exp_yaw_ok_[static_cast<std::size_t>(yc)] =
          std::abs(r1) <= s.opt->yaw_rate_max + kRateSlack ? 1 : 0;
      exp_yaw_end_[2 * yc] = psi1;
      exp_yaw_end_[2 * yc + 1] = r1;
      exp_yaw_q_[2 * yc] = Round(psi1 * (1.0 / kStateQuantum));
      exp_yaw_q_[2 * yc + 1] = Round(r1 * (1.0 / kStateQuantum));
    }
  }
  // Per axis: the cached block of this axis state, then its end states from this node.
  for (int i = 0; i < s.dim; ++i) {
    e.block_base[i] = AxisBlock(s, e, i) * s.nc;
    AxisEndStates(s, e, i);
  }
  e.clearance = NodeClearance(s, e);
  const int n_cand = CollectCandidates(s, e);
  for (int k = 0; k < n_cand; ++k) Relax(s, e, candidates_[static_cast<std::size_t>(k)]);
}

QUADLOOP_STAGE std::int32_t LatticeSearch::AxisBlock(const SearchSetup& s, const Expansion& e,
                                                     int i) {
  const LatticeSearchOptions& opt = *s.opt;
  const double p = e.p[i], v = e.v[i], a = e.a[i];
  std::int64_t q[4] = {i, Round(p * (1.0 / kStateQuantum)), Round(v * (1.0 / kStateQuantum)),
                       Round(a * (1.0 / kStateQuantum))};
  const std::uint64_t qh = AxisHash(&q[1], i);
  bool added = false;
  const std::int32_t block = FindOrAddAxisBlock(q, qh, &added);
  if (!added) return block;
  // First sight of this axis state: limit checks and extents of its nc controls (sample tables
  // are built on first use, in AxisSampleTables).
  for (int c = 0; c < s.nc; ++c) {
    const double u = s.ctrl[c];
    const bool ok = AxisWithinLimits(v, a, u, opt.dt, opt.order, opt.v_max, opt.a_max);
    axis_ok_.push_back(ok);
    axis_cells_.push_back(-1);
    double ext = 0.0;
    bool box_inside = false;
    if (ok && s.distance != nullptr) {
      // Extent of the axis motion: end point and stationary points.
      ext = std::abs(AxisOffset(v, a, u, opt.dt, opt.order));
      double ts[2];
      const int n_st = AxisStationaryTimes(v, a, u, opt.dt, opt.order, ts);
      for (int k = 0; k < n_st; ++k) {
        ext = std::max(ext, std::abs(AxisOffset(v, a, u, ts[k], opt.order)));
      }
      ext += 1e-9;
      const double o = s.grid->origin()[i];
      box_inside = std::floor((p - ext - o) / s.res) >= 0.0 &&
                   std::floor((p + ext - o) / s.res) < s.grid->size()[i];
    }
    axis_extent_.push_back(ext);
    axis_box_inside_.push_back(box_inside);
  }
  return block;
}

QUADLOOP_STAGE void LatticeSearch::AxisEndStates(const SearchSetup& s, const Expansion& e, int i) {
  // From the node's own state, so successors do not depend on the cache's rounding.
  const LatticeSearchOptions& opt = *s.opt;
  const double p = e.p[i], v = e.v[i], a = e.a[i];
  for (int c = 0; c < s.nc; ++c) {
    if (!axis_ok_[static_cast<std::size_t>(e.block_base[i] + c)]) continue;
    const int ic = i * s.nc + c;
    const double u = s.ctrl[c];
    exp_end_[3 * ic] = p + AxisOffset(v, a, u, opt.dt, opt.order);
    exp_end_[3 * ic + 1] = AxisVelocity(v, a, u, opt.dt, opt.order);
    exp_end_[3 * ic + 2] = s.jrk ? AxisAcceleration(a, u, opt.dt, opt.order) : 0.0;
    for (int k = 0; k < 3; ++k) {
      exp_q_[3 * ic + k] = Round(exp_end_[3 * ic + k] * (1.0 / kStateQuantum));
    }
    exp_hash_[ic] = AxisHash(&exp_q_[3 * ic], i);
  }
}

QUADLOOP_STAGE double LatticeSearch::NodeClearance(const SearchSetup& s, const Expansion& e) const {
  // See LatticeSearchOptions::distance.
  if (s.distance == nullptr) return 0.0;
  std::int64_t idx = 0;
  for (int i = 0; i < s.dim; ++i) {
    idx +=
        static_cast<std::int64_t>(std::floor((e.p[i] - s.grid->origin()[i]) / s.res)) * s.stride[i];
  }
  return s.distance[idx] - s.clearance_offset;
}

QUADLOOP_STAGE int LatticeSearch::CollectCandidates(const SearchSetup& s, const Expansion& e) {
  // The dynamically feasible successors, their keys, and prefetches of their hash slots (the
  // table is far larger than the cache: overlapping the misses pays).
  const int dim = s.dim, nc = s.nc;
  int n_cand = 0;
  int ci[3] = {0, 0, 0};
  const int n_combo = dim == 3 ? nc * nc * nc : nc * nc;
  const std::size_t mask = table_.size() - 1;
  // Successors of layer-k nodes (depth k - 1) have depth k: still a layer if k <= D.
  const std::int32_t child_layer = (e.layer != 0 && e.layer <= s.stop_last_depth) ? e.layer + 1 : 0;
  for (int combo = 0; combo < n_combo; ++combo) {
    if (combo > 0) {
      for (int i = 0; i < dim; ++i) {
        if (++ci[i] < nc) break;
        ci[i] = 0;
      }
    }
    bool ok = true;
    bool still_p = true;  // the position primitive would leave the position state unchanged
    double jq = 0.0;
    for (int i = 0; i < dim; ++i) {
      if (!axis_ok_[static_cast<std::size_t>(e.block_base[i] + ci[i])]) {
        ok = false;
        break;
      }
      const double u = s.ctrl[ci[i]];
      jq += u * u;
      if (u != 0.0 || e.v[i] != 0.0 || e.a[i] != 0.0) still_p = false;
    }
    if (!ok) continue;
    // Without yaw: one yaw input, 0, with a zero yaw state.
    for (int yc = 0; yc < s.ny; ++yc) {
      const double w = s.yctrl[yc];
      if (!exp_yaw_ok_[static_cast<std::size_t>(yc)]) continue;
      if (still_p && w == 0.0 && e.r == 0.0) continue;  // the state would not change
      Candidate& cd = candidates_[static_cast<std::size_t>(n_cand++)];
      cd.jq = jq * s.opt->dt;
      cd.jy = w * w * s.opt->dt;
      cd.combo = combo;
      cd.yc = yc;
      if (s.yaw) {
        cd.psi = exp_yaw_end_[2 * yc];
        cd.r = exp_yaw_end_[2 * yc + 1];
        cd.key.qy[0] = exp_yaw_q_[2 * yc];
        cd.key.qy[1] = exp_yaw_q_[2 * yc + 1];
      } else {
        cd.psi = cd.r = 0.0;
        cd.key.qy[0] = cd.key.qy[1] = 0;
      }
      for (int i = 0; i < 3; ++i) {
        cd.ci[i] = ci[i];
        if (i < dim) {
          const int ic = i * nc + ci[i];
          cd.p[i] = exp_end_[3 * ic];
          cd.v[i] = exp_end_[3 * ic + 1];
          cd.a[i] = exp_end_[3 * ic + 2];
        } else {
          cd.p[i] = e.p[i];
          cd.v[i] = 0.0;
          cd.a[i] = 0.0;
        }
      }
      // Key and hash from the per-axis parts (identical to MakeKey/Hash of the state).
      std::uint64_t ah[3] = {s.fixed_axis_hash, s.fixed_axis_hash, s.fixed_axis_hash};
      for (int i = 0; i < 3; ++i) {
        if (i < dim) {
          const int ic = i * nc + ci[i];
          for (int k = 0; k < 3; ++k) cd.key.q[3 * i + k] = exp_q_[3 * ic + k];
          ah[i] = exp_hash_[ic];
        } else {
          for (int k = 0; k < 3; ++k) cd.key.q[3 * i + k] = s.fixed_key.q[3 * i + k];
        }
      }
      cd.key.layer = child_layer;
      cd.hash = WithLayer(WithYaw(CombineAxisHashes(ah[0], ah[1], ah[2]), cd.key.qy), child_layer);
      __builtin_prefetch(&table_[static_cast<std::size_t>(cd.hash) & mask]);
    }
  }
  return n_cand;
}

QUADLOOP_STAGE void LatticeSearch::Relax(const SearchSetup& s, const Expansion& e,
                                         const Candidate& cd) {
  // Closed or non-improving successors are skipped before the collision test (consistent h).
  Slot* slot = &FindSlot(cd.key, cd.hash);
  const bool exists = slot->generation == generation_;
  double old_g = std::numeric_limits<double>::infinity();
  if (exists) {
    const Node& n = nodes_[static_cast<std::size_t>(slot->node)];
    if (n.closed) return;
    old_g = n.g;
  }
  const double yaw_cost = s.opt->yaw_weight * cd.jy;               // 0 without yaw
  if (e.g + cd.jq + s.edge_time_cost + yaw_cost >= old_g) return;  // cannot improve (Jc >= 0)

  std::size_t base[3] = {0, 0, 0};  // per axis: offset of its sample table
  if (!FreeByClearance(s, e, cd)) {
    if (!AxisSampleTables(s, e, cd, base)) return;  // leaves the grid
    if (!SweptCellsFree(s, base)) return;
  }
  if (e.layer != 0 && !StopCheckPasses(s, e, cd)) {
    ++stop_rejected_;
    return;
  }
  if (s.yaw && !HeadingCheckPasses(s, e, cd)) return;
  double jc = 0.0;
  const double weighted = s.potential != nullptr ? CollisionCost(s, base, &jc) : 0.0;
  const double g_new = s.yaw ? e.g + cd.jq + s.edge_time_cost + weighted + yaw_cost
                             : e.g + cd.jq + s.edge_time_cost + weighted;
  if (g_new >= old_g) return;

  std::int32_t child;
  if (exists) {
    child = slot->node;
  } else {
    child = AddNode(s, cd, slot);
  }
  Node& cn = nodes_[static_cast<std::size_t>(child)];
  cn.g = g_new;
  cn.jq = e.jq + cd.jq;
  cn.jc = e.jc + jc;
  cn.jy = e.jy + cd.jy;
  cn.parent = e.index;
  cn.control = cd.combo;
  cn.ycontrol = cd.yc;
  heap_.push_back({g_new + s.opt->epsilon * cn.h, g_new, child});
  std::push_heap(heap_.begin(), heap_.end(), HeapLess{});
}

QUADLOOP_STAGE bool LatticeSearch::FreeByClearance(const SearchSetup& s, const Expansion& e,
                                                   const Candidate& cd) const {
  // The primitive's bounding box stays within the node's clearance: no per-cell test needed.
  if (s.distance == nullptr || !(e.clearance > 0.0)) return false;
  double r2 = 0.0;
  bool inside = true;
  for (int i = 0; i < s.dim; ++i) {
    const std::size_t ic = static_cast<std::size_t>(e.block_base[i] + cd.ci[i]);
    r2 += axis_extent_[ic] * axis_extent_[ic];
    inside = inside && axis_box_inside_[ic];
  }
  return inside && r2 < e.clearance * e.clearance;
}

QUADLOOP_STAGE bool LatticeSearch::AxisSampleTables(const SearchSetup& s, const Expansion& e,
                                                    const Candidate& cd, std::size_t* base) {
  // Per-axis sample tables, built on first use in this search; false if one leaves the grid.
  const LatticeSearchOptions& opt = *s.opt;
  const int n_samples = s.n_samples;
  for (int i = 0; i < s.dim; ++i) {
    const std::size_t ic = static_cast<std::size_t>(e.block_base[i] + cd.ci[i]);
    if (axis_cells_[ic] == -1) {
      const double u = s.ctrl[cd.ci[i]];
      const bool inside = AxisSweepCells(e.p[i], e.v[i], e.a[i], u, opt.dt, opt.order, n_samples,
                                         s.grid->origin()[i], s.res, s.grid->size()[i], opt.sweep,
                                         sweep_lo_.data(), sweep_hi_.data(), sweep_end_.data());
      if (!inside) {
        axis_cells_[ic] = -2;
      } else {
        axis_cells_[ic] = static_cast<std::int32_t>(axis_lo_.size() / n_samples);
        for (int j = 0; j < n_samples; ++j) {
          axis_lo_.push_back(sweep_lo_[j] * s.stride[i]);
          axis_span_.push_back(sweep_hi_[j] - sweep_lo_[j]);
          if (s.potential != nullptr) {
            axis_endcell_.push_back(sweep_end_[j] * s.stride[i]);
            axis_vel_.push_back(
                AxisVelocity(e.v[i], e.a[i], u, SampleTime(j + 1, n_samples, opt.dt), opt.order));
          }
        }
      }
    }
    if (axis_cells_[ic] == -2) return false;
    base[i] = static_cast<std::size_t>(axis_cells_[ic]) * static_cast<std::size_t>(n_samples);
  }
  return true;
}

QUADLOOP_STAGE bool LatticeSearch::SweptCellsFree(const SearchSetup& s,
                                                  const std::size_t* base) const {
  // Every cell of every piece's box is usable; a one-cell box is a single load.
  const std::int8_t* cells = s.cells;
  const std::int64_t* stride = s.stride;
  const int n_samples = s.n_samples;
  const std::int64_t* lo_x = &axis_lo_[base[0]];
  const std::int64_t* lo_y = &axis_lo_[base[1]];
  const std::int32_t* sp_x = &axis_span_[base[0]];
  const std::int32_t* sp_y = &axis_span_[base[1]];
  bool ok = true;
  if (s.dim == 3) {
    const std::int64_t* lo_z = &axis_lo_[base[2]];
    const std::int32_t* sp_z = &axis_span_[base[2]];
    for (int j = 0; j < n_samples && ok; ++j) {
      if ((sp_x[j] | sp_y[j] | sp_z[j]) == 0) {
        ok = cells[lo_x[j] + lo_y[j] + lo_z[j]] == 0;
        continue;
      }
      for (int z = 0; z <= sp_z[j] && ok; ++z) {
        for (int y = 0; y <= sp_y[j] && ok; ++y) {
          const std::int64_t row = lo_x[j] + lo_y[j] + y * stride[1] + lo_z[j] + z * stride[2];
          for (int x = 0; x <= sp_x[j]; ++x) {
            if (cells[row + x] != 0) {
              ok = false;
              break;
            }
          }
        }
      }
    }
  } else {
    for (int j = 0; j < n_samples && ok; ++j) {
      if ((sp_x[j] | sp_y[j]) == 0) {
        ok = cells[lo_x[j] + lo_y[j]] == 0;
        continue;
      }
      for (int y = 0; y <= sp_y[j] && ok; ++y) {
        const std::int64_t row = lo_x[j] + lo_y[j] + y * stride[1];
        for (int x = 0; x <= sp_x[j]; ++x) {
          if (cells[row + x] != 0) {
            ok = false;
            break;
          }
        }
      }
    }
  }
  return ok;
}

QUADLOOP_STAGE double LatticeSearch::CollisionCost(const SearchSetup& s, const std::size_t* base,
                                                   double* jc_out) const {
  // Jc: right Riemann sum of U(p) |v| over the pieces; Jv (velocity term, if on): of
  // max(0, grad U(p) . v) |v| at the same samples. Both >= 0, so the heuristic stays admissible.
  double jc = 0.0;
  double jv = 0.0;
  for (int j = 0; j < s.n_samples; ++j) {
    std::int64_t idx = 0;
    double s2 = 0.0;
    for (int i = 0; i < s.dim; ++i) {
      idx += axis_endcell_[base[i] + j];
      const double vi = axis_vel_[base[i] + j];
      s2 += vi * vi;
    }
    const float u = s.potential[idx];
    if (u > 0.0f) jc += u * std::sqrt(s2);
    if (s.gradient != nullptr) {
      const float* g = s.gradient + 3 * idx;
      double du_dt = 0.0;
      for (int i = 0; i < s.dim; ++i) du_dt += g[i] * axis_vel_[base[i] + j];
      if (du_dt > 0.0) jv += du_dt * std::sqrt(s2);
    }
  }
  jc *= s.sample_dt;
  *jc_out = jc;
  if (s.gradient == nullptr) return s.opt->rho_c * jc;
  return s.opt->rho_c * jc + s.opt->rho_v * (jv * s.sample_dt);
}

QUADLOOP_STAGE std::int32_t LatticeSearch::AddNode(const SearchSetup& s, const Candidate& cd,
                                                   Slot* slot) {
  // Registers the candidate's state in `slot` (g, parent: set by the caller).
  const std::int32_t child = static_cast<std::int32_t>(nodes_.size());
  slot->hash = cd.hash;
  slot->node = child;
  slot->generation = generation_;
  ++table_used_;
  Node n{};
  for (int i = 0; i < 3; ++i) {
    n.p[i] = cd.p[i];
    n.v[i] = cd.v[i];
    n.a[i] = cd.a[i];
  }
  n.psi = cd.psi;
  n.r = cd.r;
  n.h = NodeHeuristic(s, n);
  n.layer = cd.key.layer;
  n.closed = false;
  nodes_.push_back(n);
  if (2 * table_used_ > table_.size()) GrowTable();
  return child;
}

bool LatticeSearch::StopCheckPasses(const SearchSetup& s, const Expansion& e,
                                    const Candidate& cd) const {
  const LatticeSearchOptions& opt = *s.opt;
  constexpr double kTimeSlack = 1e-9;
  const double t_node = (e.layer - 1) * opt.dt;
  const int m = s.stop_samples;
  // A primitive that starts before stop_check_s and ends after it is checked at exactly
  // stop_check_s as well (the last state the check covers), or at its end state
  // (stop_check_primitive_end).
  const double t_horizon = opt.stop_check_s - t_node;
  const bool last_check = opt.stop_check_primitive_end
                              ? t_horizon > kTimeSlack
                              : t_horizon > kTimeSlack && t_horizon < opt.dt - kTimeSlack;
  const double t_last = opt.stop_check_primitive_end ? opt.dt : t_horizon;
  for (int j = 0; j <= m; ++j) {
    double t = SampleTime(j, m, opt.dt);
    if (t_node + t > opt.stop_check_s + kTimeSlack) {
      if (!last_check) break;  // later samples are later still
      j = m;
      t = t_last;
    }
    TrajectorySample ts;
    ts.p.z() = e.p[2];
    for (int i = 0; i < s.dim; ++i) {
      const double u = s.ctrl[cd.ci[i]];
      ts.p[i] = e.p[i] + AxisOffset(e.v[i], e.a[i], u, t, opt.order);
      ts.v[i] = AxisVelocity(e.v[i], e.a[i], u, t, opt.order);
      ts.a[i] = opt.brake_keeps_acceleration ? AxisAcceleration(e.a[i], u, t, opt.order) : 0.0;
    }
    if (!StopInKnownFree(ts, opt.latency_s, opt.a_brake, *s.grid, *s.known_free)) return false;
  }
  return true;
}

bool LatticeSearch::HeadingCheckPasses(const SearchSetup& s, const Expansion& e,
                                       const Candidate& cd) const {
  Primitive pr;
  pr.dt = s.opt->dt;
  pr.order = s.opt->order;
  for (int i = 0; i < s.dim; ++i) {
    pr.start.p[i] = e.p[i];
    pr.start.v[i] = e.v[i];
    pr.start.a[i] = e.a[i];
    pr.u[i] = s.ctrl[cd.ci[i]];
  }
  pr.has_yaw = true;
  pr.start.yaw = e.psi;
  pr.start.yaw_rate = e.r;
  pr.yaw_u = s.yctrl[cd.yc];
  const int n_combo = s.dim == 3 ? s.nc * s.nc * s.nc : s.nc * s.nc;
  const std::array<std::uint64_t, 3> inputs = {
      static_cast<std::uint64_t>(s.dim) | static_cast<std::uint64_t>(s.nc) << 8 |
          static_cast<std::uint64_t>(s.ny) << 32,
      reinterpret_cast<std::uintptr_t>(s.ctrl), reinterpret_cast<std::uintptr_t>(s.yctrl)};
  return heading_memo.Keeps(pr, s.opt->heading, cd.combo * s.ny + cd.yc, n_combo * s.ny, inputs);
}

QUADLOOP_STAGE bool LatticeSearch::IsGoal(const SearchSetup& s, const Node& n) const {
  if (!s.goal_anywhere && !InGoalBox(s.hp, n.p)) return false;
  if (!s.goal_at_rest) return true;
  if (s.yaw && std::abs(n.r) > s.opt->rest_yaw_rate) return false;
  for (int i = 0; i < s.dim; ++i) {
    if (std::abs(n.v[i]) > s.rest_speed) return false;
    if (s.jrk && std::abs(n.a[i]) > s.rest_acc) return false;
  }
  return true;
}

QUADLOOP_STAGE double LatticeSearch::NodeHeuristic(const SearchSetup& s, const Node& n) const {
  if (!s.goal_anywhere) return Heuristic(s.hp, n.p, n.v, n.a);
  // Whole steps to slow every axis to rest_speed at a_max (LatticeSearchOptions::goal_anywhere).
  double k = 0.0;
  for (int i = 0; i < s.dim; ++i) {
    k = std::max(k, std::ceil((std::abs(n.v[i]) - s.rest_speed) / s.stop_h_step - 1e-6));
  }
  return s.opt->rho * s.opt->dt * k;
}

void LatticeSearch::Reconstruct(const SearchSetup& s, std::int32_t goal_node,
                                LatticeSearchResult* result) const {
  const Node& gn = nodes_[static_cast<std::size_t>(goal_node)];
  result->status = PlanStatus::kSuccess;
  result->cost = gn.g;
  result->control_cost = gn.jq;
  result->collision_cost = gn.jc;
  result->yaw_cost = gn.jy;
  for (int n = goal_node; nodes_[static_cast<std::size_t>(n)].parent >= 0;
       n = nodes_[static_cast<std::size_t>(n)].parent) {
    const Node& child = nodes_[static_cast<std::size_t>(n)];
    // Relaxation may re-parent a node to a later one, but only for a strictly smaller g, so the
    // chain cannot cycle: it is shorter than the node count.
    QUADLOOP_CHECK(result->primitives.size() < nodes_.size(),
                   "lattice search: the parent chain of the goal does not reach the start");
    const Node& par = nodes_[static_cast<std::size_t>(child.parent)];
    Primitive pr;
    pr.dt = s.opt->dt;
    pr.order = s.opt->order;
    for (int i = 0; i < 3; ++i) {
      pr.start.p[i] = par.p[i];
      pr.start.v[i] = par.v[i];
      pr.start.a[i] = par.a[i];
    }
    int c = child.control;
    for (int i = 0; i < s.dim; ++i) {
      pr.u[i] = s.ctrl[c % s.nc];
      c /= s.nc;
    }
    if (s.yaw) {
      pr.has_yaw = true;
      pr.start.yaw = par.psi;
      pr.start.yaw_rate = par.r;
      pr.yaw_u = s.yctrl[child.ycontrol];
    }
    result->primitives.push_back(pr);
  }
  std::reverse(result->primitives.begin(), result->primitives.end());
}

}  // namespace quadloop::planner

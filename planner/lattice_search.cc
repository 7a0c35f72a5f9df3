#include "planner/lattice_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace quadloop::planner {

namespace {

constexpr std::size_t kInitialTableSize = std::size_t{1} << 15;

// Max-heap order: an item is "less" if it has a larger f; among equal f the larger g first.
struct HeapLess {
  template <typename T>
  bool operator()(const T& x, const T& y) const {
    return x.f > y.f || (x.f == y.f && x.g < y.g);
  }
};

inline std::uint64_t Mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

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
  return true;
}

LatticeSearch::Key LatticeSearch::MakeKey(const double* p, const double* v,
                                          const double* a) const {
  Key k;
  for (int i = 0; i < 3; ++i) {
    k.q[3 * i] = Round(p[i] * (1.0 / kStateQuantum));
    k.q[3 * i + 1] = Round(v[i] * (1.0 / kStateQuantum));
    k.q[3 * i + 2] = Round(a[i] * (1.0 / kStateQuantum));
  }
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
}  // namespace

std::uint64_t LatticeSearch::Hash(const Key& k) {
  return CombineAxisHashes(AxisHash(&k.q[0], 0), AxisHash(&k.q[3], 1), AxisHash(&k.q[6], 2));
}

LatticeSearch::Slot& LatticeSearch::FindSlot(const Key& key, std::uint64_t hash) {
  const std::size_t mask = table_.size() - 1;
  std::size_t i = static_cast<std::size_t>(hash) & mask;
  while (true) {
    Slot& s = table_[i];
    if (s.generation != generation_) return s;
    if (s.hash == hash) {
      const Node& n = nodes_[static_cast<std::size_t>(s.node)];
      if (MakeKey(n.p, n.v, n.a) == key) return s;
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

LatticeSearchResult LatticeSearch::Search(const PrimitiveState& start,
                                          const Eigen::Vector3d& goal,
                                          const OccupancyGrid& grid,
                                          const LatticeSearchOptions& opt) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t_begin = Clock::now();
  LatticeSearchResult result;
  dim_ = opt.dim;
  const int dim = opt.dim;
  const bool jrk = opt.order == ControlOrder::kJrk;
  const int nc = static_cast<int>(opt.axis_controls.size());
  const int n_samples = LatticeSamplesPerPrimitive(opt.v_max, opt.dt, grid.resolution());
  const double sample_dt = opt.dt / n_samples;
  const double res = grid.resolution();
  const double* ctrl = opt.axis_controls.data();

  // Cells: 0 = usable. Without a tunnel the inflated grid is used as is.
  const std::int8_t* cells = grid.data().data();
  if (opt.allowed != nullptr) {
    const std::size_t n = grid.data().size();
    blocked_.resize(n);
    const std::vector<std::uint8_t>& allowed = *opt.allowed;
    for (std::size_t i = 0; i < n; ++i) {
      blocked_[i] = (grid.data()[i] != kFree || allowed[i] == 0) ? 1 : 0;
    }
    cells = reinterpret_cast<const std::int8_t*>(blocked_.data());
  }
  const float* potential =
      (opt.potential != nullptr && opt.rho_c > 0.0) ? opt.potential->data() : nullptr;
  const std::int64_t stride[3] = {1, grid.size().x(),
                                  static_cast<std::int64_t>(grid.size().x()) * grid.size().y()};

  HeuristicParams hp;
  hp.dim = dim;
  hp.order = opt.order;
  hp.kind = opt.heuristic;
  hp.dt = opt.dt;
  hp.v_max = opt.v_max;
  hp.rho = opt.rho;
  hp.goal_tolerance = opt.goal_tolerance;
  hp.goal = goal;

  // Reset the workspace (the hash table is invalidated by bumping the generation).
  if (table_.empty()) table_.assign(kInitialTableSize, Slot{});
  if (++generation_ == 0) {
    for (Slot& s : table_) s.generation = 0;
    generation_ = 1;
  }
  table_used_ = 0;
  nodes_.clear();
  heap_.clear();
  const std::size_t n_axis = static_cast<std::size_t>(3 * nc);
  // The axis cache lives for one search (a new generation empties its table).
  axis_table_used_ = 0;
  if (generation_ == 1) {
    for (AxisSlot& s : axis_table_) s.generation = 0;  // first search, or the counter wrapped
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
  exp_end_.assign(3 * n_axis, 0.0);
  exp_q_.assign(3 * n_axis, 0);
  exp_hash_.assign(n_axis, 0);
  // 2-D: the z part of every key is the start's (z position kept, v = a = 0).
  Key fixed_key{};
  {
    const double pz[3] = {0.0, 0.0, start.p.z()}, zero[3] = {0.0, 0.0, 0.0};
    fixed_key = MakeKey(pz, zero, zero);
  }
  const std::uint64_t fixed_axis_hash = AxisHash(&fixed_key.q[6], 2);
  const double* distance =
      (opt.distance != nullptr && opt.allowed == nullptr && potential == nullptr)
          ? opt.distance->data()
          : nullptr;
  const double cell_diagonal = res * std::sqrt(static_cast<double>(dim));
  sweep_lo_.assign(static_cast<std::size_t>(n_samples), 0);
  sweep_hi_.assign(static_cast<std::size_t>(n_samples), 0);
  sweep_end_.assign(static_cast<std::size_t>(n_samples), 0);
  candidates_.resize(static_cast<std::size_t>(dim == 3 ? nc * nc * nc : nc * nc));

  {
    Node s{};
    for (int i = 0; i < 3; ++i) {
      s.p[i] = start.p[i];
      s.v[i] = i < dim ? start.v[i] : 0.0;
      s.a[i] = (jrk && i < dim) ? start.a[i] : 0.0;
    }
    s.g = 0.0;
    s.h = Heuristic(hp, s.p, s.v, s.a);
    s.parent = -1;
    s.control = -1;
    s.closed = false;
    const Key key = MakeKey(s.p, s.v, s.a);
    const std::uint64_t hash = Hash(key);
    Slot& slot = FindSlot(key, hash);
    slot.hash = hash;
    slot.node = 0;
    slot.generation = generation_;
    ++table_used_;
    nodes_.push_back(s);
    heap_.push_back({opt.epsilon * s.h, 0.0, 0});
  }

  const double edge_time_cost = opt.rho * opt.dt;
  int goal_node = -1;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), HeapLess{});
    const HeapItem item = heap_.back();
    heap_.pop_back();
    Node& cur = nodes_[static_cast<std::size_t>(item.node)];
    if (cur.closed || item.g > cur.g) continue;  // stale entry (lazy deletion)
    cur.closed = true;
    ++result.expanded;
    if (InGoalBox(hp, cur.p)) {
      goal_node = item.node;
      break;
    }
    if (result.expanded >= opt.max_expansions) {
      result.status = PlanStatus::kBudgetExhausted;
      return result;
    }
    if (opt.max_time_ms > 0.0 && (result.expanded & 63) == 0) {
      const double ms =
          std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count();
      if (ms > opt.max_time_ms) {
        result.status = PlanStatus::kBudgetExhausted;
        return result;
      }
    }
    // Copy the node: nodes_ may reallocate below.
    const int cur_index = item.node;
    double p[3], v[3], a[3];
    for (int i = 0; i < 3; ++i) {
      p[i] = cur.p[i];
      v[i] = cur.v[i];
      a[i] = cur.a[i];
    }
    const double g = cur.g, g_jq = cur.jq, g_jc = cur.jc;

    // Per axis: the cached block of this axis state (limits, extents; sample tables on first
    // use), and the end states of its controls from this node's own state.
    int block_base[3] = {0, 0, 0};  // block * nc of axis i
    for (int i = 0; i < dim; ++i) {
      std::int64_t q[4] = {i, Round(p[i] * (1.0 / kStateQuantum)),
                           Round(v[i] * (1.0 / kStateQuantum)),
                           Round(a[i] * (1.0 / kStateQuantum))};
      const std::uint64_t qh = AxisHash(&q[1], i);
      bool added = false;
      const std::int32_t block = FindOrAddAxisBlock(q, qh, &added);
      block_base[i] = block * nc;
      if (added) {
        for (int c = 0; c < nc; ++c) {
          const double u = ctrl[c];
          const bool ok =
              AxisWithinLimits(v[i], a[i], u, opt.dt, opt.order, opt.v_max, opt.a_max);
          axis_ok_.push_back(ok);
          axis_cells_.push_back(-1);
          double ext = 0.0;
          bool box_inside = false;
          if (ok && distance != nullptr) {
            // Extent of the axis motion: end point and stationary points.
            ext = std::abs(AxisOffset(v[i], a[i], u, opt.dt, opt.order));
            double ts[2];
            const int n_st = AxisStationaryTimes(v[i], a[i], u, opt.dt, opt.order, ts);
            for (int k = 0; k < n_st; ++k) {
              ext = std::max(ext, std::abs(AxisOffset(v[i], a[i], u, ts[k], opt.order)));
            }
            ext += 1e-9;
            const double o = grid.origin()[i];
            box_inside = std::floor((p[i] - ext - o) / res) >= 0.0 &&
                         std::floor((p[i] + ext - o) / res) < grid.size()[i];
          }
          axis_extent_.push_back(ext);
          axis_box_inside_.push_back(box_inside);
        }
      }
      for (int c = 0; c < nc; ++c) {
        if (!axis_ok_[static_cast<std::size_t>(block_base[i] + c)]) continue;
        const int ic = i * nc + c;
        const double u = ctrl[c];
        exp_end_[3 * ic] = p[i] + AxisOffset(v[i], a[i], u, opt.dt, opt.order);
        exp_end_[3 * ic + 1] = AxisVelocity(v[i], a[i], u, opt.dt, opt.order);
        exp_end_[3 * ic + 2] = jrk ? AxisAcceleration(a[i], u, opt.dt, opt.order) : 0.0;
        for (int k = 0; k < 3; ++k) {
          exp_q_[3 * ic + k] = Round(exp_end_[3 * ic + k] * (1.0 / kStateQuantum));
        }
        exp_hash_[ic] = AxisHash(&exp_q_[3 * ic], i);
      }
    }
    // Clearance of the expanded state's cell (see LatticeSearchOptions::distance).
    double clearance = 0.0;
    if (distance != nullptr) {
      std::int64_t idx = 0;
      for (int i = 0; i < dim; ++i) {
        idx += static_cast<std::int64_t>(std::floor((p[i] - grid.origin()[i]) / res)) * stride[i];
      }
      clearance = distance[idx] - cell_diagonal;
    }

    // Pass 1: the dynamically feasible successors, their keys, and prefetches of their hash
    // slots (the table is far larger than the cache: overlapping the misses pays).
    int n_cand = 0;
    {
      int ci[3] = {0, 0, 0};
      const int n_combo = dim == 3 ? nc * nc * nc : nc * nc;
      const std::size_t mask = table_.size() - 1;
      for (int combo = 0; combo < n_combo; ++combo) {
        if (combo > 0) {
          for (int i = 0; i < dim; ++i) {
            if (++ci[i] < nc) break;
            ci[i] = 0;
          }
        }
        bool ok = true;
        bool still = true;  // the primitive would leave the state unchanged
        double jq = 0.0;
        for (int i = 0; i < dim; ++i) {
          if (!axis_ok_[static_cast<std::size_t>(block_base[i] + ci[i])]) {
            ok = false;
            break;
          }
          const double u = ctrl[ci[i]];
          jq += u * u;
          if (u != 0.0 || v[i] != 0.0 || a[i] != 0.0) still = false;
        }
        if (!ok || still) continue;
        Candidate& cd = candidates_[static_cast<std::size_t>(n_cand++)];
        cd.jq = jq * opt.dt;
        cd.combo = combo;
        for (int i = 0; i < 3; ++i) {
          cd.ci[i] = ci[i];
          if (i < dim) {
            const int ic = i * nc + ci[i];
            cd.p[i] = exp_end_[3 * ic];
            cd.v[i] = exp_end_[3 * ic + 1];
            cd.a[i] = exp_end_[3 * ic + 2];
          } else {
            cd.p[i] = p[i];
            cd.v[i] = 0.0;
            cd.a[i] = 0.0;
          }
        }
        // Key and hash from the per-axis parts (identical to MakeKey/Hash of the state).
        std::uint64_t ah[3] = {fixed_axis_hash, fixed_axis_hash, fixed_axis_hash};
        for (int i = 0; i < 3; ++i) {
          if (i < dim) {
            const int ic = i * nc + ci[i];
            for (int k = 0; k < 3; ++k) cd.key.q[3 * i + k] = exp_q_[3 * ic + k];
            ah[i] = exp_hash_[ic];
          } else {
            for (int k = 0; k < 3; ++k) cd.key.q[3 * i + k] = fixed_key.q[3 * i + k];
          }
        }
        cd.hash = CombineAxisHashes(ah[0], ah[1], ah[2]);
        __builtin_prefetch(&table_[static_cast<std::size_t>(cd.hash) & mask]);
      }
    }

    // Pass 2: look up, skip closed or non-improving successors, collision check, relax.
    for (int k = 0; k < n_cand; ++k) {
      const Candidate& cd = candidates_[static_cast<std::size_t>(k)];
      Slot* slot = &FindSlot(cd.key, cd.hash);
      const bool exists = slot->generation == generation_;
      double old_g = std::numeric_limits<double>::infinity();
      if (exists) {
        const Node& s = nodes_[static_cast<std::size_t>(slot->node)];
        if (s.closed) continue;
        old_g = s.g;
      }
      if (g + cd.jq + edge_time_cost >= old_g) continue;  // cannot improve (Jc >= 0)

      bool ok = true;
      bool free_by_clearance = false;
      if (distance != nullptr && clearance > 0.0) {
        double r2 = 0.0;
        bool inside = true;
        for (int i = 0; i < dim; ++i) {
          const std::size_t ic = static_cast<std::size_t>(block_base[i] + cd.ci[i]);
          r2 += axis_extent_[ic] * axis_extent_[ic];
          inside = inside && axis_box_inside_[ic];
        }
        free_by_clearance = inside && r2 < clearance * clearance;
      }
      // Per-axis sample tables, built on first use in this search.
      std::size_t base[3] = {0, 0, 0};
      for (int i = 0; i < dim && !free_by_clearance; ++i) {
        const std::size_t ic = static_cast<std::size_t>(block_base[i] + cd.ci[i]);
        if (axis_cells_[ic] == -1) {
          const double u = ctrl[cd.ci[i]];
          const bool inside = AxisSweepCells(
              p[i], v[i], a[i], u, opt.dt, opt.order, n_samples, grid.origin()[i], res,
              grid.size()[i], opt.sweep, sweep_lo_.data(), sweep_hi_.data(), sweep_end_.data());
          if (!inside) {
            axis_cells_[ic] = -2;
          } else {
            axis_cells_[ic] = static_cast<std::int32_t>(axis_lo_.size() / n_samples);
            for (int j = 0; j < n_samples; ++j) {
              axis_lo_.push_back(sweep_lo_[j] * stride[i]);
              axis_span_.push_back(sweep_hi_[j] - sweep_lo_[j]);
              if (potential != nullptr) {
                axis_endcell_.push_back(sweep_end_[j] * stride[i]);
                axis_vel_.push_back(AxisVelocity(v[i], a[i], u,
                                                 SampleTime(j + 1, n_samples, opt.dt), opt.order));
              }
            }
          }
        }
        if (axis_cells_[ic] == -2) {
          ok = false;
          break;
        }
        base[i] = static_cast<std::size_t>(axis_cells_[ic]) * static_cast<std::size_t>(n_samples);
      }
      if (!ok) continue;
      if (!free_by_clearance) {
        const std::int64_t* lo_x = &axis_lo_[base[0]];
        const std::int64_t* lo_y = &axis_lo_[base[1]];
        const std::int32_t* sp_x = &axis_span_[base[0]];
        const std::int32_t* sp_y = &axis_span_[base[1]];
        if (dim == 3) {
          const std::int64_t* lo_z = &axis_lo_[base[2]];
          const std::int32_t* sp_z = &axis_span_[base[2]];
          for (int j = 0; j < n_samples && ok; ++j) {
            if ((sp_x[j] | sp_y[j] | sp_z[j]) == 0) {
              ok = cells[lo_x[j] + lo_y[j] + lo_z[j]] == 0;
              continue;
            }
            for (int z = 0; z <= sp_z[j] && ok; ++z) {
              for (int y = 0; y <= sp_y[j] && ok; ++y) {
                const std::int64_t row =
                    lo_x[j] + lo_y[j] + y * stride[1] + lo_z[j] + z * stride[2];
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
        if (!ok) continue;
      }

      // Collision cost: right Riemann sum of U(p) |v| over the pieces.
      double jc = 0.0;
      if (potential != nullptr) {
        for (int j = 0; j < n_samples; ++j) {
          std::int64_t idx = 0;
          double s2 = 0.0;
          for (int i = 0; i < dim; ++i) {
            idx += axis_endcell_[base[i] + j];
            const double vi = axis_vel_[base[i] + j];
            s2 += vi * vi;
          }
          const float u = potential[idx];
          if (u > 0.0f) jc += u * std::sqrt(s2);
        }
        jc *= sample_dt;
      }
      const double g_new = g + cd.jq + edge_time_cost + opt.rho_c * jc;
      if (g_new >= old_g) continue;

      std::int32_t child;
      if (exists) {
        child = slot->node;
      } else {
        child = static_cast<std::int32_t>(nodes_.size());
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
        n.h = Heuristic(hp, n.p, n.v, n.a);
        n.closed = false;
        nodes_.push_back(n);
        if (2 * table_used_ > table_.size()) GrowTable();
      }
      Node& cn = nodes_[static_cast<std::size_t>(child)];
      cn.g = g_new;
      cn.jq = g_jq + cd.jq;
      cn.jc = g_jc + jc;
      cn.parent = cur_index;
      cn.control = cd.combo;
      heap_.push_back({g_new + opt.epsilon * cn.h, g_new, child});
      std::push_heap(heap_.begin(), heap_.end(), HeapLess{});
    }
  }
  if (goal_node < 0) {
    result.status = PlanStatus::kNoPath;
    return result;
  }

  // Reconstruct the primitives.
  const Node& gn = nodes_[static_cast<std::size_t>(goal_node)];
  result.status = PlanStatus::kSuccess;
  result.cost = gn.g;
  result.control_cost = gn.jq;
  result.collision_cost = gn.jc;
  for (int n = goal_node; nodes_[static_cast<std::size_t>(n)].parent >= 0;
       n = nodes_[static_cast<std::size_t>(n)].parent) {
    const Node& child = nodes_[static_cast<std::size_t>(n)];
    const Node& par = nodes_[static_cast<std::size_t>(child.parent)];
    Primitive pr;
    pr.dt = opt.dt;
    pr.order = opt.order;
    for (int i = 0; i < 3; ++i) {
      pr.start.p[i] = par.p[i];
      pr.start.v[i] = par.v[i];
      pr.start.a[i] = par.a[i];
    }
    int c = child.control;
    for (int i = 0; i < dim; ++i) {
      pr.u[i] = ctrl[c % nc];
      c /= nc;
    }
    result.primitives.push_back(pr);
  }
  std::reverse(result.primitives.begin(), result.primitives.end());
  return result;
}

}  // namespace quadloop::planner

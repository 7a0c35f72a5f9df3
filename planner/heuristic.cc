#include "planner/heuristic.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "planner/hash_mix.h"
#include "planner/polynomial_roots.h"

namespace quadloop::planner {

bool InGoalBox(const HeuristicParams& hp, const double* p) {
  for (int i = 0; i < hp.dim; ++i) {
    if (std::abs(p[i] - hp.goal[i]) > hp.goal_tolerance + kGoalSlack) return false;
  }
  return true;
}

int MinStepsToGoal(const HeuristicParams& hp, const double* p) {
  double d = 0.0;
  for (int i = 0; i < hp.dim; ++i) {
    d = std::max(d, std::abs(p[i] - hp.goal[i]) - hp.goal_tolerance - kGoalSlack);
  }
  if (d <= 0.0) return 0;
  // Round up to whole steps; the small subtraction absorbs rounding of exact multiples.
  return std::max(1, static_cast<int>(std::ceil(d / (hp.v_max * hp.dt) - 1e-9)));
}

namespace {

// Fewest whole steps k >= 1 with X(k dt) >= r (r > 0): X(T) = int_0^T min(vm, v0 + A(t)) dt,
// A(t) = int_0^t min(am, a0 + j s) ds (HeuristicParams, cheap). j = +inf: A(t) = am t.
int AxisMinSteps(double r, double v0, double a0, double vm, double am, double j, double dt) {
  // Acceleration phase: a0 + j t up to am (t_a), then am.
  const bool ramp = std::isfinite(j) && a0 < am;
  const double t_a = ramp ? (am - a0) / j : 0.0;
  const double a_start = ramp ? a0 : am;                                // unused with t_a = 0
  const double A_a = ramp ? a_start * t_a + 0.5 * j * t_a * t_a : 0.0;  // A(t_a)
  const double IA_a = ramp ? t_a * t_a * (0.5 * a_start + j * t_a / 6.0) : 0.0;  // int_0^t_a A
  // Before the velocity bound: v0 + A(t); X_unsat(T) its integral.
  auto x_unsat = [&](double T) {
    if (T <= t_a) return v0 * T + T * T * (0.5 * a_start + j * T / 6.0);
    const double s = T - t_a;
    return v0 * T + IA_a + A_a * s + 0.5 * am * s * s;
  };
  // t_s: first time v0 + A(t) reaches vm.
  double t_s = 0.0;
  if (v0 < vm) {
    if (ramp) {
      // j t^2 / 2 + a0 t - (vm - v0) = 0, positive root.
      t_s = (-a0 + std::sqrt(a0 * a0 + 2.0 * j * (vm - v0))) / j;
    }
    if (!ramp || t_s > t_a) t_s = t_a + (vm - v0 - A_a) / am;
  }
  const double x_s = x_unsat(t_s);
  if (r >= x_s) {
    const double t_star = t_s + (r - x_s) / vm;
    return std::max(1, static_cast<int>(std::ceil(t_star / dt - 1e-9)));
  }
  // Reached before the velocity bound (t_s > 0): scan the few steps before t_s.
  int k = 1;
  while (x_unsat(k * dt) < r - 1e-12) ++k;
  return k;
}

}  // namespace

int MinStepsToGoalFrom(const HeuristicParams& hp, const double* p, const double* v,
                       const double* a) {
  if (!(hp.a_bound > 0.0)) return MinStepsToGoal(hp, p);
  constexpr double kLimitSlack = 1e-9;  // as the primitives' limit checks (primitive.cc)
  const double vm = hp.v_max + kLimitSlack;
  const double am = hp.a_bound + kLimitSlack;
  const bool jrk = hp.order == ControlOrder::kJrk && hp.j_bound > 0.0;
  const double j = jrk ? hp.j_bound + kLimitSlack : std::numeric_limits<double>::infinity();
  const double tol = hp.goal_tolerance + kGoalSlack;
  int k = 0;
  for (int i = 0; i < hp.dim; ++i) {
    const double e = p[i] - hp.goal[i];
    if (std::abs(e) <= tol) continue;
    // Toward the goal: the sign that makes the needed displacement positive.
    const double s = e < 0.0 ? 1.0 : -1.0;
    const double a0 = jrk ? s * a[i] : 0.0;
    k = std::max(k, AxisMinSteps(std::abs(e) - tol, s * v[i], a0, vm, am, j, hp.dt));
  }
  return k;
}

double CheapHeuristic(const HeuristicParams& hp, const double* p, const double* v,
                      const double* a) {
  return hp.rho * hp.dt * MinStepsToGoalFrom(hp, p, v, a);
}

double LqmtCostAt(const HeuristicParams& hp, const double* p, const double* v, const double* a,
                  double T) {
  const bool jrk = hp.order == ControlOrder::kJrk;
  const double tol = hp.goal_tolerance + kGoalSlack;
  double e2 = 0.0;
  for (int i = 0; i < hp.dim; ++i) {
    double drift = p[i] + v[i] * T;
    if (jrk) drift += 0.5 * a[i] * T * T;
    const double e = std::max(0.0, std::abs(drift - hp.goal[i]) - tol);
    e2 += e * e;
  }
  const double t3 = T * T * T;
  return (jrk ? 20.0 * e2 / (t3 * T * T) : 3.0 * e2 / t3) + hp.rho * T;
}

namespace {

// min y' M y over the box lo <= y <= hi (n = 2 or 3, M symmetric positive definite), exact: the
// minimum of a strictly convex quadratic is its unique KKT point, which is the solution of some
// active set (each coordinate free, at lo or at hi) that lies in the box with gradient signs
// g_i = (2 M y)_i >= 0 at lo and <= 0 at hi. Active sets are tried starting from the clamp of
// the unconstrained minimum 0 into the box (usually the answer), then all the others; the first
// KKT point is the minimum. Should round-off reject every set, 0 is returned (a lower bound).
double BoxQuadraticMin(int n, const double M[3][3], const double* lo, const double* hi) {
  int guess[3] = {0, 0, 0};  // 0 free, 1 lo, 2 hi
  bool zero_inside = true;
  for (int i = 0; i < n; ++i) {
    guess[i] = lo[i] > 0.0 ? 1 : hi[i] < 0.0 ? 2 : 0;
    zero_inside = zero_inside && guess[i] == 0;
  }
  if (zero_inside) return 0.0;
  int guess_code = 0;
  for (int i = n - 1; i >= 0; --i) guess_code = 3 * guess_code + guess[i];
  int n_sets = 1;
  for (int i = 0; i < n; ++i) n_sets *= 3;
  for (int t = -1; t < n_sets; ++t) {
    const int set = t < 0 ? guess_code : t;
    if (t >= 0 && (set == guess_code || set == 0)) continue;  // tried / y = 0 is outside
    int st[3] = {0, 0, 0};
    int free_idx[3], n_free = 0;
    double y[3] = {0.0, 0.0, 0.0};
    for (int i = 0, c = set; i < n; ++i, c /= 3) {
      st[i] = c % 3;
      if (st[i] == 0) {
        free_idx[n_free++] = i;
      } else {
        y[i] = st[i] == 1 ? lo[i] : hi[i];
      }
    }
    // M_ff y_f = -M_fF y_F.
    double rhs[2] = {0.0, 0.0};
    for (int r = 0; r < n_free; ++r) {
      for (int j = 0; j < n; ++j) {
        if (st[j] != 0) rhs[r] -= M[free_idx[r]][j] * y[j];
      }
    }
    if (n_free == 1) {
      y[free_idx[0]] = rhs[0] / M[free_idx[0]][free_idx[0]];
    } else if (n_free == 2) {
      const int f0 = free_idx[0], f1 = free_idx[1];
      const double det = M[f0][f0] * M[f1][f1] - M[f0][f1] * M[f1][f0];
      y[f0] = (rhs[0] * M[f1][f1] - M[f0][f1] * rhs[1]) / det;
      y[f1] = (M[f0][f0] * rhs[1] - M[f1][f0] * rhs[0]) / det;
    }
    bool kkt = true;
    double my[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) my[i] += M[i][j] * y[j];
    }
    double scale = 0.0;
    for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(my[i]));
    for (int i = 0; i < n && kkt; ++i) {
      // Slack: a point just outside (or a multiplier just of the wrong sign) by round-off
      // counts; its value is then within round-off of the minimum.
      const double slack = 1e-9 * (1.0 + std::abs(lo[i]) + std::abs(hi[i]));
      const double gslack = 1e-9 * scale;
      if (st[i] == 0) kkt = y[i] >= lo[i] - slack && y[i] <= hi[i] + slack;
      if (st[i] == 1) kkt = my[i] >= -gslack;
      if (st[i] == 2) kkt = my[i] <= gslack;
    }
    if (!kkt) continue;
    double val = 0.0;
    for (int i = 0; i < n; ++i) val += y[i] * my[i];
    return std::max(0.0, val);
  }
  return 0.0;
}

}  // namespace

namespace {

// One axis of LqmtRestCostAt: the least effort from (pg = p - g, v, a) to the rest box in T.
double AxisRestEffort(bool jrk, double pg, double v, double a, double T, double tol, double rs,
                      double ra) {
  double M[3][3];
  int n;
  if (jrk) {
    // Inverse Gramian of the triple integrator over T (end state p, v, a).
    const double t2 = T * T, t3 = t2 * T, t4 = t3 * T, t5 = t4 * T;
    n = 3;
    M[0][0] = 720.0 / t5;
    M[0][1] = M[1][0] = -360.0 / t4;
    M[0][2] = M[2][0] = 60.0 / t3;
    M[1][1] = 192.0 / t3;
    M[1][2] = M[2][1] = -36.0 / t2;
    M[2][2] = 9.0 / T;
  } else {
    // Double integrator (end state p, v).
    const double t2 = T * T, t3 = t2 * T;
    n = 2;
    M[0][0] = 12.0 / t3;
    M[0][1] = M[1][0] = -6.0 / t2;
    M[1][1] = 4.0 / T;
  }
  const double ai = jrk ? a : 0.0;
  // Free drift (end state with zero input) and the end box, relative to it.
  const double c[3] = {pg + v * T + 0.5 * ai * T * T, v + ai * T, ai};
  const double lo[3] = {-tol - c[0], -rs - c[1], -ra - c[2]};
  const double hi[3] = {tol - c[0], rs - c[1], ra - c[2]};
  return BoxQuadraticMin(n, M, lo, hi);
}

// Direct-mapped memo of AxisRestEffort at T = k dt per thread, for lqmt_steps: an entry holds
// one axis state (pg, v, a) and 8 consecutive k (k / 8 part of its key), so that the few k a
// node needs cost one or two cache lines per axis. Keyed on all inputs bit for bit (a pure
// function: a hit returns exactly what the call would): (pg, v, a, k / 8) per entry, (jrk, dt,
// tol, rs, ra) per epoch (a change of them starts a new epoch, which empties the table). Axis
// states recur across the nodes of a 3-D search (they differ in the other axes), so most calls
// hit. 128 bytes x 2^18 entries per thread, allocated on first use.
struct AxisEffortMemo {
  static constexpr int kSteps = 8;
  struct Entry {
    double in[3];
    std::int64_t block;
    std::uint32_t epoch = 0;
    std::uint32_t have = 0;  // bit j: val[j] computed
    double val[kSteps];
  };
  static constexpr std::size_t kSize = std::size_t{1} << 18;
  std::vector<Entry> table;
  std::uint32_t epoch = 0;
  std::uint64_t params[5] = {0, 0, 0, 0, 0};
};
thread_local AxisEffortMemo axis_effort_memo;

// splitmix64: the golden-ratio increment, then the finalizer (planner/hash_mix.h).
inline std::uint64_t Mix64(std::uint64_t x) {
  return SplitMix64Finalize(x + 0x9e3779b97f4a7c15ULL);
}

inline std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// Selects the memo's epoch for these parameters.
void MemoUse(bool jrk, double dt, double tol, double rs, double ra) {
  AxisEffortMemo& m = axis_effort_memo;
  const std::uint64_t params[5] = {jrk ? 1u : 0u, Bits(dt), Bits(tol), Bits(rs), Bits(ra)};
  if (!m.table.empty() && m.epoch != 0 && std::memcmp(params, m.params, sizeof params) == 0) {
    return;
  }
  if (m.table.empty()) m.table.resize(AxisEffortMemo::kSize);
  if (++m.epoch == 0) {  // wrapped: clear
    for (AxisEffortMemo::Entry& e : m.table) e.epoch = 0;
    m.epoch = 1;
  }
  std::memcpy(m.params, params, sizeof params);
}

// The memo's entry of axis state (pg, v, a) and block of steps, claimed for it if another
// state held it (MemoUse called before). Its address from the hash only, so that callers can
// prefetch the entries of all axes before touching them: the table is larger than the caches.
inline AxisEffortMemo::Entry* MemoSlot(bool jrk, double pg, double v, double a,
                                       std::int64_t block) {
  AxisEffortMemo& m = axis_effort_memo;
  const double in[3] = {pg, v, jrk ? a : 0.0};
  std::uint64_t h = Mix64(static_cast<std::uint64_t>(block));
  for (double x : in) h = Mix64(h ^ Bits(x));  // lattice values have many zero low bits
  return &m.table[h & (AxisEffortMemo::kSize - 1)];
}

inline void MemoClaim(AxisEffortMemo::Entry* e, bool jrk, double pg, double v, double a,
                      std::int64_t block) {
  const AxisEffortMemo& m = axis_effort_memo;
  const double in[3] = {pg, v, jrk ? a : 0.0};
  if (e->epoch != m.epoch || e->block != block || std::memcmp(e->in, in, sizeof in) != 0) {
    std::memcpy(e->in, in, sizeof in);
    e->block = block;
    e->epoch = m.epoch;
    e->have = 0;
  }
}

// True if e still holds axis state (pg, v, a) of `block` (after MemoClaim, unless another axis
// of the same call has claimed that entry since: two axis states, one slot).
inline bool MemoHolds(const AxisEffortMemo::Entry* e, bool jrk, double pg, double v, double a,
                      std::int64_t block) {
  const double in[3] = {pg, v, jrk ? a : 0.0};
  return e->block == block && std::memcmp(e->in, in, sizeof in) == 0;
}

// AxisRestEffort at T = k dt through an entry that holds the axis state for k's block (e), or
// without the memo (e null).
inline double MemoValue(AxisEffortMemo::Entry* e, bool jrk, double pg, double v, double a, int k,
                        double dt, double tol, double rs, double ra) {
  if (e == nullptr) return AxisRestEffort(jrk, pg, v, a, k * dt, tol, rs, ra);
  const int j = k % AxisEffortMemo::kSteps;
  if ((e->have >> j & 1u) == 0) {
    e->val[j] = AxisRestEffort(jrk, pg, v, a, k * dt, tol, rs, ra);
    e->have |= 1u << j;
  }
  return e->val[j];
}

}  // namespace

double LqmtRestCostAt(const HeuristicParams& hp, const double* p, const double* v, const double* a,
                      double T) {
  const bool jrk = hp.order == ControlOrder::kJrk;
  const double tol = hp.goal_tolerance + kGoalSlack;
  const double ra = jrk ? hp.rest_acc : 0.0;
  double effort = 0.0;
  for (int i = 0; i < hp.dim; ++i) {
    effort += AxisRestEffort(jrk, p[i] - hp.goal[i], v[i], a[i], T, tol, hp.rest_speed, ra);
  }
  return effort + hp.rho * T;
}

double LqmtStepsHeuristic(const HeuristicParams& hp, const double* p, const double* v,
                          const double* a) {
  const bool rest = hp.rest_speed >= 0.0;
  const bool jrk = hp.order == ControlOrder::kJrk;
  const double tol = hp.goal_tolerance + kGoalSlack;
  const double ra = jrk ? hp.rest_acc : 0.0;
  int k_min = MinStepsToGoal(hp, p);
  if (rest && k_min == 0) {
    // In the box: 0 at a goal state, else at least one more step.
    bool at_rest = true;
    for (int i = 0; i < hp.dim; ++i) {
      if (std::abs(v[i]) > hp.rest_speed) at_rest = false;
      if (hp.order == ControlOrder::kJrk && std::abs(a[i]) > hp.rest_acc) at_rest = false;
    }
    if (at_rest) return 0.0;
    k_min = 1;
  }
  if (k_min == 0) return 0.0;
  if (rest) MemoUse(jrk, hp.dt, tol, hp.rest_speed, ra);
  double best = std::numeric_limits<double>::infinity();
  AxisEffortMemo::Entry* entry[3] = {nullptr, nullptr, nullptr};
  std::int64_t entry_block = -1;
  int k = k_min;
  for (; k < k_min + kLqmtMaxSteps; ++k) {
    const double t = k * hp.dt;
    if (hp.rho * t >= best) return best;
    if (rest) {
      // LqmtRestCostAt(hp, p, v, a, t), each axis through the memo: its entries of k's block
      // looked up (all axes' addresses first, prefetched) when the block changes.
      const std::int64_t block = k / AxisEffortMemo::kSteps;
      if (block != entry_block) {
        for (int i = 0; i < hp.dim; ++i) {
          entry[i] = MemoSlot(jrk, p[i] - hp.goal[i], v[i], a[i], block);
          __builtin_prefetch(entry[i], 1);
        }
        for (int i = 0; i < hp.dim; ++i) {
          MemoClaim(entry[i], jrk, p[i] - hp.goal[i], v[i], a[i], block);
        }
        for (int i = 0; i < hp.dim; ++i) {
          if (!MemoHolds(entry[i], jrk, p[i] - hp.goal[i], v[i], a[i], block)) entry[i] = nullptr;
        }
        entry_block = block;
      }
      double effort = 0.0;
      for (int i = 0; i < hp.dim; ++i) {
        effort += MemoValue(entry[i], jrk, p[i] - hp.goal[i], v[i], a[i], k, hp.dt, tol,
                            hp.rest_speed, ra);
      }
      best = std::min(best, effort + hp.rho * t);
    } else {
      best = std::min(best, LqmtCostAt(hp, p, v, a, t));
    }
  }
  // Any longer plan costs at least rho * k * dt.
  return std::min(best, hp.rho * k * hp.dt);
}

namespace {

// Per axis the offset of the free drift from the goal, w_i(T) = c0 + c1 T + c2 T^2.
inline void DriftOffsets(const HeuristicParams& hp, const double* p, const double* v,
                         const double* a, bool jrk, double w[3][3]) {
  for (int i = 0; i < hp.dim; ++i) {
    w[i][0] = p[i] - hp.goal[i];
    w[i][1] = v[i];
    w[i][2] = jrk ? 0.5 * a[i] : 0.0;
  }
}

// Piece ends, ascending: t_lo, the times in (t_lo, t_hi) where some w_i = +-tol, t_hi. Returns
// their number (at most 2 + 4 dim).
inline int PieceEnds(const HeuristicParams& hp, const double w[3][3], double tol, double t_lo,
                     double t_hi, double* ends) {
  int n_ends = 0;
  ends[n_ends++] = t_lo;
  for (int i = 0; i < hp.dim; ++i) {
    for (double side : {tol, -tol}) {
      const double c[3] = {w[i][0] - side, w[i][1], w[i][2]};
      double r[2];
      const int nr = PolynomialRootsInInterval(c, 2, t_lo, t_hi, r);
      for (int k = 0; k < nr; ++k) ends[n_ends++] = r[k];
    }
  }
  ends[n_ends++] = t_hi;
  for (int k = 1; k < n_ends; ++k) {  // insertion sort of at most 14 values
    for (int j = k; j > 0 && ends[j] < ends[j - 1]; --j) std::swap(ends[j], ends[j - 1]);
  }
  return n_ends;
}

// Q(T) = sum over the axes outside their slab at T = mid (so on the whole piece) of
// (s_i w_i(T) - tol)^2, as coefficients q[0..4].
inline void PieceSquaredOffset(const HeuristicParams& hp, const double w[3][3], double tol,
                               double mid, double q[5]) {
  for (int k = 0; k < 5; ++k) q[k] = 0.0;
  for (int i = 0; i < hp.dim; ++i) {
    const double wm = w[i][0] + mid * (w[i][1] + mid * w[i][2]);
    if (std::abs(wm) <= tol) continue;
    const double s = wm > 0.0 ? 1.0 : -1.0;
    const double r0 = s * w[i][0] - tol, r1 = s * w[i][1], r2 = s * w[i][2];
    q[0] += r0 * r0;
    q[1] += 2.0 * r0 * r1;
    q[2] += r1 * r1 + 2.0 * r0 * r2;
    q[3] += 2.0 * r1 * r2;
    q[4] += r2 * r2;
  }
}

// J' has the sign of P(T) = rho T^m+1 - C sum_k (m - k) q_k T^k; for T in [a, b] the sum is at
// most its positive terms at T = b, so P > 0 (J increasing, no interior minimum) if rho a^(m+1)
// exceeds that.
inline bool IncreasingOnPiece(double rho, const double q[5], double a_end, double b_end, bool jrk) {
  const int m = jrk ? 5 : 3;
  const double c_eff = jrk ? 20.0 : 3.0;
  double upper = 0.0, bk = 1.0;
  for (int k = 0; k < m; ++k, bk *= b_end) upper += std::max(0.0, (m - k) * q[k]) * bk;
  double am = a_end;
  for (int k = 0; k < m; ++k) am *= a_end;
  return rho * am > c_eff * upper;
}

// Candidate stationary points of J on the piece (roots of J'(T) = 0; callers keep those in
// (a_end, b_end)); returns their number.
inline int StationaryPoints(double rho, const double q[5], double a_end, double b_end, bool jrk,
                            double roots[6]) {
  if (!jrk) {
    // rho T^4 - 3 q2 T^2 - 6 q1 T - 9 q0 = 0, closed form.
    return DepressedQuarticRoots(-3.0 * q[2] / rho, -6.0 * q[1] / rho, -9.0 * q[0] / rho, roots);
  }
  // rho T^6 - 20 (5 q0 + 4 q1 T + 3 q2 T^2 + 2 q3 T^3 + q4 T^4) = 0, root finding.
  const double c[7] = {-100.0 * q[0], -80.0 * q[1], -60.0 * q[2], -40.0 * q[3],
                       -20.0 * q[4],  0.0,          rho};
  return PolynomialRootsInInterval(c, 6, a_end, b_end, roots);
}

}  // namespace

double LqmtHeuristic(const HeuristicParams& hp, const double* p, const double* v, const double* a) {
  const int k_min = MinStepsToGoal(hp, p);
  if (k_min == 0) return 0.0;
  if (!(hp.rho > 0.0)) return 0.0;
  const bool jrk = hp.order == ControlOrder::kJrk;
  const double tol = hp.goal_tolerance + kGoalSlack;
  const double t_lo = k_min * hp.dt;
  double best = LqmtCostAt(hp, p, v, a, t_lo);
  const double t_hi = best / hp.rho;  // J(T) >= rho T
  if (!(t_hi > t_lo)) return best;

  double w[3][3];
  DriftOffsets(hp, p, v, a, jrk, w);
  // J is smooth between the times where a drift enters or leaves its slab.
  double ends[2 + 3 * 4];
  const int n_ends = PieceEnds(hp, w, tol, t_lo, t_hi, ends);
  for (int k = 0; k + 1 < n_ends; ++k) {
    const double a_end = ends[k], b_end = ends[k + 1];
    best = std::min(best, LqmtCostAt(hp, p, v, a, b_end));
    if (!(b_end > a_end)) continue;
    double q[5];
    PieceSquaredOffset(hp, w, tol, 0.5 * (a_end + b_end), q);
    // Cheap test first: most pieces have no interior minimum.
    if (IncreasingOnPiece(hp.rho, q, a_end, b_end, jrk)) continue;
    double roots[6];
    const int n_roots = StationaryPoints(hp.rho, q, a_end, b_end, jrk, roots);
    for (int r = 0; r < n_roots; ++r) {
      if (roots[r] > a_end && roots[r] < b_end) {
        best = std::min(best, LqmtCostAt(hp, p, v, a, roots[r]));
      }
    }
  }
  return best;
}

}  // namespace quadloop::planner

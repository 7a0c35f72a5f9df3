#pragma once
// Admissible, consistent heuristics for the primitive lattice search with an L-inf goal box.
//
// The search reaches the goal region when max_i |p_i - g_i| <= tol (any velocity/acceleration),
// and every plan has a duration T = k dt (k primitives). Both heuristics lower-bound the cost
// Jq + rho T of any feasible plan from a state to that box:
//
//  cheap: the fewest whole steps k after which some plan can be in the box, under a relaxation
//         of the dynamics per axis: |v_i| <= v_max, and (if a_bound > 0) the acceleration
//         toward the goal is at most min(a_bound, a_i + j_bound t) (acc: a_bound = the largest
//         |u|; jrk: a_bound = a_max, j_bound = the largest |u|). The most an axis can move
//         toward its slab in time T is then X_i(T) = int_0^T min(v_max, v_i + A(t)) dt, A(t) =
//         int_0^t min(a_bound, a_i + j_bound s) ds (closed form: a rising acceleration, then
//         a_bound, then v_max), so k_i = min {k : X_i(k dt) >= |p_i - g_i| - tol}, and
//         h = rho dt max_i k_i. With a_bound = 0 only |v_i| <= v_max is used: k_min =
//         ceil(max_i max(0, |p_i - g_i| - tol) / (v_max dt)) (MinStepsToGoal). Consistent: the
//         bounds on v and a after one primitive are within those from its start one dt later,
//         so k drops by at most one per step. (The reference implementation uses rho
//         |dp|_inf / v_max to the goal *point*, which over-estimates near the box and ignores
//         the velocity; subtracting tol, whole steps and the relaxed dynamics keep the bound
//         tight and admissible.)
//
//  lqmt:  "linear quadratic minimum time" with a free end velocity (and acceleration): for a
//         fixed T the least control effort that brings p(T) into the box, without input or
//         state limits, is per axis (Cauchy-Schwarz on p(T) = drift(T) + int w(t) u(t) dt)
//           acc: 3 e_i(T)^2 / T^3,   jrk: 20 e_i(T)^2 / T^5,
//         where e_i(T) = max(0, |drift_i(T) - g_i| - tol) is the distance of the free drift
//         p_i + v_i T (+ a_i T^2/2) to the box slab (the nearest box point for that T). Dropping
//         constraints only lowers a minimum, and T >= k_min dt, so
//           h = min_{T >= k_min dt} J(T),   J(T) = C sum_i e_i(T)^2 / T^m + rho T
//         is admissible. J is smooth between the times where some drift enters or leaves its
//         slab (the roots of linear / quadratic drifts); on each such piece the active
//         terms make sum e_i^2 = Q(T) a polynomial and J'(T) = 0 is
//           acc: rho T^4 + 3 (T Q' - 3 Q) = rho T^4 - 3 q2 T^2 - 6 q1 T - 9 q0 = 0,
//                a depressed quartic solved in closed form (Ferrari);
//           jrk: rho T^6 - 20 (5 q0 + 4 q1 T + 3 q2 T^2 + 2 q3 T^3 + q4 T^4) = 0,
//                a sextic whose real roots are found by derivative isolation + Newton-bisection.
//         The minimum is taken over the roots and piece ends in [k_min dt, J(k_min dt) / rho]
//         (beyond that rho T alone exceeds J(k_min dt)).
//  lqmt_steps: the same J minimised over whole steps only, T = k dt (every plan has such a
//         duration), k from k_min up until rho k dt alone exceeds the best value (at most
//         kLqmtMaxSteps steps; beyond that rho k dt is itself the bound). At least as large as
//         lqmt (a minimum over fewer T), equally admissible, and usually cheaper to evaluate.
//  Consistency (h(s) <= c(s,s') + h(s')): prepending a primitive to the relaxed optimum of s'
//  is a relaxed plan from s with duration T + dt, and k_min drops by at most one per step.
//  With rho = 0 both LQMT forms return 0 (the cheap bound is then 0 as well).
#include <Eigen/Core>
#include <string>

#include "planner/primitive.h"

namespace quadloop::planner {

constexpr int kLqmtMaxSteps = 256;

enum class HeuristicKind {
  kCheap,      // rho * whole-step time lower bound
  kLqmt,       // LQMT, continuous T (closed form for acc, root finding for jrk)
  kLqmtSteps,  // LQMT over whole steps T = k dt
};
/// `planner.heuristic` names (config::ParseChoice, config::ToString).
inline const auto& EnumNames(HeuristicKind) {
  static constexpr config::EnumName<HeuristicKind> kNames[] = {
      {HeuristicKind::kCheap, "cheap"},
      {HeuristicKind::kLqmt, "lqmt"},
      {HeuristicKind::kLqmtSteps, "lqmt_steps"}};
  return kNames;
}
constexpr double kGoalSlack = 1e-9;  // m, added to goal_tolerance in the goal test

struct HeuristicParams {
  int dim = 2;  // 2 or 3 axes
  ControlOrder order = ControlOrder::kAcc;
  HeuristicKind kind = HeuristicKind::kLqmtSteps;
  double dt = 0.5;       // s
  double v_max = 3.0;    // m/s, per axis
  double a_bound = 0.0;  // m/s^2, per axis |a| on every primitive (0: unknown; cheap uses v only)
  double j_bound = 0.0;  // m/s^3, per axis |jerk| (jrk control; 0: a_bound alone)
  double rho = 10.0;     // time weight
  double goal_tolerance = 0.5;                    // m, half side of the goal box
  Eigen::Vector3d goal{Eigen::Vector3d::Zero()};  // m
  // Goal at rest (lqmt_steps only; off if rest_speed < 0): a plan must end in the box with
  // |v_i| <= rest_speed (and |a_i| <= rest_acc under jrk), the search's goal test with
  // LatticeSearchOptions::goal_at_rest. The LQMT effort is then the least effort to that end
  // box (LqmtRestCostAt), not to a free end velocity; see LqmtStepsHeuristic.
  double rest_speed = -1.0;  // m/s
  double rest_acc = 0.0;     // m/s^2
};

/// True iff p is inside the goal box (first dim axes).
bool InGoalBox(const HeuristicParams& hp, const double* p);
/// Lower bound on the number of primitives to reach the goal box (0 inside it).
int MinStepsToGoal(const HeuristicParams& hp, const double* p);
/// Lower bound on the number of primitives to reach the goal box from (p, v, a) under the
/// relaxed dynamics of `cheap` above (MinStepsToGoal if hp.a_bound <= 0); a ignored for acc.
int MinStepsToGoalFrom(const HeuristicParams& hp, const double* p, const double* v,
                       const double* a);
/// rho * MinStepsToGoalFrom * dt.
double CheapHeuristic(const HeuristicParams& hp, const double* p, const double* v, const double* a);
/// J(T) of the lqmt bound above at one duration T > 0; a is ignored for acc control.
double LqmtCostAt(const HeuristicParams& hp, const double* p, const double* v, const double* a,
                  double T);
/// The lqmt bound (continuous T); a is ignored for acc control.
double LqmtHeuristic(const HeuristicParams& hp, const double* p, const double* v, const double* a);
/// J(T) with the end at rest: per axis the least effort int u^2 dt of the unconstrained
/// double (acc) / triple (jrk) integrator from (p, v, a) to an end state in the box p_f in
/// [g - tol, g + tol], |v_f| <= rest_speed, |a_f| <= rest_acc (jrk), i.e. the minimum of
/// y' G(T)^-1 y over that box (y = end state minus free drift, G the controllability Gramian;
/// exact: every active set of the box is tried), plus rho T. Needs hp.rest_speed >= 0.
double LqmtRestCostAt(const HeuristicParams& hp, const double* p, const double* v, const double* a,
                      double T);
/// The lqmt_steps bound (whole steps); a is ignored for acc control. With hp.rest_speed >= 0
/// (goal at rest): 0 at a goal state (in the box and at rest), else the minimum of
/// LqmtRestCostAt over T = k dt, k >= max(1, k_min). Admissible (the end box contains every
/// goal state; dropping the limits only lowers the effort) and consistent (a primitive followed
/// by the relaxed optimum of its end state is a relaxed plan of one more step, and k_min drops
/// by at most one per step; a successor that is a goal has h = 0 and the primitive alone is a
/// relaxed plan of one step).
double LqmtStepsHeuristic(const HeuristicParams& hp, const double* p, const double* v,
                          const double* a);
/// Dispatches on hp.kind.
inline double Heuristic(const HeuristicParams& hp, const double* p, const double* v,
                        const double* a) {
  switch (hp.kind) {
    case HeuristicKind::kCheap:
      return CheapHeuristic(hp, p, v, a);
    case HeuristicKind::kLqmt:
      return LqmtHeuristic(hp, p, v, a);
    case HeuristicKind::kLqmtSteps:
      break;
  }
  return LqmtStepsHeuristic(hp, p, v, a);
}

}  // namespace quadloop::planner

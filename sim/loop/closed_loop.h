#pragma once
// ClosedLoop: the navigation system of one flight. The vehicle starts with no map, builds one
// from its lidar, and re-plans in a receding-horizon loop until it reaches the goal or fails.
//
// Data path, per physics step (sim.timestep, 1 kHz by default):
//   lidar scan (40 Hz)  -> LocalMap (sliding window, scans inserted)       [sim -> planner]
//   re-plan (3 Hz)      -> PlanningMap (inflated, distance fields) -> Planner -> Trajectory
//   controller (500 Hz) -> reference = active trajectory at t -> controller::Controller -> thrusts
//   physics             -> Simulator::Step (wind, drag, rotor lag, MuJoCo, outcome checks)
// Run is that list of stages (SwitchIfReady, ScanIfDue, ReplanIfDue, ControlIfDue, StepPhysics,
// TrackPath, CheckEnd) in a loop, then Finish; Replan is BeginCycle, RebuildPlanningMap, then
// hold at the goal, or PlanFromReference, RecordPlan and Decide (replace | keep | brake).
//
// Re-planning cycle at t_c: plan from the reference state at t_s = t_c + loop.planning_budget_s
// on the current trajectory toward the goal (or toward its projection on the known map's edge).
// The plan ends at rest at its target, and every state of its first period can brake to rest
// inside the space the lidar has seen free, a further budget of latency included (known-free
// cells: observed, and free in the inflated map; unknown cells never count, whatever
// planner.unknown_is_occupied says). It replaces the old trajectory from t_s on, so position and
// velocity are continuous there (acceleration too under jerk control). Latency is charged in sim
// time: the budget (deterministic), or with loop.charge_measured_latency the measured wall time,
// a plan later than the budget being dropped. Without a usable plan the loop keeps the current
// trajectory while it is free in the latest map and still stops inside the known free space,
// else stops: the straight brake if it stays in known-free space, else a planned stop manoeuvre
// (planner::PlanStop), else the straight brake counted as unchecked. A start inside the
// planner's inflation but clear of the hull plans its way out on the hull-inflated map.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "controller/state_noise.h"
#include "controller/tracking_controller.h"
#include "planner/local_map.h"
#include "planner/planner.h"
#include "planner/planning_map.h"
#include "sim/core/simulator.h"
#include "sim/loop/crash_cause.h"
#include "sim/loop/field_of_view.h"
#include "sim/loop/funnel_analysis.h"
#include "sim/loop/smoothness.h"
#include "sim/loop/stage_timer.h"
#include "sim/scenario/scenario.h"

namespace quadloop::sim {

class RangeSensor;
struct LidarScan;
class WorldGeometry;

/// What a re-planning cycle did with the trajectory flown (plans.csv's `action`).
enum class PlanAction {
  kReplace,         // a new plan takes over
  kEscape,          // a plan out of the inflation (PlanRecord::escape) takes over
  kKeep,            // no usable plan; the current trajectory is still safe to keep
  kBrake,           // no usable plan; the straight brake, inside the known free space
  kStop,            // ... a planned stop manoeuvre on known-free cells
  kStopInUnknown,   // ... a planned stop through unknown cells (none on known-free cells)
  kBrakeUnchecked,  // ... the straight brake, no stop found
  kHold,            // already on a safe trajectory to rest at the goal: nothing planned
};
/// "replace", "escape", "keep", "brake", "stop", "stop_in_unknown", "brake_unchecked", "hold".
const char* ToString(PlanAction action);

/// What the loop made of a cycle's plan where the planner's own status does not say it.
enum class PlanVerdict {
  kPlanner,           // the planner's status stands
  kAtGoal,            // nothing planned: on a safe trajectory to rest at the goal
  kEscape,            // the plan is an escape from the inflation
  kDroppedLate,       // the plan came after the planning budget (charge_measured_latency)
  kOutrunsKnownFree,  // the loop's own check: the plan cannot stop inside known-free space
};
/// "planner", "at_goal", "escape", "dropped_late", "outruns_known_free".
const char* ToString(PlanVerdict verdict);

/// One re-planning cycle, a row of plans.csv.
struct PlanRecord {
  double time = 0.0;                                                  // s, cycle start t_c
  planner::PlanStatus planner_status = planner::PlanStatus::kNoPath;  // what Plan() returned
  PlanVerdict verdict = PlanVerdict::kPlanner;
  double planning_ms = 0.0;  // wall time of Plan() (measured: timing.csv, not plans.csv)
  std::int64_t expanded = 0;
  double cost = 0.0;
  double collision_cost = 0.0;
  double min_clearance_m = 0.0;  // of the plan, on the planner's map
  PlanAction action = PlanAction::kKeep;
  bool escape = false;       // the plan is an escape from the inflation (EscapeInflation)
  bool known_space = false;  // planned on the known-space map (loop.known_fallback)
  Eigen::Vector3d target{Eigen::Vector3d::Zero()};  // goal given to the planner
  double known_free_ahead_m = 0.0;  // known-free range from the start state along its velocity
  bool stop_known_free = false;     // a brake from the start state stays in known-free space
  double start_yaw = 0.0;  // rad, the heading reference the plan starts from (loop.yaw_mode:
                           // fixed: mission.start_yaw; velocity: the follower's at t_c;
                           // planned: the flown trajectory's at t_s)
  // The trajectory this cycle queued (a plan, escape, brake or stop) and the sim time it takes
  // over; null when it queued none (keep, hold, failure without a fallback). Valid only during
  // the on_plan call (plan_trajectories.csv, PlanTrajectoryWriter).
  const planner::Trajectory* queued = nullptr;
  double queued_t0 = 0.0;  // s
};

/// The plans.csv status of a cycle: the verdict's name, or the planner's status under kPlanner.
const char* StatusText(const PlanRecord& record);

/// One controller step, a row of log.csv.
struct LogRow {
  double t = 0.0;
  controller::VehicleState state;
  controller::Reference ref;
  double tracking_error_m = 0.0;  // |p - p_ref|
  double clearance_m = 0.0;       // vehicle centre to the nearest obstacle surface
  double ref_clearance_m = 0.0;   // reference position to the nearest obstacle surface
  Eigen::Vector3d air_W{Eigen::Vector3d::Zero()};
  Eigen::Vector4d thrust_N{Eigen::Vector4d::Zero()};
};

/// What the machine measured during a flight (wall time): differs between two runs of the same
/// flight, so it is kept apart (the `timing` object of summary.json and of a trial line) and
/// left out of every determinism comparison. The flight itself depends on it only with
/// loop.charge_measured_latency.
struct FlightTiming {
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;  // sim time / wall time
  double planning_ms_mean = 0.0;  // wall time of Planner::Plan, mean over re-plans
  double planning_ms_std = 0.0;   // its population standard deviation over the same re-plans
  double planning_ms_max = 0.0;
  int deadline_overruns = 0;  // re-plans whose wall time exceeded the charged latency
};

/// The summary of one flight (summary.json, and one line of a Monte Carlo batch).
struct FlightSummary {
  Outcome outcome = Outcome::kRunning;
  std::string outcome_detail;
  // Why a crash happened (crash_cause.h); kNone unless the outcome is kCrash.
  CrashCause crash_cause = CrashCause::kNone;
  double crash_ref_clearance_m = std::nan("");     // m, min in the last kReferenceWindowS; +inf:
                                                   // clearance off (LoopParts); NaN: no crash
  double crash_saturated_fraction = std::nan("");  // in the last kSaturationWindowS; NaN: no crash
  double sim_time_s = 0.0;
  double path_length_m = 0.0;
  double min_clearance_m = 0.0;      // vehicle centre to obstacles, min over the flight
  double min_ref_clearance_m = 0.0;  // reference to obstacles, min over the flight
  double tracking_error_rms_m = 0.0;
  double tracking_error_max_m = 0.0;
  // Funnels of the scenario (funnel_analysis.h): the worst-case bound on |p - p_ref| and whether
  // it applies (the command inside the authority), and the predicted statistical funnel.
  double funnel_bound_m = 0.0;                                        // m
  bool funnel_bound_valid = false;                                    // HorizontalMargin >= 0
  std::string funnel_bound_invalid_reason;                            // why not; empty when valid
  Eigen::Vector3d funnel_predicted_sigma_m{Eigen::Vector3d::Zero()};  // per world axis, m
  Eigen::Vector3d funnel_predicted_bias_m{Eigen::Vector3d::Zero()};   // steady error, world, m
  double funnel_predicted_3sigma_m = 0.0;  // radius holding |e| with probability 0.9973, m
  int replans = 0;
  int plan_failures = 0;
  int keeps = 0;                         // failures that kept the current trajectory
  int brakes = 0;                        // failures that switched to the straight brake
  int stops = 0;                         // failures that flew a planned stop manoeuvre instead
  int stops_in_unknown = 0;              // ... of which through unknown cells (none in known space)
  int unchecked_brakes = 0;              // brakes that left the known free space (no stop found)
  int escapes = 0;                       // plans out of the inflation after a stop close to it
  int known_space_plans = 0;             // plans of the known-space fallback (loop.known_fallback)
  int outruns = 0;                       // plans rejected: a state could not stop in known space
  double known_free_ahead_min_m = 0.0;   // min over re-plans of PlanRecord::known_free_ahead_m
  double known_free_ahead_mean_m = 0.0;  // mean over re-plans
  int known_free_samples = 0;            // re-plans behind the mean
  int stops_outside_known_free = 0;      // re-plans whose start could not stop in known space
  int switches = 0;                      // trajectories that took over
  double switch_jump_p_max_m = 0.0;      // largest reference position jump at a switch
  double switch_jump_v_max_mps = 0.0;    // largest reference velocity jump at a switch
  std::uint64_t seed = 0;
  // Smoothness (smoothness.h) over the whole flight, at the controller updates: of the reference
  // the controller was given, and of the true state flown.
  Smoothness ref_smoothness;
  Smoothness flown_smoothness;
  // The path flown through cells the map knew free when the vehicle entered them
  // (field_of_view.h), over every physics step.
  SeenPath seen;
  FlightTiming timing;  // measured, not part of the flight
};

/// Which parts run (for `quadloop bench sim`): the full loop by default.
struct LoopParts {
  bool control = true;  // false: rotors held at hover thrust
  bool lidar = true;
  bool mapping = true;    // insert scans and re-plan
  bool clearance = true;  // clearances against the true geometry each controller step
  // Set: the wall time of each stage is charged to it (bench sim); it only reads the clock.
  StageTimer* timer = nullptr;
};

class ClosedLoop {
 public:
  /// Builds the simulator, controller, lidar, map and planner of `config`.
  /// Throws UserError for bad input.
  explicit ClosedLoop(const ScenarioConfig& config, LoopParts parts = {});
  ~ClosedLoop();

  /// Flies until an outcome. `on_row` (optional) sees every log row; `on_plan` every plan.
  FlightSummary Run(const std::function<void(const LogRow&)>& on_row = {},
                    const std::function<void(const PlanRecord&)>& on_plan = {});

  /// Flies `planner` instead of the one built from config().planner (tests: a planner that breaks
  /// the rules; the loop's own checks of every plan still apply). Before Run; not null.
  void ReplacePlanner(std::unique_ptr<planner::Planner> planner);

  /// Called (if set) at every physics step after the step, for renderers: read-only access.
  std::function<void(const ClosedLoop&)> on_step;

  const Simulator& simulator() const { return *sim_; }
  /// The effective scenario of this flight (ResolveScenario of the one given).
  const ScenarioConfig& config() const { return config_; }
  const planner::LocalMap& map() const { return *map_; }
  const planner::Trajectory& trajectory() const { return active_.traj; }
  double trajectory_start() const { return active_.t0; }
  const LidarScan* last_scan() const;
  const controller::Reference& reference() const { return ref_; }
  const std::vector<Eigen::Vector3d>& flown_path() const { return flown_; }
  /// The funnels of the configured controller, planner and wind.
  const FunnelAnalysis& funnel() const { return funnel_; }
  const std::string& planner_status() const { return last_status_; }
  /// Reference of `traj` (started at t0) at time t, held at rest past its end; in 2-D flights
  /// z is the flight altitude.
  controller::Reference ReferenceAt(const planner::Trajectory& traj, double t0, double t) const;

 private:
  using RowFn = std::function<void(const LogRow&)>;
  using PlanFn = std::function<void(const PlanRecord&)>;
  struct RunState;  // rates, counters and summary of one Run (closed_loop.cc)
  struct Cycle;     // when one re-planning cycle runs and where it plans from (closed_loop.cc)

  // The stages of Run, in the order of one physics step.
  RunState BeginRun();
  void SwitchIfReady(double t, RunState* run);
  void ScanIfDue(double t, RunState* run);
  void ReplanIfDue(double t, RunState* run, const PlanFn& on_plan);
  void ControlIfDue(double t, RunState* run, const RowFn& on_row);
  void Command(double t, const controller::VehicleState& truth, const RunState& run);
  void ApplyYawMode(const RunState& run, controller::Reference* ref);
  void RecordRow(double t, const controller::VehicleState& truth, RunState* run,
                 const RowFn& on_row);
  controller::VehicleState StepPhysics(RunState* run);
  void TrackPath(const controller::VehicleState& s, RunState* run);
  void CheckEnd(const controller::VehicleState& s, RunState* run);
  FlightSummary Finish(RunState* run) const;
  bool GoalCutOff(const Eigen::Vector3d& p) const;

  void Scan();

  // The stages of one re-planning cycle.
  void Replan(FlightSummary* summary, const PlanFn& on_plan);
  Cycle BeginCycle() const;
  double StartYaw(const Cycle& cycle) const;
  bool KnownFallbackDue() const;
  planner::PlanResult PlanInKnownSpace(const Cycle& cycle, const Eigen::Vector3d& target,
                                       PlanRecord* rec);
  planner::PlanningMapFields PlanningFields() const;
  void RebuildPlanningMap();
  void CompleteLatestScan();
  void FlushScans();
  planner::PlanResult PlanFromReference(const Cycle& cycle, PlanRecord* rec, double* wall_ms);
  void RecordPlan(const planner::PlanResult& result, double wall_ms, const Cycle& cycle,
                  PlanRecord* rec, FlightSummary* summary);
  void Decide(const planner::PlanResult& result, double wall_ms, const Cycle& cycle,
              PlanRecord* rec, FlightSummary* summary);
  void RecordKnownFree(const Cycle& cycle, PlanRecord* rec, FlightSummary* summary);
  planner::PlanRequest Request(const Cycle& cycle, const Eigen::Vector3d& target,
                               const std::vector<std::uint8_t>* known_free) const;
  void EscapeInflation(const Cycle& cycle, planner::PlanResult* result, PlanRecord* rec,
                       FlightSummary* summary);
  const std::vector<std::uint8_t>& KnownFreeFor(const PlanRecord& rec) const;
  bool KeepIsSafe(const Cycle& cycle) const;
  void ScheduleReplacement(const planner::Trajectory& plan, const Cycle& cycle,
                           const Eigen::Vector3d& target);
  planner::TrajectorySample BrakeStart(const planner::TrajectorySample& s) const;
  void ScheduleStop(const Cycle& cycle, PlanRecord* rec, FlightSummary* summary);
  Eigen::Vector3d PlannerTarget(const planner::PlanningMap& map, const Eigen::Vector3d& from) const;

  ScenarioConfig config_;
  LoopParts parts_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<controller::Controller> controller_;  // the `controller` section's kind
  std::unique_ptr<controller::StateNoise> noise_;
  std::unique_ptr<RangeSensor> lidar_;  // lidar.model: planar Lidar or SpinningLidar
  std::unique_ptr<LidarScan> scan_;
  std::unique_ptr<planner::LocalMap> map_;
  // map.free_rays full_at_replan: the rays of the latest scan that freed no cells yet, and where
  // it was taken; inserted before the next re-plan (CompleteLatestScan).
  std::vector<planner::ScanRay> skipped_rays_;
  Eigen::Vector3d skipped_from_{Eigen::Vector3d::Zero()};
  // map.free_rays batch_at_replan: the scans whose hits are marked but whose free cells are not
  // yet inserted, pending_[0, n_pending_) oldest first (the vectors keep their capacity).
  std::vector<planner::SensorScan> pending_;
  std::size_t n_pending_ = 0;
  // The window's origin at the last fence (map.fence); NaN before the first.
  Eigen::Vector3d fenced_origin_{
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  planner::PlanningMap planning_map_;     // rebuilt in place at every re-plan
  std::vector<std::uint8_t> known_free_;  // per cell of planning_map_: observed and free (inflated)
  planner::PlanningMap escape_map_;       // inflated by the hull radius only (escape plans)
  std::vector<std::uint8_t> escape_known_free_;
  planner::PlanningMap known_map_;  // unknown cells as obstacles (known-space fallback)
  double last_progress_t_ = 0.0;
  std::unique_ptr<planner::Planner> planner_;
  std::unique_ptr<WorldGeometry> geometry_;
  // A trajectory and the sim time at which it starts (and takes over).
  struct Scheduled {
    planner::Trajectory traj;
    double t0 = 0.0;
    bool ends_at_goal = false;  // it comes to rest at the mission goal
    bool fallback = false;      // a brake or stop after a failed plan (crash cause "fallback")
  };
  const Scheduled& Latest() const { return queue_.empty() ? active_ : queue_.back(); }
  bool CollisionFree(const Scheduled& s, double from_t, const planner::PlanningMap& map) const;
  bool InKnownFree(const planner::Trajectory& traj, double tau_from) const;

  Scheduled active_;              // the trajectory flown now
  std::vector<Scheduled> queue_;  // the next ones, by increasing t0

  controller::Reference ref_;
  std::vector<Eigen::Vector3d> flown_;
  FunnelAnalysis funnel_;
  std::string last_status_ = "none";
  Eigen::Vector3d goal_{Eigen::Vector3d::Zero()};
  double a_brake_ = 1.0;
  YawFollower yaw_follower_;  // loop.yaw_mode velocity: the heading reference, per control update

  // Crash-cause evidence: one sample per controller update (RecordRow), classified in Finish.
  CrashCauseTracker crash_tracker_;
};

/// `planner.collision_cost` keys given as `auto`, resolved by ResolveScenario (and ClosedLoop):
///   d_thr = hull radius + r_3sigma, r_3sigma the predicted statistical funnel of the scenario
///           (FunnelAnalysis::predicted.radius_3sigma_m: its wind, drag, cruise at v_max), so
///           the potential U(d) starts where the vehicle is likely (p99.7) to be. d is measured
///           from the obstacles inflated by planner.robot_radius (>= the hull), so the hull term
///           keeps a margin of one hull radius beyond the inflation; in calm air (r_3sigma ~ 0)
///           it is the floor of d_thr.
///   tunnel_radius = kAutoTunnelPerDThr * d_thr: the refined plan moves at most d_thr off an
///           obstacle that the nominal plan grazes (beyond d_thr U is zero and the detour only
///           costs time), and the tunnel gives as much again for a lattice step's swing.
/// d_thr_m > 0: d_thr given as a number (only the tunnel is auto); <= 0: auto.
constexpr double kAutoTunnelPerDThr = 2.0;
struct AutoCollisionCost {
  double hull_radius_m = 0.0;
  double funnel_3sigma_m = 0.0;
  double d_thr_m = 0.0;
  double tunnel_radius_m = 0.0;
};
AutoCollisionCost AutoCollisionCostOf(double hull_radius_m, double funnel_3sigma_m,
                                      double d_thr_m = -1.0);

/// The effective scenario of `config`, with nothing left to the world or the working directory:
/// mission.start, mission.goal and mission.start_velocity as the flight uses them (the world's
/// quadloop_start/quadloop_goal numerics where the scenario does not give them), model and world
/// as the absolute paths that were loaded, collision_cost `auto` keys as numbers
/// (AutoCollisionCostOf). Flying the result flies the same flight, and so does
/// flying it again from its YAML record (ScenarioToYaml). Loads the model and the world: throws
/// WorldError or ConfigError as Simulator does.
ScenarioConfig ResolveScenario(const ScenarioConfig& config);

/// The rays a scan inserts into the closed loop's map: every beam but the too-near ones, each
/// ending at its measured point; in 2-D planning a hit below loop.ground_filter_m is the floor
/// (the tilted scan plane meets it) and counts as free space up to there.
std::vector<planner::ScanRay> MapRays(const LidarScan& scan, const ScenarioConfig& config);

}  // namespace quadloop::sim

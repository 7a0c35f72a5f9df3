// The tracking controller flying the MuJoCo Pelican (rotor lag, drag, wind) at 500 Hz: hover,
// steps, a figure-eight, the funnel bound under wind, and infeasible references.
// Each test prints its measured numbers on lines starting with "[closed-loop]".
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "controller/authority.h"
#include "controller/funnel.h"
#include "controller/state_noise.h"
#include "controller/tracking_controller.h"
#include "sim/core/simulator.h"
#include "sim/core/wind.h"
#include "sim/scenario/config.h"

namespace quadloop {
namespace {

using controller::Reference;
using controller::TrackingController;
using controller::VehicleState;
using ReferenceFn = std::function<Reference(double)>;

constexpr double kPi = 3.14159265358979323846;

sim::ScenarioConfig Scenario(std::vector<std::string> sets = {}) {
  sets.insert(sets.begin(), "world=worlds/empty.xml");
  return sim::LoadScenario("", sets);
}

Reference Hold(const Eigen::Vector3d& p, double yaw = 0.0) {
  Reference r;
  r.p_W = p;
  r.yaw = yaw;
  return r;
}

// One flight: the log of every controller update.
struct Flight {
  std::vector<double> t;                               // s
  std::vector<Eigen::Vector3d> p, p_ref;               // m, world
  std::vector<Eigen::Vector3d> v;                      // m/s, world
  double min_thrust_cmd = 1e9, max_thrust_cmd = -1e9;  // N, over all updates and rotors
  double min_up = 1.0;                                 // min over time of (body z . world z)
  sim::Outcome outcome = sim::Outcome::kRunning;

  Eigen::Vector3d Error(std::size_t i) const { return p_ref[i] - p[i]; }
};

// Flies `reference` for `duration` s with the controller at its rate_hz (every N physics steps).
// `estimate` maps the true state to what the controller sees (default: the true state); the log
// holds the true state.
Flight Fly(sim::Simulator* sim, TrackingController* ctl, const ReferenceFn& reference,
           double duration,
           const std::function<VehicleState(const VehicleState&)>& estimate = nullptr) {
  Flight f;
  const int steps_per_update =
      std::max(1, static_cast<int>(std::lround(1.0 / (ctl->config().rate_hz * sim->timestep()))));
  const double t0 = sim->time();
  for (int k = 0; sim->time() - t0 < duration - 1e-9; ++k) {
    if (k % steps_per_update == 0) {
      const double t = sim->time() - t0;
      const VehicleState s = sim->TrueState();
      const Reference r = reference(t);
      const Eigen::Vector4d cmd = ctl->Update(estimate ? estimate(s) : s, r);
      f.min_thrust_cmd = std::min(f.min_thrust_cmd, cmd.minCoeff());
      f.max_thrust_cmd = std::max(f.max_thrust_cmd, cmd.maxCoeff());
      sim->SetRotorThrustCommand(cmd);
      f.t.push_back(t);
      f.p.push_back(s.p_W);
      f.v.push_back(s.v_W);
      f.p_ref.push_back(r.p_W);
      f.min_up = std::min(f.min_up, s.q_WB.toRotationMatrix()(2, 2));
    }
    sim->Step();
    if (sim->outcome() != sim::Outcome::kRunning) break;
  }
  f.outcome = sim->outcome();
  return f;
}

TEST(ControllerClosedLoopTest, HoverWithin1cmFor10sInStillAir) {
  const sim::ScenarioConfig config = Scenario();
  sim::Simulator sim(config);
  TrackingController ctl(config.controller, sim.vehicle());
  const Eigen::Vector3d p0(0.0, 0.0, 1.5);
  sim.Reset(p0);
  const Flight f = Fly(
      &sim, &ctl, [&](double) { return Hold(p0); }, 10.0);
  ASSERT_EQ(f.outcome, sim::Outcome::kRunning);
  double max_error = 0.0;
  for (std::size_t i = 0; i < f.t.size(); ++i) max_error = std::max(max_error, f.Error(i).norm());
  std::printf("[closed-loop] hover 10 s still air: max |e| = %.3g m\n", max_error);
  EXPECT_LT(max_error, 0.01);
}

// The same hover when the controller sees a noisy state estimate (controller/state_noise.h):
// 2 mm position, 1 cm/s velocity and 0.1 deg attitude noise per axis at 500 Hz.
TEST(ControllerClosedLoopTest, HoverWithin1cmWithEstimateNoise) {
  const sim::ScenarioConfig config =
      Scenario({"controller.estimate_noise.position_sigma_m=0.002",
                "controller.estimate_noise.velocity_sigma_mps=0.01",
                "controller.estimate_noise.attitude_sigma_rad=0.00175"});
  sim::Simulator sim(config);
  TrackingController ctl(config.controller, sim.vehicle());
  controller::StateNoise noise(config.controller.estimate_noise, config.seed);
  const Eigen::Vector3d p0(0.0, 0.0, 1.5);
  sim.Reset(p0);
  const Flight f = Fly(
      &sim, &ctl, [&](double) { return Hold(p0); }, 10.0,
      [&](const VehicleState& s) { return noise.Apply(s); });
  ASSERT_EQ(f.outcome, sim::Outcome::kRunning);
  double max_error = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < f.t.size(); ++i) {
    max_error = std::max(max_error, f.Error(i).norm());
    sum_sq += f.Error(i).squaredNorm();
  }
  std::printf("[closed-loop] hover 10 s with estimate noise: max |e| = %.3g m, RMS |e| = %.3g m\n",
              max_error, std::sqrt(sum_sq / f.t.size()));
  EXPECT_LT(max_error, 0.01);
}

// 1 m steps: overshoot <= 10 % and settled (|e| within 2 cm on every axis for good) within 3 s.
TEST(ControllerClosedLoopTest, OneMeterStepsSettleWithoutOvershoot) {
  const sim::ScenarioConfig config = Scenario();
  struct Case {
    const char* name;
    Eigen::Vector3d step;
  };
  const Case cases[] = {{"+x", Eigen::Vector3d(1, 0, 0)},  {"+y", Eigen::Vector3d(0, 1, 0)},
                        {"+z", Eigen::Vector3d(0, 0, 1)},  {"-z", Eigen::Vector3d(0, 0, -1)},
                        {"-x", Eigen::Vector3d(-1, 0, 0)}, {"-y", Eigen::Vector3d(0, -1, 0)}};
  for (const Case& c : cases) {
    sim::Simulator sim(config);
    TrackingController ctl(config.controller, sim.vehicle());
    const Eigen::Vector3d p0(0.0, 0.0, 2.5);
    sim.Reset(p0);
    const Eigen::Vector3d target = p0 + c.step;
    const Flight f = Fly(
        &sim, &ctl, [&](double) { return Hold(target); }, 6.0);
    ASSERT_EQ(f.outcome, sim::Outcome::kRunning) << c.name;
    const Eigen::Vector3d dir = c.step.normalized();
    double overshoot = 0.0, settle = 0.0, cross = 0.0;
    for (std::size_t i = 0; i < f.t.size(); ++i) {
      const Eigen::Vector3d e = f.p[i] - target;
      overshoot = std::max(overshoot, e.dot(dir));
      // Off-axis deviation.
      cross = std::max(cross, (e - e.dot(dir) * dir).norm());
      if (e.cwiseAbs().maxCoeff() > 0.02) settle = f.t[i];
    }
    std::printf(
        "[closed-loop] step %s 1 m: overshoot = %.1f %%, settling time (2 cm) = %.2f s, "
        "max off-axis = %.3g m\n",
        c.name, 100.0 * overshoot, settle, cross);
    EXPECT_LE(overshoot, 0.10) << c.name;
    EXPECT_LE(settle, 3.0) << c.name;
  }
}

// Figure-eight p = c + (A sin wt, A/2 sin 2wt, 0): peak speed sqrt(2) A w = 3 m/s at t = 0.
Reference FigureEight(double t, const Eigen::Vector3d& center) {
  const double a = 2.5, w = 3.0 / (std::sqrt(2.0) * a);
  Reference r;
  const double s1 = std::sin(w * t), c1 = std::cos(w * t);
  const double s2 = std::sin(2 * w * t), c2 = std::cos(2 * w * t);
  r.p_W = center + Eigen::Vector3d(a * s1, 0.5 * a * s2, 0.0);
  r.v_W = Eigen::Vector3d(a * w * c1, a * w * c2, 0.0);
  r.a_W = Eigen::Vector3d(-a * w * w * s1, -2.0 * a * w * w * s2, 0.0);
  r.j_W = Eigen::Vector3d(-a * w * w * w * c1, -4.0 * a * w * w * w * c2, 0.0);
  return r;
}

double FigureEightPeriod() { return 2.0 * kPi * std::sqrt(2.0) * 2.5 / 3.0; }

TEST(ControllerClosedLoopTest, FigureEightAt3mpsRmsUnder5cm) {
  const sim::ScenarioConfig config = Scenario();
  sim::Simulator sim(config);
  TrackingController ctl(config.controller, sim.vehicle());
  const Eigen::Vector3d center(0.0, 0.0, 2.0);
  const Reference start = FigureEight(0.0, center);
  sim.Reset(start.p_W, start.v_W);
  const double duration = 2.0 * FigureEightPeriod();
  const Flight f = Fly(
      &sim, &ctl, [&](double t) { return FigureEight(t, center); }, duration);
  ASSERT_EQ(f.outcome, sim::Outcome::kRunning);
  double sum_sq = 0.0, max_error = 0.0, max_speed = 0.0;
  for (std::size_t i = 0; i < f.t.size(); ++i) {
    sum_sq += f.Error(i).squaredNorm();
    max_error = std::max(max_error, f.Error(i).norm());
    max_speed = std::max(max_speed, f.v[i].norm());
  }
  const double rms = std::sqrt(sum_sq / f.t.size());
  std::printf(
      "[closed-loop] figure-eight 3 m/s peak, %.1f s, still air (drag on): RMS |e| = "
      "%.3g m, max |e| = %.3g m, max speed = %.2f m/s\n",
      duration, rms, max_error, max_speed);
  EXPECT_LT(rms, 0.05);
  EXPECT_GT(max_speed, 2.9);
}

// The worst-case funnel (controller/funnel.h) for a scenario's wind: |w| <= drag at |wind| +
// 3 sigma + vehicle speed, through the linearised cascade; the references here are smooth (no
// acceleration steps). It applies only while the command stays inside the tilt authority:
// a_ref_max + w_max <= g tan(max_tilt) (controller/authority.h), asserted by the caller.
struct BoundFor {
  double radius_m = 0.0;
  double margin_mps2 = 0.0;
};
BoundFor FunnelBoundFor(const sim::ScenarioConfig& config, const sim::Simulator& sim,
                        double altitude_m, double vehicle_speed_mps, double a_ref_max_mps2) {
  const controller::DragCoefficients drag{config.vehicle.rotor_drag_xy, config.vehicle.rotor_drag_z,
                                          config.vehicle.body_drag_quadratic};
  controller::WorstCaseInputs in;
  in.w_max_mps2 = controller::DragAcceleration(
      drag, sim.vehicle().mass_kg,
      sim::MaxAirSpeedBound(config.wind, altitude_m) + vehicle_speed_mps);
  const controller::WorstCaseFunnel f = controller::ComputeWorstCaseFunnel(
      controller::LinearLoopParamsFrom(config.controller, sim.vehicle().gravity,
                                       sim::kRotorTauDown),
      in, {sim::kRotorTauUp, sim::kRotorTauDown});
  const controller::Authority authority =
      controller::ComputeAuthority(sim.vehicle(), config.controller, drag);
  return {f.radius_m, controller::HorizontalMargin(authority, a_ref_max_mps2, in.w_max_mps2)};
}

struct WindCase {
  std::string name;
  std::vector<std::string> sets;
  bool figure_eight;  // fly the figure-eight instead of holding a point
  double duration;
};

void ExpectInsideFunnel(const WindCase& c) {
  const sim::ScenarioConfig config = Scenario(c.sets);
  sim::Simulator sim(config);
  TrackingController ctl(config.controller, sim.vehicle());
  const Eigen::Vector3d center(0.0, 0.0, 2.0);
  const Reference start = c.figure_eight ? FigureEight(0.0, center) : Hold(center);
  sim.Reset(start.p_W, start.v_W);
  const ReferenceFn ref = [&](double t) {
    return c.figure_eight ? FigureEight(t, center) : Hold(center);
  };
  const Flight f = Fly(&sim, &ctl, ref, c.duration);
  ASSERT_EQ(f.outcome, sim::Outcome::kRunning) << c.name;
  const double vehicle_speed = c.figure_eight ? 3.0 : 0.0;
  double a_ref_max = 0.0;
  for (double t = 0.0; t < c.duration; t += 0.01)
    a_ref_max = std::max(a_ref_max, ref(t).a_W.norm());
  const BoundFor bound = FunnelBoundFor(config, sim, center.z(), vehicle_speed, a_ref_max);
  double max_error = 0.0;
  for (std::size_t i = 0; i < f.t.size(); ++i) max_error = std::max(max_error, f.Error(i).norm());
  std::printf(
      "[closed-loop] %s: max |e| = %.3g m, funnel bound = %.3g m (air-speed bound V = %.2f m/s, "
      "authority margin %.2f m/s^2)\n",
      c.name.c_str(), max_error, bound.radius_m,
      sim::MaxAirSpeedBound(config.wind, center.z()) + vehicle_speed, bound.margin_mps2);
  ASSERT_GE(bound.margin_mps2, 0.0) << c.name << ": outside authority, the bound does not apply";
  EXPECT_LE(max_error, bound.radius_m) << c.name;
}

TEST(ControllerClosedLoopTest, ConstantWindErrorInsideFunnel) {
  ExpectInsideFunnel({"hold, constant wind 3 m/s +x",
                      {"wind.model=constant", "wind.mean=[3, 0, 0]"},
                      false,
                      20.0});
  ExpectInsideFunnel({"hold, constant wind 3 m/s (2.1, 2.1, 0)",
                      {"wind.model=constant", "wind.mean=[2.1213, 2.1213, 0]"},
                      false,
                      20.0});
  ExpectInsideFunnel({"figure-eight, constant wind 3 m/s +x",
                      {"wind.model=constant", "wind.mean=[3, 0, 0]"},
                      true,
                      2.0 * FigureEightPeriod()});
}

// Inside authority: a light breeze (W20 3 m/s, its log-profile mean 2.1 m/s at 2 m).
TEST(ControllerClosedLoopTest, DrydenLightBreezeErrorInsideFunnel) {
  for (int seed = 1; seed <= 3; ++seed) {
    ExpectInsideFunnel(
        {"hold, Dryden light breeze, seed " + std::to_string(seed),
         {"wind.model=dryden", "wind.preset=light_breeze", "seed=" + std::to_string(seed)},
         false,
         60.0});
  }
  ExpectInsideFunnel({"hold, Dryden light breeze + mean 3 m/s +x",
                      {"wind.model=dryden", "wind.preset=light_breeze", "wind.mean=[3, 0, 0]"},
                      false,
                      60.0});
  // The figure-eight's 3 m/s and its acceleration leave room for light air only (W20 1.5 m/s).
  ExpectInsideFunnel({"figure-eight, Dryden light air",
                      {"wind.model=dryden", "wind.preset=light_air"},
                      true,
                      2.0 * FigureEightPeriod()});
}

// References far beyond the rotors (huge steps, accelerations, jerks, yaw rates): every command
// stays within [thrust_min, thrust_max], the vehicle never turns over, and it recovers.
TEST(ControllerClosedLoopTest, InfeasibleReferencesNeverLeaveThrustRangeOrFlip) {
  const sim::ScenarioConfig config = Scenario();
  sim::Simulator sim(config);
  TrackingController ctl(config.controller, sim.vehicle());
  const Eigen::Vector3d p0(-8.0, -8.0, 5.0);
  sim.Reset(p0);
  const auto phase = [&](double t) {
    Reference r = Hold(p0);
    if (t < 1.5) {  // 12 m lateral step
      r.p_W = p0 + Eigen::Vector3d(12.0, 0.0, 0.0);
    } else if (t < 2.5) {  // 40 m/s^2 lateral feed-forward, away from the step
      r.p_W = p0 + Eigen::Vector3d(12.0, 0.0, 0.0);
      r.a_W = Eigen::Vector3d(-40.0, 40.0, 0.0);
    } else if (t < 3.5) {  // climb 4 m at once and turn around
      r.p_W = p0 + Eigen::Vector3d(6.0, 6.0, 4.0);
      r.yaw = kPi;
    } else if (t < 4.0) {  // fall faster than gravity
      r.p_W = p0 + Eigen::Vector3d(6.0, 6.0, 2.0);
      r.a_W = Eigen::Vector3d(0.0, 0.0, -30.0);
    } else if (t < 5.0) {  // absurd jerk and yaw rate
      r.p_W = p0 + Eigen::Vector3d(6.0, 6.0, 2.0);
      r.j_W = Eigen::Vector3d(400.0 * std::sin(20 * t), -400.0, 300.0);
      r.yaw = 20.0 * t;
      r.yaw_rate = 20.0;
    } else {  // then an ordinary hold
      r.p_W = p0 + Eigen::Vector3d(6.0, 6.0, 2.0);
    }
    return r;
  };
  const Flight f = Fly(&sim, &ctl, phase, 12.0);
  ASSERT_EQ(f.outcome, sim::Outcome::kRunning) << sim.outcome_detail();
  const double final_error = f.Error(f.t.size() - 1).norm();
  const double max_tilt_deg = std::acos(std::clamp(f.min_up, -1.0, 1.0)) * 180.0 / kPi;
  std::printf(
      "[closed-loop] infeasible references: thrust commands in [%.3g, %.3g] N (range "
      "[%.3g, %.3g]), max tilt = %.1f deg, final |e| = %.3g m\n",
      f.min_thrust_cmd, f.max_thrust_cmd, sim.vehicle().thrust_min_N, sim.vehicle().thrust_max_N,
      max_tilt_deg, final_error);
  EXPECT_GE(f.min_thrust_cmd, sim.vehicle().thrust_min_N);
  EXPECT_LE(f.max_thrust_cmd, sim.vehicle().thrust_max_N);
  EXPECT_GT(f.min_up, 0.0) << "vehicle turned over";
  EXPECT_LT(max_tilt_deg, 60.0);
  EXPECT_LT(final_error, 0.05);
}

}  // namespace
}  // namespace quadloop

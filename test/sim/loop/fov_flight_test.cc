// Flights with a limited field of view (issue 19, the loop's half): a 90 degree lidar on the
// corridor, the vehicle's heading across the route (start_yaw = pi/2, goal along +x), so a fixed
// heading looks sideways. What the loop does with it, the seen-before-entered metric
// (sim/loop/field_of_view.h) and the yaw reference of each loop.yaw_mode.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSideways = 1.5707963267948966;  // rad, start_yaw: the heading along +y

struct Recorded {
  FlightSummary summary;
  std::vector<PlanRecord> plans;
  std::vector<LogRow> rows;
  std::vector<controller::Reference> sampled;  // the active trajectory's own reference per row
};

// The corridor's first 6 m with a 90 degree lidar, heading across the route.
// planner.rest_bound auto: these flights' thresholds (the follower's lag, the seen fractions) were
// measured on the plans of the free-end bound on 2-D maps; the default rest bound finds other
// plans of the same lattice cost, which turn at other times (0.48 rad of lag in the velocity mode
// instead of < 0.35; 0.917 of the launched sideways path fast in seen space instead of < 0.9).
std::vector<std::string> Sideways(const std::string& yaw_mode) {
  return {"lidar.fov_deg=90",          "mission.start_yaw=1.5707963267948966",
          "mission.goal=[6,0,1.5]",    "mission.max_time=20",
          "loop.yaw_mode=" + yaw_mode, "planner.rest_bound=auto"};
}

Recorded Fly(std::vector<std::string> sets, const std::vector<std::string>& more = {}) {
  sets.insert(sets.end(), more.begin(), more.end());
  Recorded r;
  ClosedLoop loop(LoadScenario(DefaultConfigPath(), sets));
  r.summary = loop.Run(
      [&](const LogRow& row) {
        r.rows.push_back(row);
        r.sampled.push_back(loop.ReferenceAt(loop.trajectory(), loop.trajectory_start(), row.t));
      },
      [&](const PlanRecord& p) { r.plans.push_back(p); });
  return r;
}

double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }

double TrueYaw(const controller::VehicleState& s) {
  const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

// Looking sideways, the loop's known-free stop check (every plan must be able to stop on cells
// the lidar has seen free) keeps the fixed heading's flight in seen space, and the price is the
// flight: it creeps along the edge of what it sees and never arrives. Turned toward its velocity,
// the same vehicle sees where it goes and flies there at speed, also through seen space only.
TEST(FovFlightTest, SidewaysFixedHeadingCreepsWhileVelocityHeadingArrives) {
  const Recorded fixed = Fly(Sideways("fixed"));
  EXPECT_NE(fixed.summary.outcome, Outcome::kGoal) << fixed.summary.outcome_detail;
  EXPECT_NE(fixed.summary.outcome, Outcome::kCrash) << fixed.summary.outcome_detail;
  EXPECT_GE(fixed.summary.seen.fraction(), 0.99);
  // Mostly slow: less than a third of its path above loop.seen_speed_mps (1 m/s).
  EXPECT_GT(fixed.summary.path_length_m, 1.0);
  EXPECT_LT(fixed.summary.seen.fast_path_m, fixed.summary.path_length_m / 3.0);

  const Recorded velocity = Fly(Sideways("velocity"));
  EXPECT_EQ(velocity.summary.outcome, Outcome::kGoal) << velocity.summary.outcome_detail;
  EXPECT_LT(velocity.summary.sim_time_s, 6.0);
  EXPECT_GE(velocity.summary.seen.fraction(), 0.99);
  EXPECT_GE(velocity.summary.seen.fast_fraction(), 0.99);
  EXPECT_GT(velocity.summary.seen.fast_path_m, 0.8 * velocity.summary.path_length_m);
}

// The metric sees what the stop check cannot prevent: launched at 2 m/s along +x (the start is
// given, not planned) while looking sideways, the vehicle enters cells its lidar never covered,
// at speed, before it can brake; launched the same way looking along its velocity, it does not.
TEST(FovFlightTest, AMovingStartLookingSidewaysEntersUnseenSpaceAtSpeed) {
  const std::vector<std::string> launch = {"mission.start_velocity=[2,0,0]", "mission.max_time=3"};
  const Recorded sideways = Fly(Sideways("fixed"), launch);
  EXPECT_GT(sideways.summary.seen.unseen_fast_entries, 0);
  EXPECT_LT(sideways.summary.seen.fast_fraction(), 0.9);
  EXPECT_LT(sideways.summary.seen.fraction(), 0.95);

  std::vector<std::string> ahead = Sideways("fixed");
  ahead.push_back("mission.start_yaw=0");
  const Recorded along = Fly(ahead, launch);
  EXPECT_EQ(along.summary.seen.unseen_entries, 0);
  EXPECT_DOUBLE_EQ(along.summary.seen.fraction(), 1.0);
  EXPECT_GT(along.summary.seen.fast_path_m, 2.0);
}

// The must-show, as far as this loop allows it. With the heading planned by the 4-D search
// (90 degree view constraint), the sideways start turns and flies to the goal without entering,
// at speed, any cell it had not seen free, over more than 2 m flown above 1 m/s. A fixed heading
// does enter unseen space at speed where the stop check cannot act: launched at 2 m/s along +x
// while looking sideways. The planner refuses that launched start (its velocity is outside the
// view at speed: YawPlanningTest.StartOutOfViewAtSpeedOrTooFastATurnIsInvalid), so the planned
// flight starts at rest.
TEST(FovFlightTest, PlannedYawNeverEntersUnseenSpaceAtSpeed) {
  const Recorded planned =
      Fly(Sideways("planned"), {"planner.yaw.mode=planned", "planner.yaw.fov_deg=90"});
  EXPECT_EQ(planned.summary.outcome, Outcome::kGoal) << planned.summary.outcome_detail;
  EXPECT_EQ(planned.summary.seen.unseen_fast_entries, 0);
  EXPECT_GE(planned.summary.seen.fraction(), 0.99);  // (slowly, it may enter one: as velocity)
  EXPECT_DOUBLE_EQ(planned.summary.seen.fast_fraction(), 1.0);
  EXPECT_GT(planned.summary.seen.fast_path_m, 2.0);  // not vacuous: it flew fast
  // It turned: the heading the last plan starts from is far from the sideways start.
  ASSERT_FALSE(planned.plans.empty());
  EXPECT_GT(std::abs(Wrap(planned.plans.back().start_yaw - kSideways)), 1.0);

  const Recorded fixed =
      Fly(Sideways("fixed"), {"mission.start_velocity=[2,0,0]", "mission.max_time=3"});
  EXPECT_GT(fixed.summary.seen.unseen_fast_entries, 0);
  EXPECT_LT(fixed.summary.seen.fast_fraction(), 1.0);
}

// yaw_mode velocity at rest: the heading turns toward the velocity the trajectory is about to
// have (LookVelocity, sim/loop/closed_loop.cc), before the reference moves faster than
// loop.yaw_hold_speed_mps; the goal lies along +x (heading 0), the start heading is +y.
TEST(FovFlightTest, VelocityHeadingTurnsAtRestTowardThePlansNextVelocity) {
  const Recorded velocity = Fly(Sideways("velocity"), {"mission.max_time=3"});
  int slow_rows_turned = 0;
  double lowest_slow_yaw = kSideways;
  for (const LogRow& row : velocity.rows) {
    if (std::hypot(row.ref.v_W.x(), row.ref.v_W.y()) >= 0.3) break;  // still slow from the start
    if (std::abs(Wrap(row.ref.yaw - kSideways)) > 1e-3) ++slow_rows_turned;
    lowest_slow_yaw = std::min(lowest_slow_yaw, row.ref.yaw);
  }
  // Held below the hold speed (the rule before), the heading would stay exactly kSideways until
  // the reference is faster than 0.3 m/s; here it is already turning (at up to 3 rad/s^2).
  EXPECT_GT(slow_rows_turned, 5);
  EXPECT_LT(lowest_slow_yaw, kSideways - 1e-3);  // toward +x, the way to the goal
}

// The yaw reference of each mode, in the rows the loop logs (log.csv's ref_yaw, ref_yaw_rate) and
// the plans' start_yaw, and the vehicle tracking it.
TEST(FovFlightTest, TheYawReferenceIsThatOfTheMode) {
  // fixed: mission.start_yaw, no rate.
  const Recorded fixed = Fly(Sideways("fixed"), {"mission.max_time=4"});
  ASSERT_GT(fixed.rows.size(), 100u);
  for (const LogRow& row : fixed.rows) {
    ASSERT_EQ(row.ref.yaw, kSideways) << row.t;
    ASSERT_EQ(row.ref.yaw_rate, 0.0) << row.t;
  }
  for (const PlanRecord& p : fixed.plans) EXPECT_EQ(p.start_yaw, kSideways) << p.time;

  // planned: the flown trajectory's own heading and yaw rate (planner::Trajectory::Sample).
  const Recorded planned = Fly(Sideways("planned"), {"mission.max_time=4"});
  ASSERT_EQ(planned.rows.size(), planned.sampled.size());
  for (size_t i = 0; i < planned.rows.size(); ++i) {
    ASSERT_EQ(planned.rows[i].ref.yaw, planned.sampled[i].yaw) << planned.rows[i].t;
    ASSERT_EQ(planned.rows[i].ref.yaw_rate, planned.sampled[i].yaw_rate) << planned.rows[i].t;
  }

  // velocity: within its rate and acceleration limits, turned from the start heading toward the
  // reference velocity, and flown: the vehicle's heading follows the reference.
  const double rate_max = 1.5, acc_max = 3.0, dt = 0.002;
  const std::vector<std::string> limits = {"loop.yaw_rate_max=1.5", "loop.yaw_acc_max=3"};
  const Recorded velocity = Fly(Sideways("velocity"), limits);
  ASSERT_EQ(velocity.summary.outcome, Outcome::kGoal);
  ASSERT_GT(velocity.rows.size(), 1000u);
  double prev_rate = 0.0, max_follow_error = 0.0;
  int aligned_rows = 0;
  for (const LogRow& row : velocity.rows) {
    EXPECT_LE(std::abs(row.ref.yaw_rate), rate_max + 1e-9) << row.t;
    EXPECT_LE(std::abs(row.ref.yaw_rate - prev_rate), acc_max * dt + 1e-9) << row.t;
    prev_rate = row.ref.yaw_rate;
    // After the first turn (90 degrees at 1.5 rad/s and 3 rad/s^2: about 1.6 s), at speed.
    if (row.t > 2.0 && std::hypot(row.ref.v_W.x(), row.ref.v_W.y()) > 1.0) {
      const double dir = std::atan2(row.ref.v_W.y(), row.ref.v_W.x());
      max_follow_error = std::max(max_follow_error, std::abs(Wrap(row.ref.yaw - dir)));
      ++aligned_rows;
    }
  }
  EXPECT_GT(aligned_rows, 200);
  EXPECT_LT(max_follow_error, 0.35);  // rad: after the fact, so it lags a turning velocity
  // Each plan records the follower's heading at its cycle: that of the update before it.
  ASSERT_GT(velocity.plans.size(), 2u);
  EXPECT_EQ(velocity.plans.front().start_yaw, kSideways);
  size_t row = 0;
  for (const PlanRecord& p : velocity.plans) {
    if (p.time == 0.0) continue;
    while (row + 1 < velocity.rows.size() && velocity.rows[row + 1].t < p.time - 1e-9) ++row;
    EXPECT_EQ(p.start_yaw, velocity.rows[row].ref.yaw) << p.time;
  }
  EXPECT_GT(std::abs(Wrap(velocity.plans.back().start_yaw - kSideways)), 1.0);  // it turned

  // The attitude loop flies the heading, with the yaw rate as feed-forward: without the
  // flatness rates (controller.feed_forward_rates, jerk and yaw rate) the heading lags more.
  std::vector<std::string> no_ff = limits;
  no_ff.push_back("controller.feed_forward_rates=false");
  const Recorded lagging = Fly(Sideways("velocity"), no_ff);
  const auto heading_error = [](const Recorded& r, double* max) {
    double sq = 0.0;
    *max = 0.0;
    for (const LogRow& row : r.rows) {
      const double e = std::abs(Wrap(TrueYaw(row.state) - row.ref.yaw));
      *max = std::max(*max, e);
      sq += e * e;
    }
    return std::sqrt(sq / std::max<size_t>(1, r.rows.size()));
  };
  double max_ff = 0.0, max_no_ff = 0.0;
  const double rms_ff = heading_error(velocity, &max_ff);
  const double rms_no_ff = heading_error(lagging, &max_no_ff);
  EXPECT_LT(max_ff, 0.2);  // rad (measured 0.13 during the first turn at full rate)
  EXPECT_LT(rms_ff, 0.6 * rms_no_ff) << rms_ff << " vs " << rms_no_ff;  // measured 0.05 vs 0.15
}

// Bad values of the new keys: the message names the file, the key, the value and what is allowed.
TEST(FovFlightTest, ConfigRejectsBadYawKeys) {
  const auto message = [](const std::string& set) {
    try {
      LoadScenario(DefaultConfigPath(), {set});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (const auto& [set, want] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"loop.yaw_mode=sideways", {"loop.yaw_mode", "sideways", "fixed | velocity | planned"}},
           {"lidar.yaw_offset_deg=200", {"lidar.yaw_offset_deg", "200", "[-180, 180]"}},
           {"loop.yaw_rate_max=0", {"loop.yaw_rate_max", "0", "(0, 20]"}},
           {"loop.yaw_acc_max=-1", {"loop.yaw_acc_max", "-1", "(0, 200]"}},
           {"loop.yaw_hold_speed_mps=-0.5", {"loop.yaw_hold_speed_mps", "-0.5", ">= 0"}},
           {"loop.seen_speed_mps=-1", {"loop.seen_speed_mps", "-1", ">= 0"}}}) {
    const std::string m = message(set);
    EXPECT_NE(m.find("default.yaml"), std::string::npos) << m;
    for (const std::string& w : want) EXPECT_NE(m.find(w), std::string::npos) << set << ": " << m;
  }
}

}  // namespace
}  // namespace quadloop::sim

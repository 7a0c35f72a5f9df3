// The stage timer of `quadloop bench sim` (sim/loop/stage_timer.h): a flight with the timer on is
// the flight without it, byte for byte (every log row, plan record and physics state, the
// summary apart from its measured timing), and the timer sees every stage as often as the loop
// runs it.
#include "sim/loop/stage_timer.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/loop/closed_loop.h"
#include "sim/loop/flight_io.h"
#include "sim/scenario/config.h"
#include "sim/sensors/lidar.h"

namespace quadloop::sim {
namespace {

template <typename T>
void AppendBytes(const T& value, std::string* out) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(value));
}

void AppendBytes(const Eigen::Vector3d& v, std::string* out) {
  out->append(reinterpret_cast<const char*>(v.data()), sizeof(double) * 3);
}

// The raw bytes of everything a flight produced, and how often it ran each part.
struct Flight {
  std::string rows, plans, states, summary;
  long steps = 0, plans_made = 0, rows_seen = 0, scans = 0;
};

Flight Fly(StageTimer* timer) {
  // 10 s of the corridor flight in the default wind, every controller update a row.
  const ScenarioConfig config =
      LoadScenario(DefaultConfigPath(),
                   {"mission.max_time=10", "loop.log_every=1", "map.free_rays=full_at_replan"});
  LoopParts parts;
  parts.timer = timer;
  ClosedLoop loop(config, parts);
  Flight f;
  const LidarScan* last_scan = nullptr;
  double last_scan_t = -1.0;
  loop.on_step = [&](const ClosedLoop& l) {
    const controller::VehicleState s = l.simulator().TrueState();
    AppendBytes(s.p_W, &f.states);
    AppendBytes(s.v_W, &f.states);
    AppendBytes(s.w_B, &f.states);
    f.states.append(reinterpret_cast<const char*>(s.q_WB.coeffs().data()), sizeof(double) * 4);
    ++f.steps;
    last_scan = l.last_scan();
    if (last_scan != nullptr && last_scan->time != last_scan_t) {
      last_scan_t = last_scan->time;
      ++f.scans;
    }
  };
  const FlightSummary summary = loop.Run(
      [&](const LogRow& r) {
        AppendBytes(r.t, &f.rows);
        AppendBytes(r.state.p_W, &f.rows);
        AppendBytes(r.state.v_W, &f.rows);
        AppendBytes(r.ref.p_W, &f.rows);
        AppendBytes(r.ref.v_W, &f.rows);
        AppendBytes(r.ref.a_W, &f.rows);
        AppendBytes(r.tracking_error_m, &f.rows);
        AppendBytes(r.clearance_m, &f.rows);
        AppendBytes(r.ref_clearance_m, &f.rows);
        f.rows.append(reinterpret_cast<const char*>(r.thrust_N.data()), sizeof(double) * 4);
        ++f.rows_seen;
      },
      [&](const PlanRecord& p) {
        AppendBytes(p.time, &f.plans);
        AppendBytes(p.expanded, &f.plans);
        AppendBytes(p.cost, &f.plans);
        AppendBytes(p.collision_cost, &f.plans);
        AppendBytes(p.target, &f.plans);
        AppendBytes(p.known_free_ahead_m, &f.plans);
        f.plans += StatusText(p);
        f.plans += ToString(p.action);
        ++f.plans_made;
      });
  f.summary = WithoutTiming(SummaryToJson(summary)).dump();
  return f;
}

TEST(StageTimer, TimedFlightIsTheUntimedFlight) {
  const Flight untimed = Fly(nullptr);
  StageTimer timer;
  const Flight timed = Fly(&timer);
  ASSERT_GT(untimed.steps, 5000);
  ASSERT_GT(untimed.plans_made, 10);
  EXPECT_EQ(timed.steps, untimed.steps);
  EXPECT_TRUE(timed.states == untimed.states) << "physics states differ";
  EXPECT_TRUE(timed.rows == untimed.rows) << "log rows differ";
  EXPECT_TRUE(timed.plans == untimed.plans) << "plan records differ";
  EXPECT_EQ(timed.summary, untimed.summary);

  // Each stage was entered as often as the loop ran it.
  EXPECT_EQ(timer.entries(LoopStage::kPhysics), timed.steps);
  EXPECT_EQ(timer.entries(LoopStage::kControl), timed.rows_seen);  // log_every = 1
  EXPECT_EQ(timer.entries(LoopStage::kLogging), timed.rows_seen);
  EXPECT_EQ(timer.entries(LoopStage::kPlanning), timed.plans_made);
  EXPECT_EQ(timer.entries(LoopStage::kDistanceField), timed.plans_made);
  EXPECT_EQ(timer.entries(LoopStage::kLidar), timed.scans);
  // Insertion: at every scan, and at every re-plan the rest of the latest scan (map.free_rays
  // full_at_replan; the default, batch_at_replan, inserts at re-plans and when the seen-path
  // meter needs it).
  EXPECT_EQ(timer.entries(LoopStage::kInsertion), timed.scans + timed.plans_made);
  for (int k = 0; k < kLoopStages; ++k) {
    const auto stage = static_cast<LoopStage>(k);
    EXPECT_GE(timer.seconds(stage), 0.0) << ToString(stage);
    if (stage != LoopStage::kOther) {
      EXPECT_GT(timer.seconds(stage), 0.0) << ToString(stage);
    }
  }
}

// Each scope enters its stage once; a null timer (the loop without the hook) records nothing.
TEST(StageTimer, ScopesCountTheirEntries) {
  StageTimer timer;
  timer.Start();
  {
    const ScopedStage outer(&timer, LoopStage::kPlanning);
    { const ScopedStage inner(&timer, LoopStage::kDistanceField); }
    { const ScopedStage inner(&timer, LoopStage::kDistanceField); }
  }
  { const ScopedStage none(nullptr, LoopStage::kPhysics); }
  timer.Stop();
  EXPECT_EQ(timer.entries(LoopStage::kPlanning), 1);
  EXPECT_EQ(timer.entries(LoopStage::kDistanceField), 2);
  EXPECT_EQ(timer.entries(LoopStage::kPhysics), 0);
  EXPECT_STREQ(ToString(LoopStage::kDistanceField), "distance_field");
  EXPECT_STREQ(ToString(LoopStage::kOther), "other");
}

}  // namespace
}  // namespace quadloop::sim

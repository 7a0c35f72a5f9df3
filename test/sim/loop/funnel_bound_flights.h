#pragma once
// Seeded corridor flights inside the authority for the funnel-bound tests
// (funnel_bound_test.cc: 100 flights, funnel_bound_long_test.cc: 1000): every logged tracking
// error against the flight's worst-case bound, and the predicted 3-sigma radius against the
// empirical p99.7 of all samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sim/core/seed.h"
#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"

namespace quadloop::sim::test {

// The corridor of config/default.yaml in light turbulence that stays inside the authority:
// W20 = 1 m/s (sigma_u = sigma_v = 0.2 m/s, sigma_w = 0.1 m/s at the clamped 10 ft), a 0.5 m/s
// crosswind, given explicitly (no preset names).
inline std::vector<std::string> LightCorridorSets() {
  return {"wind.model=dryden", "wind.w20_mps=1.0", "wind.mean=[0,0.5,0]",
          "planner.max_time_ms=60000"};
}

struct BoundRun {
  int flights = 0;
  int goals = 0;
  long samples = 0;
  long exceed = 0;           // samples above the bound
  double worst_ratio = 0.0;  // max over samples of error / bound
  double bound_m = 0.0;
  bool valid = false;
  std::string invalid_reason;
  double predicted_3sigma_m = 0.0;
  double empirical_p997_m = 0.0;
  double max_error_m = 0.0;
};

// Flies `flights` seeds (DeriveSeed(1, k)) in two threads; errors are collected per flight and
// merged in seed order, so the result does not depend on the threads.
inline BoundRun FlyBoundFlights(int flights) {
  const ScenarioConfig base = LoadScenario(DefaultConfigPath(), LightCorridorSets());
  std::mutex construct;
  std::vector<std::vector<float>> errors(flights);
  std::vector<int> goal(flights, 0);
  std::vector<FunnelAnalysis> funnels(flights);
  std::atomic<int> next{0};
  const auto worker = [&] {
    for (int k = next++; k < flights; k = next++) {
      ScenarioConfig config = base;
      config.seed = DeriveSeed(1, static_cast<std::uint64_t>(k));
      std::unique_ptr<ClosedLoop> loop;
      {
        std::lock_guard<std::mutex> lock(construct);
        loop = std::make_unique<ClosedLoop>(config);
      }
      funnels[k] = loop->funnel();
      const FlightSummary s = loop->Run(
          [&](const LogRow& r) { errors[k].push_back(static_cast<float>(r.tracking_error_m)); });
      goal[k] = s.outcome == Outcome::kGoal;
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  BoundRun r;
  r.flights = flights;
  r.bound_m = funnels[0].bound.radius_m;
  r.valid = funnels[0].bound_valid;
  r.invalid_reason = funnels[0].bound_invalid_reason;
  r.predicted_3sigma_m = funnels[0].predicted.radius_3sigma_m;
  std::vector<float> all;
  for (int k = 0; k < flights; ++k) {
    r.goals += goal[k];
    // Every flight of one scenario gets the same analysis.
    EXPECT_EQ(funnels[k].bound.radius_m, r.bound_m);
    for (float e : errors[k]) {
      ++r.samples;
      r.exceed += e > r.bound_m;
      r.worst_ratio = std::max(r.worst_ratio, e / r.bound_m);
      r.max_error_m = std::max(r.max_error_m, static_cast<double>(e));
    }
    all.insert(all.end(), errors[k].begin(), errors[k].end());
  }
  if (!all.empty()) {
    const size_t at = static_cast<size_t>(0.997 * (all.size() - 1));
    std::nth_element(all.begin(), all.begin() + at, all.end());
    r.empirical_p997_m = all[at];
  }
  const FunnelAnalysis& f = funnels[0];
  std::printf(
      "%d flights (%d at the goal), %ld samples: bound %.3f m (%s; wind %.3f m + ref steps %.3f "
      "m, rotor lag %.4f s, w_max %.2f m/s^2 at V_b %.2f m/s, margin %.2f m/s^2), max error "
      "%.3f m (%.0f %% of the bound)\npredicted: sigma [%.4f %.4f %.4f] m, bias [%.4f %.4f "
      "%.4f] m, 3-sigma radius %.4f m; empirical p99.7 %.4f m (ratio %.2f)\n",
      r.flights, r.goals, r.samples, r.bound_m, r.valid ? "valid" : r.invalid_reason.c_str(),
      f.bound.wind_term_m, f.bound.ref_step_term_m, f.bound.rotor_tau_s, f.w_max_mps2,
      f.air_speed_bound_mps, f.margin_mps2, r.max_error_m, 100.0 * r.worst_ratio,
      f.predicted.sigma_m.x(), f.predicted.sigma_m.y(), f.predicted.sigma_m.z(),
      f.predicted.bias_m.x(), f.predicted.bias_m.y(), f.predicted.bias_m.z(), r.predicted_3sigma_m,
      r.empirical_p997_m, r.empirical_p997_m / r.predicted_3sigma_m);
  return r;
}

inline void ExpectBoundHolds(const BoundRun& r) {
  ASSERT_TRUE(r.valid) << "the scenario must stay inside the authority: " << r.invalid_reason;
  EXPECT_GT(r.samples, 1000L * r.flights);
  EXPECT_EQ(r.exceed, 0) << "samples above the bound " << r.bound_m << " m (largest "
                         << r.max_error_m << " m)";
}

}  // namespace quadloop::sim::test

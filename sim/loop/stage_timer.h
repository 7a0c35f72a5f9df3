#pragma once
// StageTimer: wall time of a flight split by the stage of the closed loop that spent it, for
// `quadloop bench sim`. ClosedLoop charges its stages to the timer in LoopParts::timer when one is
// given (a null check per stage otherwise); the timer only reads the steady clock, so a flight
// timed is the flight untimed (test/sim/loop/stage_timer_test.cc).
#include <array>
#include <chrono>
#include <cstdint>

namespace quadloop::sim {

/// The stages of one physics step (sim/loop/closed_loop.h's data path).
enum class LoopStage {
  kPhysics,        // Simulator::Step: wind, drag, rotor lag, mj_step, outcome checks
  kControl,        // reference sample, state noise, controller, mixer
  kLidar,          // the scan's ray casts
  kInsertion,      // rays into the sliding-window map (follow + insert)
  kDistanceField,  // planning map: inflation, distance fields, known-free mask
  kPlanning,       // the rest of a re-planning cycle: planner, checks, stop search
  kLogging,        // the row of a controller update: clearances, crash evidence, on_row
  kOther,          // everything else of the loop (switches, path, end checks)
};
constexpr int kLoopStages = 8;
/// "physics", "control", "lidar", "insertion", "distance_field", "planning", "logging", "other".
inline const char* ToString(LoopStage stage) {
  constexpr const char* kNames[kLoopStages] = {"physics",        "control",  "lidar",   "insertion",
                                               "distance_field", "planning", "logging", "other"};
  return kNames[static_cast<int>(stage)];
}

/// Exclusive wall time per stage: entering a stage pauses the one it interrupts (a distance
/// field built inside a re-planning cycle counts as distance field, not as planning).
class StageTimer {
 public:
  using Clock = std::chrono::steady_clock;

  /// Charges the time since the last switch to the current stage, then makes `stage` current;
  /// returns the stage it interrupted.
  LoopStage Enter(LoopStage stage) {
    const Clock::time_point now = Clock::now();
    seconds_[static_cast<int>(current_)] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
    const LoopStage was = current_;
    current_ = stage;
    ++entries_[static_cast<int>(stage)];
    return was;
  }
  /// Back to `stage` (what Enter returned), charging the time since the last switch.
  void Leave(LoopStage stage) {
    const Clock::time_point now = Clock::now();
    seconds_[static_cast<int>(current_)] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
    current_ = stage;
  }
  /// Starts the clock in kOther (ClosedLoop::Run calls it as it starts).
  void Start() {
    last_ = Clock::now();
    current_ = LoopStage::kOther;
  }
  /// Charges the time since the last switch (ClosedLoop::Run calls it as it ends).
  void Stop() { Leave(LoopStage::kOther); }

  double seconds(LoopStage stage) const { return seconds_[static_cast<int>(stage)]; }
  std::int64_t entries(LoopStage stage) const { return entries_[static_cast<int>(stage)]; }
  double total_seconds() const {
    double s = 0.0;
    for (double x : seconds_) s += x;
    return s;
  }

 private:
  std::array<double, kLoopStages> seconds_{};
  std::array<std::int64_t, kLoopStages> entries_{};
  LoopStage current_ = LoopStage::kOther;
  Clock::time_point last_ = Clock::now();
};

/// Charges a scope to `stage` of `timer`; does nothing when `timer` is null.
class ScopedStage {
 public:
  ScopedStage(StageTimer* timer, LoopStage stage) : timer_(timer) {
    if (timer_) was_ = timer_->Enter(stage);
  }
  ~ScopedStage() {
    if (timer_) timer_->Leave(was_);
  }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  StageTimer* timer_;
  LoopStage was_ = LoopStage::kOther;
};

}  // namespace quadloop::sim

#pragma once
// Why a flight crashed, decided at the crash from what the loop saw just before contact. The
// loop feeds a CrashCauseTracker one sample per controller update; at a crash, Classify names the
// cause, in this order of precedence:
//   fallback          the reference came within the hull radius of the true world geometry in the
//                     last kReferenceWindowS, and the active reference at contact was a brake or
//                     stop manoeuvre after a failed plan (the fallback itself was unsafe);
//   reference_unsafe  the same, on a plan (the planner's map or its margins were wrong);
//   overpowered       the controller was at its tilt or thrust limit in at least
//                     kOverpoweredFraction of the updates of the last kSaturationWindowS (the
//                     disturbance exceeded what the vehicle can reject);
//   tracking          otherwise: the reference stayed clear, the vehicle could have followed it,
//                     and it left it.
// A crash during a brake or stop whose reference stayed clear is overpowered or tracking: the
// fallback did what it had to, the vehicle did not follow it (in severe wind, most such crashes
// are at the tilt limit throughout).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace quadloop::sim {

enum class CrashCause { kNone, kFallback, kReferenceUnsafe, kOverpowered, kTracking };

/// The four causes of a crash, in order of precedence (kNone is not among them).
constexpr std::array<CrashCause, 4> kCrashCauses = {
    CrashCause::kFallback, CrashCause::kReferenceUnsafe, CrashCause::kOverpowered,
    CrashCause::kTracking};

/// "none", "fallback", "reference_unsafe", "overpowered", "tracking".
const char* ToString(CrashCause cause);
/// The cause named `name` (a ToString value); false if there is none of that name.
bool ParseCrashCause(const std::string& name, CrashCause* cause);

/// A reference that passes within the hull radius of an obstacle up to 1 s before contact is
/// taken as the crash's cause: the vehicle trails its reference through the PD error dynamics
/// (default kp = 25, kd = 10: critically damped, time constant 0.2 s, settled after about 1 s), so
/// a reference that entered the obstacle's hull zone up to ~1 s ago is what the vehicle followed
/// in; at up to 3 m/s (planner.v_max) a longer window would reach back to earlier passes by other
/// obstacles that the vehicle cleared.
constexpr double kReferenceWindowS = 1.0;
/// Saturation is judged over the last 0.5 s: long enough to span several periods of the attitude
/// loop and of a gust (so a single aggressive correction does not count), short enough that only
/// the push that actually drove the vehicle into the obstacle counts.
constexpr double kSaturationWindowS = 0.5;
/// A controller at its limit in at least half of the window's updates had no authority left for
/// most of the approach: whatever the reference did, it could not have held it.
constexpr double kOverpoweredFraction = 0.5;

/// What one controller update saw.
struct CrashSample {
  double t = 0.0;                // s, sim time of the update
  double ref_clearance_m = 0.0;  // m, reference position to the true world geometry (+inf: unknown)
  bool saturated = false;        // controller at a tilt/collective limit or mixer saturated
  bool fallback = false;         // the active reference is a brake/stop after a failed plan
};

/// The cause of a crash and the evidence it was decided on.
struct CrashEvidence {
  CrashCause cause = CrashCause::kNone;
  double ref_clearance_min_m = 0.0;  // m, min reference clearance in the last kReferenceWindowS
  double saturated_fraction = 0.0;   // of the updates in the last kSaturationWindowS, in [0, 1]
  bool fallback = false;             // at the last update (contact)
  int reference_samples = 0;         // updates in the reference window
  int saturation_samples = 0;        // updates in the saturation window
};

/// The samples of the last max(kReferenceWindowS, kSaturationWindowS) of a flight, in a ring
/// buffer sized once from the controller rate: Add never allocates.
class CrashCauseTracker {
 public:
  CrashCauseTracker() = default;
  /// Empties the tracker and sizes its buffer for `update_rate_hz` updates per second (> 0).
  void Reset(double update_rate_hz);
  /// One controller update; t must not decrease.
  void Add(double t, double ref_clearance_m, bool saturated, bool fallback);
  /// The cause of a crash at the last update, with vehicle hull radius `hull_radius_m`. The windows
  /// end at the last sample's time and include their start edge (t >= t_last - window). Without
  /// any sample: kTracking with no evidence (reference clearance +inf, fraction 0).
  CrashEvidence Classify(double hull_radius_m) const;

  size_t size() const { return count_; }
  size_t capacity() const { return ring_.size(); }

 private:
  // The i-th sample from the newest (0: newest).
  const CrashSample& FromNewest(size_t i) const;

  std::vector<CrashSample> ring_;
  size_t next_ = 0;   // where the next sample goes
  size_t count_ = 0;  // samples held, <= capacity
};

}  // namespace quadloop::sim

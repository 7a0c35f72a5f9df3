#include "sim/loop/crash_cause.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "config/check.h"

namespace quadloop::sim {
namespace {

// Slack of the window edges against the rounding of sim times (sums of 1 ms steps).
constexpr double kEdgeSlackS = 1e-9;

}  // namespace

const char* ToString(CrashCause cause) {
  switch (cause) {
    case CrashCause::kNone:
      return "none";
    case CrashCause::kFallback:
      return "fallback";
    case CrashCause::kReferenceUnsafe:
      return "reference_unsafe";
    case CrashCause::kOverpowered:
      return "overpowered";
    case CrashCause::kTracking:
      return "tracking";
  }
  return "?";
}

bool ParseCrashCause(const std::string& name, CrashCause* cause) {
  for (CrashCause c : {CrashCause::kNone, CrashCause::kFallback, CrashCause::kReferenceUnsafe,
                       CrashCause::kOverpowered, CrashCause::kTracking}) {
    if (name == ToString(c)) {
      *cause = c;
      return true;
    }
  }
  return false;
}

void CrashCauseTracker::Reset(double update_rate_hz) {
  QUADLOOP_CHECK(update_rate_hz > 0.0 && std::isfinite(update_rate_hz),
                 "CrashCauseTracker::Reset: update rate must be positive");
  // The longest window holds window * rate + 1 updates (both edges); one more for rounding.
  const double window = std::max(kReferenceWindowS, kSaturationWindowS);
  const auto capacity = static_cast<size_t>(std::ceil(window * update_rate_hz)) + 2;
  ring_.assign(capacity, CrashSample{});
  next_ = 0;
  count_ = 0;
}

void CrashCauseTracker::Add(double t, double ref_clearance_m, bool saturated, bool fallback) {
  QUADLOOP_CHECK(!ring_.empty(), "CrashCauseTracker::Add before Reset");
  QUADLOOP_CHECK(count_ == 0 || t >= FromNewest(0).t, "CrashCauseTracker::Add: time went back");
  CrashSample& s = ring_[next_];
  s.t = t;
  s.ref_clearance_m = ref_clearance_m;
  s.saturated = saturated;
  s.fallback = fallback;
  next_ = (next_ + 1) % ring_.size();
  count_ = std::min(count_ + 1, ring_.size());
}

const CrashSample& CrashCauseTracker::FromNewest(size_t i) const {
  return ring_[(next_ + ring_.size() - 1 - i) % ring_.size()];
}

CrashEvidence CrashCauseTracker::Classify(double hull_radius_m) const {
  CrashEvidence e;
  e.ref_clearance_min_m = std::numeric_limits<double>::infinity();
  if (count_ == 0) {
    e.cause = CrashCause::kTracking;
    return e;
  }
  const CrashSample& last = FromNewest(0);
  e.fallback = last.fallback;
  int saturated = 0;
  size_t i = 0;
  for (; i < count_; ++i) {
    const CrashSample& s = FromNewest(i);
    const double age = last.t - s.t;
    if (age > kReferenceWindowS + kEdgeSlackS && age > kSaturationWindowS + kEdgeSlackS) break;
    if (age <= kReferenceWindowS + kEdgeSlackS) {
      e.ref_clearance_min_m = std::min(e.ref_clearance_min_m, s.ref_clearance_m);
      ++e.reference_samples;
    }
    if (age <= kSaturationWindowS + kEdgeSlackS) {
      saturated += s.saturated ? 1 : 0;
      ++e.saturation_samples;
    }
  }
  // A full buffer whose oldest sample is still inside a window lost part of it: the capacity
  // does not match the update rate.
  QUADLOOP_CHECK(i < count_ || count_ < ring_.size(),
                 "CrashCauseTracker: updates faster than the rate given to Reset");
  e.saturated_fraction = static_cast<double>(saturated) / e.saturation_samples;
  if (e.ref_clearance_min_m < hull_radius_m) {
    e.cause = e.fallback ? CrashCause::kFallback : CrashCause::kReferenceUnsafe;
  } else if (e.saturated_fraction >= kOverpoweredFraction) {
    e.cause = CrashCause::kOverpowered;
  } else {
    e.cause = CrashCause::kTracking;
  }
  return e;
}

}  // namespace quadloop::sim

// Crash causes: names, one flight history per cause, their precedence, the window edges, and the
// ring buffer after it has wrapped around.
#include "sim/loop/crash_cause.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>

namespace quadloop::sim {
namespace {

constexpr double kRateHz = 500.0;  // the default controller rate
constexpr double kHull = 0.35;     // m
constexpr double kClear = 2.0;     // m, a reference clearance far above the hull radius

// Sample k at t = k / kRateHz (exact multiples, as the loop's times are up to rounding).
double T(int k) { return k / kRateHz; }

// A tracker fed samples 0..n-1 of `sample(k, &clearance, &saturated, &fallback)`.
CrashCauseTracker Fly(int n, const std::function<void(int, double*, bool*, bool*)>& sample) {
  CrashCauseTracker tracker;
  tracker.Reset(kRateHz);
  for (int k = 0; k < n; ++k) {
    double clearance = kClear;
    bool saturated = false, fallback = false;
    sample(k, &clearance, &saturated, &fallback);
    tracker.Add(T(k), clearance, saturated, fallback);
  }
  return tracker;
}

TEST(CrashCauseTest, NamesRoundTrip) {
  for (CrashCause c : {CrashCause::kNone, CrashCause::kFallback, CrashCause::kReferenceUnsafe,
                       CrashCause::kOverpowered, CrashCause::kTracking}) {
    CrashCause parsed = CrashCause::kNone;
    ASSERT_TRUE(ParseCrashCause(ToString(c), &parsed)) << ToString(c);
    EXPECT_EQ(parsed, c);
  }
  EXPECT_STREQ(ToString(CrashCause::kReferenceUnsafe), "reference_unsafe");
  CrashCause parsed = CrashCause::kTracking;
  EXPECT_FALSE(ParseCrashCause("Tracking", &parsed));
  EXPECT_FALSE(ParseCrashCause("", &parsed));
  EXPECT_EQ(parsed, CrashCause::kTracking);  // untouched
}

// 3 s of a clear, unsaturated reference: the vehicle left it on its own.
TEST(CrashCauseTest, ClearReferenceAndAuthorityLeftIsTracking) {
  const CrashEvidence e = Fly(1500, [](int, double*, bool*, bool*) {}).Classify(kHull);
  EXPECT_EQ(e.cause, CrashCause::kTracking);
  EXPECT_DOUBLE_EQ(e.ref_clearance_min_m, kClear);
  EXPECT_EQ(e.saturated_fraction, 0.0);
  EXPECT_FALSE(e.fallback);
  EXPECT_EQ(e.reference_samples, 501);   // 1 s at 500 Hz, both edges
  EXPECT_EQ(e.saturation_samples, 251);  // 0.5 s
}

TEST(CrashCauseTest, SaturatedMostOfTheLastHalfSecondIsOverpowered) {
  // Saturated from 2.6 s on, contact at 2.998 s: 200 of the window's 251 updates.
  const CrashEvidence e =
      Fly(1500, [](int k, double*, bool* sat, bool*) { *sat = k >= 1300; }).Classify(kHull);
  EXPECT_EQ(e.cause, CrashCause::kOverpowered);
  EXPECT_DOUBLE_EQ(e.saturated_fraction, 200.0 / 251.0);
}

// Exactly half is enough (the definition says "at least half"); one update fewer is not.
TEST(CrashCauseTest, OverpoweredThresholdIsAtLeastHalfOfTheWindow) {
  // 251 updates in the window: the last m saturated, everything older saturated too (ignored).
  const auto with_last = [](int m) {
    return Fly(1000, [m](int k, double*, bool* sat, bool*) { *sat = k >= 1000 - m || k < 749; })
        .Classify(kHull);
  };
  const CrashEvidence half = with_last(126);  // 126 / 251 = 0.502
  EXPECT_EQ(half.cause, CrashCause::kOverpowered) << half.saturated_fraction;
  const CrashEvidence below = with_last(125);  // 125 / 251 = 0.498
  EXPECT_EQ(below.cause, CrashCause::kTracking) << below.saturated_fraction;
  EXPECT_DOUBLE_EQ(below.saturated_fraction, 125.0 / 251.0);
  // With an even count the boundary is exact: 2 of 4 updates (a crash 6 ms after the start).
  const CrashEvidence early =
      Fly(4, [](int k, double*, bool* sat, bool*) { *sat = k % 2 == 0; }).Classify(kHull);
  EXPECT_EQ(early.saturation_samples, 4);
  EXPECT_EQ(early.saturated_fraction, 0.5);
  EXPECT_EQ(early.cause, CrashCause::kOverpowered);
}

TEST(CrashCauseTest, ReferenceInsideTheHullRadiusIsReferenceUnsafe) {
  // The reference passes 0.1 m from a wall 0.4 s before contact.
  const CrashEvidence e = Fly(1500, [](int k, double* clr, bool*, bool*) {
                            *clr = k == 1300 ? 0.1 : kClear;
                          }).Classify(kHull);
  EXPECT_EQ(e.cause, CrashCause::kReferenceUnsafe);
  EXPECT_DOUBLE_EQ(e.ref_clearance_min_m, 0.1);
  // Exactly at the hull radius is not inside it.
  const CrashEvidence at = Fly(1500, [](int k, double* clr, bool*, bool*) {
                             *clr = k == 1300 ? kHull : kClear;
                           }).Classify(kHull);
  EXPECT_EQ(at.cause, CrashCause::kTracking);
  // Unknown clearance (+inf: clearances off) never makes a reference unsafe.
  const CrashEvidence unknown = Fly(1500, [](int, double* clr, bool*, bool*) {
                                  *clr = std::numeric_limits<double>::infinity();
                                }).Classify(kHull);
  EXPECT_EQ(unknown.cause, CrashCause::kTracking);
  EXPECT_TRUE(std::isinf(unknown.ref_clearance_min_m));
}

TEST(CrashCauseTest, UnsafeFallbackAtContactIsFallback) {
  const CrashEvidence e = Fly(1500, [](int k, double* clr, bool*, bool* fb) {
                            *fb = k >= 1400;
                            *clr = k >= 1450 ? 0.3 : kClear;
                          }).Classify(kHull);
  EXPECT_EQ(e.cause, CrashCause::kFallback);
  EXPECT_TRUE(e.fallback);
  // A brake whose reference stayed clear did its job: the vehicle left it.
  const CrashEvidence clear =
      Fly(1500, [](int k, double*, bool*, bool* fb) { *fb = k >= 1400; }).Classify(kHull);
  EXPECT_EQ(clear.cause, CrashCause::kTracking);
  EXPECT_TRUE(clear.fallback);
  // A brake that ended before contact (a new plan took over) is not the cause.
  const CrashEvidence over = Fly(1500, [](int k, double* clr, bool*, bool* fb) {
                               *fb = k >= 1400 && k < 1499;
                               *clr = k >= 1450 ? 0.3 : kClear;
                             }).Classify(kHull);
  EXPECT_EQ(over.cause, CrashCause::kReferenceUnsafe);
  EXPECT_FALSE(over.fallback);
  const CrashEvidence over_clear = Fly(1500, [](int k, double*, bool*, bool* fb) {
                                     *fb = k >= 1400 && k < 1499;
                                   }).Classify(kHull);
  EXPECT_EQ(over_clear.cause, CrashCause::kTracking);
  EXPECT_FALSE(over_clear.fallback);
}

// An unsafe reference: fallback (on a brake or stop) or reference_unsafe (on a plan); a clear one:
// overpowered > tracking, on a brake too.
TEST(CrashCauseTest, PrecedenceOfTheCauses) {
  const auto all = [](bool fallback, bool unsafe, bool saturated) {
    return Fly(1500,
               [=](int, double* clr, bool* sat, bool* fb) {
                 *clr = unsafe ? 0.2 : kClear;
                 *sat = saturated;
                 *fb = fallback;
               })
        .Classify(kHull)
        .cause;
  };
  EXPECT_EQ(all(true, true, true), CrashCause::kFallback);
  EXPECT_EQ(all(true, true, false), CrashCause::kFallback);
  EXPECT_EQ(all(true, false, true), CrashCause::kOverpowered);
  EXPECT_EQ(all(true, false, false), CrashCause::kTracking);
  EXPECT_EQ(all(false, true, true), CrashCause::kReferenceUnsafe);
  EXPECT_EQ(all(false, true, false), CrashCause::kReferenceUnsafe);
  EXPECT_EQ(all(false, false, true), CrashCause::kOverpowered);
  EXPECT_EQ(all(false, false, false), CrashCause::kTracking);
  // The evidence is reported whatever the cause.
  const CrashEvidence e = Fly(1500, [](int, double* clr, bool* sat, bool* fb) {
                            *clr = 0.2;
                            *sat = true;
                            *fb = true;
                          }).Classify(kHull);
  EXPECT_DOUBLE_EQ(e.ref_clearance_min_m, 0.2);
  EXPECT_EQ(e.saturated_fraction, 1.0);
}

// The windows include their start edge, and nothing older.
TEST(CrashCauseTest, WindowEdges) {
  constexpr int kLast = 1499;                                                  // contact at 2.998 s
  const int ref_edge = kLast - static_cast<int>(kReferenceWindowS * kRateHz);  // age exactly 1 s
  const auto unsafe_at = [](int at) {
    return Fly(kLast + 1, [at](int k, double* clr, bool*, bool*) { *clr = k == at ? 0.0 : kClear; })
        .Classify(kHull);
  };
  EXPECT_EQ(unsafe_at(ref_edge).cause, CrashCause::kReferenceUnsafe);
  EXPECT_EQ(unsafe_at(ref_edge - 1).cause, CrashCause::kTracking);  // 1.002 s before contact
  EXPECT_EQ(unsafe_at(kLast).cause, CrashCause::kReferenceUnsafe);

  // Saturated in everything older than the saturation window: fraction 0; the edge counts.
  const int sat_edge = kLast - static_cast<int>(kSaturationWindowS * kRateHz);
  const CrashEvidence old = Fly(kLast + 1, [sat_edge](int k, double*, bool* sat, bool*) {
                              *sat = k < sat_edge;
                            }).Classify(kHull);
  EXPECT_EQ(old.saturated_fraction, 0.0);
  EXPECT_EQ(old.cause, CrashCause::kTracking);
  const CrashEvidence edge = Fly(kLast + 1, [sat_edge](int k, double*, bool* sat, bool*) {
                               *sat = k <= sat_edge;
                             }).Classify(kHull);
  EXPECT_DOUBLE_EQ(edge.saturated_fraction, 1.0 / 251.0);
}

// Times accumulated from 1 ms steps (as mjData::time is) are not exact multiples; the edges
// still hold the same samples.
TEST(CrashCauseTest, WindowEdgesWithAccumulatedTimes) {
  CrashCauseTracker tracker;
  tracker.Reset(kRateHz);
  double t = 0.0;
  for (int k = 0; k < 1500; ++k) {
    tracker.Add(t, k == 999 ? 0.0 : kClear, false, false);  // k = 999: 1 s before the last
    t += 0.001;
    t += 0.001;
  }
  const CrashEvidence e = tracker.Classify(kHull);
  EXPECT_EQ(e.reference_samples, 501);
  EXPECT_EQ(e.saturation_samples, 251);
  EXPECT_EQ(e.cause, CrashCause::kReferenceUnsafe);
}

// After many wraps the buffer holds exactly the last samples, in order, without growing.
TEST(CrashCauseTest, RingWrapAroundKeepsTheNewestSamples) {
  CrashCauseTracker tracker;
  tracker.Reset(kRateHz);
  const size_t capacity = tracker.capacity();
  EXPECT_GE(capacity, 501u);
  EXPECT_LE(capacity, 510u);
  // Updates older than the reference window (k < 7276 of 7777) touch the obstacle; inside it the
  // clearance is 1 m + 1 mm per update away from 7500.
  for (int k = 0; k < 7777; ++k) {
    const double clearance = k < 7276 ? 0.0 : 1.0 + 0.001 * std::abs(k - 7500);
    tracker.Add(T(k), clearance, k % 3 == 0, false);
    ASSERT_EQ(tracker.capacity(), capacity);
  }
  EXPECT_EQ(tracker.size(), capacity);
  const CrashEvidence e = tracker.Classify(kHull);
  EXPECT_EQ(e.reference_samples, 501);
  EXPECT_DOUBLE_EQ(e.ref_clearance_min_m, 1.0);
  EXPECT_EQ(e.cause, CrashCause::kTracking);
  // Updates 7526..7776 are the saturation window; every third is saturated (k % 3 == 0):
  // 7527, 7530, ..., 7776: 84 of 251.
  EXPECT_DOUBLE_EQ(e.saturated_fraction, 84.0 / 251.0);
  // Samples that were overwritten are gone: a very unsafe reference long ago does not count.
  CrashCauseTracker again;
  again.Reset(kRateHz);
  for (int k = 0; k < 5000; ++k) again.Add(T(k), k == 10 ? 0.0 : kClear, false, false);
  EXPECT_EQ(again.Classify(kHull).cause, CrashCause::kTracking);
  // Reset empties it.
  again.Reset(kRateHz);
  EXPECT_EQ(again.size(), 0u);
  EXPECT_EQ(again.Classify(kHull).cause, CrashCause::kTracking);
  EXPECT_EQ(again.Classify(kHull).reference_samples, 0);
}

// Updates faster than the rate the buffer was sized for would lose part of a window: a bug of
// the caller, caught.
TEST(CrashCauseDeathTest, UpdatesFasterThanTheSizedRateAreCaught) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  CrashCauseTracker tracker;
  tracker.Reset(100.0);
  for (int k = 0; k < 1000; ++k) tracker.Add(T(k), kClear, false, false);
  EXPECT_DEATH(tracker.Classify(kHull), "faster than the rate");
}

}  // namespace
}  // namespace quadloop::sim

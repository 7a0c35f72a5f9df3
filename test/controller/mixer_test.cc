// Mixer: allocation inverse, output range, saturation priorities.
#include "controller/mixer.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "test/controller/pelican_params.h"

namespace quadloop::controller {
namespace {

using test::PelicanParams;

TEST(MixerTest, AllocationMatchesPlusLayout) {
  const Mixer mixer(PelicanParams());
  // Rotor 1 (+y) pushing alone rolls positive (+x moment); rotor 0 (+x) pitches negative.
  const Eigen::Vector4d w1 = mixer.Wrench(Eigen::Vector4d(0, 1, 0, 0));
  EXPECT_DOUBLE_EQ(w1[0], 1.0);
  EXPECT_NEAR(w1[1], 0.21, 1e-12);
  EXPECT_NEAR(w1[2], 0.0, 1e-12);
  EXPECT_NEAR(w1[3], 0.016, 1e-12);
  const Eigen::Vector4d w0 = mixer.Wrench(Eigen::Vector4d(1, 0, 0, 0));
  EXPECT_NEAR(w0[2], -0.21, 1e-12);
  EXPECT_NEAR(w0[3], -0.016, 1e-12);
}

TEST(MixerTest, InvertsAllocationForFeasibleWrenches) {
  const Mixer mixer(PelicanParams());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> thrust(0.0, 7.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector4d t(thrust(rng), thrust(rng), thrust(rng), thrust(rng));
    MixerReport report;
    const Eigen::Vector4d back = mixer.Mix(mixer.Wrench(t), &report);
    EXPECT_LT((back - t).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    EXPECT_EQ(report.roll_pitch_scale, 1.0);
    EXPECT_NEAR(report.yaw_scale, 1.0, 1e-9);
  }
}

TEST(MixerTest, OutputAlwaysWithinThrustRange) {
  const VehicleParams p = PelicanParams();
  const Mixer mixer(p);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> f(-20.0, 60.0), m(-5.0, 5.0), mz(-2.0, 2.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const Eigen::Vector4d w(f(rng), m(rng), m(rng), mz(rng));
    const Eigen::Vector4d t = mixer.Mix(w);
    EXPECT_GE(t.minCoeff(), p.thrust_min_N);
    EXPECT_LE(t.maxCoeff(), p.thrust_max_N);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector4d t = mixer.Mix(Eigen::Vector4d(nan, nan, 1.0, nan));
  EXPECT_TRUE(t.allFinite());
  EXPECT_GE(t.minCoeff(), p.thrust_min_N);
  EXPECT_LE(t.maxCoeff(), p.thrust_max_N);
}

// Collective and roll/pitch are kept exactly while yaw is cut; roll/pitch is only scaled (never
// re-directed), by the largest factor any yaw allows; yaw is the largest that still fits.
TEST(MixerTest, SaturationKeepsCollectiveAndRollPitchBeforeYaw) {
  const VehicleParams p = PelicanParams();
  const Mixer mixer(p);
  const Eigen::Matrix4d inverse = mixer.allocation().inverse();
  const auto fits = [&](const Eigen::Vector4d& w) {
    const Eigen::Vector4d t = inverse * w;
    return t.minCoeff() >= p.thrust_min_N - 1e-9 && t.maxCoeff() <= p.thrust_max_N + 1e-9;
  };
  // Brute force: is there a yaw moment in [-1, 1] N m making (f, s Mx, s My, yaw) feasible?
  const auto fits_any_yaw = [&](const Eigen::Vector4d& w, double s) {
    for (double yaw = -1.0; yaw <= 1.0; yaw += 1e-4) {
      if (fits(Eigen::Vector4d(w[0], s * w[1], s * w[2], yaw))) return true;
    }
    return false;
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> f(2.0, 26.0), m(-3.0, 3.0), mz(-1.0, 1.0);
  int yaw_cut = 0, roll_pitch_cut = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Eigen::Vector4d w(f(rng), m(rng), m(rng), mz(rng));
    MixerReport report;
    const Eigen::Vector4d thrust = mixer.Mix(w, &report);
    const Eigen::Vector4d got = mixer.Wrench(thrust);
    // Collective is always kept (within [0, 28] N here); roll/pitch only scaled.
    EXPECT_NEAR(got[0], w[0], 1e-9);
    EXPECT_NEAR(got[1], report.roll_pitch_scale * w[1], 1e-9);
    EXPECT_NEAR(got[2], report.roll_pitch_scale * w[2], 1e-9);
    EXPECT_NEAR(got[3], report.yaw_Nm, 1e-9);
    if (report.roll_pitch_scale < 1.0) {
      ++roll_pitch_cut;
      // Maximal: slightly more roll/pitch does not fit with any yaw.
      if (trial < 300) {
        EXPECT_FALSE(fits_any_yaw(w, report.roll_pitch_scale + 1e-3));
      }
    } else if (std::abs(got[3] - w[3]) > 1e-9) {
      ++yaw_cut;
      EXPECT_FALSE(fits(w));
      // The yaw kept is the closest to the request: one step closer leaves the range.
      const double closer = got[3] + (w[3] > got[3] ? 1e-6 : -1e-6);
      EXPECT_FALSE(fits(Eigen::Vector4d(w[0], w[1], w[2], closer)));
    } else {
      EXPECT_LT((thrust - inverse * w).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
  EXPECT_GT(yaw_cut, 100);
  EXPECT_GT(roll_pitch_cut, 100);
}

TEST(MixerTest, CollectiveClippedToRange) {
  const Mixer mixer(PelicanParams());
  EXPECT_NEAR(mixer.Mix(Eigen::Vector4d(100, 0, 0, 0)).sum(), 28.0, 1e-12);
  EXPECT_NEAR(mixer.Mix(Eigen::Vector4d(-5, 0, 0, 0)).sum(), 0.0, 1e-12);
}

TEST(MixerTest, RejectsSingularLayoutAndEmptyRange) {
  VehicleParams p = PelicanParams();
  p.yaw_moment_per_thrust = {0.016, 0.016, 0.016, 0.016};
  EXPECT_THROW(Mixer{p}, std::invalid_argument);
  p = PelicanParams();
  p.thrust_max_N = 0.0;
  EXPECT_THROW(Mixer{p}, std::invalid_argument);
}

}  // namespace
}  // namespace quadloop::controller

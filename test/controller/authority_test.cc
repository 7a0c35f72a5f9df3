#include "controller/authority.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "test/controller/pelican_params.h"

namespace quadloop::controller {
namespace {

constexpr double kPi = 3.14159265358979323846;

DragCoefficients PelicanDrag() { return {0.4, 0.1, 0.025}; }

TEST(Authority, PelicanIsTiltLimited) {
  const VehicleParams v = test::PelicanParams();
  const ControllerConfig c;  // 35 deg, headroom 0.1
  const Authority a = ComputeAuthority(v, c, PelicanDrag());
  // Collective 4 (7 - 0.7) = 25.2 N against 1.27 * 9.81 = 12.46 N.
  EXPECT_NEAR(a.collective_max_N, 25.2, 1e-12);
  EXPECT_NEAR(a.thrust_margin, 25.2 / (1.27 * 9.81), 1e-12);
  EXPECT_FALSE(a.thrust_limited);
  EXPECT_NEAR(a.tilt_hold_rad, 35.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(a.a_horizontal_max_mps2, 9.81 * std::tan(35.0 * kPi / 180.0), 1e-12);  // 6.87
  EXPECT_NEAR(a.a_up_max_mps2, 25.2 / 1.27 - 9.81, 1e-12);
  // The air speed it holds makes drag equal to the horizontal authority.
  EXPECT_NEAR(DragAcceleration(PelicanDrag(), v.mass_kg, a.air_speed_max_mps),
              a.a_horizontal_max_mps2, 1e-9);
  EXPECT_GT(a.air_speed_max_mps, 12.0);
  EXPECT_LT(a.air_speed_max_mps, 12.6);
}

TEST(Authority, WeakRotorsRunOutOfThrustBeforeTheTiltLimit) {
  VehicleParams v = test::PelicanParams();
  v.thrust_max_N = 3.6;  // collective 14.4 N at headroom 0: 1.16 times the weight
  ControllerConfig c;
  c.thrust_headroom = 0.0;
  const Authority a = ComputeAuthority(v, c, PelicanDrag());
  EXPECT_TRUE(a.thrust_limited);
  EXPECT_NEAR(std::cos(a.tilt_hold_rad), 1.27 * 9.81 / 14.4, 1e-12);
  EXPECT_LT(a.a_horizontal_max_mps2, 9.81 * std::tan(35.0 * kPi / 180.0));
  // Vertical thrust m g at the hold tilt: the horizontal acceleration is T sin / m.
  EXPECT_NEAR(a.a_horizontal_max_mps2, 14.4 * std::sin(a.tilt_hold_rad) / 1.27, 1e-9);
}

TEST(Authority, LinearDragOnly) {
  const VehicleParams v = test::PelicanParams();
  const Authority a = ComputeAuthority(v, ControllerConfig{}, {0.4, 0.1, 0.0});
  EXPECT_NEAR(a.air_speed_max_mps, 1.27 * a.a_horizontal_max_mps2 / 0.4, 1e-9);
}

TEST(Authority, MarginSubtractsReferenceAndDisturbance) {
  const Authority a = ComputeAuthority(test::PelicanParams(), ControllerConfig{}, PelicanDrag());
  EXPECT_NEAR(HorizontalMargin(a, 3.0, 2.0), a.a_horizontal_max_mps2 - 5.0, 1e-12);
  EXPECT_LT(HorizontalMargin(a, 4.0, 3.0), 0.0);
}

TEST(Authority, RejectsAVehicleThatCannotHover) {
  VehicleParams v = test::PelicanParams();
  v.thrust_max_N = 3.0;  // 4 * 2.7 = 10.8 N < 12.46 N
  EXPECT_THROW(ComputeAuthority(v, ControllerConfig{}, PelicanDrag()), std::invalid_argument);
  v = test::PelicanParams();
  v.mass_kg = 0.0;
  EXPECT_THROW(ComputeAuthority(v, ControllerConfig{}, PelicanDrag()), std::invalid_argument);
}

}  // namespace
}  // namespace quadloop::controller

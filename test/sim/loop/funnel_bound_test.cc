// The worst-case funnel bound over 100 seeded corridor flights inside the authority (the fast
// set; funnel_bound_long_test.cc flies 1000): no logged tracking error exceeds it.
#include "test/sim/loop/funnel_bound_flights.h"

namespace quadloop::sim {
namespace {

TEST(FunnelBoundTest, NoSampleOf100FlightsExceedsTheBound) {
  test::ExpectBoundHolds(test::FlyBoundFlights(100));
}

}  // namespace
}  // namespace quadloop::sim

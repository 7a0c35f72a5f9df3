// The worst-case funnel bound over 1000 seeded corridor flights inside the authority (label
// long): no logged tracking error exceeds it. Prints predicted 3-sigma vs empirical p99.7.
#include "test/sim/loop/funnel_bound_flights.h"

namespace quadloop::sim {
namespace {

TEST(FunnelBoundLongTest, NoSampleOf1000FlightsExceedsTheBound) {
  test::ExpectBoundHolds(test::FlyBoundFlights(1000));
}

}  // namespace
}  // namespace quadloop::sim

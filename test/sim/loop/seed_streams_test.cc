// The scenario seed reaches every random stream of a flight (sim/core/seed.h): with one stream
// switched on at a time (Dryden turbulence, the wind's random force, lidar range noise, state
// estimate noise), another seed changes what that stream produces and the flight (log.csv),
// and the same seed gives the flight again byte for byte. With every stream off the seed changes
// nothing at all, so each difference seen comes from the stream switched on.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/loop/closed_loop.h"
#include "sim/loop/flight_io.h"
#include "sim/scenario/config.h"
#include "sim/sensors/lidar.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

// What one short flight produced: log.csv (LogWriter, as `quadloop run` writes it), the measured
// ranges of the first scan and the air velocity at the vehicle at every physics step.
struct Flight {
  std::string log;
  std::vector<double> first_scan;
  std::vector<double> air;
};

// The first 1.5 s of the corridor flight with every random stream off, then `sets`.
Flight Fly(std::vector<std::string> sets, std::uint64_t seed) {
  std::vector<std::string> all = {
      "mission.max_time=1.5",        "wind.model=none",
      "wind.force_sigma_N=0",        "lidar.noise_sigma_near=0",
      "lidar.noise_sigma_far=0",     "controller.estimate_noise.position_sigma_m=0",
      "seed=" + std::to_string(seed)};
  all.insert(all.end() - 1, sets.begin(), sets.end());
  const ScenarioConfig config = LoadScenario(DefaultConfigPath(), all);
  const fs::path dir = test::TempDir("seed_streams_" + std::to_string(seed));
  Flight f;
  {
    ClosedLoop loop(config);
    loop.on_step = [&f](const ClosedLoop& l) {
      f.air.push_back(l.simulator().AirVelocity().x());
      f.air.push_back(l.simulator().AirVelocity().y());
      const LidarScan* scan = l.last_scan();
      if (f.first_scan.empty() && scan != nullptr && !scan->beams.empty()) {
        for (const LidarBeam& b : scan->beams) f.first_scan.push_back(b.range);
      }
    };
    LogWriter log((dir / "log.csv").string());
    loop.Run([&log](const LogRow& r) { log.Write(r); });
  }
  std::ifstream in(dir / "log.csv", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  f.log = ss.str();
  fs::remove_all(dir);
  EXPECT_GT(f.log.size(), 10000u);
  EXPECT_FALSE(f.first_scan.empty());
  return f;
}

TEST(SeedStreams, WithEveryStreamOffTheSeedChangesNothing) {
  const Flight a = Fly({}, 1), b = Fly({}, 2);
  EXPECT_TRUE(a.log == b.log);
  EXPECT_EQ(a.first_scan, b.first_scan);
  EXPECT_EQ(a.air, b.air);
}

struct Stream {
  const char* name;
  std::vector<std::string> sets;
  bool moves_air;   // the stream shows in the air velocity
  bool moves_scan;  // ... in the first scan's ranges
};

TEST(SeedStreams, EachStreamFollowsTheSeed) {
  const std::vector<Stream> streams = {
      {"dryden", {"wind.model=dryden", "wind.preset=light_breeze"}, true, false},
      {"force", {"wind.force_sigma_N=0.5"}, false, false},
      // Range noise large enough that the map, and so the plans, differ within 1.5 s (at the
      // default 1 to 3 cm the first scans differ but the first plans need not).
      {"lidar", {"lidar.noise_sigma_near=0.3", "lidar.noise_sigma_far=0.3"}, false, true},
      {"estimate", {"controller.estimate_noise.position_sigma_m=0.01"}, false, false}};
  for (const Stream& s : streams) {
    SCOPED_TRACE(s.name);
    const Flight a = Fly(s.sets, 1), again = Fly(s.sets, 1), b = Fly(s.sets, 2);
    // The same seed: the same flight, byte for byte.
    EXPECT_TRUE(a.log == again.log);
    EXPECT_EQ(a.first_scan, again.first_scan);
    EXPECT_EQ(a.air, again.air);
    // Another seed: another flight.
    EXPECT_FALSE(a.log == b.log);
    if (s.moves_air) {
      EXPECT_NE(a.air, b.air);
    }
    if (s.moves_scan) {
      EXPECT_NE(a.first_scan, b.first_scan);
    }
  }
}

}  // namespace
}  // namespace quadloop::sim

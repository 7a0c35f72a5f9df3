// The records of one flight (sim/flight_io.h): scenario.yaml is the effective scenario, with the
// world's start and goal, the paths and the seed resolved, and re-flies the flight byte for byte
// from the repository root and from the run directory; log.csv and plans.csv hold no wall time
// (that is timing.csv and the `timing` object of summary.json).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/core/simulator.h"
#include "sim/loop/closed_loop.h"
#include "sim/loop/flight_io.h"
#include "sim/scenario/config.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The text without its "#" comment lines.
std::string WithoutComments(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) != 0) out += line + "\n";
  }
  return out;
}

// Runs the quadloop binary with `args` in directory `dir`.
test::CommandResult RunIn(const fs::path& dir, const std::string& args) {
  test::CommandResult r;
  const std::string cmd =
      "cd '" + dir.string() + "' && " + std::string(QUADLOOP_BINARY) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof(buf), pipe)) r.output.append(buf, n);
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return r;
}

TEST(ScenarioYaml, ReadsBackEveryValueExactly) {
  ScenarioConfig c = DefaultScenario();
  // Values with no short decimal form, extremes of the integer types, a string YAML would
  // otherwise read as something else.
  c.mission.start = {0.1, 1.0 / 3.0, 1.5e-7};
  c.mission.goal = {12345.678901234567, -0.0, 2.0 / 3.0};
  c.mission.max_time = std::nextafter(60.0, 100.0);
  c.planner.v_max = 1.0 / 7.0;
  c.seed = std::numeric_limits<std::uint64_t>::max();
  c.world = "/tmp/a world: \"quoted\" #not a comment.xml";
  c.sim.integrator = Integrator::kRk4;
  const fs::path dir = test::TempDir("scenario_yaml");
  const std::string path = test::WriteFile(dir / "s.yaml", ScenarioToYaml(c, "two\nlines"));
  const std::string text = ReadText(path);
  EXPECT_EQ(text.rfind("# two\n# lines\n", 0), 0u) << text;
  const ScenarioConfig back = LoadScenario(path);
  EXPECT_EQ(ScenarioToJson(back).dump(), ScenarioToJson(c).dump()) << text;
  EXPECT_EQ(back.mission.start.y(), 1.0 / 3.0);
  EXPECT_EQ(back.mission.max_time, c.mission.max_time);
  EXPECT_EQ(back.seed, c.seed);
  EXPECT_EQ(back.world, c.world);
  fs::remove_all(dir);
}

TEST(ResolveScenario, TakesStartGoalAndPathsFromTheWorld) {
  const ScenarioConfig given = LoadScenario(DefaultConfigPath(), {"world=worlds/corridor.xml"});
  ASSERT_FALSE(given.IsGiven("mission.start"));
  const ScenarioConfig resolved = ResolveScenario(given);
  const Simulator sim(given);
  EXPECT_EQ(resolved.mission.start, sim.mission_start());
  EXPECT_EQ(resolved.mission.goal, sim.mission_goal());
  // The corridor's numerics, not the struct defaults.
  EXPECT_EQ(resolved.mission.start, Eigen::Vector3d(1, 0, 1.5));
  EXPECT_EQ(resolved.mission.goal, Eigen::Vector3d(39, 0, 1.5));
  EXPECT_TRUE(resolved.IsGiven("mission.start"));
  EXPECT_TRUE(fs::path(resolved.world).is_absolute());
  EXPECT_TRUE(
      fs::equivalent(resolved.world, std::string(QUADLOOP_SOURCE_DIR) + "/worlds/corridor.xml"));
  EXPECT_TRUE(fs::path(resolved.model).is_absolute());
  // A ClosedLoop records the same: its config is the effective scenario.
  const ClosedLoop loop(given);
  EXPECT_EQ(ScenarioToJson(loop.config()).dump(), ScenarioToJson(resolved).dump());
  // Resolving twice changes nothing.
  EXPECT_EQ(ScenarioToJson(ResolveScenario(resolved)).dump(), ScenarioToJson(resolved).dump());
}

// A short flight in turbulence (so the seed matters) through a copy of the corridor, from the
// world's start toward its goal, flown by the real program; then the world's start and goal
// numerics change, and the flight is flown again from its scenario.yaml, in the run directory
// and from the repository root: the record alone fixes the flight.
TEST(FlightRecord, ScenarioYamlReFliesByteIdentical) {
  const fs::path dir = test::TempDir("flight_record");
  const std::string root = QUADLOOP_SOURCE_DIR;
  const fs::path a = dir / "a", b = dir / "b", c = dir / "c";
  const fs::path world = dir / "corridor.xml";
  const std::string world_text = ReadText(fs::path(root) / "worlds" / "corridor.xml");
  test::WriteFile(world, world_text);
  const test::CommandResult first =
      RunIn(root, "run --world '" + world.string() +
                      "' --seed 5 --set wind.model=dryden --set "
                      "wind.preset=mil_light_15kt --set wind.mean_profile=false --set "
                      "mission.max_time=6 --out '" +
                      a.string() + "'");
  ASSERT_EQ(first.status, 0) << first.output;
  // The world now says other things; the record must not depend on them.
  std::string moved = world_text;
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"data=\"1 0 1.5\"", "data=\"2 0.5 1.5\""},
        {"data=\"39 0 1.5\"", "data=\"30 0 1.5\""}}) {
    const size_t at = moved.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    moved.replace(at, from.size(), to);
  }
  test::WriteFile(world, moved);

  // The record: the world's start and goal, the seed, an absolute world path.
  const ScenarioConfig record = LoadScenario((a / "scenario.yaml").string());
  EXPECT_EQ(record.mission.start, Eigen::Vector3d(1, 0, 1.5));
  EXPECT_EQ(record.mission.goal, Eigen::Vector3d(39, 0, 1.5));
  EXPECT_EQ(record.seed, 5u);
  EXPECT_EQ(record.wind.model, WindModelKind::kDryden);
  EXPECT_EQ(record.mission.max_time, 6.0);
  EXPECT_TRUE(fs::equivalent(record.world, world)) << record.world;
  EXPECT_TRUE(fs::path(record.world).is_absolute()) << record.world;
  // summary.json's config is the same scenario.
  const nlohmann::ordered_json summary =
      nlohmann::ordered_json::parse(ReadText(a / "summary.json"));
  EXPECT_EQ(summary["config"].dump(), ScenarioToJson(record).dump());
  EXPECT_EQ(summary["seed"], 5u);

  // Wall time only in timing.csv and summary.json's timing object.
  const std::string plans = ReadText(a / "plans.csv");
  EXPECT_EQ(plans.find("planning_ms"), std::string::npos);
  const std::string timing = ReadText(a / "timing.csv");
  EXPECT_EQ(timing.rfind("plan,time,planning_ms\n", 0), 0u);
  EXPECT_EQ(std::count(timing.begin(), timing.end(), '\n'),
            std::count(plans.begin(), plans.end(), '\n'));
  ASSERT_TRUE(summary.contains(kTimingKey));
  for (const char* k : {"wall_time_s", "real_time_factor", "planning_ms_mean", "planning_ms_std",
                        "planning_ms_max", "deadline_overruns"}) {
    EXPECT_TRUE(summary[kTimingKey].contains(k)) << k;
    EXPECT_FALSE(summary.contains(k)) << k;
  }
  // The timing object's planning figures are those of timing.csv's re-plans (printed to 1e-4 ms):
  // mean, population standard deviation, maximum.
  {
    std::istringstream rows(timing);
    std::string row;
    std::getline(rows, row);  // header
    std::vector<double> ms;
    while (std::getline(rows, row)) {
      const double v = std::stod(row.substr(row.rfind(',') + 1));
      if (v > 0.0) ms.push_back(v);
    }
    ASSERT_EQ(static_cast<std::int64_t>(ms.size()), summary["replans"].get<std::int64_t>());
    ASSERT_GE(ms.size(), 3u);
    double sum = 0.0, sq = 0.0, max = 0.0;
    for (double v : ms) {
      sum += v;
      max = std::max(max, v);
    }
    const double mean = sum / ms.size();
    for (double v : ms) sq += (v - mean) * (v - mean);
    const nlohmann::ordered_json& t = summary[kTimingKey];
    EXPECT_NEAR(t["planning_ms_mean"].get<double>(), mean, 1e-4);
    EXPECT_NEAR(t["planning_ms_std"].get<double>(), std::sqrt(sq / ms.size()), 1e-3);
    EXPECT_NEAR(t["planning_ms_max"].get<double>(), max, 1e-4);
  }

  // Flown again from the run directory and from the repository root.
  const test::CommandResult again =
      RunIn(a, "run --config scenario.yaml --out '" + b.string() + "'");
  ASSERT_EQ(again.status, 0) << again.output;
  const test::CommandResult from_root = RunIn(
      root, "run --config '" + (a / "scenario.yaml").string() + "' --out '" + c.string() + "'");
  ASSERT_EQ(from_root.status, 0) << from_root.output;
  const std::string log_a = ReadText(a / "log.csv");
  EXPECT_GT(log_a.size(), 1000u);
  for (const fs::path& other : {b, c}) {
    EXPECT_TRUE(ReadText(other / "log.csv") == log_a) << other << ": log.csv differs";
    EXPECT_TRUE(ReadText(other / "plans.csv") == plans) << other << ": plans.csv differs";
    // The record of the re-flight is the record (a fixed point), apart from its comment.
    EXPECT_EQ(WithoutComments(ReadText(other / "scenario.yaml")),
              WithoutComments(ReadText(a / "scenario.yaml")));
    const nlohmann::json s = nlohmann::json::parse(ReadText(other / "summary.json"));
    EXPECT_EQ(WithoutTiming(s), WithoutTiming(nlohmann::json::parse(ReadText(a / "summary.json"))));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadloop::sim

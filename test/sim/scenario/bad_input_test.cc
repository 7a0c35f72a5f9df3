// Bad input (config, world, command line): a clear error naming file, key, value and what is
// allowed, exit status 2, never a crash. Runs the real `quadloop` program.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test/sim/test_util.h"

namespace quadloop {
namespace {

struct BadInput {
  std::string name;
  std::string file_name;             // written to the temp dir when non-empty
  std::string file_text;
  std::string args;                  // {dir} is replaced by the temp dir
  std::vector<std::string> expected;  // substrings of the message
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name << ": quadloop " << c.args; }

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) {
    s.replace(p, from.size(), to);
  }
  return s;
}

const char* kGoodWorld =
    "<mujoco><custom><numeric name=\"quadloop_bounds\" data=\"-9 -9 -1 9 9 9\"/></custom>"
    "<worldbody><geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>";

std::vector<BadInput> Cases() {
  return {
      {"unknown_top_key", "c.yaml", "seeed: 3\n", "check --config {dir}/c.yaml",
       {"c.yaml", "seeed", "unknown key", "seed"}},
      {"unknown_nested_key", "c.yaml", "planner:\n  u_maxx: 2\n", "check --config {dir}/c.yaml",
       {"c.yaml", "planner.u_maxx", "unknown key", "u_max"}},
      {"wrong_type_number", "c.yaml", "mission:\n  max_time: soon\n",
       "check --config {dir}/c.yaml", {"mission.max_time", "soon", "finite number"}},
      {"wrong_type_vector", "c.yaml", "mission:\n  goal: [1, 2]\n", "check --config {dir}/c.yaml",
       {"mission.goal", "[1, 2]", "[x, y, z]"}},
      {"out_of_range", "c.yaml", "sim:\n  timestep: 0.5\n", "check --config {dir}/c.yaml",
       {"c.yaml", "sim.timestep", "0.5", "(0, 0.01]"}},
      {"bad_enum_wind", "c.yaml", "wind:\n  model: hurricane\n", "check --config {dir}/c.yaml",
       {"wind.model", "hurricane", "dryden"}},
      {"bad_enum_preset", "c.yaml", "wind:\n  preset: extreme\n", "check --config {dir}/c.yaml",
       {"wind.preset", "extreme", "moderate"}},
      {"bad_planner_variant", "c.yaml", "planner:\n  variant: rrt\n",
       "check --config {dir}/c.yaml", {"planner.variant", "rrt", "search_collision_cost"}},
      {"negative_seed", "c.yaml", "seed: -4\n", "check --config {dir}/c.yaml",
       {"seed", "-4", "integer"}},
      {"not_yaml", "c.yaml", "mission: [1, 2\n", "check --config {dir}/c.yaml",
       {"c.yaml", "not valid YAML"}},
      {"top_level_list", "c.yaml", "- 1\n- 2\n", "check --config {dir}/c.yaml",
       {"c.yaml", "top level", "mapping"}},
      {"missing_config", "", "", "check --config {dir}/nope.yaml", {"nope.yaml", "cannot open"}},
      {"set_without_equals", "", "", "check --set mission.goal", {"--set mission.goal", "key.path=value"}},
      {"set_unknown_key", "", "", "check --set planner.speed=3",
       {"--set planner.speed", "unknown key"}},
      {"set_bad_value", "", "", "check --set lidar.beams=many", {"lidar.beams", "many", "integer"}},
      {"set_into_scalar", "", "", "check --set seed.x=1", {"seed", "not a section"}},
      {"missing_world", "", "", "check --world {dir}/absent.xml", {"world", "absent.xml", "no such file"}},
      {"malformed_world", "w.xml", "<mujoco><worldbody><geom type=\"box\"</worldbody>",
       "check --world {dir}/w.xml", {"w.xml", "MuJoCo could not load"}},
      {"world_with_joint", "w.xml",
       "<mujoco><worldbody><body><joint type=\"hinge\"/><geom size=\".1\"/></body></worldbody>"
       "</mujoco>",
       "check --world {dir}/w.xml", {"w.xml", "joint", "static"}},
      {"world_bad_bounds", "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_bounds\" data=\"1 2 3\"/></custom></mujoco>",
       "check --world {dir}/w.xml", {"w.xml", "quadloop_bounds", "exactly 6"}},
      {"start_outside_world", "w.xml", kGoodWorld,
       "check --world {dir}/w.xml --set mission.start=[100,0,1]",
       {"mission.start", "100", "bounds"}},
      {"unknown_subcommand", "", "", "fly", {"fly"}},
      {"unknown_option", "", "", "check --colour red", {"--colour"}},
      {"bad_seed_option", "", "", "check --seed abc", {"--seed", "abc"}},
      {"no_subcommand", "", "", "", {"subcommand"}},
  };
}

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, ClearErrorAndExitStatus2) {
  const BadInput& c = GetParam();
  const auto dir = test::TempDir("bad_" + c.name);
  if (!c.file_name.empty()) test::WriteFile(dir / c.file_name, c.file_text);
  const test::CommandResult r = test::RunQuadloop(Replace(c.args, "{dir}", dir.string()));
  EXPECT_EQ(r.status, 2) << r.output;
  for (const std::string& s : c.expected) {
    EXPECT_NE(r.output.find(s), std::string::npos) << "missing '" << s << "' in: " << r.output;
  }
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputTest, ::testing::ValuesIn(Cases()),
                         [](const auto& info) { return info.param.name; });

TEST(BadInputTest, HelpListsEveryOptionAndExitsZero) {
  const test::CommandResult top = test::RunQuadloop("--help");
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.output.find("check"), std::string::npos);
  EXPECT_NE(top.output.find("bench"), std::string::npos);
  const test::CommandResult check = test::RunQuadloop("check --help");
  EXPECT_EQ(check.status, 0);
  for (const char* opt : {"--config", "--world", "--seed", "--set"}) {
    EXPECT_NE(check.output.find(opt), std::string::npos) << opt;
  }
}

TEST(BadInputTest, GoodScenarioLoads) {
  const test::CommandResult r = test::RunQuadloop("check --set mission.goal=[30,0,1.5]");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"goal\""), std::string::npos);
}

}  // namespace
}  // namespace quadloop

// Bad input (config, world, command line): a clear error naming file, key, value and what is
// allowed, exit status 2, never a crash. Runs the real `quadloop` program.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test/sim/test_util.h"

namespace quadloop {
namespace {

struct BadInput {
  std::string name;
  std::string file_name;  // written to the temp dir when non-empty
  std::string file_text;
  std::string args;                   // {dir} is replaced by the temp dir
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
      {"unknown_top_key",
       "c.yaml",
       "seeed: 3\n",
       "check --config {dir}/c.yaml",
       {"c.yaml", "seeed", "unknown key", "seed"}},
      {"unknown_nested_key",
       "c.yaml",
       "planner:\n  u_maxx: 2\n",
       "check --config {dir}/c.yaml",
       {"c.yaml", "planner.u_maxx", "unknown key", "u_max"}},
      {"wrong_type_number",
       "c.yaml",
       "mission:\n  max_time: soon\n",
       "check --config {dir}/c.yaml",
       {"mission.max_time", "soon", "finite number"}},
      {"wrong_type_vector",
       "c.yaml",
       "mission:\n  goal: [1, 2]\n",
       "check --config {dir}/c.yaml",
       {"mission.goal", "[1, 2]", "[x, y, z]"}},
      {"planned_yaw_with_fixed_heading",
       "c.yaml",
       "planner:\n  yaw:\n    mode: planned\nloop:\n  yaw_mode: fixed\n",
       "check --config {dir}/c.yaml",
       {"c.yaml", "loop.yaw_mode", "fixed", "auto or planned with planner.yaw.mode planned"}},
      {"planned_yaw_with_offset_lidar",
       "c.yaml",
       "planner:\n  yaw:\n    mode: planned\nlidar:\n  yaw_offset_deg: 30\n",
       "check --config {dir}/c.yaml",
       {"c.yaml", "lidar.yaw_offset_deg", "30", "0 with planner.yaw.mode planned"}},
      {"out_of_range",
       "c.yaml",
       "sim:\n  timestep: 0.5\n",
       "check --config {dir}/c.yaml",
       {"c.yaml", "sim.timestep", "0.5", "(0, 0.01]"}},
      {"bad_enum_wind",
       "c.yaml",
       "wind:\n  model: hurricane\n",
       "check --config {dir}/c.yaml",
       {"wind.model", "hurricane", "dryden"}},
      {"bad_enum_preset",
       "c.yaml",
       "wind:\n  preset: extreme\n",
       "check --config {dir}/c.yaml",
       {"wind.preset", "extreme", "gentle_breeze"}},
      {"bad_planner_variant",
       "c.yaml",
       "planner:\n  variant: rrt\n",
       "check --config {dir}/c.yaml",
       {"planner.variant", "rrt", "search_collision_cost"}},
      {"negative_seed",
       "c.yaml",
       "seed: -4\n",
       "check --config {dir}/c.yaml",
       {"seed", "-4", "integer"}},
      {"not_yaml",
       "c.yaml",
       "mission: [1, 2\n",
       "check --config {dir}/c.yaml",
       {"c.yaml", "not valid YAML"}},
      {"top_level_list",
       "c.yaml",
       "- 1\n- 2\n",
       "check --config {dir}/c.yaml",
       {"c.yaml", "top level", "mapping"}},
      {"missing_config", "", "", "check --config {dir}/nope.yaml", {"nope.yaml", "cannot open"}},
      {"set_without_equals",
       "",
       "",
       "check --set mission.goal",
       {"--set mission.goal", "key.path=value"}},
      {"set_unknown_key",
       "",
       "",
       "check --set planner.speed=3",
       {"--set planner.speed", "unknown key"}},
      {"set_bad_value", "", "", "check --set lidar.beams=many", {"lidar.beams", "many", "integer"}},
      {"set_into_scalar", "", "", "check --set seed.x=1", {"seed", "not a section"}},
      {"missing_world",
       "",
       "",
       "check --world {dir}/absent.xml",
       {"world", "absent.xml", "no such file"}},
      {"malformed_world",
       "w.xml",
       "<mujoco><worldbody><geom type=\"box\"</worldbody>",
       "check --world {dir}/w.xml",
       {"w.xml", "MuJoCo could not load"}},
      {"world_with_joint",
       "w.xml",
       "<mujoco><worldbody><body><joint type=\"hinge\"/><geom size=\".1\"/></body></worldbody>"
       "</mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "joint", "static"}},
      {"world_bad_bounds",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_bounds\" data=\"1 2 3\"/></custom></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "quadloop_bounds", "exactly 6"}},
      {"world_with_free_joint",
       "w.xml",
       "<mujoco><worldbody><body name=\"crate\"><freejoint/><geom size=\".1\"/></body>"
       "</worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "free joint", "'crate'", "static"}},
      {"world_with_slide_body",
       "w.xml",
       "<mujoco><worldbody><body name=\"door\"><joint name=\"rail\" type=\"slide\"/>"
       "<geom size=\".1\"/></body><body><joint type=\"ball\"/><geom size=\".1\"/></body>"
       "</worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "2 joint(s)", "slide joint 'rail'", "'door'", "static"}},
      {"world_with_actuator",
       "w.xml",
       "<mujoco><worldbody><geom type=\"plane\" size=\"9 9 .1\"/><site name=\"s\"/></worldbody>"
       "<actuator><general name=\"fan\" site=\"s\"/></actuator></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "5 actuators", "'fan'", "exactly the 4 rotors"}},
      {"world_without_geoms",
       "w.xml",
       "<mujoco><worldbody><light pos=\"0 0 3\"/><body><site name=\"x\"/></body></worldbody>"
       "</mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "no geoms", "at least one static geom"}},
      {"world_empty_mujoco",
       "w.xml",
       "<!-- nothing -->\n<mujoco/>\n",
       "check --world {dir}/w.xml",
       {"w.xml", "line 2", "empty <mujoco/>", "at least one static geom"}},
      {"world_not_mjcf",
       "w.xml",
       "<?xml version=\"1.0\"?>\n<robot name=\"r\"/>\n",
       "check --world {dir}/w.xml",
       {"w.xml", "line 2", "root element <robot>", "<mujoco>"}},
      {"world_empty_file",
       "w.xml",
       "",
       "check --world {dir}/w.xml",
       {"w.xml", "MuJoCo could not load", "EMPTY_DOCUMENT"}},
      {"world_includes_file",
       "w.xml",
       "<mujoco>\n<!-- <include file=\"commented.xml\"/> -->\n<include file=\"part.xml\"/>"
       "\n</mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "line 3", "<include file=\"part.xml\"/>", "self-contained", "without <include>"}},
      {"world_missing_mesh_file",
       "w.xml",
       "<mujoco><asset><mesh name=\"m\" file=\"absent.stl\"/></asset><worldbody>"
       "<geom type=\"mesh\" mesh=\"m\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "MuJoCo could not load", "absent.stl"}},
      {"world_clashing_name",
       "w.xml",
       "<mujoco><worldbody><body name=\"pelican\"><geom size=\".1\"/></body></worldbody>"
       "</mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "MuJoCo could not load", "repeated name", "pelican"}},
      {"world_start_wrong_size",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_start\" data=\"1 2\"/></custom><worldbody>"
       "<geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "quadloop_start", "2 values", "exactly 3"}},
      {"world_goal_wrong_size",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_goal\" data=\"1 2 3 4\"/></custom><worldbody>"
       "<geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "quadloop_goal", "4 values", "exactly 3"}},
      {"world_numeric_without_data",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_goal\"/></custom><worldbody>"
       "<geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "MuJoCo could not load", "size must be"}},
      {"world_numeric_not_numbers",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_start\" data=\"a b c\"/></custom><worldbody>"
       "<geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "MuJoCo could not load", "'data'"}},
      {"world_misspelt_numeric",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_strat\" data=\"1 2 3\"/></custom><worldbody>"
       "<geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "quadloop_strat", "unknown", "quadloop_start, quadloop_goal, quadloop_bounds"}},
      {"world_inverted_bounds",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_bounds\" data=\"9 9 9 -9 -9 -9\"/></custom>"
       "<worldbody><geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "quadloop_bounds", "[9, 9, 9]", "not below"}},
      {"world_start_outside_own_bounds",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_start\" data=\"50 0 1\"/>"
       "<numeric name=\"quadloop_bounds\" data=\"-9 -9 -1 9 9 9\"/></custom><worldbody>"
       "<geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "custom numeric quadloop_start", "[50, 0, 1]", "inside the world's bounds"}},
      {"world_without_start_default_outside",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_bounds\" data=\"5 5 0 9 9 9\"/></custom>"
       "<worldbody><geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "no custom numeric quadloop_start", "[0, 0, 1.5]", "inside the world's bounds"}},
      {"world_without_goal_default_outside",
       "w.xml",
       "<mujoco><custom><numeric name=\"quadloop_start\" data=\"1 1 1\"/>"
       "<numeric name=\"quadloop_bounds\" data=\"-9 -9 -1 9 9 9\"/></custom>"
       "<worldbody><geom type=\"plane\" size=\"9 9 .1\"/></worldbody></mujoco>",
       "check --world {dir}/w.xml",
       {"w.xml", "no custom numeric quadloop_goal", "[10, 0, 1.5]", "inside the world's bounds"}},
      {"world_is_a_directory", "", "", "check --world {dir}", {"world", "no such file"}},
      {"start_outside_world",
       "w.xml",
       kGoodWorld,
       "check --world {dir}/w.xml --set mission.start=[100,0,1]",
       {"mission.start", "100", "bounds"}},
      {"unknown_subcommand", "", "", "fly", {"fly"}},
      {"unknown_option", "", "", "check --colour red", {"--colour"}},
      {"bad_seed_option", "", "", "check --seed abc", {"--seed", "abc"}},
      {"no_subcommand", "", "", "", {"subcommand"}},
  };
}

// In a sanitizer build (QUADLOOP_SANITIZE) a report in the child (leak, heap error, undefined
// behaviour) fails the test even where it would leave the exit status alone.
void ExpectNoSanitizerReport(const test::CommandResult& r) {
  for (const char* report : {"Sanitizer", "runtime error:"}) {
    EXPECT_EQ(r.output.find(report), std::string::npos) << r.output;
  }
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
  ExpectNoSanitizerReport(r);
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
  ExpectNoSanitizerReport(r);
}

}  // namespace
}  // namespace quadloop

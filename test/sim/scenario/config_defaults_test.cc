// config/default.yaml is generated from the key declarations (config::Param in each Serialize):
// the checked-in file must equal the generated text, load to the built-in defaults, and every
// declared range must be the one Validate() enforces.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "config/param.h"
#include "sim/montecarlo/montecarlo.h"
#include "sim/scenario/config.h"
#include "test/sim/test_util.h"

namespace quadloop {
namespace {

using config::Range;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(ConfigDefaults, CheckedInFileEqualsGeneratedText) {
  const std::vector<std::string> file = Lines(ReadFile(sim::DefaultConfigPath()));
  const std::vector<std::string> generated = Lines(sim::DefaultsYaml());
  for (size_t i = 0; i < std::max(file.size(), generated.size()); ++i) {
    const std::string f = i < file.size() ? file[i] : "<end of file>";
    const std::string g = i < generated.size() ? generated[i] : "<end of text>";
    if (f != g) {
      ADD_FAILURE() << "config/default.yaml differs from the key declarations at line " << i + 1
                    << ":\n  file:      " << f << "\n  generated: " << g
                    << "\nRegenerate: build/tools/quadloop config --defaults > config/default.yaml";
      break;
    }
  }
}

TEST(ConfigDefaults, SubcommandPrintsTheGeneratedText) {
  const test::CommandResult r = test::RunQuadloop("config --defaults");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, sim::DefaultsYaml());
}

TEST(ConfigDefaults, FileLoadsToTheBuiltInDefaults) {
  const nlohmann::ordered_json file =
      sim::ScenarioToJson(sim::LoadScenario(sim::DefaultConfigPath()));
  const nlohmann::ordered_json code = sim::ScenarioToJson(sim::DefaultScenario());
  // key by key, so a failure names the key
  const nlohmann::json diff = nlohmann::json::diff(nlohmann::json(code), nlohmann::json(file));
  EXPECT_TRUE(diff.empty()) << diff.dump(2);
}

// Every declared key with a range: (key path, range, kind).
struct Declared {
  std::string path;
  std::string range;
  enum Kind { kDouble, kInt, kText, kVector, kOther } kind;
};

struct DeclarationRecorder {
  std::vector<Declared>* out;
  std::string prefix;
  template <typename T>
  void Visit(const char* key, T* field, const config::Param& p = {}) {
    const std::string path = prefix + key;
    if constexpr (std::is_same_v<T, double>) {
      out->push_back({path, p.range, Declared::kDouble});
    } else if constexpr (std::is_same_v<T, bool>) {
      out->push_back({path, p.range, Declared::kOther});
    } else if constexpr (std::is_integral_v<T>) {
      out->push_back({path, p.range, Declared::kInt});
    } else if constexpr (std::is_same_v<T, std::string>) {
      out->push_back({path, p.range, Declared::kText});
    } else if constexpr (config::kIsChoice<T>) {
      // A choice key reads and writes as text; its range is its names table.
      EXPECT_STREQ(p.range, "") << path << ": the choices come from the EnumNames table";
      out->push_back({path, config::ChoicesText<T>(), Declared::kText});
    } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
      out->push_back({path, p.range, Declared::kVector});
    } else if constexpr (std::is_class_v<T> && !std::is_same_v<T, std::vector<double>> &&
                         !std::is_same_v<T, std::vector<std::string>> &&
                         !std::is_same_v<T, std::vector<sim::GustConfig>>) {
      DeclarationRecorder sub{out, path + "."};
      field->Serialize(&sub);
    }
  }
};

std::vector<Declared> AllDeclarations() {
  std::vector<Declared> out;
  sim::ScenarioConfig c;
  DeclarationRecorder r{&out, ""};
  c.Serialize(&r);
  return out;
}

// Expects `--set path=value` to be refused with a message naming the key, value and `allowed`.
void ExpectRefused(const std::string& path, const std::string& value, const std::string& allowed) {
  try {
    sim::LoadScenario(sim::DefaultConfigPath(), {path + "=" + value});
    ADD_FAILURE() << path << "=" << value << " was accepted; declared: " << allowed;
  } catch (const sim::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ": "), std::string::npos) << msg;
    EXPECT_NE(msg.find("allowed " + allowed), std::string::npos) << msg;
  }
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

TEST(ConfigDefaults, EveryDeclaredRangeIsEnforced) {
  int checked = 0;
  for (const Declared& d : AllDeclarations()) {
    SCOPED_TRACE(d.path + " (" + d.range + ")");
    const Range r = Range::Parse(d.range);
    const bool is_number = d.kind == Declared::kDouble || d.kind == Declared::kInt;
    if (d.kind == Declared::kText && !r.choices.empty()) {
      ExpectRefused(d.path, "no_such_choice", d.range);
      for (const std::string& c : r.choices) {
        EXPECT_NO_THROW(sim::LoadScenario(sim::DefaultConfigPath(), {d.path + "=" + c}));
      }
      ++checked;
    }
    if (!is_number && d.kind != Declared::kVector) continue;
    const double step = d.kind == Declared::kInt ? 1.0 : 1e-9;
    auto value = [&](double v) {
      return d.kind == Declared::kVector ? "[" + Num(v) + ", " + Num(v) + ", " + Num(v) + "]"
                                         : Num(v);
    };
    if (r.has_lo) {
      ExpectRefused(d.path, value(r.lo_open ? r.lo : r.lo - step), d.range);
      ++checked;
    }
    if (r.has_hi) {
      ExpectRefused(d.path, value(r.hi_open ? r.hi : r.hi + step), d.range);
      ++checked;
    }
    if (!r.choices.empty() && is_number) {
      ExpectRefused(d.path, "-12345", d.range);
      ++checked;
    }
    if (r.even) {
      ExpectRefused(d.path, Num(r.lo + 1), d.range);
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

// Every choice of every choice key (enums and strings alike) reads from --set and writes back to
// JSON (summary.json, scenario.yaml) as the same text.
TEST(ConfigDefaults, EveryChoiceReadsAndWritesAsItsName) {
  int checked = 0;
  for (const Declared& d : AllDeclarations()) {
    if (d.kind != Declared::kText) continue;
    std::string pointer = "/" + d.path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    for (const std::string& c : Range::Parse(d.range).choices) {
      const nlohmann::ordered_json j =
          sim::ScenarioToJson(sim::LoadScenario(sim::DefaultConfigPath(), {d.path + "=" + c}));
      EXPECT_EQ(j.at(nlohmann::ordered_json::json_pointer(pointer)), c) << d.path;
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(ConfigDefaults, EveryKeyIsDocumented) {
  for (const Declared& d : AllDeclarations()) {
    EXPECT_NO_THROW(Range::Parse(d.range)) << d.path;
  }
  const std::string yaml = sim::DefaultsYaml();
  for (const Declared& d : AllDeclarations()) {
    const std::string leaf = d.path.substr(d.path.rfind('.') + 1);
    EXPECT_NE(yaml.find(leaf + ":"), std::string::npos) << d.path;
  }
}

TEST(ParamRange, GrammarAndChecks) {
  const Range open = Range::Parse("(0, 80]");
  EXPECT_FALSE(open.AdmitsNumber(0.0));
  EXPECT_TRUE(open.AdmitsNumber(80.0));
  EXPECT_FALSE(open.AdmitsNumber(80.0000001));
  const Range positive = Range::Parse("> 0");
  EXPECT_FALSE(positive.AdmitsNumber(0.0));
  EXPECT_TRUE(positive.AdmitsNumber(1e-300));
  EXPECT_FALSE(positive.AdmitsNumber(std::numeric_limits<double>::infinity()));
  const Range note = Range::Parse(">= 0 (0: use the preset)");
  EXPECT_TRUE(note.AdmitsNumber(0.0));
  EXPECT_FALSE(note.AdmitsNumber(-1.0));
  EXPECT_EQ(note.Allowed(), ">= 0 (0: use the preset)");
  const Range choices = Range::Parse("none | constant | gusts | dryden");
  EXPECT_TRUE(choices.AdmitsText("gusts"));
  EXPECT_FALSE(choices.AdmitsText("gust"));
  const Range numbers = Range::Parse("4 | 8 | 6 | 26");
  EXPECT_TRUE(numbers.AdmitsInteger(26));
  EXPECT_FALSE(numbers.AdmitsInteger(5));
  const Range even = Range::Parse("even [16, 4096]");
  EXPECT_TRUE(even.AdmitsInteger(16));
  EXPECT_FALSE(even.AdmitsInteger(17));
  EXPECT_FALSE(even.AdmitsInteger(4098));
  const Range each = Range::Parse("each >= 0 (all 0: use the formula)");
  EXPECT_TRUE(each.each);
  EXPECT_FALSE(each.AdmitsNumber(-0.1));
  EXPECT_EQ(Range::Parse("").Allowed(), "finite");
  EXPECT_THROW(Range::Parse("(0, 80"), std::logic_error);
  EXPECT_THROW(Range::Parse("between 1 and 2"), std::logic_error);
  EXPECT_THROW(Range::Parse(">= x"), std::logic_error);
}

TEST(ParamRange, MessagesHaveOneShape) {
  EXPECT_EQ(config::BadValueMessage("planner.u_max", "-1", "> 0"),
            "planner.u_max: -1: allowed > 0");
  EXPECT_EQ(config::BadValueMessage("seeed", "3", "keys here: seed", "unknown key"),
            "seeed: 3: unknown key; allowed keys here: seed");
  sim::ScenarioConfig c;
  c.planner.collision_cost.k = 0.5;
  try {
    c.Validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "planner.collision_cost.k: 0.5: allowed [1, 16]");
  }
}

TEST(ParamRange, SweepFileUsesTheSameReaderAndMessages) {
  const auto dir = test::TempDir("sweep_reader");
  const std::string path = test::WriteFile(dir / "s.yaml", "trials: 0\npath_sample_s: x\n");
  try {
    sim::LoadConfigStruct<sim::SweepConfig>(path);
    ADD_FAILURE();
  } catch (const sim::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": path_sample_s: x: allowed a finite number");
  }
  try {
    sim::LoadConfigStruct<sim::SweepConfig>(path, {"path_sample_s=1"});
    ADD_FAILURE();
  } catch (const sim::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": trials: 0: allowed [1, 1000000]");
  }
}

}  // namespace
}  // namespace quadloop

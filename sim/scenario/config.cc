#include "sim/scenario/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "sim/scenario/config_archive.h"
#include "sim/scenario/sweep_config.h"

namespace quadloop::sim {
namespace {

std::string Flow(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  std::string s = e.c_str();
  return s.empty() ? "(empty)" : s;
}

// "<file>" or "<file> (--set <key>)" when the key came from a --set.
std::string Where(const std::string& source, const std::set<std::string>& set_keys,
                  const std::string& key) {
  return set_keys.count(key) ? source + " (--set " + key + ")" : source;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

// The one strict reader of config files (scenarios, sweeps): a key that Serialize does not visit
// is an error, and so is a value of the wrong type. Records every key path it meets in `given`.
// Ranges are not checked here but by the struct's Validate() (config::CheckParams).
class YamlReader {
 public:
  YamlReader(const YAML::Node& map, std::string source, std::string prefix,
             std::set<std::string>* given, const std::set<std::string>* set_keys)
      : map_(map),
        source_(std::move(source)),
        prefix_(std::move(prefix)),
        given_(given),
        set_keys_(set_keys) {}

  template <typename T>
  void Visit(const char* key, T* field, const config::Param& param = {}) {
    visited_.push_back(key);
    const YAML::Node child = map_[key];
    if (!child) return;
    const std::string path = prefix_ + key;
    given_->insert(path);
    if constexpr (std::is_same_v<T, double>) {
      // A key declared "auto or <range>" takes the word `auto` (resolved with the scenario).
      if (config::AdmitsAuto(param.range) && child.IsScalar() && child.Scalar() == "auto") {
        *field = config::AutoValue();
        return;
      }
    }
    Read(child, path, field);
  }

  // Fails on every key that no Visit named.
  void Finish() const {
    for (const auto& kv : map_) {
      const std::string key = kv.first.as<std::string>();
      bool known = false;
      for (const std::string& v : visited_) known = known || v == key;
      if (!known) {
        Fail(prefix_ + key, Flow(kv.second), "keys here: " + Join(visited_), "unknown key");
      }
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& path, const std::string& value,
                         const std::string& allowed, const std::string& problem = "") const {
    throw ConfigError(Where(source_, *set_keys_, path) + ": " +
                      config::BadValueMessage(path, value, allowed, problem));
  }

  void RequireScalar(const YAML::Node& n, const std::string& path, const char* allowed) const {
    if (!n.IsScalar()) Fail(path, Flow(n), allowed);
  }

  void Read(const YAML::Node& n, const std::string& path, bool* out) const {
    RequireScalar(n, path, "true or false");
    if (!YAML::convert<bool>::decode(n, *out)) Fail(path, Flow(n), "true or false");
  }
  void Read(const YAML::Node& n, const std::string& path, int* out) const {
    RequireScalar(n, path, "an integer");
    try {
      *out = n.as<int>();
    } catch (const YAML::Exception&) {
      Fail(path, Flow(n), "an integer");
    }
  }
  void Read(const YAML::Node& n, const std::string& path, std::uint64_t* out) const {
    RequireScalar(n, path, "an integer in [0, 2^64)");
    const std::string& s = n.Scalar();
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
      Fail(path, Flow(n), "an integer in [0, 2^64)");
    }
    try {
      *out = std::stoull(s);
    } catch (const std::exception&) {
      Fail(path, Flow(n), "an integer in [0, 2^64)");
    }
  }
  void Read(const YAML::Node& n, const std::string& path, std::int64_t* out) const {
    RequireScalar(n, path, "an integer");
    try {
      *out = n.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      Fail(path, Flow(n), "an integer");
    }
  }
  double ReadDouble(const YAML::Node& n, const std::string& path) const {
    RequireScalar(n, path, "a finite number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(path, Flow(n), "a finite number");
    }
    if (!std::isfinite(v)) Fail(path, Flow(n), "a finite number");
    return v;
  }
  void Read(const YAML::Node& n, const std::string& path, double* out) const {
    *out = ReadDouble(n, path);
  }
  void Read(const YAML::Node& n, const std::string& path, std::string* out) const {
    RequireScalar(n, path, "a string");
    *out = n.Scalar();
  }
  void Read(const YAML::Node& n, const std::string& path, Eigen::Vector3d* out) const {
    if (!n.IsSequence() || n.size() != 3) Fail(path, Flow(n), "[x, y, z], three numbers");
    for (int i = 0; i < 3; ++i) (*out)[i] = ReadDouble(n[i], path + "[" + std::to_string(i) + "]");
  }
  void Read(const YAML::Node& n, const std::string& path, std::vector<double>* out) const {
    if (!n.IsSequence()) Fail(path, Flow(n), "a list of numbers");
    out->clear();
    for (size_t i = 0; i < n.size(); ++i) {
      out->push_back(ReadDouble(n[i], path + "[" + std::to_string(i) + "]"));
    }
  }
  void Read(const YAML::Node& n, const std::string& path, std::vector<std::string>* out) const {
    if (!n.IsSequence()) Fail(path, Flow(n), "a list of strings");
    out->clear();
    for (size_t i = 0; i < n.size(); ++i) {
      std::string e;
      Read(n[i], path + "[" + std::to_string(i) + "]", &e);
      out->push_back(e);
    }
  }
  template <typename T>
  void Read(const YAML::Node& n, const std::string& path, std::vector<T>* out) const {
    if (!n.IsSequence()) Fail(path, Flow(n), "a list of mappings");
    out->clear();
    for (size_t i = 0; i < n.size(); ++i) {
      T element{};
      Read(n[i], path + "[" + std::to_string(i) + "]", &element);
      out->push_back(std::move(element));
    }
  }
  // A choice key: one of the names of its EnumNames table.
  template <typename E>
  void ReadChoice(const YAML::Node& n, const std::string& path, E* out) const {
    RequireScalar(n, path, config::ChoicesText<E>().c_str());
    if (!config::FromString(n.Scalar(), out)) Fail(path, Flow(n), config::ChoicesText<E>());
  }
  template <typename T>
  void Read(const YAML::Node& n, const std::string& path, T* nested) const {
    if constexpr (config::kIsChoice<T>) {
      ReadChoice(n, path, nested);
    } else {
      ReadSection(n, path, nested);
    }
  }
  template <typename T>
  void ReadSection(const YAML::Node& n, const std::string& path, T* nested) const {
    static_assert(std::is_class_v<T>, "config field of an unsupported type");
    if (n.IsNull()) return;  // `key:` with nothing: keep the defaults
    if (!n.IsMap()) Fail(path, Flow(n), "a mapping of keys");
    YamlReader sub(n, source_, path + ".", given_, set_keys_);
    nested->Serialize(&sub);
    sub.Finish();
  }

  YAML::Node map_;
  std::string source_;
  std::string prefix_;
  std::set<std::string>* given_;
  const std::set<std::string>* set_keys_;
  std::vector<std::string> visited_;
};

// Applies one "a.b.c=value" override to the YAML tree; returns the key path.
std::string ApplySet(YAML::Node* root, const std::string& set) {
  const size_t eq = set.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + set +
                      ": expected key.path=value, e.g. --set mission.goal=[30,0,1.5]");
  }
  const std::string path = set.substr(0, eq);
  const std::string text = set.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError("--set " + set + ": empty part in key path '" + path + "'");
    parts.push_back(part);
  }
  if (path.back() == '.') throw ConfigError("--set " + set + ": key path ends with '.'");
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + set + ": value '" + text + "' is not valid YAML: " + e.msg);
  }
  YAML::Node cur = *root;
  std::string walked;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (i ? "." : "") + parts[i];
    if (!cur.IsMap() && !cur.IsNull()) {
      throw ConfigError("--set " + set + ": '" + walked + "' is not a section");
    }
    YAML::Node next = cur[parts[i]];
    if (!next || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    } else if (!next.IsMap()) {
      throw ConfigError("--set " + set + ": '" + walked + "' holds " + Flow(next) +
                        ", not a section of keys");
    }
    cur.reset(next);
  }
  cur[parts.back()] = value;
  return path;
}

YAML::Node LoadRoot(const std::string& yaml_path) {
  YAML::Node root(YAML::NodeType::Map);
  if (yaml_path.empty()) return root;
  if (std::filesystem::is_directory(yaml_path)) {
    throw ConfigError(yaml_path + ": is a directory, expected a YAML config file");
  }
  std::ifstream in(yaml_path);
  if (!in) throw ConfigError(yaml_path + ": cannot open the config file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::ParserException& e) {
    throw ConfigError(yaml_path + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(yaml_path + ": not valid YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw ConfigError(yaml_path + ": " +
                      config::BadValueMessage("top level", Flow(root), "a mapping of keys"));
  }
  return root;
}

// Writes config/default.yaml: every visited key with its default and, as a comment, its unit,
// range and help (from the config::Param of each Visit).
class DefaultsWriter {
 public:
  DefaultsWriter(std::string* out, std::string indent) : out_(out), indent_(std::move(indent)) {}

  template <typename T>
  void Visit(const char* key, T* field, const config::Param& param = {}) {
    if constexpr (IsSection<T>::value) {
      if (indent_.empty()) *out_ += "\n";
      Line(indent_ + key + ":", Comment(param));
      DefaultsWriter sub(out_, indent_ + "  ");
      field->Serialize(&sub);
    } else if (param.elsewhere) {
      Line(indent_ + "# " + key + ":", Comment(param));
    } else if constexpr (config::kIsChoice<T>) {
      // The choices come from the enum's names table.
      const std::string choices = config::ChoicesText<T>();
      config::Param with_choices = param;
      with_choices.range = choices.c_str();
      Line(indent_ + key + ": " + Value(std::string(config::ToString(*field))),
           Comment(with_choices));
    } else {
      Line(indent_ + key + ": " + Value(*field), Comment(param));
      if constexpr (IsSectionList<T>::value) {
        // The keys of one element, commented.
        typename T::value_type element{};
        DefaultsWriter sub(out_, indent_ + "#   ");
        element.Serialize(&sub);
      }
    }
  }

 private:
  template <typename T>
  struct IsSectionList : std::false_type {};
  template <typename T>
  struct IsSectionList<std::vector<T>> : std::is_class<T> {};
  template <typename T>
  struct IsSection
      : std::bool_constant<std::is_class_v<T> && !std::is_same_v<T, std::string> &&
                           !std::is_same_v<T, Eigen::Vector3d> && !IsSectionList<T>::value &&
                           !std::is_same_v<T, std::vector<double>> &&
                           !std::is_same_v<T, std::vector<std::string>>> {};

  static constexpr size_t kCommentColumn = 31;
  static constexpr size_t kWidth = 100;

  static std::string Comment(const config::Param& p) {
    std::string head = p.unit;
    if (*p.range) head += (head.empty() ? "" : ", ") + std::string(p.range);
    if (!*p.help) return head;
    return head.empty() ? p.help : head + "; " + p.help;
  }

  // `code`, then the comment from kCommentColumn (or two spaces on), wrapped at kWidth.
  void Line(const std::string& code, const std::string& comment) {
    if (comment.empty()) {
      *out_ += code + "\n";
      return;
    }
    const size_t column = code.size() < kCommentColumn - 1 ? kCommentColumn : code.size() + 2;
    std::string line = code + std::string(column - code.size(), ' ') + "#";
    std::istringstream words(comment);
    bool first_word = true;
    for (std::string word; words >> word;) {
      if (!first_word && line.size() + 1 + word.size() > kWidth) {
        *out_ += line + "\n";
        line = std::string(column, ' ') + "#";
      }
      line += " " + word;
      first_word = false;
    }
    *out_ += line + "\n";
  }

  static std::string Value(bool v) { return v ? "true" : "false"; }
  static std::string Value(int v) { return std::to_string(v); }
  static std::string Value(std::int64_t v) { return std::to_string(v); }
  static std::string Value(std::uint64_t v) { return std::to_string(v); }
  // Shortest text that reads back as the same double (nlohmann's round-trip printing).
  static std::string Value(double v) {
    return config::IsAuto(v) ? "auto" : nlohmann::json(v).dump();
  }
  static std::string Value(const std::string& v) {
    const bool plain = !v.empty() && v.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyz"
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789_./-") == std::string::npos;
    YAML::Node n = YAML::Load(v);
    double d;
    bool b;
    const bool reads_as_other = !plain || n.IsNull() || YAML::convert<double>::decode(n, d) ||
                                YAML::convert<bool>::decode(n, b);
    return reads_as_other ? nlohmann::json(v).dump() : v;
  }
  static std::string Value(const Eigen::Vector3d& v) {
    return "[" + Value(v.x()) + ", " + Value(v.y()) + ", " + Value(v.z()) + "]";
  }
  template <typename T>
  static std::string Value(const std::vector<T>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) {
      if constexpr (std::is_class_v<T> && !std::is_same_v<T, std::string>) {
        s += (i ? ", " : "") + ToJson(v[i]).dump();
      } else {
        s += (i ? ", " : "") + Value(v[i]);
      }
    }
    return s + "]";
  }

  std::string* out_;
  std::string indent_;
};

constexpr const char* kDefaultsHeader =
    "# quadloop default scenario: the Pelican flies the obstacle corridor in still air.\n"
    "# Generated by `quadloop config --defaults` from the key declarations (each config struct's\n"
    "# Serialize, config/param.h); test/sim/scenario/config_defaults_test.cc fails when they "
    "differ.\n"
    "# Every key is listed with its unit, allowed range and help. Any key can be overridden on "
    "the\n"
    "# command line: --set key.path=value (value read as YAML), e.g. --set "
    "mission.goal=[30,0,1.5].\n"
    "# Paths are absolute, relative to the working directory, or relative to the source tree.\n"
    "\n";

// Validate() of a section with its key prefixed: "<section>.<key>: ...".
template <typename F>
void ValidateSection(const char* name, F&& validate) {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(name) + "." + e.what());
  }
}

// Validates a loaded struct; a failure becomes ConfigError "<file>[ (--set key)]: <message>".
template <typename T>
void ValidateLoaded(const T& config, const std::string& source,
                    const std::set<std::string>& set_keys) {
  try {
    config.Validate();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    throw ConfigError(Where(source, set_keys, msg.substr(0, msg.find(':'))) + ": " + msg);
  }
}

// Reads `config` strictly from the YAML file + `sets`, then validates it.
template <typename T>
void Load(const std::string& yaml_path, const std::vector<std::string>& sets,
          const std::string& source, std::set<std::string>* given, T* config) {
  YAML::Node root = LoadRoot(yaml_path);
  std::set<std::string> set_keys;
  for (const std::string& s : sets) set_keys.insert(ApplySet(&root, s));
  YamlReader reader(root, source, "", given, &set_keys);
  config->Serialize(&reader);
  reader.Finish();
  ValidateLoaded(*config, source, set_keys);
}

}  // namespace

void LidarConfig::Validate() const {
  config::CheckParams(*this);
  if (!(range_min < range_max)) {
    config::FailValue("range_min", config::FormatValue(range_min), "[0, range_max)");
  }
}

int SpinningLidarConfig::azimuth_beams() const {
  return std::max(1, static_cast<int>(std::lround(360.0 / azimuth_resolution_deg)));
}

void SpinningLidarConfig::Validate() const {
  config::CheckParams(*this);
  if (!(range_min < range_max)) {
    config::FailValue("range_min", config::FormatValue(range_min), "[0, range_max)");
  }
  if (channels > 1 && !(elevation_min_deg < elevation_max_deg)) {
    config::FailValue("elevation_max_deg", config::FormatValue(elevation_max_deg),
                      "(elevation_min_deg, 90] when channels > 1");
  }
  if (static_cast<long>(channels) * azimuth_beams() > 1000000) {
    config::FailValue("azimuth_resolution_deg", config::FormatValue(azimuth_resolution_deg),
                      "channels * round(360 / azimuth_resolution_deg) <= 1000000");
  }
}

void SimConfig::Validate() const { config::CheckParams(*this); }

void MissionConfig::Validate() const { config::CheckParams(*this); }

void LoopConfig::Validate() const {
  config::CheckParams(*this);
  if (!(planning_budget_s <= 1.0 / replan_hz + 1e-12)) {
    config::FailValue("planning_budget_s", config::FormatValue(planning_budget_s),
                      "(0, 1 / replan_hz] (a plan must be ready before the next cycle)");
  }
}

void ScenarioConfig::Validate() const {
  // model, world and seed declare no range; each section checks its own declared ranges (so a
  // section whose Validate forgot them fails test/sim/config_defaults_test.cc).
  if (model.empty()) config::FailValue("model", "\"\"", "a path to an MJCF file");
  if (world.empty()) config::FailValue("world", "\"\"", "a path to an MJCF file");
  ValidateSection("sim", [&] { sim.Validate(); });
  ValidateSection("mission", [&] { mission.Validate(); });
  ValidateSection("vehicle", [&] { vehicle.Validate(); });
  ValidateSection("wind", [&] { wind.Validate(); });
  ValidateSection("lidar", [&] { lidar.Validate(); });
  ValidateSection("lidar3d", [&] { lidar3d.Validate(); });
  ValidateSection("controller", [&] { controller.Validate(); });
  ValidateSection("planner", [&] { planner.Validate(); });
  ValidateSection("map", [&] { map.Validate(); });
  ValidateSection("loop", [&] { loop.Validate(); });
  ValidateSection("render", [&] { render.Validate(); });
  // Planned heading (issue 19): the planner keeps the motion inside a field of view centred on
  // the heading, so the loop must fly that heading (loop.yaw_mode auto or planned).
  const bool planner_planned = planner.yaw.mode == planner::YawMode::kPlanned;
  if (planner_planned && loop.yaw_mode != LoopYawMode::kPlanned &&
      loop.yaw_mode != LoopYawMode::kAuto) {
    config::FailValue("loop.yaw_mode", config::ToString(loop.yaw_mode),
                      "auto or planned with planner.yaw.mode planned (the loop would fly another "
                      "heading than the one the plan keeps the motion in view of)");
  }
  if (planner_planned && lidar.yaw_offset_deg != 0.0) {
    config::FailValue("lidar.yaw_offset_deg", config::FormatValue(lidar.yaw_offset_deg),
                      "0 with planner.yaw.mode planned (its field of view is centred on the "
                      "heading)");
  }
}

ScenarioConfig LoadScenario(const std::string& yaml_path, const std::vector<std::string>& sets) {
  ScenarioConfig config;
  if (!yaml_path.empty()) config.source = yaml_path;
  if (!sets.empty() && yaml_path.empty()) config.source = "<defaults>";
  Load(yaml_path, sets, config.source, &config.given, &config);
  return config;
}

template <typename T>
T LoadConfigStruct(const std::string& yaml_path, const std::vector<std::string>& sets) {
  T config{};
  std::set<std::string> given;
  Load(yaml_path, sets, yaml_path.empty() ? "<defaults>" : yaml_path, &given, &config);
  return config;
}
template SweepConfig LoadConfigStruct<SweepConfig>(const std::string&,
                                                   const std::vector<std::string>&);

ScenarioConfig DefaultScenario() { return LoadScenario(""); }

std::string DefaultConfigPath() {
  return std::string(QUADLOOP_SOURCE_DIR) + "/config/default.yaml";
}

nlohmann::ordered_json ScenarioToJson(const ScenarioConfig& config) { return ToJson(config); }

std::string DefaultsYaml() {
  std::string out = kDefaultsHeader;
  ScenarioConfig config;
  DefaultsWriter writer(&out, "");
  config.Serialize(&writer);
  return out;
}

std::string ResolveDataPath(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.is_absolute()) {
    if (fs::is_regular_file(p)) return path;
    throw WorldError(what + ": " + path + ": no such file");
  }
  if (fs::is_regular_file(p)) return fs::absolute(p).string();
  const fs::path in_tree = fs::path(QUADLOOP_SOURCE_DIR) / p;
  if (fs::is_regular_file(in_tree)) return in_tree.string();
  throw WorldError(what + ": " + path + ": no such file (looked in the working directory and in " +
                   std::string(QUADLOOP_SOURCE_DIR) + ")");
}

}  // namespace quadloop::sim

#pragma once
// Strict loading of scenario and sweep YAML files (config.cc is the only place that sees
// yaml-cpp).
//
// Unknown keys, wrong types and out-of-range values throw ConfigError with a message naming the
// file, the key path, the value and what is allowed (config::BadValueMessage), e.g.
//   config/x.yaml: planner.u_max: -1: allowed > 0
// `sets` are "key.path=value" overrides applied on top of the file, each value read as YAML.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/scenario/config_archive.h"
#include "sim/scenario/errors.h"
#include "sim/scenario/scenario.h"

namespace quadloop::sim {

/// Loads `yaml_path` (empty: code defaults only), applies `sets`, validates. Throws ConfigError.
ScenarioConfig LoadScenario(const std::string& yaml_path,
                            const std::vector<std::string>& sets = {});

/// The code defaults (config/default.yaml is generated from them).
ScenarioConfig DefaultScenario();

/// Path of config/default.yaml in the source tree.
std::string DefaultConfigPath();

/// The resolved config as JSON (for summaries).
nlohmann::ordered_json ScenarioToJson(const ScenarioConfig& config);

/// Any config struct with Serialize/Validate, loaded strictly from a YAML file + `sets` by the
/// same reader as scenarios. Throws ConfigError naming the file, key path, value and what is
/// allowed. Instantiated in config.cc (for SweepConfig); add a line there for a new struct.
template <typename T>
T LoadConfigStruct(const std::string& yaml_path, const std::vector<std::string>& sets = {});

/// config/default.yaml as generated from the declarations: every key with its default, and its
/// unit, range and help as a comment (`quadloop config --defaults`).
std::string DefaultsYaml();

/// Resolves a model/world path: absolute, or relative to the working directory, or relative to
/// the source tree. Throws WorldError naming `what`, the path and the places tried.
std::string ResolveDataPath(const std::string& path, const std::string& what);

}  // namespace quadloop::sim

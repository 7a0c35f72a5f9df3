#pragma once
// Archives that walk a config struct's Serialize(Archive*) member: JsonWriter turns a struct into
// JSON (for summaries and for echoing the resolved config). The strict YAML reader and the
// default.yaml writer live in sim/scenario/config.cc, the only file that sees yaml-cpp; the range
// checker in config/param.h. An archive's Visit takes (key, field, config::Param = {}).
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/param.h"

namespace quadloop::sim {

/// Writes every visited field of a config struct into a JSON object, in declaration order.
class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::ordered_json* out) : out_(out) {}

  template <typename T>
  void Visit(const char* key, T* field, const config::Param& = {}) {
    (*out_)[key] = Write(*field);
  }

 private:
  static nlohmann::ordered_json Write(bool v) { return v; }
  static nlohmann::ordered_json Write(int v) { return v; }
  static nlohmann::ordered_json Write(std::uint64_t v) { return v; }
  static nlohmann::ordered_json Write(std::int64_t v) { return v; }
  // A key left `auto` (config::AutoValue, before the scenario is resolved) as the word.
  static nlohmann::ordered_json Write(double v) {
    return config::IsAuto(v) ? nlohmann::ordered_json("auto") : nlohmann::ordered_json(v);
  }
  static nlohmann::ordered_json Write(const std::string& v) { return v; }
  static nlohmann::ordered_json Write(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
  static nlohmann::ordered_json Write(const std::vector<double>& v) { return v; }
  static nlohmann::ordered_json Write(const std::vector<std::string>& v) { return v; }
  template <typename T>
  static nlohmann::ordered_json Write(const std::vector<T>& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const T& e : v) a.push_back(Write(e));
    return a;
  }
  template <typename T>
  static nlohmann::ordered_json Write(const T& nested) {
    if constexpr (config::kIsChoice<T>) {
      return config::ToString(nested);  // a choice key as its name
    } else {
      return WriteSection(nested);
    }
  }
  template <typename T>
  static nlohmann::ordered_json WriteSection(const T& nested) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    T copy = nested;  // Serialize is non-const by design (one member for reading and writing)
    JsonWriter w(&j);
    copy.Serialize(&w);
    return j;
  }

  nlohmann::ordered_json* out_;
};

/// A config struct as JSON.
template <typename T>
nlohmann::ordered_json ToJson(const T& config) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  T copy = config;
  JsonWriter w(&j);
  copy.Serialize(&w);
  return j;
}

}  // namespace quadloop::sim

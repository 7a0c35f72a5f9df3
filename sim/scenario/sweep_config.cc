#include "sim/scenario/sweep_config.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

namespace quadloop::sim {
namespace {

bool ValidName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

void ValidateAxis(const std::vector<SweepAxisEntry>& axis, const std::string& key) {
  if (axis.empty()) {
    config::FailValue(key, "[]", "a list of at least one {name, sets}");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < axis.size(); ++i) {
    const std::string at = key + "[" + std::to_string(i) + "]";
    try {
      axis[i].Validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(at + "." + e.what());
    }
    if (!names.insert(axis[i].name).second) {
      config::FailValue(at + ".name", axis[i].name, "a name not used before on this axis");
    }
  }
}

bool HasName(const std::vector<SweepAxisEntry>& axis, const std::string& name) {
  for (const SweepAxisEntry& e : axis) {
    if (e.name == name) return true;
  }
  return false;
}

std::string Names(const std::vector<SweepAxisEntry>& axis) {
  std::string out;
  for (const SweepAxisEntry& e : axis) out += (out.empty() ? "" : " | ") + e.name;
  return out;
}

void ValidatePrimary(const SweepPrimary& p, const std::vector<SweepAxisEntry>& variants,
                     const std::vector<SweepAxisEntry>& levels) {
  if (p.empty()) return;
  if (!HasName(variants, p.a)) {
    config::FailValue("primary.a", "\"" + p.a + "\"", "a variant of the sweep: " + Names(variants));
  }
  if (!HasName(variants, p.b) || p.b == p.a) {
    config::FailValue("primary.b", "\"" + p.b + "\"",
                      "another variant of the sweep than primary.a: " + Names(variants));
  }
  if (!HasName(levels, p.level)) {
    config::FailValue("primary.level", "\"" + p.level + "\"",
                      "a level of the sweep: " + Names(levels));
  }
}

}  // namespace

int SweepConfig::TrialsAt(size_t variant, size_t level) const {
  const int n = levels[level].trials > 0 ? levels[level].trials : trials;
  return variants[variant].trials > 0 ? std::min(n, variants[variant].trials) : n;
}

void SweepAxisEntry::Validate() const {
  config::CheckParams(*this);
  if (!ValidName(name)) {
    config::FailValue("name", "\"" + name + "\"",
                      "a non-empty name of letters, digits, '_', '-', '.'");
  }
  for (size_t i = 0; i < sets.size(); ++i) {
    const size_t eq = sets[i].find('=');
    if (eq == std::string::npos || eq == 0) {
      config::FailValue("sets[" + std::to_string(i) + "]", "\"" + sets[i] + "\"",
                        "key.path=value, e.g. wind.preset=mil_light_15kt");
    }
  }
}

void SweepConfig::Validate() const {
  config::CheckParams(*this);
  if (scenario.empty()) config::FailValue("scenario", "\"\"", "a path to a scenario YAML");
  for (size_t i = 0; i < sets.size(); ++i) {
    if (sets[i].find('=') == std::string::npos || sets[i].find('=') == 0) {
      config::FailValue("sets[" + std::to_string(i) + "]", "\"" + sets[i] + "\"", "key.path=value");
    }
  }
  ValidateAxis(variants, "variants");
  ValidateAxis(levels, "levels");
  ValidatePrimary(primary, variants, levels);
  for (size_t i = 0; i < variants.size(); ++i) {
    const std::string at = "variants[" + std::to_string(i) + "]";
    const SweepSpeedMatch& m = variants[i].speed_matched;
    if (m.empty()) continue;
    const auto plain = [&](const std::string& name) {
      for (const SweepAxisEntry& v : variants) {
        if (v.name == name) return v.speed_matched.empty();
      }
      return false;
    };
    if (!plain(m.base) || m.base == variants[i].name) {
      config::FailValue(
          at + ".speed_matched.base", "\"" + m.base + "\"",
          "another variant of the sweep, not speed-matched itself: " + Names(variants));
    }
    if (!plain(m.match) || m.match == variants[i].name) {
      config::FailValue(
          at + ".speed_matched.match", "\"" + m.match + "\"",
          "another variant of the sweep, not speed-matched itself: " + Names(variants));
    }
  }
  for (size_t i = 0; i < levels.size(); ++i) {
    if (!levels[i].speed_matched.empty()) {
      config::FailValue("levels[" + std::to_string(i) + "].speed_matched.base",
                        "\"" + levels[i].speed_matched.base + "\"",
                        "nothing (speed_matched is a variant key)");
    }
  }
}

}  // namespace quadloop::sim

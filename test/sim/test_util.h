#pragma once
// Helpers for sim tests: scenarios with inline worlds, and running the `quadloop` program.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/scenario/config.h"

namespace quadloop::test {

/// A fresh temporary directory under the system temp dir, unique per test.
inline std::filesystem::path TempDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("quadloop_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

/// A CSV line split at its commas (no quoting, as in summary.csv); a trailing comma gives a last
/// empty field.
inline std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

/// A world MJCF text with `body` inside <worldbody> (and a generous fly-away box).
inline std::string WorldXml(const std::string& body,
                            const std::string& bounds = "-50 -50 -5 50 50 50") {
  return "<mujoco model=\"test\"><custom><numeric name=\"quadloop_bounds\" data=\"" + bounds +
         "\"/></custom><worldbody>" + body + "</worldbody></mujoco>";
}

/// Default scenario with the given world file and drag switched off.
inline sim::ScenarioConfig ScenarioWithWorld(const std::string& world_path) {
  sim::ScenarioConfig c = sim::LoadScenario("", {"world=\"" + world_path + "\""});
  return c;
}

struct CommandResult {
  int status = -1;     // exit status
  std::string output;  // stdout + stderr
};

/// Runs the quadloop binary with `args` (a shell-quoted string), capturing output.
inline CommandResult RunQuadloop(const std::string& args) {
  CommandResult r;
  const std::string cmd = std::string(QUADLOOP_BINARY) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) r.output.append(buf.data(), n);
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return r;
}

}  // namespace quadloop::test

#include "sim/montecarlo/batch_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/core/seed.h"
#include "sim/loop/crash_cause.h"
#include "sim/loop/flight_io.h"
#include "sim/montecarlo/trial.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

constexpr const char* kFormat = "quadloop-montecarlo-1";

// One line of a trials file: the record, or nothing if it is not a complete trial record.
bool ParseTrialLine(const std::string& line, nlohmann::json* j) {
  try {
    *j = nlohmann::json::parse(line);
    return j->is_object() && j->contains("index");
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

// A trial line's outcome: a flight outcome other than running, or "error".
void CheckOutcome(const nlohmann::json& j, const std::string& path, int line_no) {
  TrialOutcome outcome;
  if (!ParseTrialOutcome(j, &outcome)) {
    throw UserError(path + ":" + std::to_string(line_no) + ": outcome " +
                    (j.contains("outcome") ? j["outcome"].dump() : std::string("missing")) +
                    ": allowed goal, crash, fly_away, diverged, timeout, stuck, goal_unreachable "
                    "or error");
  }
}

// A trial line's crash_cause, where it has one (lines of older versions do not): a known cause,
// "none" exactly when the outcome is not a crash.
void CheckCrashCause(const nlohmann::json& j, const std::string& path, int line_no) {
  const auto it = j.find("crash_cause");
  if (it == j.end()) return;
  CrashCause cause = CrashCause::kNone;
  const std::string where = path + ":" + std::to_string(line_no) + ": crash_cause " + it->dump();
  if (!it->is_string() || !ParseCrashCause(it->get<std::string>(), &cause)) {
    throw UserError(where + ": allowed none, fallback, reference_unsafe, overpowered or tracking");
  }
  const bool crash = TrialOutcomeOf(j).Is(Outcome::kCrash);
  if (crash != (cause != CrashCause::kNone)) {
    throw UserError(where + " with outcome " + j.value("outcome", "") +
                    ": allowed none exactly when the outcome is not a crash");
  }
}

// The sweep.json of `dir` (resumed) must be this run's sweep and shard.
void CheckSameBatch(const std::string& dir, const ojson& record) {
  const std::string sweep_path = dir + "/sweep.json";
  const nlohmann::json old = ReadSweepJson(dir);
  if (old["sweep_hash"].get<std::string>() != record["sweep_hash"].get<std::string>()) {
    throw UserError(sweep_path + ": sweep_hash " + old["sweep_hash"].dump() + " differs from " +
                    record["sweep_hash"].dump() +
                    " of this sweep (config, --trials or --set changed): allowed --resume "
                    "only with the same sweep; use another --out");
  }
  const std::string shard = record["shard"].get<std::string>();
  if (old.value("shard", "1/1") != shard) {
    throw UserError(sweep_path + ": shard " + old.value("shard", "1/1") + " differs from --shard " +
                    shard + ": allowed --resume only of the same shard");
  }
}

// The trials recorded in `dir` (truncated last line cut), each checked to be of this shard.
RecordedTrials ReadRecordedTrials(const std::string& dir, const SweepConfig& sweep,
                                  const std::string& shard, int shard_index, int shard_count) {
  const std::string trials_path = dir + "/trials.jsonl";
  RecordedTrials done;
  for (const nlohmann::json& t : ReadTrialsFile(trials_path, true)) {
    const std::int64_t i = t["index"].get<std::int64_t>();
    if (i < 0 || i >= TotalTrials(sweep) || i % shard_count != shard_index - 1) {
      throw UserError(trials_path + ": trial index " + std::to_string(i) +
                      " is not part of shard " + shard + " of this sweep");
    }
    const TrialId id = TrialOf(sweep, i);
    if (t.value("variant", "") != sweep.variants[id.variant].name ||
        t.value("level", "") != sweep.levels[id.level].name || t.value("trial", -1) != id.trial) {
      throw UserError(trials_path + ": trial index " + std::to_string(i) +
                      ": variant/level/trial do not match the sweep's enumeration");
    }
    if (!done.indices.insert(i).second) {
      throw UserError(trials_path + ": trial index " + std::to_string(i) + " recorded twice");
    }
    if (TrialOutcomeOf(t).Is(Outcome::kCrash)) ++done.crashes;
  }
  return done;
}

// A new batch: `dir` must hold no trials; starts an empty trials.jsonl and writes sweep.json.
void StartBatch(const std::string& dir, const ojson& record, bool resume) {
  const std::string trials_path = dir + "/trials.jsonl";
  const bool has_trials = fs::exists(trials_path) && fs::file_size(trials_path) > 0;
  if (resume && has_trials) {
    throw UserError(trials_path + ": exists without sweep.json: cannot resume it");
  }
  if (!resume && has_trials) {
    throw UserError("--out " + dir +
                    ": holds a batch already (trials.jsonl): allowed --resume "
                    "to continue it, or another --out");
  }
  std::ofstream(trials_path, std::ios::trunc);  // empty
  WriteFileAtomic(dir + "/sweep.json", record.dump(2) + "\n");
}

}  // namespace

std::vector<nlohmann::json> ReadTrials(const std::string& dir) {
  return ReadTrialsFile(dir + "/trials.jsonl", false);
}

std::string CellScenarioPath(const std::string& dir, const SweepCell& cell) {
  return dir + "/cells/" + cell.variant_name + "/" + cell.level_name + "/scenario.yaml";
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(path + ": cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ojson SweepRecord(const SweepConfig& sweep, const std::string& sweep_source,
                  const std::vector<SweepCell>& cells, const std::vector<std::string>& cli_sets,
                  const std::string& shard) {
  ojson j;
  j["format"] = kFormat;
  j["sweep_source"] = sweep_source;
  j["sweep"] = SweepToJson(sweep);
  j["cli_sets"] = cli_sets;
  const std::string base_path = ResolveDataPath(sweep.scenario, "scenario");
  j["base_scenario"] = base_path;
  j["base_scenario_hash"] = CellHash(LoadScenario(base_path));
  j["total_trials"] = TotalTrials(sweep);
  // A sweep without a primary comparison hashes as before the key existed (batches resume).
  ojson hashed_sweep = j["sweep"];
  if (sweep.primary.empty()) hashed_sweep.erase("primary");
  // Likewise axis entries without per-level trials or a speed match.
  for (const char* axis : {"variants", "levels"}) {
    for (auto& e : hashed_sweep[axis]) {
      if (e.value("trials", 0) == 0) e.erase("trials");
      if (e.contains("speed_matched") && e["speed_matched"].value("base", "").empty() &&
          e["speed_matched"].value("match", "").empty()) {
        e.erase("speed_matched");
      }
    }
  }
  std::string all = hashed_sweep.dump() + j["cli_sets"].dump() + j["base_scenario_hash"].dump();
  ojson cj = ojson::array();
  for (const SweepCell& c : cells) {
    ojson e;
    e["variant"] = c.variant_name;
    e["level"] = c.level_name;
    e["config_hash"] = c.config_hash;
    e["config"] = ScenarioToJson(c.config);
    if (!c.speed_match.is_null()) e["speed_match"] = c.speed_match;
    if (c.resolve_error.empty()) {
      e["scenario_record"] = "cells/" + c.variant_name + "/" + c.level_name + "/scenario.yaml";
    } else {
      e["resolve_error"] = c.resolve_error;
    }
    all += c.config_hash;
    cj.push_back(std::move(e));
  }
  // The identity of the experiment: sweep, overrides and every cell's resolved config.
  j["sweep_hash"] = Fnv1a(all);
  j["cells"] = std::move(cj);
  j["shard"] = shard;
  return j;
}

nlohmann::json ReadSweepJson(const std::string& dir) {
  const std::string path = dir + "/sweep.json";
  if (!fs::is_regular_file(path)) {
    throw UserError(path + ": no such file (not a montecarlo batch directory)");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadText(path));
  } catch (const nlohmann::json::exception& e) {
    throw UserError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kFormat || !j.contains("sweep_hash") ||
      !j.contains("cells") || !j.contains("sweep")) {
    throw UserError(path + ": format: allowed " + std::string(kFormat) +
                    " with sweep, sweep_hash and cells");
  }
  return j;
}

std::vector<nlohmann::json> ReadTrialsFile(const std::string& path, bool repair) {
  std::vector<nlohmann::json> out;
  if (!fs::exists(path)) return out;
  const std::string text = ReadText(path);
  size_t pos = 0;
  size_t good_end = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    ++line_no;
    const bool last = nl == std::string::npos || nl + 1 >= text.size();
    const std::string line =
        text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    nlohmann::json j;
    const bool ok = nl != std::string::npos && (line.empty() || ParseTrialLine(line, &j));
    if (!ok) {
      if (!last) {
        throw UserError(path + ":" + std::to_string(line_no) +
                        ": not a trial record (only the last line may be truncated)");
      }
      break;
    }
    if (!line.empty()) {
      CheckOutcome(j, path, line_no);
      CheckCrashCause(j, path, line_no);
      out.push_back(std::move(j));
    }
    good_end = nl + 1;
    pos = nl + 1;
  }
  if (repair && good_end < text.size()) fs::resize_file(path, good_end);
  return out;
}

LineAppender::LineAppender(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw UserError(path + ": cannot open for appending");
}

LineAppender::~LineAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void LineAppender::Append(const std::string& line) {
  const char* p = line.data();
  size_t left = line.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw UserError(path_ + ": write failed");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
}

void CreateOutDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    throw UserError("--out " + dir + ": cannot create the directory: " + ec.message());
  }
}

RecordedTrials PrepareBatchDir(const std::string& dir, const SweepConfig& sweep,
                               const ojson& record, bool resume, int shard_index, int shard_count) {
  CreateOutDir(dir);
  if (resume && fs::exists(dir + "/sweep.json")) {
    CheckSameBatch(dir, record);
    return ReadRecordedTrials(dir, sweep, record["shard"].get<std::string>(), shard_index,
                              shard_count);
  }
  StartBatch(dir, record, resume);
  return {};
}

void WriteCellRecords(const std::string& dir, const SweepConfig& sweep,
                      const std::vector<SweepCell>& cells) {
  for (const SweepCell& c : cells) {
    if (!c.resolve_error.empty()) continue;
    const std::string path = CellScenarioPath(dir, c);
    std::error_code ec;
    fs::create_directories(fs::path(path).parent_path(), ec);
    if (ec) throw UserError(path + ": cannot create its directory: " + ec.message());
    ScenarioConfig record = c.config;
    record.seed = DeriveSeed(sweep.seed, 0);
    WriteFileAtomic(path,
                    ScenarioToYaml(record, "Effective scenario of Monte Carlo cell variant " +
                                               c.variant_name + " x level " + c.level_name +
                                               " (every key resolved), with the seed of trial 0.\n"
                                               "Trial k: quadloop run --config " +
                                               path +
                                               " --seed <seed of its "
                                               "trials.jsonl line>"));
  }
}

void CheckMergeOut(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw UserError("merge: no batch directories given: allowed one or more");
  std::error_code ec;
  for (const std::string& d : dirs) {
    if (fs::exists(out_dir) && fs::exists(d) && fs::equivalent(d, out_dir, ec)) {
      throw UserError("merge: --out " + out_dir + " is also an input: allowed a new directory");
    }
  }
}

MergeInputs ReadMergeInputs(const std::vector<std::string>& dirs) {
  MergeInputs in;
  std::map<std::int64_t, std::string> from;
  for (size_t n = 0; n < dirs.size(); ++n) {
    const nlohmann::json s = ReadSweepJson(dirs[n]);
    if (n == 0) {
      in.sweep = s;
    } else if (s["sweep_hash"] != in.sweep["sweep_hash"]) {
      throw UserError("merge: " + dirs[n] + "/sweep.json: sweep_hash " + s["sweep_hash"].dump() +
                      " differs from " + in.sweep["sweep_hash"].dump() + " of " + dirs[0] +
                      ": allowed only batches of the same sweep (config, --trials, --set)");
    }
    in.shards.push_back(s.value("shard", "1/1"));
    for (nlohmann::json& t : ReadTrials(dirs[n])) {
      const std::int64_t i = t["index"].get<std::int64_t>();
      if (in.trials.count(i)) {
        throw UserError("merge: trial index " + std::to_string(i) + " is in both " + from[i] +
                        " and " + dirs[n] + ": allowed disjoint batches (shards)");
      }
      from[i] = dirs[n];
      in.trials[i] = std::move(t);
    }
  }
  return in;
}

void CreateMergeDir(const std::string& out_dir) {
  CreateOutDir(out_dir);
  if (fs::exists(out_dir + "/trials.jsonl") && fs::file_size(out_dir + "/trials.jsonl") > 0) {
    throw UserError("--out " + out_dir +
                    ": holds a batch already (trials.jsonl): allowed a new "
                    "directory");
  }
}

void WriteMergedBatch(const std::vector<std::string>& dirs, const MergeInputs& inputs,
                      const std::string& out_dir) {
  // Re-read in file order (ordered) for a faithful copy.
  ojson record = ojson::parse(ReadText(dirs[0] + "/sweep.json"));
  record["shard"] = "1/1";
  record["merged_from"] = dirs;
  record["merged_shards"] = inputs.shards;
  std::string text;
  for (const auto& [i, t] : inputs.trials) {
    (void)i;
    text += ojson(t).dump() + "\n";
  }
  WriteFileAtomic(out_dir + "/trials.jsonl", text);
  WriteFileAtomic(out_dir + "/sweep.json", record.dump(2) + "\n");
  // The cells' scenario records (the same in every shard of one sweep): from the first input
  // that has them (batches of earlier versions have none).
  for (const std::string& d : dirs) {
    if (!fs::is_directory(d + "/cells")) continue;
    std::error_code ec;
    fs::copy(d + "/cells", out_dir + "/cells",
             fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
    if (ec) throw UserError(out_dir + "/cells: cannot copy from " + d + ": " + ec.message());
    break;
  }
}

}  // namespace quadloop::sim

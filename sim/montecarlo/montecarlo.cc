#include "sim/montecarlo/montecarlo.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "sim/scenario/config.h"
#include "sim/scenario/config_archive.h"
#include "sim/scenario/errors.h"
#include "sim/loop/flight_io.h"
#include "sim/core/seed.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

constexpr const char* kFormat = "quadloop-montecarlo-1";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string Fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return Hex64(h);
}

// Rounds for compact, still deterministic, jsonl arrays (0.1 mm).
double Round4(double v) { return std::isfinite(v) ? std::round(v * 1e4) / 1e4 : v; }

ojson NumberOrNull(double v) { return std::isfinite(v) ? ojson(Round4(v)) : ojson(nullptr); }

double ToDouble(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : kNaN;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(path + ": cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}


// The resolved scenario JSON of a cell without its seed (set per trial).
std::string CellHash(const ScenarioConfig& config) {
  ojson j = ScenarioToJson(config);
  j.erase("seed");
  return Fnv1a(j.dump());
}

// sweep.json of a batch (everything that makes two batches the same experiment, plus the shard).
ojson SweepRecord(const SweepConfig& sweep, const std::string& sweep_source,
                  const std::vector<SweepCell>& cells, const std::vector<std::string>& cli_sets) {
  ojson j;
  j["format"] = kFormat;
  j["sweep_source"] = sweep_source;
  j["sweep"] = SweepToJson(sweep);
  j["cli_sets"] = cli_sets;
  const std::string base_path = ResolveDataPath(sweep.scenario, "scenario");
  j["base_scenario"] = base_path;
  j["base_scenario_hash"] = CellHash(LoadScenario(base_path));
  j["total_trials"] = TotalTrials(sweep);
  std::string all = j["sweep"].dump() + j["cli_sets"].dump() + j["base_scenario_hash"].dump();
  ojson cj = ojson::array();
  for (const SweepCell& c : cells) {
    ojson e;
    e["variant"] = c.variant_name;
    e["level"] = c.level_name;
    e["config_hash"] = c.config_hash;
    e["config"] = ScenarioToJson(c.config);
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

// Writes one line with a single write(2) on an O_APPEND descriptor.
class LineAppender {
 public:
  explicit LineAppender(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw UserError(path + ": cannot open for appending");
  }
  ~LineAppender() {
    if (fd_ >= 0) ::close(fd_);
  }
  LineAppender(const LineAppender&) = delete;
  LineAppender& operator=(const LineAppender&) = delete;
  void Append(const std::string& line) {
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

 private:
  std::string path_;
  int fd_ = -1;
};

// Complete lines of trials.jsonl; a truncated (no newline) or unparsable last line is dropped
// and, if `repair`, cut from the file.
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
    const std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    nlohmann::json j;
    bool ok = nl != std::string::npos;
    if (ok && !line.empty()) {
      try {
        j = nlohmann::json::parse(line);
        ok = j.is_object() && j.contains("index");
      } catch (const nlohmann::json::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      if (!last) {
        throw UserError(path + ":" + std::to_string(line_no) +
                        ": not a trial record (only the last line may be truncated)");
      }
      break;
    }
    if (!line.empty()) out.push_back(std::move(j));
    good_end = nl + 1;
    pos = nl + 1;
  }
  if (repair && good_end < text.size()) fs::resize_file(path, good_end);
  return out;
}

std::string Fmt(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string Duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  }
  return buf;
}

// Serialises construction of flights: MuJoCo's XML loader is not documented as thread-safe in
// 2.2.2; construction takes milliseconds of a flight's seconds, so this costs nothing.
std::mutex& ConstructionMutex() {
  static std::mutex m;
  return m;
}

// cells/<variant>/<level>/scenario.yaml of every cell whose scenario resolved.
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
    WriteFileAtomic(path, ScenarioToYaml(
        record, "Effective scenario of Monte Carlo cell variant " + c.variant_name + " x level " +
                    c.level_name + " (every key resolved), with the seed of trial 0.\n"
                    "Trial k: quadloop run --config " + path + " --seed <seed of its "
                    "trials.jsonl line>"));
  }
}

}  // namespace



SweepConfig LoadSweep(const std::string& path, const std::vector<std::string>& sets) {
  if (fs::is_directory(path)) throw ConfigError(path + ": is a directory, expected a sweep YAML");
  return LoadConfigStruct<SweepConfig>(path, sets);
}

ojson SweepToJson(const SweepConfig& sweep) { return ToJson(sweep); }

std::pair<int, int> ParseShard(const std::string& text) {
  const auto bad = [&]() {
    return UserError("--shard " + text + ": allowed K/N with integers 1 <= K <= N, e.g. 2/8");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() < 10 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(a) || !digits(b)) throw bad();
  const int k = std::stoi(a), n = std::stoi(b);
  if (n < 1 || k < 1 || k > n) throw bad();
  return {k, n};
}

std::vector<SweepCell> ResolveCells(const SweepConfig& sweep,
                                    const std::vector<std::string>& cli_sets) {
  const std::string base = ResolveDataPath(sweep.scenario, "scenario");
  std::vector<SweepCell> cells;
  for (size_t v = 0; v < sweep.variants.size(); ++v) {
    for (size_t l = 0; l < sweep.levels.size(); ++l) {
      SweepCell c;
      c.variant = static_cast<int>(v);
      c.level = static_cast<int>(l);
      c.variant_name = sweep.variants[v].name;
      c.level_name = sweep.levels[l].name;
      std::vector<std::string> sets = sweep.sets;
      sets.insert(sets.end(), sweep.variants[v].sets.begin(), sweep.variants[v].sets.end());
      sets.insert(sets.end(), sweep.levels[l].sets.begin(), sweep.levels[l].sets.end());
      sets.insert(sets.end(), cli_sets.begin(), cli_sets.end());
      try {
        c.config = LoadScenario(base, sets);
      } catch (const ConfigError& e) {
        throw ConfigError("sweep cell variant " + c.variant_name + " x level " + c.level_name +
                          ": " + e.what());
      }
      c.config_hash = CellHash(c.config);
      // The record is the effective scenario; a world that does not load fails its trials.
      try {
        c.config = ResolveScenario(c.config);
      } catch (const UserError& e) {
        c.resolve_error = e.what();
      }
      cells.push_back(std::move(c));
    }
  }
  return cells;
}

std::int64_t TotalTrials(const SweepConfig& sweep) {
  return static_cast<std::int64_t>(sweep.variants.size()) *
         static_cast<std::int64_t>(sweep.levels.size()) * sweep.trials;
}

TrialId TrialOf(const SweepConfig& sweep, std::int64_t index) {
  TrialId id;
  id.index = index;
  const std::int64_t n = sweep.trials;
  const std::int64_t levels = static_cast<std::int64_t>(sweep.levels.size());
  id.trial = static_cast<int>(index % n);
  id.level = static_cast<int>((index / n) % levels);
  id.variant = static_cast<int>(index / (n * levels));
  // Common random numbers: the seed depends on k alone, not on the variant or level.
  id.seed = DeriveSeed(sweep.seed, static_cast<std::uint64_t>(id.trial));
  return id;
}

std::string CellScenarioPath(const std::string& dir, const SweepCell& cell) {
  return dir + "/cells/" + cell.variant_name + "/" + cell.level_name + "/scenario.yaml";
}

ojson RunTrial(const SweepConfig& sweep, const SweepCell& cell, const TrialId& id) {
  ojson j;
  j["index"] = id.index;
  j["variant"] = cell.variant_name;
  j["level"] = cell.level_name;
  j["trial"] = id.trial;
  j["seed"] = id.seed;
  TrialTrace trace;
  trace.tracking_max_m.assign(kFunnelBins, kNaN);
  trace.ref_clearance_min_m.assign(kFunnelBins, kNaN);
  Eigen::Vector2d last_xy(kNaN, kNaN);
  try {
    ScenarioConfig config = cell.config;
    config.seed = id.seed;
    std::unique_ptr<ClosedLoop> loop;
    {
      std::lock_guard<std::mutex> lock(ConstructionMutex());
      loop = std::make_unique<ClosedLoop>(config);
    }
    // Progress s along the straight line start -> goal (the world's numerics unless given).
    const Eigen::Vector3d s0 = loop->simulator().mission_start();
    const Eigen::Vector3d route = loop->simulator().mission_goal() - s0;
    const double route2 = std::max(route.head<2>().squaredNorm(), 1e-12);
    double next_sample_t = 0.0;
    const FlightSummary s = loop->Run([&](const LogRow& r) {
      const Eigen::Vector2d p = r.state.p_W.head<2>();
      const double progress =
          std::clamp((p - s0.head<2>()).dot(route.head<2>()) / route2, 0.0, 1.0);
      const int bin = std::min(kFunnelBins - 1, static_cast<int>(progress * kFunnelBins));
      double& te = trace.tracking_max_m[bin];
      if (!(te >= r.tracking_error_m)) te = r.tracking_error_m;
      double& rc = trace.ref_clearance_min_m[bin];
      if (!(rc <= r.ref_clearance_m)) rc = r.ref_clearance_m;
      if (r.t >= next_sample_t) {
        trace.path_xy.push_back({p.x(), p.y()});
        next_sample_t += sweep.path_sample_s;
        while (next_sample_t <= r.t) next_sample_t += sweep.path_sample_s;
      }
      last_xy = p;
    });
    const ojson summary = SummaryToJson(s);
    for (auto it = summary.begin(); it != summary.end(); ++it) j[it.key()] = it.value();
    j["seed"] = id.seed;
    j["time_to_goal_s"] = s.outcome == Outcome::kGoal ? ojson(s.sim_time_s) : ojson(nullptr);
  } catch (const std::exception& e) {
    j["outcome"] = "error";
    j["outcome_detail"] = e.what();
    j["error"] = e.what();
  }
  if (std::isfinite(last_xy.x())) {
    if (trace.path_xy.empty() || trace.path_xy.back()[0] != last_xy.x() ||
        trace.path_xy.back()[1] != last_xy.y()) {
      trace.path_xy.push_back({last_xy.x(), last_xy.y()});
    }
    j["final_xy"] = {Round4(last_xy.x()), Round4(last_xy.y())};
  } else {
    j["final_xy"] = nullptr;
  }
  ojson te = ojson::array(), rc = ojson::array(), path = ojson::array();
  for (int b = 0; b < kFunnelBins; ++b) {
    te.push_back(NumberOrNull(trace.tracking_max_m[b]));
    rc.push_back(NumberOrNull(trace.ref_clearance_min_m[b]));
  }
  for (const auto& xy : trace.path_xy) {
    path.push_back({std::round(xy[0] * 1e3) / 1e3, std::round(xy[1] * 1e3) / 1e3});
  }
  j["funnel_tracking_max_m"] = std::move(te);
  j["funnel_ref_clearance_min_m"] = std::move(rc);
  j["path_xy"] = std::move(path);
  return j;
}

std::vector<nlohmann::json> ReadTrials(const std::string& dir) {
  return ReadTrialsFile(dir + "/trials.jsonl", false);
}

MonteCarloStats RunMonteCarlo(const SweepConfig& sweep_in, const std::string& sweep_source,
                              const MonteCarloOptions& options) {
  SweepConfig sweep = sweep_in;
  try {
    sweep.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(sweep_source + ": " + e.what());
  }
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count) {
    throw UserError("--shard " + std::to_string(options.shard_index) + "/" +
                    std::to_string(options.shard_count) + ": allowed K/N with 1 <= K <= N");
  }
  if (options.jobs < 0) {
    throw UserError("--jobs " + std::to_string(options.jobs) + ": allowed >= 1 (0: all cores)");
  }
  const std::vector<SweepCell> cells = ResolveCells(sweep, options.sets);
  ojson record = SweepRecord(sweep, sweep_source, cells, options.sets);
  const std::string shard =
      std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count);
  record["shard"] = shard;

  const std::string& dir = options.out_dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    throw UserError("--out " + dir + ": cannot create the directory: " + ec.message());
  }
  const std::string trials_path = dir + "/trials.jsonl";
  const std::string sweep_path = dir + "/sweep.json";
  std::set<std::int64_t> done;
  std::int64_t done_crashes = 0;
  if (options.resume && fs::exists(sweep_path)) {
    const nlohmann::json old = ReadSweepJson(dir);
    if (old["sweep_hash"].get<std::string>() != record["sweep_hash"].get<std::string>()) {
      throw UserError(sweep_path + ": sweep_hash " + old["sweep_hash"].dump() + " differs from " +
                      record["sweep_hash"].dump() +
                      " of this sweep (config, --trials or --set changed): allowed --resume "
                      "only with the same sweep; use another --out");
    }
    if (old.value("shard", "1/1") != shard) {
      throw UserError(sweep_path + ": shard " + old.value("shard", "1/1") + " differs from --shard " +
                      shard + ": allowed --resume only of the same shard");
    }
    for (const nlohmann::json& t : ReadTrialsFile(trials_path, true)) {
      const std::int64_t i = t["index"].get<std::int64_t>();
      if (i < 0 || i >= TotalTrials(sweep) || i % options.shard_count != options.shard_index - 1) {
        throw UserError(trials_path + ": trial index " + std::to_string(i) +
                        " is not part of shard " + shard + " of this sweep");
      }
      const TrialId id = TrialOf(sweep, i);
      if (t.value("variant", "") != sweep.variants[id.variant].name ||
          t.value("level", "") != sweep.levels[id.level].name || t.value("trial", -1) != id.trial) {
        throw UserError(trials_path + ": trial index " + std::to_string(i) +
                        ": variant/level/trial do not match the sweep's enumeration");
      }
      if (!done.insert(i).second) {
        throw UserError(trials_path + ": trial index " + std::to_string(i) + " recorded twice");
      }
      if (t.value("outcome", "") == "crash") ++done_crashes;
    }
  } else {
    if (options.resume && fs::exists(trials_path) && fs::file_size(trials_path) > 0) {
      throw UserError(trials_path + ": exists without sweep.json: cannot resume it");
    }
    if (!options.resume && fs::exists(trials_path) && fs::file_size(trials_path) > 0) {
      throw UserError("--out " + dir + ": holds a batch already (trials.jsonl): allowed --resume "
                      "to continue it, or another --out");
    }
    std::ofstream(trials_path, std::ios::trunc);  // empty
    WriteFileAtomic(sweep_path, record.dump(2) + "\n");
  }
  WriteCellRecords(dir, sweep, cells);

  std::vector<std::int64_t> pending;
  MonteCarloStats stats;
  for (std::int64_t i = options.shard_index - 1; i < TotalTrials(sweep); i += options.shard_count) {
    ++stats.total;
    if (!done.count(i)) pending.push_back(i);
  }
  stats.skipped = stats.total - static_cast<std::int64_t>(pending.size());
  std::int64_t to_run = static_cast<std::int64_t>(pending.size());
  if (options.max_new_trials >= 0) to_run = std::min(to_run, options.max_new_trials);

  int jobs = options.jobs > 0 ? options.jobs
                              : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  jobs = static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(jobs, to_run)));

  LineAppender appender(trials_path);
  std::mutex mutex;  // guards the appender and the counters below
  std::condition_variable cv;
  std::atomic<std::int64_t> next{0};
  std::int64_t finished = 0, crashes = 0, errors = 0;
  int workers_left = jobs;
  std::string first_write_error;
  const auto t0 = std::chrono::steady_clock::now();

  auto worker = [&]() {
    while (true) {
      if (options.cancel && options.cancel->load()) break;
      const std::int64_t k = next.fetch_add(1);
      if (k >= to_run) break;
      const TrialId id = TrialOf(sweep, pending[static_cast<size_t>(k)]);
      const SweepCell& cell = cells[static_cast<size_t>(id.variant) * sweep.levels.size() +
                                    static_cast<size_t>(id.level)];
      const ojson line = RunTrial(sweep, cell, id);
      const std::string text = line.dump() + "\n";
      std::lock_guard<std::mutex> lock(mutex);
      try {
        appender.Append(text);
      } catch (const std::exception& e) {
        if (first_write_error.empty()) first_write_error = e.what();
      }
      ++finished;
      const std::string outcome = line["outcome"].get<std::string>();
      crashes += outcome == "crash";
      errors += outcome == "error";
      cv.notify_all();
    }
    std::lock_guard<std::mutex> lock(mutex);
    --workers_left;
    cv.notify_all();
  };

  std::vector<std::thread> threads;
  for (int w = 0; w < jobs && to_run > 0; ++w) threads.emplace_back(worker);
  if (to_run <= 0) workers_left = 0;
  {
    std::unique_lock<std::mutex> lock(mutex);
    std::int64_t shown = -1;
    while (workers_left > 0) {
      cv.wait_for(lock, std::chrono::milliseconds(250));
      if (!options.progress || finished == shown) continue;
      shown = finished;
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::int64_t all_done = stats.skipped + finished;
      const double rate = finished > 0 ? el / static_cast<double>(finished) : kNaN;
      const double eta = rate * static_cast<double>(to_run - finished);
      const double crash_pct =
          all_done > 0 ? 100.0 * static_cast<double>(done_crashes + crashes) / all_done : 0.0;
      std::fprintf(stderr, "\r[montecarlo] %lld/%lld trials  crash %.1f%%  errors %lld  ETA %s   ",
                   static_cast<long long>(all_done), static_cast<long long>(stats.total),
                   crash_pct, static_cast<long long>(errors), Duration(eta).c_str());
      std::fflush(stderr);
    }
  }
  for (std::thread& t : threads) t.join();
  if (options.progress && to_run > 0) std::fprintf(stderr, "\n");
  stats.ran = finished;
  stats.crashes = crashes;
  stats.errors = errors;
  stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!first_write_error.empty()) throw UserError(first_write_error);
  WriteAggregates(dir);
  return stats;
}

std::int64_t MergeMonteCarlo(const std::vector<std::string>& dirs, const std::string& out_dir,
                             std::int64_t* missing) {
  if (dirs.empty()) throw UserError("merge: no batch directories given: allowed one or more");
  std::error_code ec;
  for (const std::string& d : dirs) {
    if (fs::exists(out_dir) && fs::exists(d) && fs::equivalent(d, out_dir, ec)) {
      throw UserError("merge: --out " + out_dir + " is also an input: allowed a new directory");
    }
  }
  nlohmann::json first;
  std::map<std::int64_t, nlohmann::json> trials;
  std::map<std::int64_t, std::string> from;
  std::vector<std::string> shards;
  for (size_t n = 0; n < dirs.size(); ++n) {
    const nlohmann::json s = ReadSweepJson(dirs[n]);
    if (n == 0) {
      first = s;
    } else if (s["sweep_hash"] != first["sweep_hash"]) {
      throw UserError("merge: " + dirs[n] + "/sweep.json: sweep_hash " + s["sweep_hash"].dump() +
                      " differs from " + first["sweep_hash"].dump() + " of " + dirs[0] +
                      ": allowed only batches of the same sweep (config, --trials, --set)");
    }
    shards.push_back(s.value("shard", "1/1"));
    for (nlohmann::json& t : ReadTrials(dirs[n])) {
      const std::int64_t i = t["index"].get<std::int64_t>();
      if (trials.count(i)) {
        throw UserError("merge: trial index " + std::to_string(i) + " is in both " + from[i] +
                        " and " + dirs[n] + ": allowed disjoint batches (shards)");
      }
      from[i] = dirs[n];
      trials[i] = std::move(t);
    }
  }
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) {
    throw UserError("--out " + out_dir + ": cannot create the directory: " + ec.message());
  }
  if (fs::exists(out_dir + "/trials.jsonl") && fs::file_size(out_dir + "/trials.jsonl") > 0) {
    throw UserError("--out " + out_dir + ": holds a batch already (trials.jsonl): allowed a new "
                    "directory");
  }
  nlohmann::ordered_json record = nlohmann::ordered_json::parse(first.dump());
  // Re-read in file order (ordered) for a faithful copy.
  record = nlohmann::ordered_json::parse(ReadText(dirs[0] + "/sweep.json"));
  record["shard"] = "1/1";
  record["merged_from"] = dirs;
  record["merged_shards"] = shards;
  std::string text;
  for (const auto& [i, t] : trials) {
    (void)i;
    text += nlohmann::ordered_json(t).dump() + "\n";
  }
  WriteFileAtomic(out_dir + "/trials.jsonl", text);
  WriteFileAtomic(out_dir + "/sweep.json", record.dump(2) + "\n");
  // The cells' scenario records (the same in every shard of one sweep): from the first input
  // that has them (batches of earlier versions have none).
  for (const std::string& d : dirs) {
    if (!fs::is_directory(d + "/cells")) continue;
    fs::copy(d + "/cells", out_dir + "/cells",
             fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
    if (ec) throw UserError(out_dir + "/cells: cannot copy from " + d + ": " + ec.message());
    break;
  }
  const std::int64_t total = first["total_trials"].get<std::int64_t>();
  if (missing) *missing = total - static_cast<std::int64_t>(trials.size());
  WriteAggregates(out_dir);
  return static_cast<std::int64_t>(trials.size());
}

std::pair<double, double> WilsonInterval(std::int64_t successes, std::int64_t n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  // Exact ends at k = 0 and k = n (the formula gives them up to rounding).
  return {successes <= 0 ? 0.0 : std::max(0.0, centre - half),
          successes >= n ? 1.0 : std::min(1.0, centre + half)};
}

double Quantile(std::vector<double> values, double q) {
  values.erase(std::remove_if(values.begin(), values.end(),
                              [](double v) { return !std::isfinite(v); }),
               values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

void WriteAggregates(const std::string& dir) {
  const nlohmann::json sweep = ReadSweepJson(dir);
  const std::vector<nlohmann::json> trials = ReadTrials(dir);
  struct Cell {
    std::string variant, level;
    std::int64_t n = 0, errors = 0, crashes = 0, goals = 0;
    std::map<std::string, std::int64_t> outcomes;
    std::vector<double> time_to_goal, rms, max_err, min_clear, funnel_bound;
    std::vector<std::vector<double>> bin_te, bin_rc;
  };
  std::vector<Cell> cells;
  std::map<std::pair<std::string, std::string>, size_t> at;
  for (const auto& c : sweep["cells"]) {
    Cell cell;
    cell.variant = c["variant"].get<std::string>();
    cell.level = c["level"].get<std::string>();
    cell.bin_te.resize(kFunnelBins);
    cell.bin_rc.resize(kFunnelBins);
    at[{cell.variant, cell.level}] = cells.size();
    cells.push_back(std::move(cell));
  }
  for (const nlohmann::json& t : trials) {
    const auto it = at.find({t.value("variant", ""), t.value("level", "")});
    if (it == at.end()) continue;
    Cell& c = cells[it->second];
    const std::string outcome = t.value("outcome", "");
    c.outcomes[outcome]++;
    if (outcome == "error") {
      ++c.errors;
      continue;
    }
    ++c.n;
    c.crashes += outcome == "crash";
    if (outcome == "goal") {
      ++c.goals;
      c.time_to_goal.push_back(ToDouble(t["sim_time_s"]));
    }
    c.rms.push_back(ToDouble(t["tracking_error_rms_m"]));
    c.max_err.push_back(ToDouble(t["tracking_error_max_m"]));
    c.min_clear.push_back(ToDouble(t["min_clearance_m"]));
    c.funnel_bound.push_back(ToDouble(t["funnel_bound_m"]));
    const auto& te = t["funnel_tracking_max_m"];
    const auto& rc = t["funnel_ref_clearance_min_m"];
    for (int b = 0; b < kFunnelBins && b < static_cast<int>(te.size()); ++b) {
      if (te[b].is_number()) c.bin_te[b].push_back(te[b].get<double>());
      if (b < static_cast<int>(rc.size()) && rc[b].is_number()) {
        c.bin_rc[b].push_back(rc[b].get<double>());
      }
    }
  }
  const auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    int n = 0;
    for (double x : v) {
      if (std::isfinite(x)) {
        s += x;
        ++n;
      }
    }
    return n ? s / n : kNaN;
  };
  const auto jnum = [](double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); };
  ojson summary;
  summary["sweep_hash"] = sweep["sweep_hash"];
  summary["trials_recorded"] = trials.size();
  summary["total_trials"] = sweep["total_trials"];
  summary["definitions"] = {
      {"crash_rate", "crashes / trials with a flight outcome (errors excluded); Wilson 95 % "
                     "score interval, no continuity correction"},
      {"time_to_goal_mean_s", "mean sim time of the trials that reached the goal"},
      {"tracking_rms_mean_m", "mean over trials of each trial's tracking-error RMS"},
      {"tracking_max_p95_m", "95th percentile over trials of each trial's maximum tracking error"},
      {"min_clearance", "distribution over trials of each trial's minimum clearance (vehicle "
                        "centre to obstacle surface); quantiles by linear interpolation (type 7)"}};
  ojson jcells = ojson::array();
  std::string csv =
      "variant,level,trials,errors,crashes,crash_rate,crash_rate_lo95,crash_rate_hi95,goals,"
      "goal_rate,goal_rate_lo95,goal_rate_hi95,time_to_goal_mean_s,tracking_rms_mean_m,"
      "tracking_max_p95_m,min_clearance_min_m,min_clearance_p5_m,min_clearance_p50_m,"
      "min_clearance_p95_m,funnel_bound_m,outcomes\n";
  std::string fcsv =
      "variant,level,bin,s_lo,s_hi,trials,tracking_p50_m,tracking_p90_m,tracking_p95_m,"
      "tracking_p99_m,ref_clearance_mean_m,ref_clearance_min_m,funnel_bound_m\n";
  for (const Cell& c : cells) {
    const double n = static_cast<double>(c.n);
    const auto crash_ci = WilsonInterval(c.crashes, c.n);
    const auto goal_ci = WilsonInterval(c.goals, c.n);
    const double crash_rate = c.n ? c.crashes / n : kNaN;
    const double goal_rate = c.n ? c.goals / n : kNaN;
    double bound = kNaN;
    for (double b : c.funnel_bound) {
      if (std::isfinite(b)) bound = std::isfinite(bound) ? std::max(bound, b) : b;
    }
    ojson j;
    j["variant"] = c.variant;
    j["level"] = c.level;
    j["trials"] = c.n;
    j["errors"] = c.errors;
    j["crashes"] = c.crashes;
    j["crash_rate"] = jnum(crash_rate);
    j["crash_rate_ci95"] = {crash_ci.first, crash_ci.second};
    j["goals"] = c.goals;
    j["goal_rate"] = jnum(goal_rate);
    j["goal_rate_ci95"] = {goal_ci.first, goal_ci.second};
    j["time_to_goal_mean_s"] = jnum(mean(c.time_to_goal));
    j["tracking_rms_mean_m"] = jnum(mean(c.rms));
    j["tracking_max_p95_m"] = jnum(Quantile(c.max_err, 0.95));
    j["min_clearance_m"] = {{"min", jnum(Quantile(c.min_clear, 0.0))},
                            {"p5", jnum(Quantile(c.min_clear, 0.05))},
                            {"p50", jnum(Quantile(c.min_clear, 0.5))},
                            {"p95", jnum(Quantile(c.min_clear, 0.95))}};
    j["funnel_bound_m"] = jnum(bound);
    j["outcomes"] = c.outcomes;
    std::string outcomes;
    for (const auto& [k, v] : c.outcomes) {
      outcomes += (outcomes.empty() ? "" : " ") + k + "=" + std::to_string(v);
    }
    csv += c.variant + "," + c.level + "," + std::to_string(c.n) + "," +
           std::to_string(c.errors) + "," + std::to_string(c.crashes) + "," + Fmt(crash_rate) +
           "," + Fmt(crash_ci.first) + "," + Fmt(crash_ci.second) + "," + std::to_string(c.goals) +
           "," + Fmt(goal_rate) + "," + Fmt(goal_ci.first) + "," + Fmt(goal_ci.second) + "," +
           Fmt(mean(c.time_to_goal)) + "," + Fmt(mean(c.rms)) + "," +
           Fmt(Quantile(c.max_err, 0.95)) + "," + Fmt(Quantile(c.min_clear, 0.0)) + "," +
           Fmt(Quantile(c.min_clear, 0.05)) + "," + Fmt(Quantile(c.min_clear, 0.5)) + "," +
           Fmt(Quantile(c.min_clear, 0.95)) + "," + Fmt(bound) + "," + outcomes + "\n";
    for (int b = 0; b < kFunnelBins; ++b) {
      double rc_min = kNaN;
      for (double v : c.bin_rc[b]) rc_min = std::isfinite(rc_min) ? std::min(rc_min, v) : v;
      fcsv += c.variant + "," + c.level + "," + std::to_string(b) + "," +
              Fmt(static_cast<double>(b) / kFunnelBins) + "," +
              Fmt(static_cast<double>(b + 1) / kFunnelBins) + "," +
              std::to_string(c.bin_te[b].size()) + "," + Fmt(Quantile(c.bin_te[b], 0.5)) + "," +
              Fmt(Quantile(c.bin_te[b], 0.9)) + "," + Fmt(Quantile(c.bin_te[b], 0.95)) + "," +
              Fmt(Quantile(c.bin_te[b], 0.99)) + "," + Fmt(mean(c.bin_rc[b])) + "," +
              Fmt(rc_min) + "," + Fmt(bound) + "\n";
    }
    jcells.push_back(std::move(j));
  }
  summary["cells"] = std::move(jcells);
  WriteFileAtomic(dir + "/summary.json", summary.dump(2) + "\n");
  WriteFileAtomic(dir + "/summary.csv", csv);
  WriteFileAtomic(dir + "/funnels.csv", fcsv);
}

bool PlotMonteCarlo(const std::string& dir) {
  const std::string script = std::string(QUADLOOP_SOURCE_DIR) + "/tools/plot_montecarlo.py";
  const auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  const std::string cmd = "/usr/bin/python3 " + quote(script) + " " + quote(dir);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::fprintf(stderr, "quadloop: warning: plotting failed (%s, status %d); the results in %s "
                 "are complete\n", cmd.c_str(), rc, dir.c_str());
    return false;
  }
  return true;
}

}  // namespace quadloop::sim

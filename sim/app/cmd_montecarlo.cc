// quadloop montecarlo / merge / plot / bench montecarlo: batches of seeded closed-loop flights
// over a sweep of planner variants x disturbance levels (sim/montecarlo.h).
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "sim/app/commands.h"
#include "sim/loop/flight_io.h"
#include "sim/montecarlo/montecarlo.h"
#include "sim/render/flight_video.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"

namespace quadloop::app {

namespace {

namespace fs = std::filesystem;

struct MonteCarloCliOptions {
  std::string config;
  int trials = 0;  // 0: the sweep's
  int jobs = 0;    // 0: all cores
  std::string out = "out/montecarlo";
  bool resume = false;
  std::string shard = "1/1";
  std::vector<std::string> sets;
  bool no_plot = false;
  bool quiet = false;
  std::int64_t stop_after = -1;
  int videos = 0;             // first K trials of each (variant, level) cell
  bool crash_videos = false;  // also every crash recorded in --out
};

// Renders chosen trials again, one after another in this thread: flights are deterministic and
// rendering does not change them, so a re-flown trial is the recorded one (checked: outcome and
// sim time must match the trials.jsonl line).
void RenderTrialVideos(const sim::SweepConfig& sweep, const std::vector<std::string>& sets,
                       const std::string& out_dir, int first_k, bool crashes) {
  const std::vector<sim::SweepCell> cells = sim::ResolveCells(sweep, sets);
  const std::vector<nlohmann::json> trials = sim::ReadTrials(out_dir);
  const std::string dir = out_dir + "/videos";
  std::filesystem::create_directories(dir);
  int rendered = 0;
  for (const nlohmann::json& t : trials) {
    if (!t.contains("index") || !t.contains("outcome")) continue;
    const sim::TrialId id = sim::TrialOf(sweep, t["index"].get<std::int64_t>());
    const sim::TrialOutcome recorded = sim::TrialOutcomeOf(t);
    const bool crashed = recorded.Is(sim::Outcome::kCrash);
    if (!(id.trial < first_k || (crashes && crashed))) continue;
    const sim::SweepCell& cell = cells[id.variant * sweep.levels.size() + id.level];
    sim::ScenarioConfig config = cell.config;
    config.seed = id.seed;
    const std::string name = cell.variant_name + "_" + cell.level_name + "_" +
                             std::to_string(id.trial) + (crashed ? "_crash" : "") + ".mp4";
    sim::ClosedLoop loop(config);
    sim::FlightVideo video(loop, config.render, dir + "/" + name, "");
    loop.on_step = [&video](const sim::ClosedLoop& l) { video.OnStep(l); };
    const sim::FlightSummary s = loop.Run();
    video.Close();
    ++rendered;
    const bool same = recorded.Is(s.outcome) &&
                      (!t.contains("sim_time_s") || t["sim_time_s"].get<double>() == s.sim_time_s);
    std::fprintf(stderr, "video %d: %s/%s (%s%s)\n", rendered, dir.c_str(), name.c_str(),
                 sim::ToString(s.outcome), same ? "" : ", DIFFERS from the recorded trial");
  }
}

std::string DefaultSweepPath() {
  return std::string(QUADLOOP_SOURCE_DIR) + "/config/montecarlo_corridor.yaml";
}

sim::SweepConfig LoadSweepWithTrials(const std::string& path, int trials) {
  std::vector<std::string> sweep_sets;
  if (trials != 0) {
    if (trials < 1) {
      throw sim::UserError("--trials " + std::to_string(trials) + ": allowed an integer >= 1");
    }
    sweep_sets.push_back("trials=" + std::to_string(trials));
  }
  return sim::LoadSweep(path, sweep_sets);
}

// Planning time per cell over every re-plan (thesis Table 4.2 layout: average, standard deviation,
// maximum, in ms), from timing.json: measured on this machine, not a result of the flights.
void PrintTiming(const std::string& dir) {
  std::ifstream in(dir + "/timing.json");
  if (!in) return;
  const nlohmann::json t = nlohmann::json::parse(in);
  const auto num = [](const nlohmann::json& j) {
    return j.is_number() ? j.get<double>() : std::nan("");
  };
  std::printf("\nplanning time per re-plan (wall ms on this machine, timing.csv):\n");
  std::printf("%-24s %-10s %8s %9s %9s %9s %9s %7s\n", "variant", "level", "replans", "avg_ms",
              "std_ms", "max_ms", "overruns", "rtf");
  for (const auto& c : t["cells"]) {
    std::printf("%-24s %-10s %8lld %9.2f %9.2f %9.2f %9lld %7.1f\n",
                c["variant"].get<std::string>().c_str(), c["level"].get<std::string>().c_str(),
                c["replans"].get<long long>(), num(c["planning_ms_mean"]),
                num(c["planning_ms_std"]), num(c["planning_ms_max"]),
                c["deadline_overruns"].get<long long>(), num(c["real_time_factor_mean"]));
  }
}

// A table of the aggregates on stdout.
void PrintSummary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  // Crashes by cause: counts of fallback, reference_unsafe, overpowered, tracking.
  std::printf("%-24s %-10s %6s %8s %17s %7s %8s %9s %9s   %s\n", "variant", "level", "trials",
              "crash", "crash 95% CI", "goal", "t_goal_s", "te_rms_m", "clr_p5_m",
              "crashes: fallback ref_unsafe overpowered tracking");
  const auto num = [](const nlohmann::json& j) {
    return j.is_number() ? j.get<double>() : std::nan("");
  };
  for (const auto& c : s["cells"]) {
    std::printf("%-24s %-10s %6lld %8.3f   [%5.3f, %5.3f] %7.3f %8.2f %9.3f %9.3f",
                c["variant"].get<std::string>().c_str(), c["level"].get<std::string>().c_str(),
                c["trials"].get<long long>(), num(c["crash_rate"]),
                c["crash_rate_ci95"][0].get<double>(), c["crash_rate_ci95"][1].get<double>(),
                num(c["goal_rate"]), num(c["time_to_goal_mean_s"]), num(c["tracking_rms_mean_m"]),
                num(c["min_clearance_m"]["p5"]));
    std::printf("   %8s %8lld %10lld %11lld %8lld\n", "", c.value("crash_fallback", 0LL),
                c.value("crash_reference_unsafe", 0LL), c.value("crash_overpowered", 0LL),
                c.value("crash_tracking", 0LL));
  }
  PrintTiming(dir);
  // Paired crashes (trial k against trial k), the primary comparison first.
  if (!s.contains("pairs") || s["pairs"].empty()) return;
  std::printf("\npaired crashes (same seed k; exact McNemar p; pairs needed for 80 %% power):\n");
  std::printf("%-10s %-24s %-24s %6s %8s %8s %7s %7s %9s %9s\n", "level", "a", "b", "pairs",
              "crash_a", "crash_b", "only_a", "only_b", "p", "n_needed");
  for (const auto& p : s["pairs"]) {
    const double needed = num(p["pairs_needed_80pct"]);
    std::printf(
        "%-10s %-24s %-24s %6lld %8lld %8lld %7lld %7lld %9.4g %9s%s\n",
        p["level"].get<std::string>().c_str(), p["a"].get<std::string>().c_str(),
        p["b"].get<std::string>().c_str(), p["pairs"].get<long long>(),
        p["crashes_a"].get<long long>(), p["crashes_b"].get<long long>(),
        p["only_a_crashed"].get<long long>(), p["only_b_crashed"].get<long long>(),
        p["mcnemar_exact_p"].get<double>(),
        std::isfinite(needed) ? std::to_string(static_cast<long long>(needed)).c_str() : "-",
        p.value("primary", false) ? "   (primary)" : "");
  }
}

}  // namespace

void RegisterMonteCarloCommand(CLI::App& app) {
  auto opts = std::make_shared<MonteCarloCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "montecarlo",
      "Fly a sweep (planner variants x wind levels x N seeded trials) in parallel; write "
      "trials.jsonl, sweep.json, summary.json/.csv, funnels.csv and plots to --out");
  cmd->add_option("--config", opts->config,
                  "Sweep YAML (default: config/montecarlo_corridor.yaml of the source tree)");
  cmd->add_option("--trials", opts->trials,
                  "Trials per (variant, level) cell, overrides the "
                  "sweep's `trials`");
  cmd->add_option("--jobs,-j", opts->jobs, "Worker threads (default 0: all cores)")
      ->capture_default_str();
  cmd->add_option("--out", opts->out, "Output directory (created)")->capture_default_str();
  cmd->add_flag("--resume", opts->resume,
                "Continue the batch in --out: skip recorded trials (refused if the sweep differs)");
  cmd->add_option("--shard", opts->shard,
                  "Run only the K-th of N disjoint slices (trial index mod N == K-1), e.g. 2/8")
      ->capture_default_str();
  cmd->add_option("--set", opts->sets,
                  "Override a scenario key for every trial (applied after the sweep's own "
                  "overrides), value read as YAML: --set wind.mean=[0,2,0] (repeatable)")
      ->take_all();
  cmd->add_flag("--no-plot", opts->no_plot, "Do not run tools/plot_montecarlo.py at the end");
  cmd->add_flag("--quiet", opts->quiet, "No progress bar on stderr");
  cmd->add_option("--videos", opts->videos,
                  "Afterwards, render the first K trials of each (variant, level) cell into "
                  "--out/videos (re-flown, render.* keys apply)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--crash-videos", opts->crash_videos,
                "Afterwards, also render every recorded crash into --out/videos");
  cmd->add_option("--stop-after", opts->stop_after,
                  "Start at most this many new trials, then stop as if killed (for tests of "
                  "--resume)");
  cmd->callback([opts] {
    const std::string path = opts->config.empty() ? DefaultSweepPath() : opts->config;
    const sim::SweepConfig sweep = LoadSweepWithTrials(path, opts->trials);
    const auto [k, n] = sim::ParseShard(opts->shard);
    if (opts->jobs < 0) {
      throw sim::UserError("--jobs " + std::to_string(opts->jobs) +
                           ": allowed an integer >= 1, or 0 for all cores");
    }
    sim::MonteCarloOptions mc;
    mc.out_dir = opts->out;
    mc.jobs = opts->jobs;
    mc.resume = opts->resume;
    mc.shard_index = k;
    mc.shard_count = n;
    mc.sets = opts->sets;
    mc.progress = !opts->quiet;
    mc.max_new_trials = opts->stop_after;
    const sim::MonteCarloStats st = sim::RunMonteCarlo(sweep, path, mc);
    std::printf(
        "montecarlo: shard %d/%d: %lld trials, %lld already recorded, %lld flown in %.1f s "
        "(%lld crashes, %lld errors) -> %s\n",
        k, n, static_cast<long long>(st.total), static_cast<long long>(st.skipped),
        static_cast<long long>(st.ran), st.wall_s, static_cast<long long>(st.crashes),
        static_cast<long long>(st.errors), opts->out.c_str());
    PrintSummary(opts->out);
    if (!opts->no_plot) sim::PlotMonteCarlo(opts->out);
    if (opts->videos > 0 || opts->crash_videos) {
      RenderTrialVideos(sweep, opts->sets, opts->out, opts->videos, opts->crash_videos);
    }
  });
}

void RegisterMergeCommand(CLI::App& app) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto no_plot = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Combine montecarlo batch directories (e.g. shards) into one; refuses mismatched "
      "sweeps and duplicate trials");
  cmd->add_option("dirs", *dirs, "Batch directories to merge")->required();
  cmd->add_option("--out", *out, "Output directory (created; must not hold a batch)")->required();
  cmd->add_flag("--no-plot", *no_plot, "Do not run tools/plot_montecarlo.py at the end");
  cmd->callback([dirs, out, no_plot] {
    std::int64_t missing = 0;
    const std::int64_t n = sim::MergeMonteCarlo(*dirs, *out, &missing);
    std::printf("merge: %lld trials from %zu directories -> %s\n", static_cast<long long>(n),
                dirs->size(), out->c_str());
    if (missing > 0) {
      std::fprintf(stderr,
                   "quadloop: warning: merge: %lld trials of the sweep are missing (not "
                   "all shards given, or some unfinished); `quadloop montecarlo --resume --out %s` "
                   "flies them\n",
                   static_cast<long long>(missing), out->c_str());
    }
    PrintSummary(*out);
    if (!*no_plot) sim::PlotMonteCarlo(*out);
  });
}

void RegisterPlotCommand(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Plot a montecarlo batch directory: montecarlo_paths.png, montecarlo_funnels.png, "
      "montecarlo_crash_rate.png");
  cmd->add_option("dir", *dir, "Batch directory (with sweep.json, trials.jsonl)")->required();
  cmd->callback([dir] {
    if (!fs::is_regular_file(*dir + "/sweep.json")) {
      throw sim::UserError(*dir + ": no sweep.json: allowed a montecarlo batch directory");
    }
    // Aggregates first, so plots always match trials.jsonl.
    sim::WriteAggregates(*dir);
    if (!sim::PlotMonteCarlo(*dir)) throw CLI::RuntimeError(1);
  });
}

namespace {

// CPU seconds (user + system) of this process so far, all threads.
double ProcessCpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  const auto s = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return s(u.ru_utime) + s(u.ru_stime);
}

// The 1, 5 and 15 minute load averages of the machine (/proc/loadavg), or empty.
nlohmann::ordered_json LoadAverage() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(in >> a >> b >> c)) return nlohmann::ordered_json::array();
  return {a, b, c};
}

}  // namespace

void RegisterBenchMonteCarloCommand(CLI::App& bench) {
  auto trials = std::make_shared<int>(2);
  auto config = std::make_shared<std::string>();
  CLI::App* cmd = bench.add_subcommand(
      "montecarlo",
      "Throughput of the Monte Carlo worker pool: the same small batch with 1 and "
      "2 jobs; prints JSON with trials/s, flights per core-second and per CPU-second, the "
      "ratios and the machine's load average");
  cmd->add_option("--trials", *trials, "Trials per cell of the batch")->capture_default_str();
  cmd->add_option("--config", *config,
                  "Sweep YAML (default: config/montecarlo_ci.yaml of the source tree)");
  cmd->callback([trials, config] {
    const std::string path =
        config->empty() ? std::string(QUADLOOP_SOURCE_DIR) + "/config/montecarlo_ci.yaml" : *config;
    if (*trials < 1) throw sim::UserError("--trials " + std::to_string(*trials) + ": allowed >= 1");
    const sim::SweepConfig sweep = LoadSweepWithTrials(path, *trials);
    const fs::path base =
        fs::temp_directory_path() / ("quadloop_bench_montecarlo_" + std::to_string(::getpid()));
    fs::remove_all(base);
    nlohmann::ordered_json out;
    out["benchmark"] = "montecarlo";
    out["sweep"] = path;
    out["trials"] = sim::TotalTrials(sweep);
    out["hardware_threads"] = std::thread::hardware_concurrency();
    out["load_average_before"] = LoadAverage();
    std::map<int, std::vector<std::string>> lines;
    double tput[3] = {0, 0, 0};
    double per_cpu[3] = {0, 0, 0};
    for (int jobs : {1, 2}) {
      sim::MonteCarloOptions mc;
      mc.out_dir = (base / ("jobs" + std::to_string(jobs))).string();
      mc.jobs = jobs;
      mc.progress = false;
      const double cpu0 = ProcessCpuSeconds();
      const sim::MonteCarloStats st = sim::RunMonteCarlo(sweep, path, mc);
      const double cpu_s = ProcessCpuSeconds() - cpu0;
      tput[jobs] = static_cast<double>(st.ran) / st.wall_s;
      per_cpu[jobs] = static_cast<double>(st.ran) / cpu_s;
      nlohmann::ordered_json j;
      j["wall_s"] = st.wall_s;
      j["trials_per_s"] = tput[jobs];
      // Flights per core-second: per second of each of the `jobs` cores the pool held (wall),
      // and per second of CPU the process used (this run, resolving and aggregating included).
      j["flights_per_core_s"] = tput[jobs] / jobs;
      j["cpu_s"] = cpu_s;
      j["flights_per_cpu_s"] = per_cpu[jobs];
      j["crashes"] = st.crashes;
      j["errors"] = st.errors;
      out["jobs" + std::to_string(jobs)] = j;
      for (const nlohmann::json& t : sim::ReadTrials(mc.out_dir)) {
        lines[jobs].push_back(sim::WithoutTiming(t).dump());
      }
      std::sort(lines[jobs].begin(), lines[jobs].end());
    }
    out["load_average_after"] = LoadAverage();
    out["ratio_2_over_1"] = tput[2] / tput[1];
    // Below 1 when two workers make each flight cost more CPU (shared caches, the construction
    // lock's waits are not CPU): the scaling the code allows, whatever else loads the machine.
    out["cpu_efficiency_2_over_1"] = per_cpu[2] / per_cpu[1];
    out["identical_trials"] = lines[1] == lines[2];
    fs::remove_all(base);
    std::printf("%s\n", out.dump(2).c_str());
  });
}

}  // namespace quadloop::app

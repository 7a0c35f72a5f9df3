// tools/slurm_montecarlo.sh against a real Slurm: when slurm-wlm and munge are installed
// (tools/install_deps.sh; this test installs nothing), tools/slurm_localhost.sh starts munged,
// slurmctld and one slurmd on 127.0.0.1 under a temporary directory, the script submits a small
// sweep as a job array of 2 shards and its merge job, the daemons stop once the queue is empty,
// and the merged trials must equal a single local run of the same sweep (timing aside). Without
// Slurm the test reports SKIPPED.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sim/loop/flight_io.h"
#include "sim/montecarlo/montecarlo.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

// Where `name` is installed as an executable (PATH, then /usr/sbin), or "".
std::string FindProgram(const std::string& name) {
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/sbin";
  std::stringstream ss(path);
  for (std::string dir; std::getline(ss, dir, ':');) {
    if (dir.empty()) continue;
    const std::string p = dir + "/" + name;
    if (::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return p;
  }
  return "";
}

// Output and status of a shell command line.
test::CommandResult Shell(const std::string& cmd) {
  test::CommandResult r;
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof(buf), pipe)) r.output.append(buf, n);
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return r;
}

// Sorted trial lines without their timing object.
std::vector<std::string> Canonical(const fs::path& dir) {
  std::vector<std::string> out;
  for (const nlohmann::json& t : ReadTrials(dir.string())) out.push_back(WithoutTiming(t).dump());
  std::sort(out.begin(), out.end());
  return out;
}

std::string Text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SlurmLocalhost, JobArrayShardsMergeToTheLocalRun) {
  std::vector<std::string> missing;
  for (const char* prog : {"munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue"}) {
    if (FindProgram(prog).empty()) missing.push_back(prog);
  }
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += " " + m;
    GTEST_SKIP() << "slurm-wlm/munge not installed (missing:" << list
                 << "); tools/install_deps.sh installs them";
  }
  const fs::path dir = test::TempDir("slurm");
  // 2 planners x 1 wind level x 2 trials of a short corridor mission, in 2 shards.
  const std::string sweep_path = test::WriteFile(
      dir / "sweep.yaml",
      "scenario: config/default.yaml\n"
      "sets: [\"mission.goal=[12,0,1.5]\", mission.max_time=20, planner.max_time_ms=60000]\n"
      "trials: 2\nseed: 5\n"
      "variants:\n"
      "  - {name: search, sets: [planner.variant=search]}\n"
      "  - {name: cc, sets: [planner.variant=search_collision_cost]}\n"
      "levels:\n"
      "  - {name: gusty, sets: [wind.model=dryden, wind.preset=mil_moderate_30kt, "
      "\"wind.mean=[0,1,0]\"]}\n");
  const fs::path out = dir / "cluster";
  const std::string cmd = "cd " + std::string(QUADLOOP_SOURCE_DIR) +
                          " && QUADLOOP=" + QUADLOOP_BINARY +
                          " CPUS_PER_TASK=1 SLURM_CPUS=2 WAIT_S=300 tools/slurm_localhost.sh " +
                          (dir / "slurm").string() + " -- tools/slurm_montecarlo.sh " + sweep_path +
                          " 2 " + out.string();
  const test::CommandResult r = Shell(cmd);
  ASSERT_EQ(r.status, 0) << cmd << "\n" << r.output;
  // It went through sbatch (not the dry run), as an array of 2 and a merge job.
  EXPECT_NE(r.output.find("submitted array"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("sbatch not available"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("quadloop_mc_merge COMPLETED"), std::string::npos) << r.output;
  // The daemons were stopped by their pids.
  const size_t at = r.output.find("(pids ");
  ASSERT_NE(at, std::string::npos) << r.output;
  std::stringstream pids(r.output.substr(at + 6, r.output.find(';', at) - at - 6));
  int daemons = 0;
  for (long pid; pids >> pid; ++daemons) {
    EXPECT_NE(::kill(static_cast<pid_t>(pid), 0), 0) << "daemon " << pid << " still runs";
  }
  EXPECT_EQ(daemons, 3);

  // Each shard holds its own slice; the merge holds all of them.
  std::set<std::int64_t> seen;
  for (int k = 1; k <= 2; ++k) {
    const std::vector<nlohmann::json> shard =
        ReadTrials((out / ("shard_" + std::to_string(k))).string());
    EXPECT_EQ(shard.size(), 2u) << "shard " << k;
    for (const nlohmann::json& t : shard) {
      const std::int64_t i = t["index"].get<std::int64_t>();
      EXPECT_EQ(i % 2, k - 1);
      EXPECT_TRUE(seen.insert(i).second) << "trial " << i << " in two shards";
    }
  }
  EXPECT_EQ(seen.size(), 4u);
  const std::string merge_log = Text(out / "logs" / "merge.out");
  EXPECT_NE(merge_log.find("merge: 4 trials from 2 directories"), std::string::npos) << merge_log;

  // The merged trials are those of one local run of the same sweep.
  MonteCarloOptions local;
  local.out_dir = (dir / "local").string();
  local.jobs = 1;
  local.progress = false;
  RunMonteCarlo(LoadSweep(sweep_path), sweep_path, local);
  const std::vector<std::string> reference = Canonical(dir / "local");
  ASSERT_EQ(reference.size(), 4u);
  EXPECT_EQ(Canonical(out / "merged"), reference);
  EXPECT_EQ(Text(out / "merged" / "summary.csv"), Text(dir / "local" / "summary.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadloop::sim

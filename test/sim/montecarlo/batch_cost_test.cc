// No per-trial cost of a batch grows with the batch: the bytes a run reads and writes (the
// kernel's count for this process, /proc/self/io rchar and wchar: every file, trials.jsonl, the
// aggregates) grow linearly with the trials. Batches of m, 2m and 3m trials: their second
// difference is near zero, where re-reading trials.jsonl, rewriting it or re-aggregating after
// each trial would make it a multiple of a trial line per trial. Counts bytes, not time.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/montecarlo/montecarlo.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

struct IoBytes {
  double read = 0.0, written = 0.0;
};

// What this process has read and written through system calls so far (all threads).
IoBytes ProcessIo() {
  std::ifstream in("/proc/self/io");
  IoBytes io;
  std::string key;
  double value = 0.0;
  while (in >> key >> value) {
    if (key == "rchar:") io.read = value;
    if (key == "wchar:") io.written = value;
  }
  return io;
}

// One variant x one level; flights of 0.5 s of the corridor (a few ms of wall time each).
SweepConfig TinySweep(int trials) {
  SweepConfig s;
  s.scenario = "config/default.yaml";
  s.sets = {"mission.max_time=0.5", "planner.max_time_ms=60000"};
  s.trials = trials;
  s.seed = 3;
  s.variants = {{"search", {"planner.variant=search"}, 0, {}}};
  s.levels = {{"calm", {"wind.model=none"}, 0, {}}};
  return s;
}

// Bytes read and written by one batch of `trials` trials in `jobs` threads, and its trials file.
struct BatchIo {
  IoBytes io;
  double trials_bytes = 0.0;
};

BatchIo RunBatch(const fs::path& dir, int trials, int jobs) {
  MonteCarloOptions o;
  o.out_dir = dir.string();
  o.jobs = jobs;
  o.progress = false;
  const IoBytes before = ProcessIo();
  const MonteCarloStats st = RunMonteCarlo(TinySweep(trials), "test", o);
  const IoBytes after = ProcessIo();
  EXPECT_EQ(st.ran, trials);
  BatchIo b;
  b.io = {after.read - before.read, after.written - before.written};
  b.trials_bytes = static_cast<double>(fs::file_size(dir / "trials.jsonl"));
  return b;
}

TEST(BatchCost, BytesReadAndWrittenGrowLinearlyWithTheTrials) {
  ASSERT_TRUE(fs::exists("/proc/self/io")) << "needs Linux /proc/self/io";
  const fs::path dir = test::TempDir("mc_cost");
  constexpr int m = 1;
  for (int jobs : {2}) {
    const std::string j = std::to_string(jobs);
    const BatchIo a = RunBatch(dir / ("a" + j), m, jobs);
    const BatchIo b = RunBatch(dir / ("b" + j), 2 * m, jobs);
    const BatchIo c = RunBatch(dir / ("c" + j), 3 * m, jobs);
    // A trial line's size: re-reading or rewriting trials.jsonl once per trial would add about
    // (line size) x m^2 to the second difference.
    const double line = a.trials_bytes / m;
    ASSERT_GT(line, 500.0);
    const double read_d1 = b.io.read - a.io.read, read_d2 = c.io.read - 2 * b.io.read + a.io.read;
    const double write_d1 = b.io.written - a.io.written;
    const double write_d2 = c.io.written - 2 * b.io.written + a.io.written;
    // Lines differ a little in size (paths differ); that is what remains.
    const double lines_d2 =
        std::abs(c.trials_bytes - 2 * b.trials_bytes + a.trials_bytes) + 0.05 * line * m;
    std::printf(
        "jobs %d: per m=%d trials read %.0f B (second difference %.0f), written %.0f B "
        "(%.0f); trial line %.0f B\n",
        jobs, m, read_d1, read_d2, write_d1, write_d2, line);
    EXPECT_GT(read_d1, 0.0);
    EXPECT_GT(write_d1, line * m * 0.9);  // every line is written once at least
    EXPECT_LE(std::abs(read_d2), 2 * lines_d2 + 0.01 * read_d1) << "jobs " << jobs;
    EXPECT_LE(std::abs(write_d2), 2 * lines_d2 + 0.01 * write_d1) << "jobs " << jobs;
    // A quadratic pattern of one line per trial, for scale: far above the bounds.
    EXPECT_GT(line * m * m, 2 * (2 * lines_d2 + 0.01 * std::max(read_d1, write_d1)));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadloop::sim

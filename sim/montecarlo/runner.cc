#include "sim/montecarlo/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

#include "sim/montecarlo/batch_files.h"
#include "sim/montecarlo/trial.h"

namespace quadloop::sim {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

// Worker threads take the next trial from a shared counter; the counters and the appender are
// shared under one mutex, whose condition wakes the progress bar.
class Pool {
 public:
  Pool(const SweepConfig& sweep, const std::vector<SweepCell>& cells,
       const std::vector<std::int64_t>& trials, const std::string& trials_path,
       const PoolProgress& progress, const std::atomic<bool>* cancel)
      : sweep_(sweep),
        cells_(cells),
        trials_(trials),
        appender_(trials_path),
        progress_(progress),
        cancel_(cancel) {}

  PoolResult Run(int jobs) {
    const std::int64_t to_run = static_cast<std::int64_t>(trials_.size());
    // Counted before any worker starts, since each one counts itself out.
    workers_left_ = to_run > 0 ? jobs : 0;
    t0_ = Clock::now();
    std::vector<std::thread> threads;
    for (int w = 0; w < jobs && to_run > 0; ++w) threads.emplace_back([this] { Work(); });
    ShowProgressUntilDone();
    for (std::thread& t : threads) t.join();
    if (progress_.show && to_run > 0) std::fprintf(stderr, "\n");
    result_.wall_s = std::chrono::duration<double>(Clock::now() - t0_).count();
    return result_;
  }

 private:
  void Work() {
    while (true) {
      if (cancel_ && cancel_->load()) break;
      const std::int64_t k = next_.fetch_add(1);
      if (k >= static_cast<std::int64_t>(trials_.size())) break;
      const TrialId id = TrialOf(sweep_, trials_[static_cast<size_t>(k)]);
      Record(RunTrial(sweep_, CellOf(cells_, sweep_, id), id));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    --workers_left_;
    cv_.notify_all();
  }

  // Appends the line of a finished trial and counts it.
  void Record(const nlohmann::ordered_json& line) {
    const std::string text = line.dump() + "\n";
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      appender_.Append(text);
    } catch (const std::exception& e) {
      if (result_.first_write_error.empty()) result_.first_write_error = e.what();
    }
    ++result_.finished;
    const TrialOutcome outcome = TrialOutcomeOf(line);
    result_.crashes += outcome.Is(Outcome::kCrash);
    result_.errors += outcome.error;
    cv_.notify_all();
  }

  // Redraws the bar whenever a trial finished (at most every 250 ms), until the workers end.
  void ShowProgressUntilDone() {
    std::unique_lock<std::mutex> lock(mutex_);
    std::int64_t shown = -1;
    while (workers_left_ > 0) {
      cv_.wait_for(lock, std::chrono::milliseconds(250));
      if (!progress_.show || result_.finished == shown) continue;
      shown = result_.finished;
      DrawProgress();
    }
  }

  void DrawProgress() const {
    const std::int64_t finished = result_.finished;
    const std::int64_t to_run = static_cast<std::int64_t>(trials_.size());
    const double el = std::chrono::duration<double>(Clock::now() - t0_).count();
    const std::int64_t all_done = progress_.recorded + finished;
    const double rate = finished > 0 ? el / static_cast<double>(finished) : kNaN;
    const double eta = rate * static_cast<double>(to_run - finished);
    const double crash_pct =
        all_done > 0
            ? 100.0 * static_cast<double>(progress_.recorded_crashes + result_.crashes) / all_done
            : 0.0;
    std::fprintf(stderr, "\r[montecarlo] %lld/%lld trials  crash %.1f%%  errors %lld  ETA %s   ",
                 static_cast<long long>(all_done), static_cast<long long>(progress_.total),
                 crash_pct, static_cast<long long>(result_.errors), Duration(eta).c_str());
    std::fflush(stderr);
  }

  const SweepConfig& sweep_;
  const std::vector<SweepCell>& cells_;
  const std::vector<std::int64_t>& trials_;
  LineAppender appender_;
  const PoolProgress progress_;
  const std::atomic<bool>* cancel_;
  std::mutex mutex_;  // guards appender_, result_ and workers_left_
  std::condition_variable cv_;
  std::atomic<std::int64_t> next_{0};
  int workers_left_ = 0;
  PoolResult result_;
  Clock::time_point t0_;
};

}  // namespace

int WorkerCount(int jobs, std::int64_t to_run) {
  const int n =
      jobs > 0 ? jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(n, to_run)));
}

PoolResult RunPool(const SweepConfig& sweep, const std::vector<SweepCell>& cells,
                   const std::vector<std::int64_t>& trials, int jobs,
                   const std::string& trials_path, const PoolProgress& progress,
                   const std::atomic<bool>* cancel) {
  Pool pool(sweep, cells, trials, trials_path, progress, cancel);
  return pool.Run(jobs);
}

}  // namespace quadloop::sim

#pragma once
// The aggregates of a batch, always recomputed from its trials.jsonl: per cell the crash and goal
// rates and the crash rate of each cause (sim/loop/crash_cause.h) with Wilson intervals, tracking
// and clearance statistics (summary.json, summary.csv), the funnel quantiles per progress bin
// (funnels.csv), the paired crash comparisons of every two variants per level, the sweep's
// primary one first (exact McNemar test and pairs needed, sim/montecarlo/paired_stats.h;
// summary.json `primary` and `pairs`, pairs.csv), and the plots (tools/plot_montecarlo.py).
// Apart from these, what the machine measured: timing.csv / timing.json, per cell the planning
// time over every re-plan (mean, standard deviation, maximum: thesis Table 4.2), deadline
// overruns and real-time factors.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace quadloop::sim {

/// Recomputes summary.json, summary.csv, funnels.csv, pairs.csv, timing.csv and timing.json of
/// DIR from its sweep.json and trials.jsonl.
void WriteAggregates(const std::string& dir);

/// Wilson score interval of `successes` out of `n` at normal quantile z (95 %: 1.959964).
/// n == 0 gives [0, 1].
std::pair<double, double> WilsonInterval(std::int64_t successes, std::int64_t n,
                                         double z = 1.959963984540054);

/// Quantile q in [0, 1] of `values` by linear interpolation between order statistics
/// (Hyndman-Fan type 7, numpy's default). Empty: NaN.
double Quantile(std::vector<double> values, double q);

/// Runs tools/plot_montecarlo.py on DIR with /usr/bin/python3. Returns false (and prints a
/// warning on stderr) on failure.
bool PlotMonteCarlo(const std::string& dir);

}  // namespace quadloop::sim

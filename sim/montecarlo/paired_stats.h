#pragma once
// Paired binary outcomes of two variants flown on the same seeds (trial k of every cell of a
// level flies seed k): the exact McNemar test and the pairs needed to detect a difference.
#include <cstdint>
#include <vector>

namespace quadloop::sim {

/// P(X <= k) for X ~ Binomial(n, p), 0 <= p <= 1 (summed in log space; k < 0: 0, k >= n: 1).
double BinomialCdf(std::int64_t k, std::int64_t n, double p);

/// Exact (conditional, binomial) two-sided McNemar test of discordant counts b (only A had the
/// outcome) and c (only B): p = min(1, 2 P(X <= min(b, c))), X ~ Binomial(b + c, 1/2); b + c == 0
/// gives 1. The same as the exact two-sided sign test.
double ExactMcNemarP(std::int64_t b, std::int64_t c);

/// Standard normal quantile: z with Phi(z) = q, 0 < q < 1 (bisection on erfc to 1e-15).
double NormalQuantile(double q);

/// Pairs needed for McNemar's test to detect a difference delta = p10 - p01 of two paired
/// proportions with discordant proportion psi = p10 + p01, two-sided level alpha and the given
/// power, by the normal approximation of Connor (1987, Biometrics 43:207-211):
///   n = (z_{1-alpha/2} sqrt(psi) + z_{power} sqrt(psi - delta^2))^2 / delta^2,
/// rounded up. NaN (no finite n) if delta == 0; requires 0 < |delta| <= psi <= 1 otherwise.
double McNemarPairsNeeded(double psi, double delta, double alpha = 0.05, double power = 0.8);

/// Student t quantile t_{q, df}, 0.5 <= q < 1, df >= 3, by the Cornish-Fisher expansion of
/// Abramowitz & Stegun 26.7.5 (four terms): within 1e-3 for df >= 5, 1e-5 for df >= 30.
double StudentTQuantile(double q, double df);

/// Mean of paired differences with its two-sided 95 % t interval (n >= 2; sd: sample sd).
struct PairedMean {
  double mean = 0.0, sd = 0.0, lo95 = 0.0, hi95 = 0.0;
  std::int64_t n = 0;
};
PairedMean PairedMeanInterval(const std::vector<double>& differences);

/// Pairs a paired t test needs to detect mean difference `mean` of differences with sd `sd` at
/// two-sided level alpha and the given power, normal approximation
/// n = ((z_{1-alpha/2} + z_power) sd / mean)^2, rounded up; NaN if mean == 0.
double PairedTPairsNeeded(double mean, double sd, double alpha = 0.05, double power = 0.8);

}  // namespace quadloop::sim

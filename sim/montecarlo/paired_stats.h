#pragma once
// Paired binary outcomes of two variants flown on the same seeds (trial k of every cell of a
// level flies seed k): the exact McNemar test and the pairs needed to detect a difference.
#include <cstdint>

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

}  // namespace quadloop::sim

#include "sim/montecarlo/paired_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "config/check.h"

namespace quadloop::sim {

double BinomialCdf(std::int64_t k, std::int64_t n, double p) {
  QUADLOOP_CHECK(n >= 0 && p >= 0.0 && p <= 1.0, "BinomialCdf: needs n >= 0 and p in [0, 1]");
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (p == 0.0) return 1.0;
  if (p == 1.0) return 0.0;
  const double nn = static_cast<double>(n);
  const double lp = std::log(p), lq = std::log1p(-p);
  // log of each term; summed relative to the largest so that no term underflows first.
  double log_max = -std::numeric_limits<double>::infinity();
  const auto log_term = [&](std::int64_t i) {
    const double x = static_cast<double>(i);
    return std::lgamma(nn + 1.0) - std::lgamma(x + 1.0) - std::lgamma(nn - x + 1.0) + x * lp +
           (nn - x) * lq;
  };
  for (std::int64_t i = 0; i <= k; ++i) log_max = std::max(log_max, log_term(i));
  double s = 0.0;
  for (std::int64_t i = 0; i <= k; ++i) s += std::exp(log_term(i) - log_max);
  return std::min(1.0, s * std::exp(log_max));
}

double ExactMcNemarP(std::int64_t b, std::int64_t c) {
  QUADLOOP_CHECK(b >= 0 && c >= 0, "ExactMcNemarP: needs b, c >= 0");
  if (b + c == 0) return 1.0;
  return std::min(1.0, 2.0 * BinomialCdf(std::min(b, c), b + c, 0.5));
}

double NormalQuantile(double q) {
  QUADLOOP_CHECK(q > 0.0 && q < 1.0, "NormalQuantile: needs 0 < q < 1");
  // Phi(z) = erfc(-z / sqrt 2) / 2 is increasing; |z| < 40 for every double q in (0, 1).
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double McNemarPairsNeeded(double psi, double delta, double alpha, double power) {
  if (delta == 0.0) return std::numeric_limits<double>::quiet_NaN();
  QUADLOOP_CHECK(std::abs(delta) <= psi + 1e-12 && psi <= 1.0,
                 "McNemarPairsNeeded: needs 0 < |delta| <= psi <= 1");
  QUADLOOP_CHECK(alpha > 0.0 && alpha < 1.0 && power > 0.0 && power < 1.0,
                 "McNemarPairsNeeded: needs alpha and power in (0, 1)");
  const double za = NormalQuantile(1.0 - alpha / 2.0);
  const double zb = NormalQuantile(power);
  const double root = za * std::sqrt(psi) + zb * std::sqrt(std::max(0.0, psi - delta * delta));
  return std::ceil(root * root / (delta * delta) - 1e-9);
}

double StudentTQuantile(double q, double df) {
  QUADLOOP_CHECK(q >= 0.5 && q < 1.0 && df >= 3.0, "StudentTQuantile: needs 0.5 <= q < 1, df >= 3");
  const double z = NormalQuantile(q);
  const double z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
  return z + (z3 + z) / (4.0 * df) + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * df * df) +
         (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * df * df * df) +
         (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) /
             (92160.0 * df * df * df * df);
}

PairedMean PairedMeanInterval(const std::vector<double>& d) {
  QUADLOOP_CHECK(d.size() >= 2, "PairedMeanInterval: needs two differences or more");
  PairedMean m;
  m.n = static_cast<std::int64_t>(d.size());
  const double n = static_cast<double>(d.size());
  for (double x : d) m.mean += x;
  m.mean /= n;
  double ss = 0.0;
  for (double x : d) ss += (x - m.mean) * (x - m.mean);
  m.sd = std::sqrt(ss / (n - 1.0));
  // df < 3 (n < 4): the expansion does not hold; such a small interval is not reported anyway.
  const double t = n - 1.0 >= 3.0 ? StudentTQuantile(0.975, n - 1.0) : 12.706204736174698;
  const double half = t * m.sd / std::sqrt(n);
  m.lo95 = m.mean - half;
  m.hi95 = m.mean + half;
  return m;
}

double PairedTPairsNeeded(double mean, double sd, double alpha, double power) {
  QUADLOOP_CHECK(alpha > 0.0 && alpha < 1.0 && power > 0.0 && power < 1.0 && sd >= 0.0,
                 "PairedTPairsNeeded: needs alpha and power in (0, 1), sd >= 0");
  if (mean == 0.0) return std::numeric_limits<double>::quiet_NaN();
  const double k = (NormalQuantile(1.0 - alpha / 2.0) + NormalQuantile(power)) * sd / mean;
  return std::max(2.0, std::ceil(k * k));
}

}  // namespace quadloop::sim

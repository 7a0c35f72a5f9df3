// Real-root finders of the LQMT heuristic: against polynomials built from known roots, and the
// closed-form quartic against the general isolation method.
#include "planner/polynomial_roots.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace quadloop::planner {
namespace {

// Ascending coefficients of lead * prod (x - r_k).
std::vector<double> FromRoots(const std::vector<double>& roots, double lead) {
  std::vector<double> c = {lead};
  for (double r : roots) {
    std::vector<double> next(c.size() + 1, 0.0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      next[k + 1] += c[k];
      next[k] -= r * c[k];
    }
    c = next;
  }
  return c;
}

TEST(PolynomialRootsTest, FindsKnownRootsInTheInterval) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> root(-5.0, 5.0), lead(0.2, 30.0);
  int found = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % 6;
    std::vector<double> roots(static_cast<std::size_t>(n));
    for (double& r : roots) r = root(rng);
    std::sort(roots.begin(), roots.end());
    // Keep the roots apart so that each is well conditioned.
    bool apart = true;
    for (int k = 1; k < n; ++k) apart = apart && roots[k] - roots[k - 1] > 0.05;
    if (!apart) continue;
    const std::vector<double> c = FromRoots(roots, trial % 2 ? lead(rng) : -lead(rng));
    const double lo = -3.0, hi = 4.0;
    std::vector<double> expected;
    for (double r : roots) {
      if (r >= lo + 1e-6 && r <= hi - 1e-6) expected.push_back(r);
    }
    double out[kMaxPolynomialDegree];
    const int m = PolynomialRootsInInterval(c.data(), n, lo, hi, out);
    ASSERT_EQ(m, static_cast<int>(expected.size())) << "trial " << trial;
    for (int k = 0; k < m; ++k) {
      EXPECT_NEAR(out[k], expected[static_cast<std::size_t>(k)], 1e-9) << "trial " << trial;
      ++found;
    }
  }
  EXPECT_GT(found, 3000);
}

TEST(PolynomialRootsTest, DoubleRootsDegreeDropAndNoRoots) {
  double out[kMaxPolynomialDegree];
  // (x - 1)^2 (x + 2): the double root is a critical point with value zero.
  const std::vector<double> c = FromRoots({1.0, 1.0, -2.0}, 1.0);
  ASSERT_EQ(PolynomialRootsInInterval(c.data(), 3, -5.0, 5.0, out), 2);
  EXPECT_NEAR(out[0], -2.0, 1e-12);
  EXPECT_NEAR(out[1], 1.0, 1e-7);
  // Leading zeros lower the degree: 0 x^3 + 0 x^2 + 2 x - 1.
  const double lin[4] = {-1.0, 2.0, 0.0, 0.0};
  ASSERT_EQ(PolynomialRootsInInterval(lin, 3, 0.0, 1.0, out), 1);
  EXPECT_DOUBLE_EQ(out[0], 0.5);
  // x^2 + 1 has no real roots; the zero polynomial none either.
  const double pos[3] = {1.0, 0.0, 1.0};
  EXPECT_EQ(PolynomialRootsInInterval(pos, 2, -10.0, 10.0, out), 0);
  const double zero[3] = {0.0, 0.0, 0.0};
  EXPECT_EQ(PolynomialRootsInInterval(zero, 2, -10.0, 10.0, out), 0);
  // An empty interval.
  EXPECT_EQ(PolynomialRootsInInterval(c.data(), 3, 2.0, 1.0, out), 0);
}

TEST(PolynomialRootsTest, LargestCubicRootClosedForm) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> root(-4.0, 4.0);
  for (int trial = 0; trial < 1000; ++trial) {
    std::vector<double> roots = {root(rng), root(rng), root(rng)};
    if (trial % 3 == 0) roots.resize(1);  // one real root and a complex pair
    std::vector<double> c;
    if (roots.size() == 3) {
      c = FromRoots(roots, 1.0);
    } else {
      // (x - r)(x^2 + b x + q) with b^2 < 4 q.
      const double b = root(rng), q = 0.25 * b * b + 0.5 + std::abs(root(rng));
      const double r = roots[0];
      c = {-r * q, q - r * b, b - r, 1.0};
    }
    const double largest = *std::max_element(roots.begin(), roots.end());
    const double x = LargestCubicRoot(c[2], c[1], c[0]);
    // Well separated largest root: accurate; clustered roots: at least a root of the cubic.
    EXPECT_LT(std::abs(EvaluatePolynomial(c.data(), 3, x)), 1e-8) << "trial " << trial;
    std::vector<double> sorted = roots;
    std::sort(sorted.begin(), sorted.end());
    if (sorted.size() == 1 || sorted[sorted.size() - 1] - sorted[sorted.size() - 2] > 0.1) {
      EXPECT_NEAR(x, largest, 1e-8) << "trial " << trial;
    }
  }
}

TEST(PolynomialRootsTest, QuarticClosedFormMatchesIsolation) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> coef(-20.0, 20.0);
  int compared = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // The LQMT quartic: rho T^4 - 3 q2 T^2 - 6 q1 T - 9 q0, monic: x^4 + p x^2 + q x + r.
    const double p = coef(rng), q = trial % 7 == 0 ? 0.0 : coef(rng), r = coef(rng);
    double closed[4];
    const int n_closed = DepressedQuarticRoots(p, q, r, closed);
    const double c[5] = {r, q, p, 0.0, 1.0};
    double iso[kMaxPolynomialDegree];
    const int n_iso = PolynomialRootsInInterval(c, 4, -50.0, 50.0, iso);
    // Compare the distinct roots (a double root appears twice in the closed form).
    std::vector<double> distinct;
    for (int k = 0; k < n_closed; ++k) {
      if (distinct.empty() || closed[k] - distinct.back() > 1e-6) distinct.push_back(closed[k]);
    }
    std::vector<double> iso_distinct;
    for (int k = 0; k < n_iso; ++k) {
      if (iso_distinct.empty() || iso[k] - iso_distinct.back() > 1e-6) {
        iso_distinct.push_back(iso[k]);
      }
    }
    if (distinct.size() != iso_distinct.size()) {
      // Only allowed for a (near) double root that one method sees as a tangent touch.
      double min_gap = 1e9;
      for (std::size_t k = 1; k < distinct.size(); ++k) {
        min_gap = std::min(min_gap, distinct[k] - distinct[k - 1]);
      }
      for (std::size_t k = 1; k < iso_distinct.size(); ++k) {
        min_gap = std::min(min_gap, iso_distinct[k] - iso_distinct[k - 1]);
      }
      EXPECT_LT(min_gap, 1e-3) << "trial " << trial << " p " << p << " q " << q << " r " << r;
      continue;
    }
    for (std::size_t k = 0; k < distinct.size(); ++k) {
      EXPECT_NEAR(distinct[k], iso_distinct[k], 1e-8) << "trial " << trial;
      ++compared;
    }
  }
  EXPECT_GT(compared, 4000);
}

}  // namespace
}  // namespace quadloop::planner

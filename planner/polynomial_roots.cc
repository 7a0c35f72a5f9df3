#include "planner/polynomial_roots.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadloop::planner {

double EvaluatePolynomial(const double* c, int n, double x) {
  double y = c[n];
  for (int k = n - 1; k >= 0; --k) y = y * x + c[k];
  return y;
}

namespace {

// The root of a polynomial that is monotone on [a, b] with f(a) f(b) < 0: Newton steps kept
// inside the bracket, bisection when a step leaves it or converges too slowly.
double MonotoneRoot(const double* c, const double* dc, int n, double a, double b, double fa) {
  double x = 0.5 * (a + b);
  for (int it = 0; it < 200; ++it) {
    const double fx = EvaluatePolynomial(c, n, x);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == (fa < 0.0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    const double width = b - a;
    if (width <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x))) {
      break;
    }
    const double d = EvaluatePolynomial(dc, n - 1, x);
    double next = d != 0.0 ? x - fx / d : a - 1.0;
    if (!(next > a && next < b)) {
      next = 0.5 * (a + b);
    } else if (std::abs(next - x) <= 1e-15 * std::max(1.0, std::abs(x))) {
      return next;  // Newton has converged
    }
    if (next == x) break;
    x = next;
  }
  return x;
}

// Real roots of c0 + c1 x + c2 x^2 (c2 != 0), ascending and written without cancellation: 2
// (equal for a double root) or 0.
int QuadraticRoots(double c0, double c1, double c2, double* x) {
  const double disc = c1 * c1 - 4.0 * c2 * c0;
  if (disc < 0.0) return 0;
  const double s = std::sqrt(disc);
  const double t = -0.5 * (c1 + (c1 >= 0.0 ? s : -s));
  if (t != 0.0) {
    x[0] = t / c2;
    x[1] = c0 / t;
  } else {
    x[0] = x[1] = 0.0;  // c0 = c1 = 0
  }
  if (x[0] > x[1]) std::swap(x[0], x[1]);
  return 2;
}

}  // namespace

int PolynomialRootsInInterval(const double* c_in, int n, double lo, double hi, double* roots) {
  if (n > kMaxPolynomialDegree) throw std::invalid_argument("polynomial degree above 8");
  while (n > 0 && c_in[n] == 0.0) --n;
  if (n <= 0 || !(lo <= hi)) return 0;
  double c[kMaxPolynomialDegree + 1];
  std::copy(c_in, c_in + n + 1, c);
  if (n == 1) {
    const double x = -c[0] / c[1];
    if (x >= lo && x <= hi) {
      roots[0] = x;
      return 1;
    }
    return 0;
  }
  if (n == 2) {
    double x[2];
    int m = 0;
    for (int k = 0; k < QuadraticRoots(c[0], c[1], c[2], x); ++k) {
      if (x[k] >= lo && x[k] <= hi && (m == 0 || x[k] > roots[m - 1])) roots[m++] = x[k];
    }
    return m;
  }
  double dc[kMaxPolynomialDegree];
  for (int k = 1; k <= n; ++k) dc[k - 1] = k * c[k];
  double crit[kMaxPolynomialDegree];
  const int n_crit = PolynomialRootsInInterval(dc, n - 1, lo, hi, crit);
  // Piece ends: lo, the critical points, hi. The polynomial is monotone on each piece.
  double ends[kMaxPolynomialDegree + 2];
  int n_ends = 0;
  ends[n_ends++] = lo;
  for (int k = 0; k < n_crit; ++k) {
    if (crit[k] > ends[n_ends - 1]) ends[n_ends++] = crit[k];
  }
  if (hi > ends[n_ends - 1]) ends[n_ends++] = hi;
  int n_roots = 0;
  auto add = [&](double x) {
    if (n_roots > 0 && x <= roots[n_roots - 1]) return;  // a root at a shared piece end
    roots[n_roots++] = x;
  };
  double a = ends[0];
  double fa = EvaluatePolynomial(c, n, a);
  if (fa == 0.0) add(a);
  // Scale of the terms at x, to recognise a zero at a critical point (a double root).
  auto scale = [&](double x) {
    double s = 0.0, xp = 1.0;
    for (int k = 0; k <= n; ++k, xp *= std::abs(x)) s += std::abs(c[k]) * xp;
    return s;
  };
  for (int k = 1; k < n_ends; ++k) {
    const double b = ends[k];
    const double fb = EvaluatePolynomial(c, n, b);
    if (fa != 0.0 && fb != 0.0 && (fa < 0.0) != (fb < 0.0)) {
      add(MonotoneRoot(c, dc, n, a, b, fa));
    }
    if (fb == 0.0 || (k < n_ends - 1 && std::abs(fb) <= 1e-13 * scale(b))) add(b);
    a = b;
    fa = fb;
  }
  return n_roots;
}

double LargestCubicRoot(double a, double b, double c) {
  // x = y - a/3: y^3 + P y + Q = 0.
  const double shift = a / 3.0;
  const double P = b - a * shift;
  const double Q = 2.0 * shift * shift * shift - b * shift + c;
  double y;
  const double h = 0.25 * Q * Q + P * P * P / 27.0;
  if (h > 0.0) {
    // One real root (Cardano), written without cancellation.
    const double sq = std::sqrt(h);
    const double u = std::cbrt(-0.5 * Q + (Q <= 0.0 ? sq : -sq));
    y = u != 0.0 ? u - P / (3.0 * u) : 0.0;
  } else if (P < 0.0) {
    // Three real roots (trigonometric form); k = 0 is the largest.
    const double m = 2.0 * std::sqrt(-P / 3.0);
    const double arg = std::clamp(3.0 * Q / (P * m), -1.0, 1.0);
    y = m * std::cos(std::acos(arg) / 3.0);
  } else {
    y = 0.0;  // P = Q = 0: triple root
  }
  double x = y - shift;
  // One Newton step against round-off.
  const double f = ((x + a) * x + b) * x + c;
  const double d = (3.0 * x + 2.0 * a) * x + b;
  if (d != 0.0) x -= f / d;
  return x;
}

int DepressedQuarticRoots(double p, double q, double r, double* roots) {
  int n = 0;
  auto quadratic = [&](double b, double c0) {  // x^2 + b x + c0 = 0
    n += QuadraticRoots(c0, b, 1.0, roots + n);
  };
  const double scale = std::max({std::abs(p), std::sqrt(std::abs(r)), 1e-300});
  if (std::abs(q) <= 1e-14 * scale * std::sqrt(scale)) {
    // Biquadratic: x^2 = z with z^2 + p z + r = 0.
    double z[2];
    const int nz = QuadraticRoots(r, p, 1.0, z);
    for (int i = 0; i < nz; ++i) {
      if (z[i] >= 0.0) {
        const double s = std::sqrt(z[i]);
        roots[n++] = -s;
        roots[n++] = s;
      }
    }
  } else {
    // Resolvent: m^3 + p m^2 + (p^2/4 - r) m - q^2/8 = 0 has a root m > 0 (its value at 0 is
    // -q^2/8 < 0); then x^4 + p x^2 + q x + r = (x^2 + p/2 + m)^2 - (s x - q/(2s))^2, s = sqrt(2m).
    const double m = LargestCubicRoot(p, 0.25 * p * p - r, -0.125 * q * q);
    if (m > 0.0) {
      const double s = std::sqrt(2.0 * m);
      quadratic(-s, 0.5 * p + m + q / (2.0 * s));
      quadratic(s, 0.5 * p + m - q / (2.0 * s));
    }
  }
  for (int i = 0; i < n; ++i) {
    double x = roots[i];
    for (int it = 0; it < 2; ++it) {
      const double x2 = x * x;
      const double f = (x2 + p) * x2 + q * x + r;
      const double d = (4.0 * x2 + 2.0 * p) * x + q;
      if (d == 0.0) break;
      x -= f / d;
    }
    roots[i] = x;
  }
  std::sort(roots, roots + n);
  return n;
}

}  // namespace quadloop::planner

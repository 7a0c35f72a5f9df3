#pragma once
// Real roots of low-degree polynomials, for the LQMT heuristic's minimum over the plan
// duration T (a quartic in T under acceleration control, a sextic under jerk control).
//
// Coefficients are ascending: c[0] + c[1] x + ... + c[n] x^n.

namespace quadloop::planner {

constexpr int kMaxPolynomialDegree = 8;

/// Value of the polynomial of degree n at x (Horner).
double EvaluatePolynomial(const double* c, int n, double x);

/// All real roots in [lo, hi] of the polynomial of degree n <= kMaxPolynomialDegree, ascending,
/// written to roots (room for n values); returns their number. Isolation by recursion on the
/// derivative (between consecutive critical points the polynomial is monotone, so each piece
/// holds at most one root), then safeguarded Newton-bisection on each sign change; degree 2 in
/// closed form (a double root is reported once). A double
/// root is found where it is a critical point at which the value is zero to round-off.
/// Leading zero coefficients lower the degree; an identically zero polynomial has no roots.
int PolynomialRootsInInterval(const double* c, int n, double lo, double hi, double* roots);

/// Closed form (Ferrari, with the resolvent cubic solved by Cardano / the trigonometric form)
/// of the real roots of the depressed quartic x^4 + p x^2 + q x + r, ascending, each polished
/// by two Newton steps; returns their number (0, 2 or 4; a double root counts twice).
int DepressedQuarticRoots(double p, double q, double r, double* roots);

/// The largest real root of the monic cubic x^3 + a x^2 + b x + c (closed form).
double LargestCubicRoot(double a, double b, double c);

}  // namespace quadloop::planner

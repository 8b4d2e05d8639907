#include "stats/student_t.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata::stats {

namespace {

// Continued fraction of the regularized incomplete beta function (modified Lentz), valid and
// quickly convergent for x < (a + 1) / (a + b + 2).
double betaContinuedFraction(double a, double b, double x) {
  const double tiny = 1e-300, eps = 1e-16;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m < 10000; ++m) {
    const double m2 = 2.0 * m;
    // Even step, then odd step of the fraction's recurrence.
    double num = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1 + num * d;
    c = 1 + num / c;
    if (std::fabs(d) < tiny) d = tiny;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    h *= d * c;
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1 + num * d;
    c = 1 + num / c;
    if (std::fabs(d) < tiny) d = tiny;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1) < eps) break;
  }
  return h;
}

// I_x(a, b), the regularized incomplete beta function.
double incompleteBeta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double logFront =
      a * std::log(x) + b * std::log1p(-x) + std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  if (x < (a + 1) / (a + b + 2)) return std::exp(logFront) * betaContinuedFraction(a, b, x) / a;
  return 1 - std::exp(logFront) * betaContinuedFraction(b, a, 1 - x) / b;
}

}  // namespace

double normalUpperTail(double z) {
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

double normalQuantileUpper(double p) {
  double lo = -40, hi = 40;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::fabs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (normalUpperTail(mid) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double studentTUpperTail(double t, double nu) {
  if (std::isnan(t) || !(nu > 0)) return std::numeric_limits<double>::quiet_NaN();
  if (std::isinf(t)) return t > 0 ? 0.0 : 1.0;
  // P(T > |t|) = I_x(nu/2, 1/2) / 2 with x = nu / (nu + t²): the tail itself, so no
  // cancellation however far out it is.
  const double x = nu / (nu + t * t);
  const double tail = 0.5 * incompleteBeta(0.5 * nu, 0.5, x);
  return t >= 0 ? tail : 1 - tail;
}

double studentTQuantileUpper(double p, double nu) {
  if (!(p > 0 && p < 1) || !(nu > 0)) return std::numeric_limits<double>::quiet_NaN();
  if (p > 0.5) return -studentTQuantileUpper(1 - p, nu);
  double lo = 0, hi = 1;
  while (studentTUpperTail(hi, nu) > p && hi < 1e300) hi *= 2;
  for (int i = 0; i < 400 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (studentTUpperTail(mid, nu) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double noncentralTTwoSidedPower(double crit, double nu, double lambda) {
  // T = (Z + lambda) / U with U = sqrt(V / nu): given U = u, |T| > crit when Z > crit·u − lambda
  // or Z < −crit·u − lambda. Integrate those normal tails against U's density,
  //   f(u) = 2 nu u · chi²_nu(nu u²),
  // over where it has mass: ±15 of U's standard deviations (Simpson's rule).
  const double spread = std::sqrt(2.0 / nu);
  const double uLo = std::sqrt(std::max(0.0, 1 - 15 * spread));
  const double uHi = std::sqrt(1 + 15 * spread + 60 / nu);
  const int n = 4000;  // even; some 130 points per standard deviation of U
  const double h = (uHi - uLo) / n;
  const double logNorm = -0.5 * nu * std::log(2.0) - std::lgamma(0.5 * nu);
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double u = uLo + i * h;
    // log f(u), with the powers of u gathered so that u = 0 is exact (0 for nu > 1, the
    // finite limit for nu = 1).
    const double uPow = nu == 1 ? 0.0 : (u > 0 ? (nu - 1) * std::log(u) : -INFINITY);
    const double logF =
        std::log(2 * nu) + (0.5 * nu - 1) * std::log(nu) + uPow - 0.5 * nu * u * u + logNorm;
    const double tails = normalUpperTail(crit * u - lambda) + normalUpperTail(crit * u + lambda);
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += w * std::exp(logF) * tails;
  }
  return std::clamp(sum * h / 3, 0.0, 1.0);
}

double noncentralTDetectable(double crit, double nu, double power) {
  double lo = 0, hi = crit + 50;
  for (int i = 0; i < 60 && hi - lo > 1e-7; ++i) {
    const double mid = 0.5 * (lo + hi);
    (noncentralTTwoSidedPower(crit, nu, mid) < power ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace strata::stats

#pragma once
// Student's t distribution, central and non-central: what the golden layer-mean test needs to
// turn a false-alarm rate into a bound and a bound into the smallest bias it detects. Plain
// double-precision numerics, no GL and no libraries (the lean build keeps them).
namespace strata::stats {

// Upper tail P(T > t) of Student's t with nu > 0 degrees of freedom (any real t). Accurate in
// relative terms far into the tail (1e-12 and below), which Bonferroni bounds need.
double studentTUpperTail(double t, double nu);

// The t with P(T > t) = upperTail (0 < upperTail < 1).
double studentTQuantileUpper(double upperTail, double nu);

// Power of the two-sided test |T| > crit when T = (Z + lambda) / sqrt(V / nu), Z standard
// normal, V chi-square with nu degrees of freedom: the non-central t with non-centrality
// lambda. Computed by integrating the normal tails over the distribution of sqrt(V / nu).
double noncentralTTwoSidedPower(double crit, double nu, double lambda);

// The smallest non-centrality lambda >= 0 at which that test reaches `power` (in (0, 1)).
double noncentralTDetectable(double crit, double nu, double power);

// Standard normal upper tail and its inverse (for reporting and the tests' own checks).
double normalUpperTail(double z);
double normalQuantileUpper(double upperTail);

}  // namespace strata::stats

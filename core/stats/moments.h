#pragma once
// The sample mean and standard deviation the golden statistics share (internal to stats/).
#include <cmath>
#include <vector>

namespace strata::stats::detail {

inline double meanOf(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

// The unbiased (n - 1) estimate; 0 for fewer than two values.
inline double stddevOf(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = meanOf(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

}  // namespace strata::stats::detail

#include "paper_lobe.h"

#include <algorithm>
#include <cmath>

#include "sampling/paper_sampling.h"

namespace strata::nodes {

double focusDensity(double cosTheta, double alpha) {
  constexpr double kPi = 3.14159265358979323846;
  if (alpha <= 0) return cosTheta >= 1 ? INFINITY : 0;  // every direction is the axis
  const double sin2 = std::max(0.0, 1 - cosTheta * cosTheta);
  const double d = alpha * alpha - (1 - alpha) * (1 - alpha) * sin2;
  if (d <= 0) return 0;
  const double sq = std::sqrt(d);
  double p = 0;
  for (double t : {(1 - alpha) * cosTheta + sq, (1 - alpha) * cosTheta - sq})
    if (t > 0 && t * cosTheta >= 1 - alpha) p += t * t / (2 * kPi * alpha * sq);
  return p;
}

double focusedLobeNormalization(double q, double alpha) {
  const int n = 4096;
  const double half = 1.5707963267948966;
  double z = 0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) / n * half;
    const double x = alpha * std::sin(t), y = alpha * std::cos(t) + 1 - alpha;
    const double len = std::sqrt(x * x + y * y);
    z += sampling::lobeWeight(len > 0 ? y / len : 1.0, q) * std::sin(t) * (half / n);
  }
  return z;
}

}  // namespace strata::nodes

#include "sampling/paper_sampling.h"

#include <algorithm>
#include <cmath>

namespace strata::sampling {

glm::dvec3 uniformSphere(double u1, double u2) {
  const double z = 1.0 - 2.0 * u1;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = 2.0 * M_PI * u2;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

glm::dvec3 foldToHemisphere(const glm::dvec3& r, const glm::dvec3& n) {
  return glm::dot(n, r) < 0.0 ? -r : r;
}

double maxLobeAngle(double s, double T) {
  if (!(s > 0.0) || !(T > 0.0)) return M_PI / 2;  // flat lobe or no threshold: everything
  if (T >= 1.0) return 0.0;
  // T^(1/s) through logs: no overflow for tiny s, no pow(0, ·) corner.
  const double c = std::exp(std::log(T) / s);
  return std::acos(std::clamp(c, 0.0, 1.0));
}

double focusWeight(double gammaMax) {
  const double g = std::clamp(gammaMax, 0.0, M_PI / 2);
  return std::clamp(0.5 * (1.0 + std::tan(g - M_PI / 4)), 0.0, 1.0);
}

glm::dvec3 focusDirection(const glm::dvec3& rH, const glm::dvec3& h, double alpha) {
  const glm::dvec3 v = alpha * rH + (1.0 - alpha) * h;
  const double len = glm::length(v);
  return len > 1e-12 ? v / len : h;
}

double lobeWeight(double cosine, double s) {
  if (cosine < 0.0) return 0.0;
  if (s <= 0.0) return 1.0;
  const double c = cosine;
  if (c <= 0.0) return 0.0;
  return std::exp(s * std::log(c));
}

}  // namespace strata::sampling

#pragma once
// The paper's sampling scheme (Rezk-Salama, section 5), on the CPU. The GLSL in
// shaders/common/sampling.glsl mirrors these functions; tests hold both to the closed forms.
#include <glm/glm.hpp>

namespace strata::sampling {

// Uniform direction on the unit sphere from two uniform numbers in [0, 1).
glm::dvec3 uniformSphere(double u1, double u2);

// Eq. 6: fold a sphere sample into the hemisphere around n (sgn(n·r) r). A sample exactly on
// the horizon (sgn = 0 in the paper) would vanish; we keep it as is, which has measure zero.
glm::dvec3 foldToHemisphere(const glm::dvec3& r, const glm::dvec3& n);

// Eqs. 8–9: the widest angle at which the lobe cos(γ)^s still exceeds threshold T.
// Limits, all finite: s → 0 or T → 0 give π/2 (whole hemisphere); s → ∞ or T → 1 give 0.
double maxLobeAngle(double shininess, double threshold);

// Eq. 10: the focusing weight α for a cone of half-angle γmax, clamped to [0, 1].
double focusWeight(double gammaMax);
inline double focusWeight(double shininess, double threshold) {
  return focusWeight(maxLobeAngle(shininess, threshold));
}

// Eq. 7: focus a hemisphere sample rH around h: normalize(α rH + (1 − α) h). When the sum
// cancels (only possible for α = ½ and rH = −h, outside the hemisphere), h is returned.
glm::dvec3 focusDirection(const glm::dvec3& rH, const glm::dvec3& h, double alpha);

// Phong lobe weight max(cos, 0)^s with 0^0 taken as 1 (s = 0 is the flat lobe).
double lobeWeight(double cosine, double shininess);

}  // namespace strata::sampling

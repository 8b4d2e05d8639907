#pragma once
// The paper's transmission lobe as a density, so that it can be combined with other sampling
// techniques. Eqs. 6–7 draw rH uniformly on the hemisphere about the axis a and focus it:
// d = normalize(α rH + (1 − α) a), a central projection onto the unit sphere of the sphere of
// radius α about (1 − α) a. Its density in solid angle, with θ the angle of d from a, sums over
// the points x = t d of that sphere with rH in the hemisphere (t cos θ ≥ 1 − α):
//   p_f(d) = Σ t² / (2π α √D),  D = α² − (1 − α)² sin² θ,  t = (1 − α) cos θ ± √D
// (dΩ_d = α² |d·rH| / t² dΩ_rH, and d·rH = ±√D/α). The paper's estimator Σ w L / Σ w with
// w = (a·d)^q converges to ∫ g L dω with the lobe g = w p_f / Z, Z = E[w] = ∫ w p_f dω.
// Mirrored by shaders/common/paper_lobe.glsl.
namespace strata::nodes {

double focusDensity(double cosTheta, double alpha);

// Z = E[(a·d)^q] over the focused directions: ∫₀^{π/2} cos^q θ(θ') sin θ' dθ', θ(θ') the angle
// of the focused direction whose hemisphere sample lies at θ'.
double focusedLobeNormalization(double q, double alpha);

}  // namespace strata::nodes

// The paper's focused lobe as a density in solid angle (nodes/paper_lobe.h has the derivation):
// directions d = normalize(α rH + (1 − α) a), rH uniform on the hemisphere about a, have
//   p_f(d) = Σ t² / (2π α √D),  D = α² − (1 − α)² sin² θ,  t = (1 − α) cos θ ± √D,
// over the roots with t cos θ ≥ 1 − α (θ the angle of d from a). α = 0 focuses everything on
// the axis: a delta, returned as 0 off it (no other technique can meet it there).
float focusDensity(float cosTheta, float alpha) {
  if (alpha <= 0.0) return 0.0;
  float d = alpha * alpha - (1.0 - alpha) * (1.0 - alpha) * max(0.0, 1.0 - cosTheta * cosTheta);
  if (d <= 0.0) return 0.0;
  float sq = sqrt(d), p = 0.0;
  float t1 = (1.0 - alpha) * cosTheta + sq, t2 = (1.0 - alpha) * cosTheta - sq;
  if (t1 > 0.0 && t1 * cosTheta >= 1.0 - alpha) p += t1 * t1;
  if (t2 > 0.0 && t2 * cosTheta >= 1.0 - alpha) p += t2 * t2;
  return p / (6.28318530718 * alpha * sq);
}

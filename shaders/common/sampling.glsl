// Eqs. 6–7 and the Phong lobe weight; mirrors core/sampling/paper_sampling.cpp.

// Eq. 6: sgn(n·r) r, the sphere sample folded into the hemisphere around n.
vec3 foldToHemisphere(vec3 r, vec3 n) { return dot(n, r) < 0.0 ? -r : r; }

// Eq. 7: normalize(α rH + (1 − α) h); h when the sum cancels.
vec3 focusDirection(vec3 rH, vec3 h, float alpha) {
  vec3 v = alpha * rH + (1.0 - alpha) * h;
  float len = length(v);
  return len > 1e-12 ? v / len : h;
}

// max(cos, 0)^s with 0^0 = 1; exp/log keeps huge exponents finite.
float lobeWeight(float c, float s) {
  if (c < 0.0) return 0.0;
  if (s <= 0.0) return 1.0;
  if (c <= 0.0) return 0.0;
  return exp(s * log(c));
}

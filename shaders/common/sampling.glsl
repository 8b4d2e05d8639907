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

// Importance sampling (IsoBeauty's `sampler: importance`).

// An orthonormal basis around unit n (Duff et al. 2017), no branches on the pole.
void basisAround(vec3 n, out vec3 t, out vec3 b) {
  float s = n.z >= 0.0 ? 1.0 : -1.0;
  float a = -1.0 / (s + n.z);
  float c = n.x * n.y * a;
  t = vec3(1.0 + s * n.x * n.x * a, s * c, -s * n.x);
  b = vec3(c, s + n.y * n.y * a, -n.y);
}

vec3 aroundAxis(vec3 axis, float cosTheta, float phi) {
  vec3 t, b;
  basisAround(axis, t, b);
  float sinTheta = sqrt(max(0.0, 1.0 - cosTheta * cosTheta));
  return normalize(sinTheta * (cos(phi) * t + sin(phi) * b) + cosTheta * axis);
}

// A uniform direction on the sphere from two uniforms.
vec3 uniformSphere(vec2 u) {
  float z = 1.0 - 2.0 * u.x;
  float r = sqrt(max(0.0, 1.0 - z * z));
  float phi = 6.28318530718 * u.y;
  return vec3(r * cos(phi), r * sin(phi), z);
}

// Cosine-weighted about n: pdf cos θ / π.
vec3 cosineHemisphere(vec2 u, vec3 n) { return aroundAxis(n, sqrt(1.0 - u.x), 6.28318530718 * u.y); }

// The normalized Phong lobe about r: pdf (s + 1)/(2π) (r·ω)^s. cos θ = u^(1/(s+1)) through
// exp/log so s = 10^6 stays finite (it gives cos θ → 1, the mirror direction).
vec3 phongLobe(vec2 u, vec3 r, float s) {
  float cosTheta = exp(log(max(1.0 - u.x, 1e-30)) / (s + 1.0));
  return aroundAxis(r, cosTheta, 6.28318530718 * u.y);
}

// Real spherical harmonics to order 2 (bands l = 0, 1, 2: nine coefficients), the basis of the
// light cache and of FastScatter's prefiltered environment. Mirrors nodes/spherical_harmonics.h.
//
// A function f on the sphere is stored as c_lm = ∫ f(ω) Y_lm(ω) dω. Convolving it with a kernel
// k(ω·a) that depends only on the angle to an axis a scales each band (Funk–Hecke):
//   ∫ k(ω·a) f(ω) dω = Σ_l Λ_l Σ_m c_lm Y_lm(a),  Λ_l = 2π ∫₋₁¹ k(t) P_l(t) dt.
// The clamped cosine max(t, 0) gives Λ = (π, 2π/3, π/4) (Ramamoorthi & Hanrahan 2001: the
// irradiance); the normalized Phong lobe (q + 1)/(2π) max(t, 0)^q gives
// Λ = (1, (q + 1)/(q + 2), q/(q + 3)).

const int kShCoeffs = 9;

void shBasis(vec3 d, out float y[kShCoeffs]) {
  y[0] = 0.282094792;
  y[1] = 0.488602512 * d.y;
  y[2] = 0.488602512 * d.z;
  y[3] = 0.488602512 * d.x;
  y[4] = 1.092548431 * d.x * d.y;
  y[5] = 1.092548431 * d.y * d.z;
  y[6] = 0.315391565 * (3.0 * d.z * d.z - 1.0);
  y[7] = 1.092548431 * d.x * d.z;
  y[8] = 0.546274215 * (d.x * d.x - d.y * d.y);
}

// Σ_l Λ_l Σ_m c_lm Y_lm(a) for band factors Λ = (band.x, band.y, band.z).
vec4 shConvolve(vec4 c[kShCoeffs], vec3 a, vec3 band) {
  float y[kShCoeffs];
  shBasis(a, y);
  vec4 r = band.x * c[0] * y[0];
  for (int k = 1; k < 4; ++k) r += band.y * c[k] * y[k];
  for (int k = 4; k < kShCoeffs; ++k) r += band.z * c[k] * y[k];
  return r;
}

const vec3 kShCosineBands = vec3(3.14159265358979, 2.09439510239320, 0.785398163397448);

vec3 shPhongBands(float q) { return vec3(1.0, (q + 1.0) / (q + 2.0), q / (q + 3.0)); }

// Finding isosurfaces along a ray: the crossing test FirstHit uses, shared by the passes that
// march further from a hit. Needs common/volume.glsl and uIso[NUM_SURFACES].

// Bisection on a bracket [a, b] with f(a) = fa, f(b) = fb of opposite signs, then a secant
// step inside the final bracket: the error falls by 2^-refine, then quadratically.
float refineCrossing(vec3 o, vec3 d, float a, float b, float fa, float fb, float iso, int refine) {
  for (int j = 0; j < refine; ++j) {
    float m = 0.5 * (a + b);
    float fm = sampleVolume(o + d * m) - iso;
    if ((fm < 0.0) == (fa < 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
      fb = fm;
    }
  }
  float denom = fa - fb;
  return abs(denom) > 1e-30 ? a + (b - a) * clamp(fa / denom, 0.0, 1.0) : 0.5 * (a + b);
}

// True when the field crosses isovalue iso between samples a and b.
bool crosses(float a, float b, float iso) {
  float fa = a - iso, fb = b - iso;
  return fa != fb && fa * fb <= 0.0;
}

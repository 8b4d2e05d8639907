// Per-pixel moments of a pass's own samples, so each frame's value goes out with its variance
// as an estimate: the variance among the samples divided by their count (what the
// accumulator's frame variance means). Kept beside the pass's own sums, never instead of them,
// so the estimate itself is bit for bit what it was.

// A plain mean of n samples: Welford's update, stable in float.
struct Moments {
  float n;
  vec3 mean;
  vec3 m2;
};
Moments momentsNone() { return Moments(0.0, vec3(0.0), vec3(0.0)); }
void momentsAdd(inout Moments m, vec3 x) {
  m.n += 1.0;
  vec3 d = x - m.mean;
  m.mean += d / m.n;
  m.m2 += d * (x - m.mean);
}
// s² / n; negative (unknown) with a single sample.
vec3 varianceOfMean(Moments m) {
  return m.n > 1.5 ? max(m.m2, vec3(0.0)) / (m.n * (m.n - 1.0)) : vec3(-1.0);
}

// A self-normalized mean R = Σ wᵢyᵢ / Σ wᵢ (the paper's lobe-weighted estimators). Its
// variance by the delta method, with the n/(n−1) small-sample factor:
//   Var R ≈ n/(n−1) · Σ wᵢ²(yᵢ − R)² / (Σ wᵢ)²
// (for equal weights exactly s²/n).
struct RatioMoments {
  float n, w, w2;
  vec3 w2y, w2y2;
};
RatioMoments ratioNone() { return RatioMoments(0.0, 0.0, 0.0, vec3(0.0), vec3(0.0)); }
void ratioAdd(inout RatioMoments m, float w, vec3 y) {
  m.n += 1.0;
  m.w += w;
  m.w2 += w * w;
  m.w2y += w * w * y;
  m.w2y2 += w * w * y * y;
}
vec3 varianceOfRatio(RatioMoments m, vec3 R) {
  if (m.n < 1.5 || m.w <= 0.0) return vec3(-1.0);
  vec3 s = m.w2y2 - 2.0 * R * m.w2y + R * R * m.w2;
  return max(s, vec3(0.0)) / (m.w * m.w) * (m.n / (m.n - 1.0));
}

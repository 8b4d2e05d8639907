// Shared by the Denoise passes: FirstHit's G-buffer as the guide, and the edge-stopping weights
// of the edge-avoiding à-trous filter (Dammertz et al. 2010) with the variance steering of
// SVGF (Schied et al. 2017). A weight is zero across surfaces (surface id) and from misses, so
// nothing ever mixes two surfaces or a surface with the background.
//
// The prepare pass packs what a tap needs into one texel (uGuide: octahedral normal, depth,
// surface id), so each of the 25 taps of a level reads the guide once.
uniform ivec2 uImageSize;
uniform float uSigmaNormal;  // normal weight (n_p·n_q)^σn
uniform float uSigmaDepth;   // depth tolerance, in units of the local depth gradient

const vec3 kLuma = vec3(0.2126, 0.7152, 0.0722);

struct Guide {
  int id;  // −1: miss
  vec3 n;
  float z;
};

// Octahedral mapping of unit vectors to [−1, 1]² (Meyer et al. 2010), exact to float rounding.
vec2 octEncode(vec3 n) {
  n /= abs(n.x) + abs(n.y) + abs(n.z);
  vec2 e = n.xy;
  if (n.z < 0.0) e = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
  return e;
}
vec3 octDecode(vec2 e) {
  vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
  if (n.z < 0.0) n.xy = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
  return normalize(n);
}

vec4 packGuide(vec4 position, vec3 normal, float depth) {
  return position.w < 0.0 ? vec4(0.0, 0.0, 0.0, -1.0)
                          : vec4(octEncode(normal), depth, float(int(position.w + 0.5)));
}
Guide unpackGuide(vec4 t) {
  Guide g;
  g.id = t.w < 0.0 ? -1 : int(t.w + 0.5);
  g.n = octDecode(t.xy);
  g.z = t.z;
  return g;
}

bool inImage(ivec2 q) { return all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, uImageSize)); }

// Geometry weight of q seen from p: zero across surfaces and from misses; the normals' cosine
// to the power σn; depth within σz times what the depth gradient of p predicts over the
// offset `o` (pixels), plus 0.1% of the depth so a surface facing the camera is not cut up.
float geometryWeight(Guide p, Guide q, vec2 gradient, vec2 o) {
  if (q.id != p.id || q.id < 0) return 0.0;
  float wn = pow(max(dot(p.n, q.n), 0.0), uSigmaNormal);
  float tolerance = uSigmaDepth * abs(dot(gradient, o)) + 1e-3 * abs(p.z) + 1e-12;
  return wn * exp(-abs(p.z - q.z) / tolerance);
}

// Luminance variance from per-channel variances, as if the channels' errors were fully
// correlated (one sample lights all three): (Σ wᶜ σᶜ)².
float lumaVariance(vec3 v) {
  float s = dot(kLuma, sqrt(max(v, vec3(0.0))));
  return s * s;
}

// The weights of one à-trous level, built to be the same seen from either pixel, w(p, q) =
// w(q, p), so the level can be balanced into a doubly stochastic filter (denoise_balance.comp):
// one that keeps a constant layer constant and a layer's sum what it was. A weight that trusts
// one side more than the other — the centre's depth gradient, the centre's variance alone —
// makes some pixels count for more than one pixel's worth of light in the result: under a sun
// that turned the rare bright samples down and moved the lit rims' share by up to 20%.
//
// Depth: within σz times what both depth gradients predict over the offset `o`, plus 0.1% of
// the depth, so a surface facing the camera is not cut up.
float pairGeometryWeight(Guide p, Guide q, vec2 gp, vec2 gq, vec2 o) {
  if (q.id != p.id || q.id < 0) return 0.0;
  float wn = pow(max(dot(p.n, q.n), 0.0), uSigmaNormal);
  float tolerance = uSigmaDepth * 0.5 * (abs(dot(gp, o)) + abs(dot(gq, o))) +
                    0.5e-3 * (abs(p.z) + abs(q.z)) + 1e-12;
  return wn * exp(-abs(p.z - q.z) / tolerance);
}

// Luminance: the difference over its own standard deviation, a z-test of two independent
// estimates, Var(l_p − l_q) = Var l_p + Var l_q, each the level's variance blurred 3×3 on the
// surface (Schied et al. 2017 steer by the centre's alone).
float pairLuminanceWeight(float lp, float lq, float vp, float vq, float sigma) {
  return exp(-abs(lp - lq) / (sigma * sqrt(vp + vq) + 1e-10));
}

// Denoise, first pass: the layer divided by the albedo (when one is given), its variance as an
// estimate — the layer's own where the pass measured it (ImageResource::variance), else the
// spread of the neighbourhood on the same surface (7×7, geometry-weighted, as SVGF does while
// history is short) — an optional firefly clamp, the packed guide and the depth gradient the
// weights use.
#include "common/denoise.glsl"

layout(binding = 1) uniform sampler2D uPosition;  // FirstHit: xyz world, w surface id (< 0: miss)
layout(binding = 2) uniform sampler2D uNormal;
layout(binding = 3) uniform sampler2D uDepth;     // r camera-space Z

Guide guideAt(ivec2 px) {
  Guide g;
  float w = texelFetch(uPosition, px, 0).w;
  g.id = w < 0.0 ? -1 : int(w + 0.5);
  g.n = texelFetch(uNormal, px, 0).xyz;
  g.z = texelFetch(uDepth, px, 0).r;
  return g;
}

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 4) uniform sampler2D uLayer;
layout(binding = 5) uniform sampler2D uLayerVariance;
layout(binding = 6) uniform sampler2D uAlbedo;
layout(rgba32f, binding = 0) uniform writeonly image2D uColorOut;     // rgb demodulated, a alpha
layout(rgba32f, binding = 1) uniform writeonly image2D uVarianceOut;  // rgb variance
layout(rgba32f, binding = 2) uniform writeonly image2D uGradientOut;  // rg depth gradient
layout(rgba32f, binding = 3) uniform writeonly image2D uGuideOut;     // packGuide

uniform int uHasVariance;  // 0: estimate every pixel's from its neighbourhood
uniform int uHasAlbedo;
uniform float uFirefly;    // > 0: clamp luminance to μ + k·σ of the neighbourhood (k = this)

// What the layer is divided by: the albedo where it is not (nearly) zero, else 1, so a
// channel without albedo passes through and is multiplied back by the same 1.
vec3 albedoFactor(ivec2 px) {
  if (uHasAlbedo == 0) return vec3(1.0);
  vec3 a = texelFetch(uAlbedo, px, 0).rgb;
  return mix(vec3(1.0), a, greaterThan(a, vec3(1e-3)));
}

vec3 demodulated(ivec2 q) { return texelFetch(uLayer, q, 0).rgb / albedoFactor(q); }

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 layer = texelFetch(uLayer, px, 0);
  Guide p = guideAt(px);
  imageStore(uGuideOut, px,
             packGuide(texelFetch(uPosition, px, 0), texelFetch(uNormal, px, 0).xyz, p.z));
  if (p.id < 0) {
    imageStore(uColorOut, px, layer);
    imageStore(uVarianceOut, px, vec4(0.0));
    imageStore(uGradientOut, px, vec4(0.0));
    return;
  }
  vec3 f = albedoFactor(px);
  vec3 c = layer.rgb / f;

  // Depth gradient per pixel: central differences where both neighbours lie on this surface,
  // one-sided where one does, none where neither does.
  vec2 gradient = vec2(0.0);
  for (int axis = 0; axis < 2; ++axis) {
    ivec2 e = axis == 0 ? ivec2(1, 0) : ivec2(0, 1);
    bool a = inImage(px + e) && guideAt(px + e).id == p.id;
    bool b = inImage(px - e) && guideAt(px - e).id == p.id;
    float za = a ? guideAt(px + e).z : p.z, zb = b ? guideAt(px - e).z : p.z;
    gradient[axis] = (a && b) ? 0.5 * (za - zb) : (za - zb);
  }

  vec3 variance = uHasVariance != 0 ? texelFetch(uLayerVariance, px, 0).rgb : vec3(-1.0);
  bool known = all(greaterThanEqual(variance, vec3(0.0)));
  if (known) variance /= f * f;

  // Neighbourhood statistics on this surface: the spatial variance (7×7) and, for the firefly
  // clamp, the luminance mean and spread of the 5×5 around p without p itself.
  vec3 m1 = vec3(0.0), m2 = vec3(0.0);
  float w = 0.0;
  float l1 = 0.0, l2 = 0.0, lw = 0.0;
  if (!known || uFirefly > 0.0) {
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        ivec2 q = px + ivec2(dx, dy);
        if (!inImage(q)) continue;
        float g = geometryWeight(p, guideAt(q), gradient, vec2(dx, dy));
        if (g <= 0.0) continue;
        vec3 cq = demodulated(q);
        m1 += g * cq;
        m2 += g * cq * cq;
        w += g;
        if ((dx != 0 || dy != 0) && abs(dx) <= 2 && abs(dy) <= 2) {
          float l = dot(kLuma, cq);
          l1 += g * l;
          l2 += g * l * l;
          lw += g;
        }
      }
  }
  if (!known) {
    vec3 mean = m1 / w;
    variance = max(m2 / w - mean * mean, vec3(0.0));
  }
  if (uFirefly > 0.0 && lw > 0.0) {
    float mu = l1 / lw;
    float sigma = sqrt(max(l2 / lw - mu * mu, 0.0));
    float limit = mu + uFirefly * sigma;
    float l = dot(kLuma, c);
    if (l > limit && l > 0.0) c *= limit / l;
  }
  imageStore(uColorOut, px, vec4(c, layer.a));
  imageStore(uVarianceOut, px, vec4(variance, 0.0));
  imageStore(uGradientOut, px, vec4(gradient, 0.0, 0.0));
}

// Denoise, one à-trous level (Dammertz et al. 2010): the 5×5 B3-spline kernel with holes of
// uStep pixels, each tap weighted by the geometry (common/denoise.glsl) and by luminance,
//   w_l = exp(−|l_p − l_q| / (σl · sqrt(g₃ₓ₃(Var l_p)) + ε))
// where the variance is the current level's, blurred 3×3 on the surface (Schied et al. 2017).
// The variance goes along with the colour: Var = Σ w² Var_q / (Σ w)² (as if the taps' errors
// were independent, which after the first level they are not: the filter's own estimate).
#include "common/denoise.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 4) uniform sampler2D uColor;
layout(binding = 5) uniform sampler2D uVariance;
layout(binding = 6) uniform sampler2D uGradient;  // rg: the depth gradient
layout(binding = 7) uniform sampler2D uGuide;     // packGuide
layout(rgba32f, binding = 0) uniform writeonly image2D uColorOut;
layout(rgba32f, binding = 1) uniform writeonly image2D uVarianceOut;

uniform int uStep;
uniform float uSigmaLuminance;

const float kKernel[3] = float[3](3.0 / 8.0, 1.0 / 4.0, 1.0 / 16.0);

Guide guideAt(ivec2 q) { return unpackGuide(texelFetch(uGuide, q, 0)); }
int idAt(ivec2 q) {
  float w = texelFetch(uGuide, q, 0).w;
  return w < 0.0 ? -1 : int(w + 0.5);
}

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 cp = texelFetch(uColor, px, 0);
  vec3 vp = texelFetch(uVariance, px, 0).rgb;
  Guide p = guideAt(px);
  if (p.id < 0) {
    imageStore(uColorOut, px, cp);
    imageStore(uVarianceOut, px, vec4(vp, 0.0));
    return;
  }
  vec2 gradient = texelFetch(uGradient, px, 0).rg;

  // The luminance tolerance: this level's variance, blurred 3×3 over the same surface.
  float steer = 0.0, steerWeight = 0.0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      ivec2 q = px + ivec2(dx, dy);
      if (!inImage(q) || idAt(q) != p.id) continue;
      float k = (dx == 0 ? 0.5 : 0.25) * (dy == 0 ? 0.5 : 0.25);
      steer += k * lumaVariance(texelFetch(uVariance, q, 0).rgb);
      steerWeight += k;
    }
  float tolerance = uSigmaLuminance * sqrt(steer / steerWeight) + 1e-10;
  float lp = dot(kLuma, cp.rgb);

  vec3 sum = vec3(0.0), variance = vec3(0.0);
  float weight = 0.0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      ivec2 o = ivec2(dx, dy) * uStep;
      ivec2 q = px + o;
      if (!inImage(q)) continue;
      float w = kKernel[abs(dx)] * kKernel[abs(dy)];
      if (dx != 0 || dy != 0) {
        w *= geometryWeight(p, guideAt(q), gradient, vec2(o));
        if (w <= 0.0) continue;
        vec3 cq = texelFetch(uColor, q, 0).rgb;
        w *= exp(-abs(lp - dot(kLuma, cq)) / tolerance);
      }
      sum += w * (dx != 0 || dy != 0 ? texelFetch(uColor, q, 0).rgb : cp.rgb);
      variance += w * w * texelFetch(uVariance, q, 0).rgb;
      weight += w;
    }
  imageStore(uColorOut, px, vec4(sum / weight, cp.a));
  imageStore(uVarianceOut, px, vec4(variance / (weight * weight), 0.0));
}

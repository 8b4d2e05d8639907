// Denoise, the weights of one à-trous level: the 12 taps of each pixel's upper half
// (common/denoise_level.glsl), the other 12 being its neighbours' own.
#include "common/denoise_level.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

// One pixel's side of a tap's weight.
struct Side {
  Guide g;
  vec2 gradient;
  float luma, steer;
};
Side sideAt(ivec2 px) {
  Side s;
  s.g = guideAt(px);
  s.gradient = texelFetch(uGradient, px, 0).rg;
  s.luma = dot(kLuma, texelFetch(uColor, px, 0).rgb);
  s.steer = texelFetch(uSteer, px, 0).r;
  return s;
}

float pairWeight(Side p, ivec2 px, int dx, int dy) {
  ivec2 o = ivec2(dx, dy) * uStep;
  ivec2 q = px + o;
  if (!inImage(q) || p.g.id < 0) return 0.0;
  Side s = sideAt(q);
  float w = kKernel[abs(dx)] * kKernel[abs(dy)] *
            pairGeometryWeight(p.g, s.g, p.gradient, s.gradient, vec2(o));
  if (w <= 0.0) return 0.0;
  return w * pairLuminanceWeight(p.luma, s.luma, p.steer, s.steer, uSigmaLuminance);
}

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  Side p = sideAt(px);
  float w[12];
  for (int dy = 0; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      if (upperTap(dx, dy)) w[tapSlot(dx, dy)] = pairWeight(p, px, dx, dy);
  int base = (px.y * uImageSize.x + px.x) * 6;
  for (int i = 0; i < 6; ++i) uWeights[base + i] = packHalf2x16(vec2(w[2 * i], w[2 * i + 1]));
}

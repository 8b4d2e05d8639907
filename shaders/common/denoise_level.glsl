// What the passes of one à-trous level share (denoise_steer, _weights, _balance, _atrous): the
// 5×5 B3-spline kernel with holes of uStep pixels and each tap's weight,
//   w(p, q) = k(o) · geometry(p, q) · exp(−|l_p − l_q| / (σl · sqrt(V̄_p + V̄_q)))
// with V̄ the level's luminance variance blurred 3×3 on the surface (uSteer). The weights are
// computed once per level (denoise_weights.comp) and read by the balancing iterations and the
// filter: since w(p, q) = w(q, p), a pixel stores only the 12 taps of its upper half (dy > 0,
// or dy = 0 and dx > 0) and reads the others from the neighbour's entry for the opposite
// offset, packed two to a word as 16-bit floats: 24 bytes per pixel, shared exactly by both
// sides of a pair, so the filter stays exactly symmetric.
#include "common/denoise.glsl"

layout(binding = 4) uniform sampler2D uColor;
layout(binding = 5) uniform sampler2D uVariance;
layout(binding = 6) uniform sampler2D uGradient;  // rg: the depth gradient
layout(binding = 7) uniform sampler2D uGuide;     // packGuide
layout(binding = 8) uniform sampler2D uSteer;     // r: V̄, the blurred luminance variance
layout(binding = 9) uniform sampler2D uBalance;   // r: the balancing factor d (denoise_balance)

layout(std430, binding = 2) buffer Weights { uint uWeights[]; };  // 6 words per pixel

uniform int uStep;
uniform float uSigmaLuminance;
uniform int uHasBalance;  // 0: d = 1 everywhere (the first balancing iteration)

const float kKernel[3] = float[3](3.0 / 8.0, 1.0 / 4.0, 1.0 / 16.0);

Guide guideAt(ivec2 q) { return unpackGuide(texelFetch(uGuide, q, 0)); }
float balanceAt(ivec2 q) { return uHasBalance != 0 ? texelFetch(uBalance, q, 0).r : 1.0; }

// Where tap (dx, dy) of the upper half is kept in a pixel's 12: dy = 0 holds dx = 1, 2, then
// dy = 1 and dy = 2 hold dx = −2..2.
bool upperTap(int dx, int dy) { return dy > 0 || (dy == 0 && dx > 0); }
int tapSlot(int dx, int dy) { return dy == 0 ? dx - 1 : 2 + (dy - 1) * 5 + (dx + 2); }

float storedWeight(ivec2 px, int slot) {
  vec2 pair = unpackHalf2x16(uWeights[(px.y * uImageSize.x + px.x) * 6 + slot / 2]);
  return (slot & 1) == 0 ? pair.x : pair.y;
}

// The level's weight between px and its tap (dx, dy), q = px + (dx, dy)·uStep (returned);
// 0 outside the image, across surfaces and from misses.
float levelWeight(ivec2 px, int dx, int dy, out ivec2 q) {
  q = px + ivec2(dx, dy) * uStep;
  if (dx == 0 && dy == 0) return kKernel[0] * kKernel[0];
  if (!inImage(q)) return 0.0;
  return upperTap(dx, dy) ? storedWeight(px, tapSlot(dx, dy)) : storedWeight(q, tapSlot(-dx, -dy));
}

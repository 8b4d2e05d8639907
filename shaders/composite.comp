// Composite, one layer per dispatch, in the stack's order:
//   add:       acc += gain · layer
//   multiply:  acc *= 1 + gain · (layer − 1)   (gain 1: × layer; gain 0: layer removed)
// Coverage (alpha) is the largest of the enabled layers' alphas.
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform image2D uAccum;
layout(binding = 1) uniform sampler2D uLayer;
uniform ivec2 uImageSize;
uniform int uOp;  // 0 clear, 1 add, 2 multiply
uniform vec3 uGain;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  if (uOp == 0) {
    imageStore(uAccum, px, vec4(0.0));
    return;
  }
  vec4 acc = imageLoad(uAccum, px);
  vec4 layer = texelFetch(uLayer, px, 0);
  if (uOp == 1)
    acc.rgb += uGain * layer.rgb;
  else
    acc.rgb *= vec3(1.0) + uGain * (layer.rgb - vec3(1.0));
  acc.a = max(acc.a, layer.a);
  imageStore(uAccum, px, acc);
}

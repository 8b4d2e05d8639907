// Composite, one layer per dispatch, in the stack's order:
//   add:       acc += gain · layer
//   multiply:  acc *= 1 + gain · (layer − 1)   (gain 1: × layer; gain 0: layer removed)
// Coverage (alpha) is the largest of the enabled layers' alphas.
//
// Beside it, the variance of the composite as an estimate, from the layers' own (those that
// carry one; a deterministic layer adds none), as if the layers' errors were independent:
//   add:       Var acc += gain² · Var layer
//   multiply:  Var acc  = m² · Var acc + (gain · acc)² · Var layer,   m = 1 + gain · (layer − 1)
// (the delta method: exact for add, first order for multiply). A layer whose variance is not
// known yet (< 0) makes the composite's unknown too.
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform image2D uAccum;
layout(rgba32f, binding = 2) uniform image2D uAccumVariance;
layout(binding = 1) uniform sampler2D uLayer;
layout(binding = 3) uniform sampler2D uLayerVariance;
uniform ivec2 uImageSize;
uniform int uOp;  // 0 clear, 1 add, 2 multiply
uniform vec3 uGain;
uniform int uHasLayerVariance;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  if (uOp == 0) {
    imageStore(uAccum, px, vec4(0.0));
    imageStore(uAccumVariance, px, vec4(0.0));
    return;
  }
  vec4 acc = imageLoad(uAccum, px);
  vec4 layer = texelFetch(uLayer, px, 0);
  vec3 var = imageLoad(uAccumVariance, px).rgb;
  vec3 layerVar = uHasLayerVariance != 0 ? texelFetch(uLayerVariance, px, 0).rgb : vec3(0.0);
  bvec3 unknown = bvec3(var.r < 0.0 || layerVar.r < 0.0, var.g < 0.0 || layerVar.g < 0.0,
                        var.b < 0.0 || layerVar.b < 0.0);
  if (uOp == 1) {
    var += uGain * uGain * layerVar;
    acc.rgb += uGain * layer.rgb;
  } else {
    vec3 m = vec3(1.0) + uGain * (layer.rgb - vec3(1.0));
    var = m * m * var + (uGain * acc.rgb) * (uGain * acc.rgb) * layerVar;
    acc.rgb *= m;
  }
  var = mix(var, vec3(-1.0), unknown);
  acc.a = max(acc.a, layer.a);
  imageStore(uAccum, px, acc);
  imageStore(uAccumVariance, px, vec4(var, 0.0));
}

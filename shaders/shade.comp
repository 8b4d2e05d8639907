// Shade: the lightest shading strata offers, for previews and for comparing with classic ray
// casters: Phong with a headlight (the light sits at the eye), no sampling, no environment.
//   colour = albedo · (ambient + diffuse · max(n·l, 0)) + specular · max(r·v, 0)^shininess
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D uPosition;
layout(binding = 2) uniform sampler2D uNormal;
layout(rgba32f, binding = 0) uniform writeonly image2D uImage;

uniform ivec2 uImageSize;
uniform vec3 uEye;
uniform vec3 uAlbedo[NUM_SURFACES];
uniform float uAmbient, uDiffuse, uSpecular, uShininess;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 P = texelFetch(uPosition, px, 0);
  if (P.w < 0.0) {
    imageStore(uImage, px, vec4(0.0));
    return;
  }
  int k = clamp(int(P.w + 0.5), 0, NUM_SURFACES - 1);
  vec3 n = normalize(texelFetch(uNormal, px, 0).xyz);
  vec3 v = normalize(uEye - P.xyz);
  float ndl = max(dot(n, v), 0.0);
  // Mirror of the light (= the view) about n; pow(0, 0) is left out so shininess 0 is flat.
  float rdv = max(dot(reflect(-v, n), v), 0.0);
  float spec = uShininess > 0.0 ? pow(rdv, uShininess) : 1.0;
  vec3 c = uAlbedo[k] * (uAmbient + uDiffuse * ndl) + uSpecular * spec * float(ndl > 0.0);
  imageStore(uImage, px, vec4(c, 1.0));
}

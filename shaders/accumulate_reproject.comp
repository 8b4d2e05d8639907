// Carries a running estimate (core/exec/accumulator.h) from the previous view to the new one
// through the exact hit positions of the isosurface: each new hit is projected into the
// previous camera, and the history there is read bilinearly over the four texels around that
// sub-pixel position, each kept only when it saw the same point — the same surface id, a
// normal within ~25°, a hit within kPlaneTolerance pixel footprints of the new point's tangent
// plane (a depth test that allows for the surface's slope) and within kDistanceTolerance
// footprints of the point itself. The last is for grazing views: there one pixel spans a long
// stretch of surface, so a texel beside the new point on its tangent plane may have seen a
// point far along it, lit otherwise: accepted, such texels made the silhouettes' specular
// drift bright along an orbit (the layer's mean +5.7% by frame 24 of graphs/shot-orbit.yaml
// with 4 passes of history; +2.2% with this test; docs/shots.md). The bilinear weights are
// renormalized over the texels that pass; none passing (a disocclusion, a new surface, a point
// outside the old view) leaves no history. Blending sums and counts with the same weights
// keeps the mean a weighted mean of the neighbours' means.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D uPrevSum;
layout(binding = 2) uniform sampler2D uPrevCompensation;
layout(binding = 3) uniform sampler2D uPrevMoments;
layout(binding = 4) uniform sampler2D uPrevWithin;
layout(binding = 5) uniform sampler2D uPrevPosition;
layout(binding = 6) uniform sampler2D uPrevNormal;
layout(binding = 7) uniform sampler2D uPosition;
layout(binding = 8) uniform sampler2D uNormal;
layout(rgba32f, binding = 0) uniform writeonly image2D uSum;
layout(rgba32f, binding = 1) uniform writeonly image2D uCompensation;
layout(rgba32f, binding = 2) uniform writeonly image2D uMoments;
layout(rgba32f, binding = 3) uniform writeonly image2D uWithin;

uniform ivec2 uImageSize;
uniform ivec2 uPrevImageSize;
uniform vec3 uPrevCamPos;
uniform vec3 uPrevCamForward;
uniform vec3 uPrevCamRight;
uniform vec3 uPrevCamUp;
uniform float uPrevTanHalfFov;
uniform vec2 uPrevJitter;
uniform float uBound;  // at most this many frames survive (< 0: all)

const float kNormalCos = 0.9;        // ~25°
const float kPlaneTolerance = 2.0;   // pixel footprints
const float kDistanceTolerance = 1.5;  // pixel footprints

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(px, uImageSize))) return;
  vec4 P = texelFetch(uPosition, px, 0);
  vec4 sum = vec4(0.0), moments = vec4(0.0), within = vec4(0.0);
  float weight = 0.0;
  if (P.w >= 0.0) {
    vec3 n = texelFetch(uNormal, px, 0).xyz;
    vec3 d = P.xyz - uPrevCamPos;
    float z = dot(d, uPrevCamForward);
    if (z > 0.0) {
      // The inverse of cameraRay (common/camera.glsl) for the previous camera.
      float aspect = float(uPrevImageSize.x) / float(uPrevImageSize.y);
      vec2 s = vec2(dot(d, uPrevCamRight), dot(d, uPrevCamUp)) / (z * uPrevTanHalfFov);
      vec2 uv = vec2((s.x / aspect + 1.0) * 0.5, (1.0 - s.y) * 0.5);
      vec2 f = uv * vec2(uPrevImageSize) - uPrevJitter;
      ivec2 i0 = ivec2(floor(f));
      vec2 t = f - vec2(i0);
      float footprint = 2.0 * z * uPrevTanHalfFov / float(uPrevImageSize.y);
      int id = int(P.w + 0.5);
      for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        ivec2 q = i0 + o;
        if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, uPrevImageSize))) continue;
        vec4 Q = texelFetch(uPrevPosition, q, 0);
        if (Q.w < 0.0 || int(Q.w + 0.5) != id) continue;
        if (dot(n, texelFetch(uPrevNormal, q, 0).xyz) < kNormalCos) continue;
        if (abs(dot(Q.xyz - P.xyz, n)) > kPlaneTolerance * footprint) continue;
        if (length(Q.xyz - P.xyz) > kDistanceTolerance * footprint) continue;
        float w = (o.x == 1 ? t.x : 1.0 - t.x) * (o.y == 1 ? t.y : 1.0 - t.y);
        if (w <= 0.0) continue;
        sum += w * (texelFetch(uPrevSum, q, 0) - texelFetch(uPrevCompensation, q, 0));
        moments += w * texelFetch(uPrevMoments, q, 0);
        within += w * texelFetch(uPrevWithin, q, 0);
        weight += w;
      }
    }
  }
  if (weight > 1e-4) {
    float s = 1.0 / weight;
    float count = moments.a * s;
    if (uBound >= 0.0 && count > uBound) s *= uBound / count;
    sum *= s;
    moments *= s;
    within *= s;
  } else {
    sum = moments = within = vec4(0.0);
  }
  imageStore(uSum, px, sum);
  imageStore(uCompensation, px, vec4(0.0));
  imageStore(uMoments, px, moments);
  imageStore(uWithin, px, within);
}

// Empty-space skipping over the volume's min–max bricks (VolumeResource::bricks). A brick whose
// value range holds no isovalue, entered from a sample on the same side of every isovalue,
// cannot contain a crossing: a march on a fixed grid of steps may jump to its last sample inside
// the brick. The samples the march then takes are ones the plain march takes too, and the ones
// skipped could not change a crossing test, so results are identical. A cut (CUT_SHAPES) adds
// bricks it wholly removes, and keeps bricks where a cap may lie. Needs volume.glsl and
// uIso[NUM_SURFACES].
uniform sampler3D uBricks;  // RG: min, max
uniform ivec3 uBrickDims;
const float kBrickMargin = 1.0 / 1024.0;  // texture filtering is not exactly convex

// Steps are at t0 + j · step along o + t d. The last j whose sample stays in the brick of step
// i's sample, or i when that brick may hold a surface.
int lastStepInEmptyBrick(vec3 o, vec3 d, float t0, float step, int i, float prev) {
  vec3 p = o + d * (t0 + float(i) * step);
  vec3 cell = toTexture(p) * vec3(uDims) / float(BRICK_SIZE);
  ivec3 b = clamp(ivec3(floor(cell)), ivec3(0), uBrickDims - 1);
  vec2 mm = texelFetch(uBricks, b, 0).rg;
  vec3 voxel = (uBoxMax - uBoxMin) / vec3(uDims);
  vec3 lo = uBoxMin + vec3(b * BRICK_SIZE) * voxel;
  vec3 hi = min(uBoxMin + vec3((b + 1) * BRICK_SIZE) * voxel, uBoxMax);
#if CUT_SHAPES > 0
  // With a cut, per surface: a brick the cut wholly removes for it holds nothing of it; one the
  // cut's boundary may pass holds a cap where the brick lies in the surface's material. The
  // ball reaches a step beyond the brick, over the segment that enters it.
  vec3 centre = 0.5 * (lo + hi);
  float reach = 0.5 * length(hi - lo) + step;
#endif
  for (int k = 0; k < NUM_SURFACES; ++k) {
    float iso = uIso[k];
    bool below = iso < mm.x - kBrickMargin && prev > iso;
    bool above = iso > mm.y + kBrickMargin && prev < iso;
#if CUT_SHAPES > 0
    float dk = cutDistance(centre, k);
    if (dk < -reach) continue;
#if CUT_CAPS
    if (below && dk <= reach) return i;
#endif
#endif
    if (!below && !above) return i;
  }
  vec3 inv = 1.0 / d;
  vec3 tb = max((lo - o) * inv, (hi - o) * inv);
  float tExit = min(min(tb.x, tb.y), tb.z);
  return max(i, int(floor((tExit - t0) / step)));
}

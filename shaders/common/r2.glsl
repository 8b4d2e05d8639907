// Roberts' R2 low-discrepancy sequence in 32-bit fixed point: point k after a start `shift`
// (a Cranley–Patterson rotation). The additive recurrence wraps exactly at any k.
vec2 r2Point(uvec2 shift, uint k) {
  uvec2 x = shift + k * uvec2(3242174889u, 2447445414u);
  return vec2(x >> 8u) * (1.0 / 16777216.0);
}

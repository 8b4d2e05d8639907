// An integer hash for decorrelating what neighbours draw (pixels, grid points).
uint hashU32(uint x) {
  // lowbias32 (Wellons): full avalanche, so neighbouring pixels get unrelated offsets.
  x ^= x >> 16; x *= 0x7feb352du;
  x ^= x >> 15; x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

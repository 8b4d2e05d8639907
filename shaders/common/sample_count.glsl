// The volume samples and rays a pass took, for its samples-per-ray report
// (nodes/sample_counter.h): 64-bit sums kept as two 32-bit words each, since GL 4.5 has no
// 64-bit atomics and a frame can take more than 2^32 samples (final.yaml's Scatter at 512²
// takes about 10^10). The add that carries the low word past 2^32 counts the carry.
layout(std430, binding = 0) buffer SampleCount { uint uCountLow[2]; uint uCountHigh[2]; };

void countAdd(int which, uint n) {
  uint before = atomicAdd(uCountLow[which], n);
  if (before + n < before) atomicAdd(uCountHigh[which], 1u);
}
void countSamples(uint n) { countAdd(0, n); }
void countRays(uint n) { countAdd(1, n); }

// A pass's frame in bounded chunks (core/exec/chunked_work.h). Each dispatch runs the samples
// [uChunkBegin, uChunkEnd) of the frame's uChunkSamples over one tile (a tile runs all its
// chunks before the next); a pixel keeps its partial sums between chunks in WORK_SLOTS RGBA32F
// slots of the tile's storage and finishes in the last chunk. Sample
// indices are global within the frame, so the random numbers of sample k never depend on the
// chunking, and the sums add in the same order as in one dispatch: the same bits.
//
// workCheck() ends every invocation that looped: a loop of uWorkCanary (2) passes the compiler
// cannot unroll. Where a driver stops an invocation's loops after a number of passes (llvmpipe:
// 65535, all loops together, silently), a budget already spent cuts this loop short too, and
// the invocation is counted as cut; the host redoes the frame in smaller chunks.
uniform int uChunkBegin;
uniform int uChunkEnd;
uniform int uChunkSamples;
uniform ivec2 uTileOrigin;
uniform ivec2 uTileSize;
uniform int uWorkCanary = 2;

layout(std430, binding = 7) buffer WorkCheck { uint uCutInvocations; };
#if WORK_SLOTS > 0
layout(rgba32f, binding = 7) uniform image3D uWorkState;
#endif

// This invocation's pixel, or ivec2(-1) outside the tile.
ivec2 workPixel() {
  ivec2 local = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(local, uTileSize))) return ivec2(-1);
  return uTileOrigin + local;
}

bool firstChunk() { return uChunkBegin == 0; }
bool lastChunk() { return uChunkEnd >= uChunkSamples; }

#if WORK_SLOTS > 0
// This invocation's partial sums so far: zero in the first chunk, else what the chunk before
// stored.
vec4 workLoad(int slot) {
  return firstChunk() ? vec4(0.0) : imageLoad(uWorkState, ivec3(gl_GlobalInvocationID.xy, slot));
}
void workStore(int slot, vec4 v) {
  imageStore(uWorkState, ivec3(gl_GlobalInvocationID.xy, slot), v);
}
#endif

void workCheck() {
  int passes = 0;
  for (int i = 0; i < uWorkCanary; ++i) ++passes;
  if (passes != uWorkCanary) atomicAdd(uCutInvocations, 1u);
}

#pragma once
// How a pass's frame of work is cut into dispatches. GL-free, so it is unit-tested without a
// context: the chunks follow from the counts and the budgets alone, never from timing, so a
// render is the same bit for bit run to run and the same as one dispatch wherever one dispatch
// fits (each pixel adds its samples in the same order either way).
//
// Two budgets bound a dispatch (docs/work-budgets.md):
//  - loop passes per invocation: every loop iteration of one shader invocation, all loops
//    together. Mesa's llvmpipe stops every loop of an invocation after 65535 of them, silently
//    (gallivm's loop limiter); a GPU has no such limit but a long invocation is a long dispatch.
//  - loop passes per dispatch (invocations × passes): what keeps one dispatch short enough for a
//    display GPU's watchdog and lets progress, cancel and the editor act between dispatches.
#include <cstdint>
#include <string>
#include <vector>

namespace strata {

struct WorkBudget {
  static constexpr int64_t kDefaultLoopPasses = 32768;
  static constexpr int64_t kDefaultDispatchPasses = int64_t(1) << 30;
  int64_t loopPasses = kDefaultLoopPasses;
  int64_t dispatchPasses = kDefaultDispatchPasses;
};

// What a pass asks for in one frame, as it declares it: a grid of invocations, each running
// `samples` iterations of its sample loop. The pass states upper bounds of what one sample and
// one chunk cost in loop passes (inner loops included); the shader's own cut check
// (shaders/common/work.glsl) catches a bound that was too low.
struct WorkShape {
  int width = 1, height = 1;
  int64_t samples = 1;
  int64_t passesPerSample = 1;
  int64_t passesPerChunk = 0;  // besides the samples: setup, a resumed state, the finish
  std::string sampleText;      // what one sample is, for errors ("a (primary, secondary) pair")
  // Samples that share work when a chunk holds them all (Scatter's secondaries of one primary:
  // a chunk that starts inside a primary retraces its first leg). Chunks hold whole multiples
  // of it wherever the loop budget allows, and the image is tiled smaller for that instead.
  int64_t alignment = 1;
};

struct WorkChunk {
  int64_t begin = 0, end = 0;                 // samples [begin, end) of the frame
  int x0 = 0, y0 = 0, width = 0, height = 0;  // the tile it covers
};

struct WorkPlan {
  int64_t samplesPerChunk = 1;
  int tileWidth = 0, tileHeight = 0;
  int64_t passesPerInvocation = 0;  // the bound of one chunk's invocation
  bool fits = true;                 // false: one sample alone costs more than the loop budget
  std::vector<WorkChunk> chunks;    // tile by tile, each tile's sample ranges in order
};

// The chunks of `shape` under `budget`. Tiles are whole rows where the dispatch budget allows
// (full-width dispatches keep a GPU occupied), multiples of 8 (the passes' work groups), and
// never smaller than 8×8.
WorkPlan planWork(const WorkShape& shape, const WorkBudget& budget);

// The budget a run asks for, bounded by what the driver allows: a measured loop limit
// (0: none found) leaves room for the shader's own check at the end of an invocation.
WorkBudget effectiveBudget(const WorkBudget& asked, int64_t driverLoopLimit);

// "" when `b` is valid, else what is wrong (for --loop-budget / --dispatch-budget).
std::string checkWorkBudget(const WorkBudget& b);

}  // namespace strata

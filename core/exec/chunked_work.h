#pragma once
// Runs a pass's frame in the bounded chunks planWork gives (exec/work_plan.h) and checks that
// the driver cut none of them. The one mechanism every marching pass uses: a pass declares its
// work (WorkShape) and how many RGBA32F slots of partial sums a pixel keeps between chunks;
// its shader includes common/work.glsl, loops over the chunk's samples with their frame-global
// indices (so sample k's random numbers never depend on the chunking), adds into its slots,
// and finishes in the last chunk.
//
// Cut work is never silent: each invocation ends with a check that its loop budget was not
// exhausted (common/work.glsl), counted in a buffer read once per frame, not per chunk. A cut
// frame is redone with chunks of half the loop passes; a cut that one sample per chunk cannot
// avoid fails the pass with its counts and the driver's limit, so no image is written.
#include <functional>
#include <memory>

#include "exec/node_impl.h"
#include "exec/work_plan.h"
#include "gl/objects.h"

namespace strata {

class ChunkedWork {
 public:
  explicit ChunkedWork(int stateSlots) : slots_(stateSlots) {}

  // Runs `program` (already bound with its inputs) over the frame: per chunk it sets
  // uChunkBegin, uChunkEnd, uChunkSamples and uTileOrigin and dispatches the tile.
  // `beforeAttempt` runs before each attempt at the frame (a retry starts the frame over: reset
  // counters there). Throws Error on a cut it cannot split away, Cancelled when the run's
  // observer asks, and Suspended when the run's time slice ends between two chunks (the editor):
  // the next call for the same frame (ExecContext::frameKey) goes on from that chunk, any other
  // call abandons it.
  void run(ExecContext& ctx, GLuint program, const WorkShape& shape,
           const std::function<void()>& beforeAttempt = {});

  // The last frame's plan and how many attempts it took (1 unless a cut was found).
  const WorkPlan& plan() const { return plan_; }
  int attempts() const { return attempts_; }

 private:
  // Dispatches every chunk of plan_; true when no invocation reported a cut.
  // From chunk `first` of plan_ on.
  bool attempt(ExecContext& ctx, GLuint program, int64_t samples, size_t first);
  void bindState(ExecContext& ctx);
  void bindCuts(bool zero);

  int slots_;
  std::unique_ptr<gl::Texture> state_;  // a tile's partial sums: tile size × slots
  gl::Buffer cuts_;                     // invocations whose loop budget ran out
  WorkPlan plan_;
  int attempts_ = 0;
  // A frame suspended between chunks: its key and the chunk it goes on from (0: none).
  uint64_t resumeKey_ = 0;
  size_t resumeAt_ = 0;
};

}  // namespace strata

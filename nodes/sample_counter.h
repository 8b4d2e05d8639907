#pragma once
// A GPU counter a pass's shader adds its volume samples and rays to (an SSBO at binding 0,
// shaders/common/sample_count.glsl: 64-bit sums as low and high words), so the samples per
// ray — what empty-space skipping saves — can be reported.
#include <cstdint>

#include "gl/objects.h"

namespace strata::nodes {

class SampleCounter {
 public:
  void reset();  // zero and bind at SSBO binding 0, before the dispatch
  // After it (waits for the GPU): the samples (0) or the rays (1).
  uint64_t read(int index = 0) const;

 private:
  gl::Buffer buffer_;
};

}  // namespace strata::nodes

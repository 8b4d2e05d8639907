#pragma once
// A GPU counter a pass's shader adds its volume samples to (an SSBO at binding 0), so the
// samples per ray — what empty-space skipping saves — can be reported.
#include <cstdint>

#include "gl/objects.h"

namespace strata::nodes {

class SampleCounter {
 public:
  void reset();  // zero and bind at SSBO binding 0, before the dispatch
  // After it (waits for the GPU): the buffer's first or second uint (samples, rays).
  uint32_t read(int index = 0) const;

 private:
  gl::Buffer buffer_;
};

}  // namespace strata::nodes

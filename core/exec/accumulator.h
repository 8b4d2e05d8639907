#pragma once
// The running estimate of a stochastic pass: frames of samples added up with compensated
// summation; reset when the executor says the pass's inputs or parameters changed.
#include <memory>

#include "exec/gpu_services.h"

namespace strata {

class Accumulator {
 public:
  // Adds `frame` (reset: starts over with it) and returns the mean of all frames so far as a
  // texture of its own, safe to publish.
  std::shared_ptr<gl::Texture> add(GpuServices& gpu, const gl::Texture& frame, bool reset,
                                   const std::string& requester);
  int64_t frames() const { return frames_; }

 private:
  std::unique_ptr<gl::Texture> sum_, compensation_;
  std::shared_ptr<gl::Texture> mean_;
  int64_t frames_ = 0;
};

}  // namespace strata

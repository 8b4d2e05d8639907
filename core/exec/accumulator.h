#pragma once
// The running estimate of a stochastic pass: frames of samples added up with compensated
// summation, beside their second moments, so every published mean carries the variance of
// itself as an estimate (ImageResource::variance). Reset when the pass's inputs or parameters
// change; carried to a new view through the hit positions when only the camera moved and the
// pass declares that its output allows it (ViewReuse).
#include <memory>
#include <string>

#include "exec/gpu_services.h"
#include "exec/resources.h"

namespace strata {

// How the next frame joins the running estimate (ExecContext::history gives it to a pass).
struct History {
  enum class Kind {
    Reset,      // start over with this frame
    Continue,   // same view: add to what is there
    Reproject,  // the camera moved: carry the estimate to the new view first
  };
  Kind kind = Kind::Reset;
  int bound = -1;  // Reproject: at most this many frames of history survive the move (−1: all)
};

struct Estimate {
  std::shared_ptr<gl::Texture> mean;      // RGBA32F
  std::shared_ptr<gl::Texture> variance;  // rgb variance of the mean (−1: unknown), a frames
};

class Accumulator {
 public:
  // Adds `frame` to the estimate and returns its mean and variance as textures of their own,
  // safe to publish. `frameVariance` (optional) is the pass's own measure of how uncertain this
  // frame's value is: per pixel, rgb = the variance among the frame's samples divided by their
  // count (negative: unknown). Without it the variance comes from the spread between frames,
  // and is unknown (−1) until there are four. `hit` is the G-buffer the frame was computed on:
  // kept for the next Reproject, which needs the previous view's positions and camera.
  //
  // Per pixel the state is: the Kahan sum of frame values and its compensation, the frame
  // count n (fractional after a reprojection blends neighbours), Welford's M2 of the frame
  // values, and the sum of the frames' own variances. The variance of the mean is
  //   (mean of the frames' own variances) / n   where the pass measured them, else
  //   M2 / (n (n − 1))                          from the frames' spread, for n ≥ 4.
  Estimate add(GpuServices& gpu, const gl::Texture& frame, const gl::Texture* frameVariance,
               const History& history, std::shared_ptr<const HitResource> hit,
               const std::string& requester);
  // The plain form: reset or continue, no per-frame variance.
  std::shared_ptr<gl::Texture> add(GpuServices& gpu, const gl::Texture& frame, bool reset,
                                   const std::string& requester);
  int64_t frames() const { return frames_; }  // added since the last reset

 private:
  struct State {
    std::unique_ptr<gl::Texture> sum, compensation, moments, within;
    bool fits(int w, int h) const { return sum && sum->width() == w && sum->height() == h; }
  };
  State make(GpuServices& gpu, int w, int h) const;
  // Fills `spare_` with the estimate carried from the previous view to `hit`'s, then swaps.
  void reproject(GpuServices& gpu, const HitResource& hit, int bound, const std::string& requester);

  State state_, spare_;
  std::shared_ptr<const HitResource> previousHit_;
  std::shared_ptr<gl::Texture> mean_, variance_;
  int64_t frames_ = 0;
};

}  // namespace strata

#pragma once
// Flicker, measured: an image sequence against a reference sequence, per layer, and a sequence's
// own frame-to-frame change. GL-free (images as read from files), unit-tested on sequences whose
// values the test computes by hand.
//
//   frame RMSE     sqrt(mean over frames, pixels, channels of (I_t − R_t)² − v_t)
//   temporal RMSE  sqrt(mean over t ≥ 1 of ((I_t − I_{t−1}) − (R_t − R_{t−1}))² − (v_t + v_{t−1}))
//   flicker        mean over t ≥ 1 of |I_t − I_{t−1}|   (of a still camera: the noise that moves)
//
// v_t is the reference's variance of its mean where the reference carries it (an Output layer
// written with `variance: true`, `<layer>_var` beside `<layer>`), else 0: the reference's own
// noise taken out of the squared errors, so a reference of a few hundred passes measures like a
// converged one. A mean below zero (noise larger than the error) reads as 0.
#include <string>
#include <vector>

#include "io/image_io.h"

namespace strata::stats {

struct SequenceLayer {
  std::string layer;  // "beauty" for the bare R, G, B, A channels
  double frameRmse = 0, temporalRmse = 0;
  double flicker = 0;           // of the sequence checked
  double referenceFlicker = 0;  // of the reference
  bool varianceSubtracted = false;
};

// `reference` empty: the flicker alone (frameRmse and temporalRmse stay 0). Throws strata::Error
// when frame counts or sizes differ, or a sequence has fewer than two frames.
std::vector<SequenceLayer> compareSequences(const std::vector<io::Image>& frames,
                                            const std::vector<io::Image>& reference);

}  // namespace strata::stats

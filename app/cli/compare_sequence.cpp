#include "cli/compare_sequence.h"

#include <cstdio>
#include <iostream>

#include "anim/animation.h"
#include "io/image_io.h"
#include "stats/temporal_error.h"

namespace strata::app {

int compareSequence(const std::string& a, const std::string& b, const std::string& range) {
  try {
    // The range as a shot's: FIRST-LAST (one frame is no sequence).
    anim::Animation whole;
    whole.first = -1000000000;
    whole.last = 1000000000;
    std::vector<int64_t> frames;
    if (const std::string e = anim::shotFrames(whole, range, 1, frames); !e.empty()) {
      std::cerr << "strata compare: " << e << "\n";
      return 2;
    }
    std::vector<io::Image> seq, ref;
    for (const int64_t f : frames) {
      seq.push_back(io::readImage(anim::framePath(a, f)));
      if (!b.empty()) ref.push_back(io::readImage(anim::framePath(b, f)));
    }
    const auto layers = stats::compareSequences(seq, ref);
    std::printf("%zu frames, %s%s%s\n", frames.size(), anim::framePath(a, frames.front()).c_str(),
                b.empty() ? "" : " against ",
                b.empty() ? "" : anim::framePath(b, frames.front()).c_str());
    if (b.empty()) {
      std::printf("%-20s %14s\n", "layer", "flicker");
      for (const auto& l : layers) std::printf("%-20s %14.6g\n", l.layer.c_str(), l.flicker);
      std::printf(
          "flicker: mean |I_t - I_t-1| over pixels and channels (a still camera's moving "
          "noise)\n");
      return 0;
    }
    std::printf("%-20s %14s %14s %14s %14s %10s\n", "layer", "frame_rmse", "temporal_rmse",
                "flicker", "flicker_ref", "ref_noise");
    for (const auto& l : layers)
      std::printf("%-20s %14.6g %14.6g %14.6g %14.6g %10s\n", l.layer.c_str(), l.frameRmse,
                  l.temporalRmse, l.flicker, l.referenceFlicker,
                  l.varianceSubtracted ? "out" : "in");
    std::printf(
        "temporal_rmse: of (I_t - I_t-1) - (R_t - R_t-1); ref_noise out: the reference's variance "
        "(its <layer>_var) subtracted from the squared errors\n");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "strata compare: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace strata::app

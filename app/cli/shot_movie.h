#pragma once
// The MP4 preview of a rendered shot: its PNG frames through ffmpeg (H.264, yuv420p, so any
// player takes it), when ffmpeg is on PATH. Each frame is held `step` frames of the shot, so
// the preview plays in the shot's time even when only every Nth frame was rendered. Written
// to a temporary name and renamed: an interrupted encode leaves no half-written movie.
#include <string>
#include <vector>

namespace strata::app {

struct MovieResult {
  bool written = false;
  std::string message;  // what was written, or why not
};

// `frames` are the PNGs in shot order; `out` the movie's path.
MovieResult writeShotMovie(const std::vector<std::string>& frames, double fps, int64_t step,
                           const std::string& out);

}  // namespace strata::app

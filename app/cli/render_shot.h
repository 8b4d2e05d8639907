#pragma once
// Rendering one image (a still, or one frame of a shot) with its progressive passes, and a
// graph's whole shot frame by frame: `strata render GRAPH --shot [--range A-B] [--step N]`.
#include <string>

#include "anim/animation.h"
#include "cli/pass_progress.h"
#include "exec/executor.h"

namespace strata::app {

struct RenderRequest {
  uint32_t seed = 1;
  int passes = 1;  // progressive passes per image (`--passes`)
  std::string outDir;
  WorkBudget budget;
  bool profile = false;
};

// The progressive loop of one image: `passes` runs, the outputs written after the last (none
// when `rs.writeOutputs` is off: a shot's history frame). The
// report holds the first run's times (everything ran) and the last run's files and samples.
RunReport renderImage(Executor& exec, const RunSettings& rs, int passes, PassProgress& progress);

// Pass `pass` of `passes` of one image, from its first pass's settings: a shot's pass index
// counted on, a shot frame's start only at the first pass, the outputs written only after the
// last. RunSettings::frame stays the caller's to count.
RunSettings passOf(const RunSettings& first, int pass, int passes);

struct ShotRequest {
  std::string range;  // "A-B" or "A"; "" = the animation's frames
  int64_t step = 1;
  bool movie = true;  // an MP4 preview of each Output's PNGs, where ffmpeg is installed
  // Reuse along the shot: passes of history each carried estimate keeps from frame to frame
  // (0: every frame on its own, bit for bit what it is rendered alone), and the frames before
  // the range rendered first as history when the range starts inside the shot.
  int reuse = -1;  // -1: the animation's `reuse: history` (0 when it says none)
  int64_t warmup = -1;
  // Every frame with the render's seed itself (not one of its own): the noise sticks to the
  // screen and slides over the moving image. For measuring that, mostly.
  bool sameSeed = false;
};

// Reuse along the shot for the passes of `frame` (RunSettings::shotHistory and shotPass; the
// seed stays the caller's): each carried estimate keeps at most `history` passes; `continues`
// is false for the first frame of a run, which has nothing before it to carry; `from`, the
// frame the run began at, goes into the header beside the history.
void setShotReuse(RunSettings& rs, const anim::Animation& a, int history, int64_t frame, int passes,
                  bool continues, int64_t from);

// Every frame of the graph's shot: its tracks applied at the frame, its Output paths numbered
// (anim::framePath), its seed anim::frameSeed(seed, frame), its frame and track values in the
// EXR header. One executor for the shot keeps what a frame's values do not touch. Prints a
// line per frame with the shot's time left; false (after saying why) when a frame failed or
// the graph has no shot. Throws Cancelled on Ctrl-C (nothing of that frame is written). After
// the last frame, each Output's PNGs become an MP4 preview beside them (cli/shot_movie.h).
bool renderShot(const Graph& g, const RenderRequest& r, const ShotRequest& s, GpuServices& gpu,
                PassProgress& progress);

}  // namespace strata::app

#pragma once
// A graph's shot: the frame range, the frame rate, and tracks that key any value `--set` can
// reach (`cam.azimuth`, `comp.layers[sss].gain`, a vector or colour as a whole). GL-free; the
// graph file's `animation:` section loads into it (graph/graph_animation.h) and `strata render
// --shot` renders it frame by frame.
#include <cstdint>
#include <string>
#include <vector>

#include "anim/camera_path.h"
#include "anim/curve.h"
#include "graph/diagnostics.h"

namespace strata::anim {

// A track's number as text for --set and headers: 15 significant digits (30, not
// 29.999999999999996).
std::string valueNumber(double x);

struct Track {
  std::string target;         // as `--set` names it
  std::vector<Curve> curves;  // one per component: 1 for a number, 2 to 4 for a vector
  SourceLoc loc;              // of the target's key in the file
  // The target takes whole numbers (an image size, a sample count): its values round to the
  // nearest, as Blender's integer properties do, so a curve between keys stays a valid value.
  bool whole = false;

  // The track's value at `frame` as YAML text (`0.5`, `[1, 0.25, 0]`), what `--set` parses.
  std::string valueText(double frame) const;
};

// A camera track of whole poses (`cam.pose`): sets the Camera's azimuth, elevation, distance
// and target at each frame.
struct PoseTrack {
  std::string camera;  // the Camera node's id
  CameraPath path;
  SourceLoc loc;
};

struct Animation {
  int64_t first = 1, last = 1;  // the shot's frames, inclusive
  double fps = 24;
  std::vector<Track> tracks;
  std::vector<PoseTrack> poses;
  // Reuse along the shot by default (`reuse: {history, warmup}`; strata render --reuse and
  // --warmup override): passes of history carried from frame to frame (0: every frame on its
  // own), and frames rendered before a range as its history.
  int reuseHistory = 0;
  int64_t reuseWarmup = 0;
  SourceLoc loc;
  std::string yaml;  // the section as written, saved back whole by the saver's own layout
};

// The frames of a shot to render: [first, last] of the animation or `range` ("A-B" or "A"),
// every `step`th from its start. "" or what is wrong (a range outside the animation, a step
// below 1, a malformed range).
std::string shotFrames(const Animation& a, const std::string& range, int64_t step,
                       std::vector<int64_t>& frames);

// Reuse along the shot: the frames a run of it that starts at `frame` renders first, unwritten,
// as its history: up to `warmup` of them, every `step`th before it, none before the shot's first.
std::vector<int64_t> warmupFrames(const Animation& a, int64_t frame, int64_t step, int64_t warmup);

// Reuse along the shot: the index of pass `pass` (of `passes`) of `frame` in the whole shot,
// which the stochastic passes draw that pass's samples by. It depends on the frame alone, never
// on where a range or a shard began, so a frame draws the same new samples wherever it renders.
int64_t shotPass(const Animation& a, int64_t frame, int passes, int pass);

// The seed of one frame of a shot: a hash of the render's seed and the frame number alone, so
// a frame rendered alone is the frame rendered within its shot, whatever order frames run in.
uint32_t frameSeed(uint32_t seed, int64_t frame);

// A file name for one frame: `####` (any number of #) or `%0Nd` in `path` becomes the frame
// number padded to that width; otherwise `.NNNN` (four digits, more when needed) goes before
// the extension: `head.exr` -> `head.0001.exr`.
std::string framePath(const std::string& path, int64_t frame);

// A batch item's file of one frame: its suffix before the frame number, whatever form the
// number takes (`head.exr`, `head.####.exr` and `head.%04d.exr` with `_kd-0.7` at frame 1 all
// give `head_kd-0.7.0001.exr`).
std::string framePathWithSuffix(const std::string& path, const std::string& suffix, int64_t frame);

// The preview movie of a shot whose frames are `path` (as the Output names them, numbered or
// not): the frame number's place and its separator dropped and the extension .mp4, with
// `range` ("0001-0024", or "" for the whole shot) where the number was: `head.png`,
// `head.####.png` and `head.%04d.png` give `head.mp4` or `head.0001-0024.mp4`.
std::string moviePath(const std::string& path, const std::string& range);

}  // namespace strata::anim

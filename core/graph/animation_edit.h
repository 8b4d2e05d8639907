#pragma once
// Editing a graph's shot key by key, as the editor's timeline and inspector do. Each operation
// changes one track's keys in the `animation:` section as the file holds them (YAML, so a key
// written as a map stays a map and an untouched track keeps its text) and then loads the whole
// section again with the loader's own checks: what the file could not say — a value outside
// the parameter's range anywhere on the curve (a spline's overshoot included), two keys on one
// frame, a target that takes no number — is refused here as loading would refuse it, and the
// graph is left as it was. "" on success, else what is wrong. GL-free.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "graph/graph.h"
#include "graph/registry.h"

namespace strata {

// A key at `frame` of the track `target` (as --set names it) with the value `yamlValue` (a
// number, or [x, y, z] for a vector), replacing the value of a key already on that frame (its
// interpolation kept), else a new bezier key. A graph without a shot gets one: frames 1-48 at
// 24 fps, where Blender's artists expect a timeline to start.
std::string setAnimationKey(Graph& g, const Registry& reg, const std::string& target, int64_t frame,
                            const std::string& yamlValue);
// The key of `target` at `frame` goes; the track goes with its last key.
std::string removeAnimationKey(Graph& g, const Registry& reg, const std::string& target,
                               int64_t frame);
// The key keeps its value and interpolation and moves to `to` (not onto another key).
std::string moveAnimationKey(Graph& g, const Registry& reg, const std::string& target, int64_t from,
                             int64_t to);
// The interpolation of the segment that starts at the key, and its ease ("none" drops it).
std::string setAnimationKeyInterp(Graph& g, const Registry& reg, const std::string& target,
                                  int64_t frame, const std::string& interp,
                                  const std::string& ease);
// A key on the Camera's pose track (`CAMERA.pose`): `values` are the pose's parameters
// (azimuth, elevation, distance, target) as YAML; a key on that frame is replaced whole.
std::string setPoseKey(Graph& g, const Registry& reg, const std::string& camera, int64_t frame,
                       const std::vector<std::pair<std::string, std::string>>& values);
// The shot's first and last frame and its frame rate.
std::string setShotFrames(Graph& g, const Registry& reg, int64_t first, int64_t last, double fps);

// The frames `target`'s track has keys on, in order (empty: no such track), value and pose
// tracks alike, with the interpolation name of each key's segment.
struct KeyMark {
  double frame = 0;
  std::string interp, ease;
};
std::vector<KeyMark> trackKeys(const Graph& g, const std::string& target);
// Every track's name, in the file's order.
std::vector<std::string> trackNames(const Graph& g);

}  // namespace strata

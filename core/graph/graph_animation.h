#pragma once
// The graph file's `animation:` section: loading it (every problem a file:line:col diagnostic
// naming the track, found before anything renders) and applying one frame's values.
//
//   animation:
//     frames: [1, 48]          # the shot, first and last inclusive
//     fps: 24                  # default 24
//     tracks:                  # keyed by what --set accepts
//       cam.azimuth: [[1, 0], [48, 90]]                     # [frame, value] (bezier)
//       comp.layers[sss].gain:
//         - [1, 0, linear]                                  # [frame, value, interp]
//         - {frame: 24, value: 1, interp: bezier, ease: in-out}
//       sky.rotate: [[1, 0, constant], [30, 45]]
//       cam.target: [[1, [0, 0, 0]], [48, [0, 0, 0.1]]]   # a vector as a whole
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "graph/graph.h"
#include "graph/registry.h"

namespace YAML {
class Node;
}

namespace strata {

// Reads `node` into g.animation. Tracks are checked against `g` as loaded: the target exists
// and takes numbers, and the value at every key and at every extreme between keys (a spline's
// overshoot) is one the parameter accepts.
void parseAnimation(const YAML::Node& node, const std::string& file, const Registry& reg, Graph& g,
                    Diagnostics& diags);

// Sets every track's value at `frame` in `g` (as --set would). "" or what went wrong;
// `applied` gets (target, value text) per track.
std::string applyAnimationFrame(
    Graph& g, const Registry& reg, int64_t frame,
    std::vector<std::pair<std::string, std::string>>* applied = nullptr);

// What a frame's EXR header says of it (strata:KEY attributes): the frame, the shot's frames,
// its fps, the render's seed (the frame's own is anim::frameSeed of it), and every track's value
// at the frame as `track:TARGET` (a pose track as the Camera values it sets).
std::vector<std::pair<std::string, std::string>> shotHeader(const anim::Animation& a, int64_t frame,
                                                            uint32_t renderSeed);

}  // namespace strata

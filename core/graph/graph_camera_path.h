#pragma once
// Camera tracks of whole poses in a graph's animation (`cam.pose`, anim/camera_path.h): read
// from the file with every check the scalar tracks get, and applied frame by frame as the
// Camera's azimuth, elevation, distance and target.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "anim/animation.h"
#include "graph/diagnostics.h"
#include "graph/graph.h"
#include "graph/registry.h"

namespace strata {

// `target` is "CAMERA.pose"; errors go to `diags` at their line. Keys are maps:
//   {frame: F, azimuth: A, elevation: E, distance: D, target: [x, y, z], interp: I, ease: E}
// or with `position: [x, y, z]` in place of azimuth, elevation and distance; what a key leaves
// out is the Camera node's own value.
std::optional<anim::PoseTrack> loadPoseTrack(const YAML::Node& targetNode, const YAML::Node& keys,
                                             const Graph& g, const Registry& reg,
                                             const std::string& file, Diagnostics& diags);

// The pose at `frame` as the parameters it sets, ("cam.azimuth", "35"), ...: what
// applyAnimationFrame sets and the frame's header lists.
std::vector<std::pair<std::string, std::string>> poseValues(const anim::PoseTrack& t, double frame);

}  // namespace strata

#include "graph/graph_camera_path.h"

#include <cstdio>

#include "graph/graph_editor.h"
#include "graph/graph_yaml_values.h"
#include "graph/param_view.h"

namespace strata {

namespace {

using anim::valueNumber;

bool vec3Of(const YAML::Node& n, glm::dvec3& out) {
  if (!n.IsSequence() || n.size() != 3) return false;
  for (int c = 0; c < 3; ++c)
    if (!toDouble(n[c], out[c])) return false;
  return true;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> poseValues(const anim::PoseTrack& t,
                                                            double frame) {
  const anim::OrbitPose p = t.path.at(frame);
  const std::string c = t.camera + ".";
  // Appended: GCC 12 warns (-Wrestrict, falsely) on "[" + std::string&&.
  std::string target = "[";
  target.append(valueNumber(p.target.x)).append(", ").append(valueNumber(p.target.y)).append(", ");
  target.append(valueNumber(p.target.z)).append("]");
  return {{c + "azimuth", valueNumber(p.azimuth)},
          {c + "elevation", valueNumber(p.elevation)},
          {c + "distance", valueNumber(p.distance)},
          {c + "target", target}};
}

std::optional<anim::PoseTrack> loadPoseTrack(const YAML::Node& targetNode, const YAML::Node& keys,
                                             const Graph& g, const Registry& reg,
                                             const std::string& file, Diagnostics& diags) {
  const std::string target = targetNode.Scalar();
  const std::string id = target.substr(0, target.size() - std::string(".pose").size());
  auto fail = [&](const YAML::Node& at, const std::string& what) {
    diags.error(locOf(at, file), "", "track '" + target + "': " + what);
    return std::nullopt;
  };
  const NodeSpec* cam = g.find(id);
  if (!cam || cam->type != "Camera")
    return fail(targetNode, cam ? "'" + id + "' is a " + cam->type + "; a pose track keys a Camera"
                                : "no node '" + id + "' (a pose track keys a Camera: CAMERA.pose)");
  const NodeDecl* decl = reg.find("Camera");
  const ParamView own(decl->params, cam->params);
  if (!keys.IsSequence() || keys.size() == 0)
    return fail(keys, "a pose track is a list of keys, at least one");
  std::vector<anim::PoseKey> poses;
  for (const auto& k : keys) {
    if (!k.IsMap())
      return fail(k,
                  "a pose key is a map: {frame: F, azimuth: A, elevation: E, distance: D, "
                  "target: [x, y, z]} (or position: [x, y, z] in place of the angles)");
    anim::PoseKey pk;
    pk.pose.azimuth = own.number("azimuth");
    pk.pose.elevation = own.number("elevation");
    pk.pose.distance = own.number("distance");
    pk.pose.target = glm::dvec3(own.vec3("target"));
    bool haveFrame = false, angles = false;
    std::optional<glm::dvec3> position;
    for (const auto& kv : k) {
      const std::string key = kv.first.Scalar();
      double x = 0;
      glm::dvec3 v;
      if (key == "frame" || key == "azimuth" || key == "elevation" || key == "distance") {
        if (!toDouble(kv.second, x)) return fail(kv.second, "'" + key + "' is a number");
        if (key == "frame") {
          pk.frame = x;
          haveFrame = true;
        } else {
          angles = true;
          (key == "azimuth"     ? pk.pose.azimuth
           : key == "elevation" ? pk.pose.elevation
                                : pk.pose.distance) = x;
        }
      } else if (key == "target" || key == "position") {
        if (!vec3Of(kv.second, v)) return fail(kv.second, "'" + key + "' is [x, y, z]");
        if (key == "target")
          pk.pose.target = v;
        else
          position = v;
      } else if (key == "interp") {
        if (!(kv.second.IsScalar() && anim::parseInterp(kv.second.Scalar(), pk.interp)))
          return fail(kv.second, "interpolation " + describe(kv.second) + " is not one of " +
                                     anim::interpNames());
      } else if (key == "ease") {
        if (!(kv.second.IsScalar() && anim::parseEase(kv.second.Scalar(), pk.ease)))
          return fail(kv.second,
                      "ease " + describe(kv.second) + " is not one of " + anim::easeNames());
      } else {
        return fail(kv.first, "unknown key '" + key + "' in a pose key" +
                                  suggestion(key, {"frame", "azimuth", "elevation", "distance",
                                                   "target", "position", "interp", "ease"}));
      }
    }
    if (!haveFrame) return fail(k, "a pose key needs its 'frame'");
    if (position) {
      if (angles)
        return fail(k, "a pose key gives 'position' or azimuth / elevation / distance, not both");
      const glm::dvec3 t = pk.pose.target;
      pk.pose = anim::OrbitPose::lookAt(*position, t);
    }
    poses.push_back(pk);
  }
  if (const std::string why = anim::CameraPath::check(poses); !why.empty()) return fail(keys, why);
  anim::PoseTrack track{id, anim::CameraPath(std::move(poses)), locOf(targetNode, file)};
  // Every key, and the path between them (sampled finely: a great circle can rise above both
  // its keys), as the Camera would take it.
  std::vector<double> frames;
  const auto& ks = track.path.keys();
  for (size_t i = 0; i < ks.size(); ++i) {
    frames.push_back(ks[i].frame);
    if (i + 1 < ks.size())
      for (int s = 1; s < 32; ++s)
        frames.push_back(ks[i].frame + (ks[i + 1].frame - ks[i].frame) * s / 32.0);
  }
  for (double f : frames) {
    GraphEditor editor(g, reg);
    for (const auto& [name, value] : poseValues(track, f))
      if (const std::string e = editor.setByName(name, value); !e.empty()) {
        char at[32];
        std::snprintf(at, sizeof at, "%g", f);
        return fail(targetNode, std::string("at frame ") + at + ": " + e);
      }
  }
  return track;
}

}  // namespace strata

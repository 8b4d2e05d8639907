#include "anim/camera_path.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"

namespace strata::anim {

namespace {

std::vector<Key> componentKeys(const std::vector<PoseKey>& keys, int which) {
  std::vector<Key> out;
  for (const auto& k : keys) {
    const double v = which < 0 ? k.pose.distance : k.pose.target[which];
    // The ease warps the segment's time for every component alike: the curves run linearly in
    // the warped time, applied by at().
    out.push_back({k.frame, v, k.interp, Ease::None});
  }
  return out;
}

std::string frameText(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", f);
  return buf;
}

}  // namespace

glm::dvec3 OrbitPose::direction() const {
  const double az = glm::radians(azimuth), el = glm::radians(elevation);
  return {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
}

OrbitPose OrbitPose::lookAt(const glm::dvec3& position, const glm::dvec3& target) {
  OrbitPose p;
  const glm::dvec3 offset = position - target;
  p.target = target;
  p.distance = glm::length(offset);
  const glm::dvec3 d = p.distance > 0 ? offset / p.distance : glm::dvec3(0, 1, 0);
  p.elevation = glm::degrees(std::asin(std::clamp(d.z, -1.0, 1.0)));
  p.azimuth = glm::degrees(std::atan2(d.x, d.y));
  return p;
}

std::string CameraPath::check(const std::vector<PoseKey>& keys) {
  if (keys.empty()) return "a camera path needs at least one key";
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::string key =
        "key " + std::to_string(i) + " (frame " + frameText(keys[i].frame) + ")";
    if (!std::isfinite(keys[i].frame)) return key + ": the frame is not a finite number";
    if (i > 0 && !(keys[i].frame > keys[i - 1].frame))
      return key + ": frames must increase from key to key";
    if (!(keys[i].pose.distance > 0)) return key + ": the distance must be positive";
    if (i > 0 && glm::dot(keys[i].pose.direction(), keys[i - 1].pose.direction()) < -0.9999)
      return key + " looks from the opposite side of key " + std::to_string(i - 1) +
             ": no one great circle joins them; add a key between";
  }
  return "";
}

CameraPath::CameraPath(std::vector<PoseKey> keys)
    : keys_((check(keys).empty() ? void() : throw Error(check(keys)), std::move(keys))),
      distance_(componentKeys(keys_, -1)) {
  for (int c = 0; c < 3; ++c) target_.emplace_back(componentKeys(keys_, c));
}

OrbitPose CameraPath::at(double frame) const {
  if (frame <= keys_.front().frame || keys_.size() == 1) return keys_.front().pose;
  if (frame >= keys_.back().frame) return keys_.back().pose;
  size_t i = 0;
  while (keys_[i + 1].frame <= frame) ++i;
  const PoseKey &a = keys_[i], &b = keys_[i + 1];
  const double span = b.frame - a.frame;
  const double t = a.interp == Interp::Constant ? 0.0 : easeTime(a.ease, (frame - a.frame) / span);
  const double warped = a.frame + t * span;  // the components' curves at the eased time
  OrbitPose p;
  p.distance = distance_.at(warped);
  for (int c = 0; c < 3; ++c) p.target[c] = target_[c].at(warped);
  // Slerp of the direction: the great circle from a's to b's at a steady angular rate.
  const glm::dvec3 da = a.pose.direction(), db = b.pose.direction();
  const double omega = std::acos(std::clamp(glm::dot(da, db), -1.0, 1.0));
  glm::dvec3 d = da;
  if (omega > 1e-9)
    d = (std::sin((1 - t) * omega) * da + std::sin(t * omega) * db) / std::sin(omega);
  d = glm::normalize(d);
  p.elevation = glm::degrees(std::asin(std::clamp(d.z, -1.0, 1.0)));
  // The azimuth as a turn from the segment's first key (within half a turn of it), so it reads
  // continuously along the segment whatever turn the keys were written in.
  const double az = glm::degrees(std::atan2(d.x, d.y));
  p.azimuth = a.pose.azimuth + std::remainder(az - a.pose.azimuth, 360.0);
  return p;
}

}  // namespace strata::anim

#include "graph/animation_edit.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "anim/animation.h"
#include "graph/graph_animation.h"
#include "graph/graph_yaml_values.h"

namespace strata {

namespace {

// The section as YAML; a graph without a shot starts one.
YAML::Node sectionOf(const Graph& g) {
  if (g.animation) return YAML::Load(g.animation->yaml);
  YAML::Node n(YAML::NodeType::Map);
  YAML::Node frames(YAML::NodeType::Sequence);
  frames.push_back(1);
  frames.push_back(48);
  frames.SetStyle(YAML::EmitterStyle::Flow);
  n["frames"] = frames;
  n["fps"] = 24;
  return n;
}

YAML::Node tracksOf(YAML::Node& section) {
  if (!section["tracks"] || !section["tracks"].IsMap())
    section["tracks"] = YAML::Node(YAML::NodeType::Map);
  return section["tracks"];
}

// The frame a key holds: [frame, ...] or {frame: F, ...}.
bool keyFrame(const YAML::Node& key, double& frame) {
  if (key.IsSequence() && key.size() >= 1) return toDouble(key[0], frame);
  if (key.IsMap() && key["frame"]) return toDouble(key["frame"], frame);
  return false;
}

// The index of the key on `frame` in `keys`, or -1: the nearest within half a frame, so a key
// the file put on 12.5 is the timeline's key of frame 13, where it is drawn.
int keyAt(const YAML::Node& keys, double frame) {
  if (!keys.IsSequence()) return -1;
  int best = -1;
  double nearest = 0.5;
  for (size_t i = 0; i < keys.size(); ++i) {
    double f = 0;
    if (keyFrame(keys[i], f) && std::abs(f - frame) <= nearest) {
      if (best >= 0 && std::abs(f - frame) == nearest) continue;
      best = int(i);
      nearest = std::abs(f - frame);
    }
  }
  return best;
}

// `keys` rebuilt in frame order without key `drop` (-1: none), in its own style. (Indices are
// sorted, not nodes: assigning a YAML::Node writes through to what it refers to.)
YAML::Node rebuilt(const YAML::Node& keys, int drop = -1) {
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (int(i) == drop) continue;
    double f = 0;
    keyFrame(keys[i], f);
    order.emplace_back(f, i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  YAML::Node out(YAML::NodeType::Sequence);
  out.SetStyle(keys.Style());
  for (const auto& [f, i] : order) out.push_back(YAML::Clone(keys[i]));
  return out;
}

YAML::Node flowPair(int64_t frame, const YAML::Node& value) {
  YAML::Node k(YAML::NodeType::Sequence);
  k.push_back(frame);
  k.push_back(value);
  k.SetStyle(YAML::EmitterStyle::Flow);
  return k;
}

// Loads `section` into a copy of `g` with every check of the loader; the copy replaces `g`
// only when it loads cleanly.
std::string reload(Graph& g, const Registry& reg, const YAML::Node& section) {
  Graph next = g;
  Diagnostics d;
  // A node built here has no place in the file: the messages stand without line numbers.
  parseAnimation(YAML::Load(YAML::Dump(section)), g.file, reg, next, d);
  if (!d.ok()) {
    std::string why;
    for (const auto& item : d.items()) why += (why.empty() ? "" : "; ") + item.message;
    return why;
  }
  g = std::move(next);
  return "";
}

YAML::Node parsedValue(const std::string& yaml, std::string& error) {
  try {
    YAML::Node v = YAML::Load(yaml);
    if (v.IsSequence()) v.SetStyle(YAML::EmitterStyle::Flow);
    return v;
  } catch (const YAML::Exception& e) {
    error = "'" + yaml + "' is not a value: " + e.msg;
    return {};
  }
}

std::string noKey(const std::string& target, int64_t frame) {
  return "track '" + target + "' has no key on frame " + std::to_string(frame);
}

}  // namespace

std::string setAnimationKey(Graph& g, const Registry& reg, const std::string& target, int64_t frame,
                            const std::string& yamlValue) {
  std::string error;
  const YAML::Node value = parsedValue(yamlValue, error);
  if (!error.empty()) return error;
  YAML::Node section = sectionOf(g);
  YAML::Node tracks = tracksOf(section);
  YAML::Node keys = tracks[target];
  if (!keys || !keys.IsSequence()) {
    YAML::Node fresh(YAML::NodeType::Sequence);
    fresh.SetStyle(YAML::EmitterStyle::Flow);
    fresh.push_back(flowPair(frame, value));
    tracks[target] = fresh;
    return reload(g, reg, section);
  }
  if (const int i = keyAt(keys, double(frame)); i >= 0) {
    YAML::Node k = keys[size_t(i)];
    if (k.IsSequence())
      k[1] = value;
    else if (k.IsMap())
      k["value"] = value;
  } else {
    keys.push_back(flowPair(frame, value));
    tracks[target] = rebuilt(keys);
  }
  return reload(g, reg, section);
}

std::string removeAnimationKey(Graph& g, const Registry& reg, const std::string& target,
                               int64_t frame) {
  YAML::Node section = sectionOf(g);
  YAML::Node tracks = tracksOf(section);
  const YAML::Node keys = tracks[target];
  const int i = keys ? keyAt(keys, double(frame)) : -1;
  if (i < 0) return noKey(target, frame);
  if (keys.size() == 1)
    tracks.remove(target);
  else
    tracks[target] = rebuilt(keys, i);
  return reload(g, reg, section);
}

std::string moveAnimationKey(Graph& g, const Registry& reg, const std::string& target, int64_t from,
                             int64_t to) {
  if (from == to) return "";
  YAML::Node section = sectionOf(g);
  YAML::Node tracks = tracksOf(section);
  YAML::Node keys = tracks[target];
  const int i = keys ? keyAt(keys, double(from)) : -1;
  if (i < 0) return noKey(target, from);
  if (keyAt(keys, double(to)) >= 0)
    return "track '" + target + "' already has a key on frame " + std::to_string(to);
  YAML::Node k = keys[size_t(i)];
  if (k.IsSequence())
    k[0] = to;
  else
    k["frame"] = to;
  tracks[target] = rebuilt(keys);
  return reload(g, reg, section);
}

std::string setAnimationKeyInterp(Graph& g, const Registry& reg, const std::string& target,
                                  int64_t frame, const std::string& interp,
                                  const std::string& ease) {
  YAML::Node section = sectionOf(g);
  YAML::Node tracks = tracksOf(section);
  YAML::Node keys = tracks[target];
  const int i = keys ? keyAt(keys, double(frame)) : -1;
  if (i < 0) return noKey(target, frame);
  YAML::Node k = keys[size_t(i)];
  const bool eased = !ease.empty() && ease != "none";
  if (k.IsMap()) {
    k["interp"] = interp;
    if (eased)
      k["ease"] = ease;
    else if (k["ease"])
      k.remove("ease");
  } else {
    // [frame, value, interp(, ease)]
    YAML::Node out(YAML::NodeType::Sequence);
    out.SetStyle(k.Style());
    out.push_back(k[0]);
    out.push_back(k[1]);
    out.push_back(interp);
    if (eased) out.push_back(ease);
    keys[size_t(i)] = out;
  }
  return reload(g, reg, section);
}

std::string setPoseKey(Graph& g, const Registry& reg, const std::string& camera, int64_t frame,
                       const std::vector<std::pair<std::string, std::string>>& values) {
  YAML::Node key(YAML::NodeType::Map);
  key.SetStyle(YAML::EmitterStyle::Flow);
  key["frame"] = frame;
  for (const auto& [name, yaml] : values) {
    std::string error;
    const YAML::Node v = parsedValue(yaml, error);
    if (!error.empty()) return error;
    key[name] = v;
  }
  YAML::Node section = sectionOf(g);
  YAML::Node tracks = tracksOf(section);
  const std::string target = camera + ".pose";
  YAML::Node keys = tracks[target];
  if (!keys || !keys.IsSequence()) {
    YAML::Node fresh(YAML::NodeType::Sequence);
    fresh.push_back(key);
    tracks[target] = fresh;
    return reload(g, reg, section);
  }
  if (const int i = keyAt(keys, double(frame)); i >= 0) {
    const YAML::Node old = keys[size_t(i)];
    if (old.IsMap() && old["interp"]) key["interp"] = old["interp"];
    if (old.IsMap() && old["ease"]) key["ease"] = old["ease"];
    keys[size_t(i)] = key;
  } else {
    keys.push_back(key);
    tracks[target] = rebuilt(keys);
  }
  return reload(g, reg, section);
}

std::string setShotFrames(Graph& g, const Registry& reg, int64_t first, int64_t last, double fps) {
  YAML::Node section = sectionOf(g);
  YAML::Node frames(YAML::NodeType::Sequence);
  frames.push_back(first);
  frames.push_back(last);
  frames.SetStyle(YAML::EmitterStyle::Flow);
  section["frames"] = frames;
  section["fps"] = anim::valueNumber(fps);  // 23.976, not 23.975999999999999
  return reload(g, reg, section);
}

std::vector<KeyMark> trackKeys(const Graph& g, const std::string& target) {
  std::vector<KeyMark> out;
  if (!g.animation) return out;
  for (const auto& t : g.animation->tracks)
    if (t.target == target && !t.curves.empty())
      for (const auto& k : t.curves[0].keys())
        out.push_back({k.frame, anim::interpName(k.interp), anim::easeName(k.ease)});
  for (const auto& p : g.animation->poses)
    if (p.camera + ".pose" == target)
      for (const auto& k : p.path.keys())
        out.push_back({k.frame, anim::interpName(k.interp), anim::easeName(k.ease)});
  return out;
}

std::vector<std::string> trackNames(const Graph& g) {
  std::vector<std::string> out;
  if (!g.animation) return out;
  const YAML::Node section = YAML::Load(g.animation->yaml);
  if (const YAML::Node tracks = section["tracks"]; tracks && tracks.IsMap())
    for (const auto& kv : tracks) out.push_back(kv.first.Scalar());
  return out;
}

}  // namespace strata

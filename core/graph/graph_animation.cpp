#include "graph/graph_animation.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>

#include "graph/graph_camera_path.h"
#include "graph/graph_editor.h"
#include "graph/graph_yaml_values.h"
#include "graph/param_view.h"

namespace strata {

namespace {

struct KeyText {
  double frame = 0;
  std::vector<double> value;
  anim::Interp interp = anim::Interp::Bezier;
  anim::Ease ease = anim::Ease::None;
  SourceLoc loc;
};

class AnimationLoader {
 public:
  AnimationLoader(const std::string& file, const Registry& reg, Diagnostics& diags)
      : file_(file), reg_(reg), diags_(diags) {}

  void load(const YAML::Node& node, Graph& g) {
    anim::Animation a;
    a.loc = locOf(node, file_);
    if (!node.IsMap()) {
      error(node, "", "'animation' is a map with 'frames', 'fps' and 'tracks'");
      return;
    }
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (key != "frames" && key != "fps" && key != "tracks" && key != "reuse")
        error(kv.first, "",
              "unknown key '" + key + "' in 'animation'" +
                  suggestion(key, {"frames", "fps", "tracks", "reuse"}));
    }
    const YAML::Node frames = node["frames"];
    int64_t first = 0, last = 0;
    if (!frames || !frames.IsSequence() || frames.size() != 2 || !toInt(frames[0], first) ||
        !toInt(frames[1], last)) {
      error(frames ? frames : node, "",
            "'frames' is the shot's first and last frame, [FIRST, LAST] (whole numbers)");
    } else if (std::abs(first) > 1000000000 || std::abs(last) > 1000000000) {
      error(frames, "", "'frames' are frame numbers within ±1000000000");
    } else if (last - first >= 1000000) {
      error(frames, "",
            "'frames' spans " + std::to_string(last - first + 1) +
                " frames; a shot holds at most 1000000");
    } else if (last < first) {
      error(frames, "",
            "'frames' ends (" + std::to_string(last) + ") before it starts (" +
                std::to_string(first) + ")");
    }
    a.first = first;
    a.last = last;
    if (const YAML::Node fps = node["fps"]) {
      if (!toDouble(fps, a.fps) || !(a.fps > 0) || a.fps > 1000)
        error(fps, "", "'fps' is a number of frames per second in (0, 1000]");
    }
    if (const YAML::Node reuse = node["reuse"]) loadReuse(reuse, a);
    if (const YAML::Node tracks = node["tracks"]) {
      if (!tracks.IsMap()) {
        error(tracks, "", "'tracks' is a map of a target (as --set names it) to its keys");
      } else {
        for (const auto& kv : tracks) loadTrack(kv.first, kv.second, g, a);
      }
    }
    // A pose track sets its Camera's pose: a track of one of those values would fight it.
    for (const auto& p : a.poses)
      for (const auto& t : a.tracks)
        for (const char* v : {"azimuth", "elevation", "distance", "target"})
          if (t.target == p.camera + "." + v)
            diags_.error(t.loc, "",
                         "track '" + t.target + "' keys a value that track '" + p.camera +
                             ".pose' sets: key it in the pose track, or drop one");
    a.yaml = YAML::Dump(node);
    g.animation = std::move(a);
  }

 private:
  // `reuse: {history: N, warmup: K}`: the shot's reuse along it, what --reuse / --warmup say.
  void loadReuse(const YAML::Node& n, anim::Animation& a) {
    const std::string form =
        "'reuse' is {history: N, warmup: K}: passes of history carried from frame to frame "
        "(0: none) and frames rendered before a range as its history";
    if (!n.IsMap()) return error(n, "", form);
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      int64_t v = 0;
      if (key != "history" && key != "warmup")
        error(kv.first, "",
              "unknown key '" + key + "' in 'reuse'" + suggestion(key, {"history", "warmup"}));
      else if (!toInt(kv.second, v) || v < 0 || v > (key == "history" ? 1 << 20 : 1000000))
        error(kv.second, "",
              "'" + key + "' is a whole number from 0 to " +
                  (key == "history" ? std::to_string(1 << 20) : std::string("1000000")));
      else if (key == "history")
        a.reuseHistory = int(v);
      else
        a.reuseWarmup = v;
    }
  }

  void error(const YAML::Node& at, const std::string& track, const std::string& what) {
    diags_.error(locOf(at, file_), "", (track.empty() ? "" : "track '" + track + "': ") + what);
  }

  bool parseValue(const YAML::Node& n, std::vector<double>& out) {
    out.clear();
    double x = 0;
    if (n.IsScalar() && toDouble(n, x)) {
      out.push_back(x);
      return true;
    }
    if (!n.IsSequence() || n.size() < 2 || n.size() > 4) return false;
    for (const auto& c : n) {
      if (!toDouble(c, x)) return false;
      out.push_back(x);
    }
    return true;
  }

  bool parseKey(const YAML::Node& n, const std::string& target, KeyText& k) {
    k.loc = locOf(n, file_);
    // Absent, not null: a default YAML::Node counts as present.
    std::optional<YAML::Node> frame, value, interp, ease;
    if (n.IsSequence() && n.size() >= 2 && n.size() <= 4) {
      frame = n[0];
      value = n[1];
      if (n.size() > 2) interp = n[2];
      if (n.size() > 3) ease = n[3];
    } else if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string key = kv.first.Scalar();
        if (key == "frame")
          frame = kv.second;
        else if (key == "value")
          value = kv.second;
        else if (key == "interp")
          interp = kv.second;
        else if (key == "ease")
          ease = kv.second;
        else {
          error(kv.first, target,
                "unknown key '" + key + "' in a key" +
                    suggestion(key, {"frame", "value", "interp", "ease"}));
          return false;
        }
      }
    } else {
      error(n, target,
            "a key is [frame, value], [frame, value, interp], [frame, value, interp, ease] or "
            "{frame: F, value: V, interp: I, ease: E}, got " +
                describe(n));
      return false;
    }
    if (!frame || !toDouble(*frame, k.frame)) {
      error(frame ? *frame : n, target, "a key's frame is a number");
      return false;
    }
    if (!value || !parseValue(*value, k.value)) {
      error(value ? *value : n, target,
            "a key's value is a number or a list of 2 to 4 numbers (a vector or colour)");
      return false;
    }
    if (interp && !(interp->IsScalar() && anim::parseInterp(interp->Scalar(), k.interp))) {
      error(*interp, target,
            "interpolation " + describe(*interp) + " is not one of " + anim::interpNames());
      return false;
    }
    if (ease && !(ease->IsScalar() && anim::parseEase(ease->Scalar(), k.ease))) {
      error(*ease, target, "ease " + describe(*ease) + " is not one of " + anim::easeNames());
      return false;
    }
    return true;
  }

  void loadTrack(const YAML::Node& keyNode, const YAML::Node& keys, const Graph& g,
                 anim::Animation& a) {
    const std::string target = keyNode.Scalar();
    const std::string pose = ".pose";
    if (target.size() > pose.size() &&
        target.compare(target.size() - pose.size(), pose.size(), pose) == 0) {
      if (auto t = loadPoseTrack(keyNode, keys, g, reg_, file_, diags_))
        a.poses.push_back(std::move(*t));
      return;
    }
    if (!keys.IsSequence() || keys.size() == 0) {
      error(keys, target, "a track is a list of keys, at least one");
      return;
    }
    std::vector<KeyText> parsed;
    for (const auto& k : keys) {
      KeyText kt;
      if (!parseKey(k, target, kt)) return;
      if (!parsed.empty() && kt.value.size() != parsed[0].value.size()) {
        diags_.error(
            kt.loc, "",
            "track '" + target + "': every key has " + std::to_string(parsed[0].value.size()) +
                " component(s), as the first; this one has " + std::to_string(kt.value.size()));
        return;
      }
      parsed.push_back(std::move(kt));
    }
    anim::Track t;
    t.target = target;
    t.loc = locOf(keyNode, file_);
    for (size_t c = 0; c < parsed[0].value.size(); ++c) {
      std::vector<anim::Key> ks;
      for (const auto& k : parsed) {
        ks.push_back({k.frame, k.value[c], k.interp, k.ease});
        if (const std::string why = anim::Curve::check(ks); !why.empty()) {
          diags_.error(k.loc, "", "track '" + target + "': " + why);
          return;
        }
      }
      t.curves.emplace_back(std::move(ks));
    }
    if (checkValues(t, g)) a.tracks.push_back(std::move(t));
  }

  // Every key's value and every extreme between keys, set on a copy of the graph as --set
  // would: the target must exist, take numbers, and accept each.
  bool checkValues(anim::Track& t, const Graph& g) {
    // A text parameter would take a number's text: say it is not a number instead.
    const size_t dot = t.target.find('.');
    if (dot != std::string::npos && t.target.find_first_of(".[", dot + 1) == std::string::npos)
      if (const NodeSpec* n = g.find(t.target.substr(0, dot)))
        if (const NodeDecl* decl = reg_.find(n->type))
          if (const ParamDecl* p = decl->param(t.target.substr(dot + 1))) {
            const ParamType ty = p->type;
            if (ty != ParamType::Int && ty != ParamType::Float && ty != ParamType::Vec3 &&
                ty != ParamType::Color && ty != ParamType::FloatList) {
              diags_.error(t.loc, "",
                           "track '" + t.target + "': " + n->type + "'s '" + p->name + "' is " +
                               toString(ty) + ", not a number a track can key");
              return false;
            }
            t.whole = ty == ParamType::Int;
          }
    std::vector<double> frames;
    for (const auto& k : t.curves[0].keys()) frames.push_back(k.frame);
    for (const auto& c : t.curves) {
      const anim::ValueRange r = c.range();
      // Keys whose values overflow a double make NaN between them: the keys' own check says so.
      for (double f : {r.minFrame, r.maxFrame})
        if (std::isfinite(f)) frames.push_back(f);
    }
    std::sort(frames.begin(), frames.end());
    frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
    for (double f : frames) {
      GraphEditor editor(g, reg_);
      const std::string value = t.valueText(f);
      std::string e = editor.setByName(t.target, value);
      if (e.empty()) e = nodeCheck(editor.graph(), t.target);
      if (!e.empty()) {
        const bool atKey = std::any_of(t.curves[0].keys().begin(), t.curves[0].keys().end(),
                                       [&](const anim::Key& k) { return k.frame == f; });
        const std::string at = formatValue(Value(f));
        diags_.error(t.loc, "",
                     "track '" + t.target + "' " +
                         (atKey ? "at its key of frame " : "between its keys, at frame ") + at +
                         " (value " + value + "): " + e);
        return false;
      }
    }
    return true;
  }

  // The target node's own checks of its values together (a box's min below its max, one
  // value or one per surface), as the compiler runs them: "" or the first problem.
  std::string nodeCheck(const Graph& g, const std::string& target) const {
    const NodeSpec* n = g.find(target.substr(0, target.find_first_of(".[")));
    const NodeDecl* decl = n ? reg_.find(n->type) : nullptr;
    if (!decl || !decl->check) return "";
    Diagnostics d;
    decl->check(*n, ParamView(decl->params, n->params), d);
    return d.ok() ? "" : d.items().front().message;
  }

  const std::string& file_;
  const Registry& reg_;
  Diagnostics& diags_;
};

}  // namespace

void parseAnimation(const YAML::Node& node, const std::string& file, const Registry& reg, Graph& g,
                    Diagnostics& diags) {
  AnimationLoader(file, reg, diags).load(node, g);
}

std::string applyAnimationFrame(Graph& g, const Registry& reg, int64_t frame,
                                std::vector<std::pair<std::string, std::string>>* applied) {
  if (!g.animation) return "";
  const anim::Animation a = *g.animation;
  GraphEditor editor(std::move(g), reg);
  std::string error;
  for (const auto& t : a.tracks) {
    const std::string value = t.valueText(double(frame));
    if (const std::string e = editor.setByName(t.target, value); !e.empty()) {
      error = "track '" + t.target + "' at frame " + std::to_string(frame) + ": " + e;
      break;
    }
    if (applied) applied->push_back({t.target, value});
  }
  for (const auto& p : a.poses) {
    if (!error.empty()) break;
    for (const auto& [name, value] : poseValues(p, double(frame))) {
      if (const std::string e = editor.setByName(name, value); !e.empty()) {
        error = "track '" + p.camera + ".pose' at frame " + std::to_string(frame) + ": " + e;
        break;
      }
      if (applied) applied->push_back({name, value});
    }
  }
  g = editor.graph();
  return error;
}

std::vector<std::pair<std::string, std::string>> shotHeader(const anim::Animation& a, int64_t frame,
                                                            uint32_t renderSeed) {
  std::vector<std::pair<std::string, std::string>> h{
      {"frame", std::to_string(frame)},
      {"shot", std::to_string(a.first) + "-" + std::to_string(a.last)},
      {"fps", formatValue(Value(a.fps))},
      {"render_seed", std::to_string(renderSeed)}};
  for (const auto& t : a.tracks) h.push_back({"track:" + t.target, t.valueText(double(frame))});
  for (const auto& p : a.poses)
    for (const auto& [name, value] : poseValues(p, double(frame)))
      h.push_back({"track:" + name, value});
  return h;
}

}  // namespace strata

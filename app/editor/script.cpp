#include "editor/script.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

#include "graph/diagnostics.h"

namespace strata::editor {

ScriptPlayer ScriptPlayer::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read the script");
  std::stringstream text;
  text << in.rdbuf();
  ScriptPlayer p;
  p.file_ = path;
  for (auto& s : parseScript(text.str(), path)) p.steps_.push_back(std::move(s));
  return p;
}

void ScriptPlayer::fail(const std::string& why) {
  error_ = file_ + ":" + std::to_string(stepLine_) + ": " + why;
  steps_.clear();
  micro_.clear();
}

ScriptPlayer::Found ScriptPlayer::resolve(const ScriptTarget& t, const UiMarks& marks,
                                          ImVec2& at) const {
  if (t.name.empty()) {
    at = ImVec2(t.fx + t.dx, t.fy + t.dy);
    return Found::Visible;
  }
  const MarkedRect* r = marks.find(t.name);
  if (!r) return Found::Missing;
  at = ImVec2(r->min.x + (r->max.x - r->min.x) * t.fx + t.dx,
              r->min.y + (r->max.y - r->min.y) * t.fy + t.dy);
  // A press there would land on whatever is drawn over the clipped widget, or on nothing.
  return r->shows(at) ? Found::Visible : Found::Clipped;
}

std::string ScriptPlayer::clippedMessage(const ScriptTarget& t, const UiMarks& marks,
                                         ImVec2 at) const {
  const MarkedRect& r = *marks.find(t.name);
  char where[160];
  std::snprintf(where, sizeof where, " (at %.0f,%.0f; its window shows x %.0f..%.0f, y %.0f..%.0f)",
                at.x, at.y, r.clipMin.x, r.clipMax.x, r.clipMin.y, r.clipMax.y);
  // What of its kind can be reached instead: the same widget of other rows first
  // ("comp.layers.*.gain"), then the same row, then anything of the same node or panel.
  const std::string& n = t.name;
  const std::string head = n.substr(0, n.find_first_of(".:") + 1);
  const std::string row = n.substr(0, n.find_last_of('.') + 1);
  const std::string last = n.substr(n.find_last_of('.') + 1);
  const std::vector<std::function<bool(const std::string&)>> kinds = {
      [&](const std::string& m) {
        return !head.empty() && m.rfind(head, 0) == 0 && m.size() > last.size() &&
               m.compare(m.size() - last.size() - 1, last.size() + 1, "." + last) == 0;
      },
      [&](const std::string& m) { return !row.empty() && m.rfind(row, 0) == 0; },
      [&](const std::string& m) { return !head.empty() && m.rfind(head, 0) == 0; }};
  std::string visible;
  for (const auto& kind : kinds) {
    for (const auto& m : marks.names()) {
      const MarkedRect* mr = marks.find(m);
      if (kind(m) && mr && mr->visible() && visible.size() < 300) visible += " " + m;
    }
    if (!visible.empty()) break;
  }
  const bool canvas =
      head == "node:" || head == "in:" || head == "out:" || head == "body:" || head == "link:";
  const std::string hint = canvas ? "press f to frame every node"
                           : at.y >= r.clipMax.y
                               ? "scroll its panel down first, e.g. 'scroll inspector -5'"
                               : "scroll its panel up first, e.g. 'scroll inspector 5'";
  return "'" + t.text + "' is scrolled or clipped out of view" + where + ": " + hint +
         (visible.empty() ? std::string() : "; visible:" + visible);
}

ScriptPlayer::Micro ScriptPlayer::micro(Micro::Kind k, int button, int frames) {
  Micro m;
  m.kind = k;
  m.button = button;
  m.frames = frames;
  return m;
}

void ScriptPlayer::expand(const ScriptStep& s) {
  stepLine_ = s.line;
  auto glide = [&](const ScriptTarget& t, int frames) {
    Micro m = micro(Micro::Glide, 0, frames);
    m.target = t;
    micro_.push_back(m);
  };
  if (s.verb == "move") {
    glide(s.targets[0], 6);
  } else if (s.verb == "click" || s.verb == "double-click") {
    glide(s.targets[0], 6);
    micro_.push_back(micro(Micro::Wait, 0, 1));
    const int b = s.button;
    for (int i = 0; i < (s.verb == "click" ? 1 : 2); ++i) {
      micro_.push_back(micro(Micro::Down, b));
      micro_.push_back(micro(Micro::Up, b));
    }
    micro_.push_back(micro(Micro::Wait, 0, 2));
  } else if (s.verb == "drag") {
    const int b = s.button;
    glide(s.targets[0], 6);
    micro_.push_back(micro(Micro::Wait, 0, 1));
    micro_.push_back(micro(Micro::Down, b));
    micro_.push_back(micro(Micro::Wait, 0, 1));
    glide(s.targets[1], 12);
    micro_.push_back(micro(Micro::Wait, 0, 2));
    micro_.push_back(micro(Micro::Up, b));
    micro_.push_back(micro(Micro::Wait, 0, 2));
  } else if (s.verb == "scroll") {
    glide(s.targets[0], 4);
    Micro m = micro(Micro::Wheel);
    m.amount = s.amount;
    micro_.push_back(m);
    micro_.push_back(micro(Micro::Wait, 0, 2));
  } else if (s.verb == "key") {
    Micro down = micro(Micro::KeysDown);
    down.keys = s.keys;
    Micro up = down;
    up.kind = Micro::KeysUp;
    micro_.push_back(down);
    micro_.push_back(up);
    micro_.push_back(micro(Micro::Wait, 0, 2));
  } else if (s.verb == "type") {
    Micro m = micro(Micro::Chars);
    m.text = s.text;
    micro_.push_back(m);
    micro_.push_back(micro(Micro::Wait, 0, 1));
  } else if (s.verb == "wait") {
    micro_.push_back(micro(Micro::Wait, 0, std::max(1, s.frames)));
  } else if (s.verb == "settle") {
    micro_.push_back(micro(Micro::Settle, 0, s.frames));
  } else if (s.verb == "screenshot") {
    Micro m = micro(Micro::Shot);
    m.text = s.text;
    if (!s.targets.empty()) m.target = s.targets[0];
    micro_.push_back(m);
    micro_.push_back(micro(Micro::Wait, 0, 1));
  } else if (s.verb == "expect-ran") {
    Micro m = micro(Micro::Expect);
    m.ids = s.args;
    micro_.push_back(m);
  } else if (s.verb == "crash") {
    micro_.push_back(micro(Micro::Crash));
  }
}

void ScriptPlayer::feed(ImGuiIO& io, const UiMarks& marks, ScriptHost& host) {
  if (micro_.empty() && !steps_.empty()) {
    expand(steps_.front());
    steps_.pop_front();
  }
  if (!micro_.empty()) {
    Micro& m = micro_.front();
    bool done = true;
    switch (m.kind) {
      case Micro::Glide: {
        if (glideFrame_ < 0) {
          ImVec2 to;
          const Found found = resolve(m.target, marks, to);
          if (found != Found::Visible) {
            // It may appear (or scroll into view) in a frame or two, a popup opening; then it
            // is an error.
            if (++resolveTries_ < 30) {
              done = false;
              break;
            }
            if (found == Found::Clipped) {
              fail(clippedMessage(m.target, marks, to));
              return;
            }
            std::string near;
            const std::string& stem = m.target.name;
            const std::string prefix = stem.substr(0, stem.find(':') + 1);
            for (const auto& n : marks.names())
              if (!prefix.empty() && n.rfind(prefix, 0) == 0 && near.size() < 300) near += " " + n;
            fail("nothing called '" + stem + "' is on screen" +
                 (near.empty() ? std::string() : "; on screen:" + near));
            return;
          }
          resolveTries_ = 0;
          glideFrom_ = mouse_;
          glideTo_ = to;
          glideFrame_ = 0;
        }
        // Follow a target that moves while the mouse travels (a popup centring itself).
        ImVec2 now;
        const Found found = resolve(m.target, marks, now);
        if (found != Found::Missing) glideTo_ = now;
        ++glideFrame_;
        const float t = float(glideFrame_) / float(std::max(1, m.frames));
        mouse_ = ImVec2(glideFrom_.x + (glideTo_.x - glideFrom_.x) * t,
                        glideFrom_.y + (glideTo_.y - glideFrom_.y) * t);
        done = glideFrame_ >= m.frames;
        if (done) {
          glideFrame_ = -1;
          // Where the button goes down or up must be visible then, not only when aimed at.
          if (found == Found::Clipped) {
            fail(clippedMessage(m.target, marks, now));
            return;
          }
        }
        break;
      }
      case Micro::Down:
        down_[m.button] = true;
        break;
      case Micro::Up:
        down_[m.button] = false;
        break;
      case Micro::KeysDown:
        for (int k : m.keys) held_.push_back(k);
        break;
      case Micro::KeysUp:
        for (int k : m.keys) std::erase(held_, k);
        for (int k : m.keys) io.KeysDown[k] = false;
        break;
      case Micro::Chars:
        io.AddInputCharactersUTF8(m.text.c_str());
        break;
      case Micro::Wait:
        done = --m.frames <= 0;
        break;
      case Micro::Settle:
        if (!host.settled()) {
          done = --m.frames <= 0;
          if (done) {
            fail("the viewport did not settle");
            return;
          }
        }
        break;
      case Micro::Shot: {
        ImVec2 unused;
        const MarkedRect* crop = nullptr;
        if (!m.target.text.empty()) {
          crop = marks.find(m.target.name);
          if (!crop || resolve(m.target, marks, unused) == Found::Missing) {
            fail("nothing called '" + m.target.text + "' to crop the screenshot to");
            return;
          }
        }
        host.requestScreenshot(m.text, crop);
        break;
      }
      case Micro::Wheel:
        wheel_ = m.amount;
        break;
      case Micro::Expect:
        if (host.lastExecuted() != m.ids) {
          std::string ran, want;
          for (const auto& id : host.lastExecuted()) ran += " " + id;
          for (const auto& id : m.ids) want += " " + id;
          fail("expected the last update to run" + want + ", it ran" +
               (ran.empty() ? std::string(" nothing") : ran));
          return;
        }
        break;
      case Micro::Crash:
        host.crash();
    }
    if (done) micro_.pop_front();
  }
  io.MousePos = mouse_;
  for (int b = 0; b < 5; ++b) io.MouseDown[b] = down_[b];
  io.MouseWheel += wheel_;
  wheel_ = 0;
  for (int k : held_) io.KeysDown[k] = true;
  auto held = [&](int a, int b) {
    return std::find(held_.begin(), held_.end(), a) != held_.end() ||
           std::find(held_.begin(), held_.end(), b) != held_.end();
  };
  io.KeyCtrl = held(GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL);
  io.KeyShift = held(GLFW_KEY_LEFT_SHIFT, GLFW_KEY_RIGHT_SHIFT);
  io.KeyAlt = held(GLFW_KEY_LEFT_ALT, GLFW_KEY_RIGHT_ALT);
  io.KeySuper = held(GLFW_KEY_LEFT_SUPER, GLFW_KEY_RIGHT_SUPER);
}

}  // namespace strata::editor

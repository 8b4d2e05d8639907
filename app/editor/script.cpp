#include "editor/script.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "graph/diagnostics.h"

namespace strata::editor {

namespace {

const std::map<std::string, int>& namedKeys() {
  static const std::map<std::string, int> keys = {
      {"ctrl", GLFW_KEY_LEFT_CONTROL},
      {"shift", GLFW_KEY_LEFT_SHIFT},
      {"alt", GLFW_KEY_LEFT_ALT},
      {"super", GLFW_KEY_LEFT_SUPER},
      {"delete", GLFW_KEY_DELETE},
      {"backspace", GLFW_KEY_BACKSPACE},
      {"enter", GLFW_KEY_ENTER},
      {"escape", GLFW_KEY_ESCAPE},
      {"tab", GLFW_KEY_TAB},
      {"space", GLFW_KEY_SPACE},
      {"left", GLFW_KEY_LEFT},
      {"right", GLFW_KEY_RIGHT},
      {"up", GLFW_KEY_UP},
      {"down", GLFW_KEY_DOWN},
      {"home", GLFW_KEY_HOME},
      {"end", GLFW_KEY_END},
  };
  return keys;
}

bool parseChord(const std::string& chord, std::vector<int>& keys) {
  std::stringstream ss(chord);
  std::string part;
  while (std::getline(ss, part, '+')) {
    for (auto& c : part) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (const auto it = namedKeys().find(part); it != namedKeys().end())
      keys.push_back(it->second);
    else if (part.size() == 1 && part[0] >= 'a' && part[0] <= 'z')
      keys.push_back(GLFW_KEY_A + (part[0] - 'a'));
    else if (part.size() == 1 && part[0] >= '0' && part[0] <= '9')
      keys.push_back(GLFW_KEY_0 + (part[0] - '0'));
    else if (part.size() >= 2 && part[0] == 'f' &&
             std::isdigit(static_cast<unsigned char>(part[1])))
      keys.push_back(GLFW_KEY_F1 + std::stoi(part.substr(1)) - 1);
    else
      return false;
  }
  return !keys.empty();
}

int parseButton(const std::string& b) {
  if (b == "left") return 0;
  if (b == "right") return 1;
  if (b == "middle") return 2;
  return -1;
}

std::vector<std::string> splitWords(const std::string& line) {
  std::vector<std::string> w;
  std::stringstream ss(line);
  std::string x;
  while (ss >> x) w.push_back(x);
  return w;
}

}  // namespace

ScriptPlayer ScriptPlayer::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the script");
  ScriptPlayer p;
  p.file_ = path;
  std::string line;
  int number = 0;
  static const std::map<std::string, std::pair<int, int>> arity = {
      {"move", {1, 1}},       {"click", {1, 2}},  {"double-click", {1, 1}},
      {"drag", {2, 3}},       {"scroll", {2, 2}}, {"key", {1, 1}},
      {"type", {0, 99}},      {"wait", {1, 1}},   {"settle", {0, 1}},
      {"screenshot", {1, 2}}, {"crash", {0, 0}},  {"expect-ran", {1, 99}}};
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    auto words = splitWords(line);
    Step s{number, words[0], {words.begin() + 1, words.end()}};
    const auto it = arity.find(s.verb);
    auto where = [&] { return path + ":" + std::to_string(number) + ": "; };
    if (it == arity.end()) {
      std::vector<std::string> verbs;
      for (const auto& [v, a] : arity) verbs.push_back(v);
      throw Error(where() + "unknown command '" + s.verb + "'" + suggestion(s.verb, verbs));
    }
    if (s.verb == "type") {
      const auto at = line.find("type", first) + 4;
      s.args = {at < line.size() ? line.substr(at + 1) : ""};
    } else if (int(s.args.size()) < it->second.first || int(s.args.size()) > it->second.second) {
      throw Error(where() + "'" + s.verb + "' takes " + std::to_string(it->second.first) +
                  (it->second.first == it->second.second
                       ? ""
                       : " to " + std::to_string(it->second.second)) +
                  " argument(s)");
    }
    std::vector<int> keys;
    if (s.verb == "key" && !parseChord(s.args[0], keys))
      throw Error(where() + "cannot read the key chord '" + s.args[0] +
                  "' (modifiers ctrl, shift, alt joined by + to a letter, digit or key name)");
    if ((s.verb == "click" || s.verb == "drag") && s.args.size() == (s.verb == "click" ? 2u : 3u) &&
        parseButton(s.args.back()) < 0)
      throw Error(where() + "button '" + s.args.back() + "' is not left, right or middle");
    if (s.verb == "wait" || s.verb == "scroll" || (s.verb == "settle" && !s.args.empty())) {
      try {
        (void)std::stod(s.args.back());
      } catch (...) {
        throw Error(where() + "'" + s.args.back() + "' is not a number");
      }
    }
    p.steps_.push_back(std::move(s));
  }
  return p;
}

void ScriptPlayer::fail(const std::string& why) {
  error_ = file_ + ":" + std::to_string(stepLine_) + ": " + why;
  steps_.clear();
  micro_.clear();
}

bool ScriptPlayer::resolve(const std::string& target, const UiMarks& marks, ImVec2& at) const {
  // NAME[@fx,fy][+dx,dy] or @x,y
  std::string name = target;
  float fx = 0.5f, fy = 0.5f, dx = 0, dy = 0;
  if (const auto plus = name.find_last_of('+');
      plus != std::string::npos && plus > 0 && name.find(',', plus) != std::string::npos) {
    std::sscanf(name.c_str() + plus + 1, "%f,%f", &dx, &dy);
    name = name.substr(0, plus);
  }
  if (const auto atSign = name.find('@'); atSign != std::string::npos) {
    float a = 0, b = 0;
    std::sscanf(name.c_str() + atSign + 1, "%f,%f", &a, &b);
    if (atSign == 0) {
      at = ImVec2(a + dx, b + dy);
      return true;
    }
    fx = a;
    fy = b;
    name = name.substr(0, atSign);
  }
  const MarkedRect* r = marks.find(name);
  if (!r) return false;
  at = ImVec2(r->min.x + (r->max.x - r->min.x) * fx + dx,
              r->min.y + (r->max.y - r->min.y) * fy + dy);
  return true;
}

ScriptPlayer::Micro ScriptPlayer::micro(Micro::Kind k, int button, int frames) {
  Micro m;
  m.kind = k;
  m.button = button;
  m.frames = frames;
  return m;
}

void ScriptPlayer::expand(const Step& s) {
  stepLine_ = s.line;
  auto glide = [&](const std::string& t, int frames) {
    Micro m = micro(Micro::Glide, 0, frames);
    m.target = t;
    micro_.push_back(m);
  };
  auto button = [&](size_t i) { return s.args.size() > i ? parseButton(s.args[i]) : 0; };
  if (s.verb == "move") {
    glide(s.args[0], 6);
  } else if (s.verb == "click" || s.verb == "double-click") {
    glide(s.args[0], 6);
    micro_.push_back(micro(Micro::Wait, 0, 1));
    const int b = s.verb == "click" ? button(1) : 0;
    for (int i = 0; i < (s.verb == "click" ? 1 : 2); ++i) {
      micro_.push_back(micro(Micro::Down, b));
      micro_.push_back(micro(Micro::Up, b));
    }
    micro_.push_back(micro(Micro::Wait, 0, 2));
  } else if (s.verb == "drag") {
    const int b = button(2);
    glide(s.args[0], 6);
    micro_.push_back(micro(Micro::Wait, 0, 1));
    micro_.push_back(micro(Micro::Down, b));
    micro_.push_back(micro(Micro::Wait, 0, 1));
    glide(s.args[1], 12);
    micro_.push_back(micro(Micro::Wait, 0, 2));
    micro_.push_back(micro(Micro::Up, b));
    micro_.push_back(micro(Micro::Wait, 0, 2));
  } else if (s.verb == "scroll") {
    glide(s.args[0], 4);
    Micro m = micro(Micro::Wheel);
    m.amount = std::stof(s.args[1]);
    micro_.push_back(m);
    micro_.push_back(micro(Micro::Wait, 0, 2));
  } else if (s.verb == "key") {
    Micro down = micro(Micro::KeysDown);
    parseChord(s.args[0], down.keys);
    Micro up = down;
    up.kind = Micro::KeysUp;
    micro_.push_back(down);
    micro_.push_back(up);
    micro_.push_back(micro(Micro::Wait, 0, 2));
  } else if (s.verb == "type") {
    Micro m = micro(Micro::Chars);
    m.text = s.args[0];
    micro_.push_back(m);
    micro_.push_back(micro(Micro::Wait, 0, 1));
  } else if (s.verb == "wait") {
    micro_.push_back(micro(Micro::Wait, 0, std::max(1, std::stoi(s.args[0]))));
  } else if (s.verb == "settle") {
    micro_.push_back(micro(Micro::Settle, 0, s.args.empty() ? 600 : std::stoi(s.args[0])));
  } else if (s.verb == "screenshot") {
    Micro m = micro(Micro::Shot);
    m.text = s.args[0];
    m.target = s.args.size() > 1 ? s.args[1] : "";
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
          if (!resolve(m.target, marks, to)) {
            // It may appear in a frame or two (a popup opening); then it is an error.
            if (++resolveTries_ < 30) {
              done = false;
              break;
            }
            std::string near;
            const std::string stem = m.target.substr(0, m.target.find_first_of("@+"));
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
        if (ImVec2 now; resolve(m.target, marks, now)) glideTo_ = now;
        ++glideFrame_;
        const float t = float(glideFrame_) / float(std::max(1, m.frames));
        mouse_ = ImVec2(glideFrom_.x + (glideTo_.x - glideFrom_.x) * t,
                        glideFrom_.y + (glideTo_.y - glideFrom_.y) * t);
        done = glideFrame_ >= m.frames;
        if (done) glideFrame_ = -1;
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
        if (!m.target.empty()) {
          crop = marks.find(m.target);
          if (!crop || !resolve(m.target, marks, unused)) {
            fail("nothing called '" + m.target + "' to crop the screenshot to");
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

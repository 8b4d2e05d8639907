#include "editor/script_parse.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only: nothing here links GLFW

#include <charconv>
#include <cmath>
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

// A whole, finite number: "1e99" and "nan" are refused here, not by a later std::stoi.
bool number(const std::string& s, double& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && b != e && std::isfinite(out);
}

// "a,b" as two finite numbers.
bool pair(const std::string& s, float& a, float& b) {
  const auto comma = s.find(',');
  if (comma == std::string::npos) return false;
  double x, y;
  if (!number(s.substr(0, comma), x) || !number(s.substr(comma + 1), y)) return false;
  if (std::abs(x) > 1e6 || std::abs(y) > 1e6) return false;
  a = float(x);
  b = float(y);
  return true;
}

std::vector<std::string> splitWords(const std::string& line) {
  std::vector<std::string> w;
  std::stringstream ss(line);
  std::string x;
  while (ss >> x) w.push_back(x);
  return w;
}

struct Arity {
  int min, max;
};

const std::map<std::string, Arity>& arities() {
  static const std::map<std::string, Arity> a = {
      {"move", {1, 1}},       {"click", {1, 2}},  {"double-click", {1, 1}},
      {"drag", {2, 3}},       {"scroll", {2, 2}}, {"key", {1, 1}},
      {"type", {0, 99}},      {"wait", {1, 1}},   {"settle", {0, 1}},
      {"screenshot", {1, 2}}, {"crash", {0, 0}},  {"expect-ran", {1, 99}}};
  return a;
}

}  // namespace

std::optional<ScriptTarget> parseTarget(const std::string& text) {
  ScriptTarget t;
  t.text = text;
  std::string rest = text;
  // The pixel offset is the last '+' followed by "dx,dy".
  if (const auto plus = rest.find_last_of('+'); plus != std::string::npos && plus > 0) {
    if (!pair(rest.substr(plus + 1), t.dx, t.dy)) return std::nullopt;
    rest = rest.substr(0, plus);
  }
  if (const auto at = rest.find('@'); at != std::string::npos) {
    if (!pair(rest.substr(at + 1), t.fx, t.fy)) return std::nullopt;
    t.name = rest.substr(0, at);
    // Inside the rectangle: a point beyond it would be some other widget's.
    if (!t.name.empty() && !(t.fx >= 0 && t.fx <= 1 && t.fy >= 0 && t.fy <= 1)) return std::nullopt;
  } else {
    t.name = rest;
  }
  if (t.name.find_first_of("@+") != std::string::npos) return std::nullopt;
  if (t.name.empty() && rest.find('@') == std::string::npos) return std::nullopt;
  return t;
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
    else if ((part.size() == 2 || part.size() == 3) && part[0] == 'f' &&
             std::isdigit(static_cast<unsigned char>(part[1])) &&
             (part.size() == 2 || std::isdigit(static_cast<unsigned char>(part[2]))) &&
             std::stoi(part.substr(1)) >= 1 && std::stoi(part.substr(1)) <= 25)
      keys.push_back(GLFW_KEY_F1 + std::stoi(part.substr(1)) - 1);
    else
      return false;
  }
  return !keys.empty() && !chord.empty() && chord.back() != '+';
}

int parseButton(const std::string& b) {
  if (b == "left") return 0;
  if (b == "right") return 1;
  if (b == "middle") return 2;
  return -1;
}

std::vector<ScriptStep> parseScript(const std::string& text, const std::string& file) {
  std::vector<ScriptStep> steps;
  std::stringstream in(text);
  std::string line;
  int number_ = 0;
  while (std::getline(in, line)) {
    ++number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto words = splitWords(line);
    // Blank to the stream though not to " \t" (a form feed, a vertical tab): nothing to do.
    if (words.empty()) continue;
    ScriptStep s;
    s.line = number_;
    s.verb = words[0];
    s.args.assign(words.begin() + 1, words.end());
    const std::string where = file + ":" + std::to_string(number_) + ": ";
    const auto it = arities().find(s.verb);
    if (it == arities().end()) {
      std::vector<std::string> verbs;
      for (const auto& [v, a] : arities()) verbs.push_back(v);
      throw Error(where + "unknown command '" + s.verb + "'" + suggestion(s.verb, verbs));
    }
    const Arity a = it->second;
    if (s.verb == "type") {
      // Everything after "type " as written, spaces included.
      const auto at = line.find("type", first) + 4;
      s.text = at < line.size() ? line.substr(at + 1) : "";
      s.args = {s.text};
      steps.push_back(std::move(s));
      continue;
    }
    if (int(s.args.size()) < a.min || int(s.args.size()) > a.max)
      throw Error(where + "'" + s.verb + "' takes " + std::to_string(a.min) +
                  (a.min == a.max ? "" : " to " + std::to_string(a.max)) + " argument(s)");
    auto target = [&](const std::string& t) {
      auto parsed = parseTarget(t);
      if (!parsed)
        throw Error(where + "cannot read the target '" + t +
                    "' (NAME, NAME@fx,fy with fractions in [0, 1], @x,y, each optionally "
                    "+dx,dy in pixels)");
      s.targets.push_back(*parsed);
    };
    auto button = [&](size_t i) {
      if (s.args.size() <= i) return;
      s.button = parseButton(s.args[i]);
      if (s.button < 0)
        throw Error(where + "button '" + s.args[i] + "' is not left, right or middle");
    };
    auto count = [&](const std::string& t, int lo, int hi) {
      double x;
      if (!number(t, x)) throw Error(where + "'" + t + "' is not a number");
      if (x < lo || x > hi || x != std::floor(x))
        throw Error(where + "'" + t + "' must be a whole number in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
      return int(x);
    };
    if (s.verb == "move" || s.verb == "double-click") {
      target(s.args[0]);
    } else if (s.verb == "click") {
      target(s.args[0]);
      button(1);
    } else if (s.verb == "drag") {
      target(s.args[0]);
      target(s.args[1]);
      button(2);
    } else if (s.verb == "scroll") {
      target(s.args[0]);
      double x;
      if (!number(s.args[1], x)) throw Error(where + "'" + s.args[1] + "' is not a number");
      if (std::abs(x) > 1000) throw Error(where + "scroll by at most 1000 notches");
      s.amount = float(x);
    } else if (s.verb == "key") {
      if (!parseChord(s.args[0], s.keys))
        throw Error(where + "cannot read the key chord '" + s.args[0] +
                    "' (modifiers ctrl, shift, alt joined by + to a letter, digit or key name)");
    } else if (s.verb == "wait") {
      s.frames = count(s.args[0], 0, 100000);
    } else if (s.verb == "settle") {
      s.frames = s.args.empty() ? 600 : count(s.args[0], 1, 100000);
    } else if (s.verb == "screenshot") {
      s.text = s.args[0];
      if (s.args.size() > 1) target(s.args[1]);
    }
    steps.push_back(std::move(s));
  }
  return steps;
}

}  // namespace strata::editor

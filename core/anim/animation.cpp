#include "anim/animation.h"

#include <cstdio>
#include <regex>

namespace strata::anim {

namespace {

// 15 significant digits: a header and a --set line read 30, not 29.999999999999996, and the
// text is the same whichever frames were rendered before.
std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return buf;
}

}  // namespace

std::string Track::valueText(double frame) const {
  if (curves.size() == 1) return num(curves[0].at(frame));
  std::string s = "[";
  for (size_t c = 0; c < curves.size(); ++c) s += (c ? ", " : "") + num(curves[c].at(frame));
  return s + "]";
}

std::string shotFrames(const Animation& a, const std::string& range, int64_t step,
                       std::vector<int64_t>& frames) {
  frames.clear();
  if (step < 1) return "--step must be 1 or more, got " + std::to_string(step);
  int64_t first = a.first, last = a.last;
  if (!range.empty()) {
    static const std::regex re(R"((-?\d{1,12})(?:-(-?\d{1,12}))?)");
    std::smatch m;
    if (!std::regex_match(range, m, re))
      return "--range expects FIRST-LAST or one frame (e.g. 1-240 or 12), got '" + range + "'";
    first = std::stoll(m[1]);
    last = m[2].matched ? std::stoll(m[2]) : first;
    if (last < first) return "--range " + range + " ends before it starts";
    if (first < a.first || last > a.last)
      return "--range " + range + " is outside the animation's frames " + std::to_string(a.first) +
             "-" + std::to_string(a.last);
  }
  for (int64_t f = first; f <= last; f += step) frames.push_back(f);
  return "";
}

uint32_t frameSeed(uint32_t seed, int64_t frame) {
  // SplitMix64's finalizer over both: neighbouring frames and seeds get unrelated streams.
  uint64_t z = (uint64_t(seed) << 32) ^ uint64_t(frame) ^ 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return uint32_t(z ^ (z >> 32));
}

std::string framePath(const std::string& path, int64_t frame) {
  auto padded = [&](size_t width) {
    std::string s = std::to_string(frame < 0 ? -frame : frame);
    if (s.size() < width) s.insert(0, width - s.size(), '0');
    return (frame < 0 ? "-" : "") + s;
  };
  // Only the file name is looked at: a folder named `take#1` stays as it is.
  const size_t slash = path.find_last_of('/');
  const size_t nameStart = slash == std::string::npos ? 0 : slash + 1;
  const size_t hashes = path.find('#', nameStart);
  if (hashes != std::string::npos) {
    size_t end = hashes;
    while (end < path.size() && path[end] == '#') ++end;
    return path.substr(0, hashes) + padded(end - hashes) + path.substr(end);
  }
  static const std::regex printfPad(R"(%0?(\d?)d)");
  std::smatch m;
  const std::string name = path.substr(nameStart);
  if (std::regex_search(name, m, printfPad)) {
    const size_t width = m[1].length() ? size_t(std::stoi(m[1])) : 1;
    return path.substr(0, nameStart) + m.prefix().str() + padded(width) + m.suffix().str();
  }
  const size_t dot = name.find_last_of('.');
  const size_t at = dot == std::string::npos || dot == 0 ? path.size() : nameStart + dot;
  return path.substr(0, at) + "." + padded(4) + path.substr(at);
}

}  // namespace strata::anim

#include "anim/animation.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace strata::anim {

// 15 significant digits: a header and a --set line read 30, not 29.999999999999996, and the
// text is the same whichever frames were rendered before.
std::string valueNumber(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return buf;
}

namespace {

// An integer of 1 to 12 digits with an optional minus at s[i]; advances i past it.
bool readInt(const std::string& s, size_t& i, int64_t& out) {
  size_t j = i;
  const bool negative = j < s.size() && s[j] == '-';
  if (negative) ++j;
  const size_t digits = j;
  int64_t v = 0;
  while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j])) && j - digits < 12)
    v = v * 10 + (s[j++] - '0');
  if (j == digits || (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j])))) return false;
  out = negative ? -v : v;
  i = j;
  return true;
}

}  // namespace

std::string Track::valueText(double frame) const {
  if (curves.size() == 1 && whole) return std::to_string(std::llround(curves[0].at(frame)));
  if (curves.size() == 1) return valueNumber(curves[0].at(frame));
  std::string s = "[";
  for (size_t c = 0; c < curves.size(); ++c)
    s += (c ? ", " : "") + valueNumber(curves[c].at(frame));
  return s + "]";
}

std::string shotFrames(const Animation& a, const std::string& range, int64_t step,
                       std::vector<int64_t>& frames) {
  frames.clear();
  if (step < 1) return "--step must be 1 or more, got " + std::to_string(step);
  int64_t first = a.first, last = a.last;
  if (!range.empty()) {
    size_t i = 0;
    bool ok = readInt(range, i, first);
    last = first;
    if (ok && i < range.size()) ok = range[i++] == '-' && readInt(range, i, last);
    if (!ok || i != range.size())
      return "--range expects FIRST-LAST or one frame (e.g. 1-240 or 12), got '" + range + "'";
    if (last < first) return "--range " + range + " ends before it starts";
    if (first < a.first || last > a.last)
      return "--range " + range + " is outside the animation's frames " + std::to_string(a.first) +
             "-" + std::to_string(a.last);
  }
  for (int64_t f = first; f <= last; f += step) frames.push_back(f);
  return "";
}

std::vector<int64_t> warmupFrames(const Animation& a, int64_t frame, int64_t step, int64_t warmup) {
  std::vector<int64_t> out;
  for (int64_t k = std::max<int64_t>(warmup, 0); k >= 1; --k)
    if (const int64_t f = frame - k * step; f >= a.first) out.push_back(f);
  return out;
}

int64_t shotPass(const Animation& a, int64_t frame, int passes, int pass) {
  return (frame - a.first) * passes + pass;
}

uint32_t frameSeed(uint32_t seed, int64_t frame) {
  // SplitMix64's step, once over the seed and once more with the frame mixed in: neighbouring
  // frames and seeds get unrelated streams, and no (seed, frame) pair aliases another's bits.
  auto mix = [](uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  const uint64_t z = mix(mix(seed) ^ uint64_t(frame));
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
  const std::string name = path.substr(nameStart);
  // printf's %d, %4d or %04d: the number padded with zeros to that width.
  if (const size_t pct = name.find('%'); pct != std::string::npos) {
    size_t j = pct + 1, width = 1;
    if (j < name.size() && name[j] == '0') ++j;
    if (j < name.size() && std::isdigit(static_cast<unsigned char>(name[j])))
      width = size_t(name[j++] - '0');
    if (j < name.size() && name[j] == 'd')
      return path.substr(0, nameStart) + name.substr(0, pct) + padded(width) + name.substr(j + 1);
  }
  const size_t dot = name.find_last_of('.');
  const size_t at = dot == std::string::npos || dot == 0 ? path.size() : nameStart + dot;
  return path.substr(0, at) + "." + padded(4) + path.substr(at);
}

std::string framePathWithSuffix(const std::string& path, const std::string& suffix, int64_t frame) {
  const size_t slash = path.find_last_of('/');
  const size_t nameStart = slash == std::string::npos ? 0 : slash + 1;
  // Where the frame number goes: a run of #, or a %d, %4d, %04d.
  size_t at = path.find('#', nameStart);
  if (at == std::string::npos)
    for (size_t pct = path.find('%', nameStart); pct != std::string::npos;
         pct = path.find('%', pct + 1)) {
      size_t j = pct + 1;
      if (j < path.size() && path[j] == '0') ++j;
      if (j < path.size() && std::isdigit(static_cast<unsigned char>(path[j]))) ++j;
      if (j < path.size() && path[j] == 'd') {
        at = pct;
        break;
      }
    }
  std::string withSuffix;
  if (at != std::string::npos) {
    // Before the number's separator: head.####.exr -> head_kd-0.7.####.exr; with none
    // (frame####.exr), a dot keeps the suffix's last value apart from the number.
    const bool separated =
        at > nameStart && (path[at - 1] == '.' || path[at - 1] == '_' || path[at - 1] == '-');
    if (separated) --at;
    withSuffix =
        path.substr(0, at) + suffix + (separated || suffix.empty() ? "" : ".") + path.substr(at);
  } else {
    const std::string name = path.substr(nameStart);
    const size_t dot = name.find_last_of('.');
    const size_t ext = dot == std::string::npos || dot == 0 ? path.size() : nameStart + dot;
    withSuffix = path.substr(0, ext) + suffix + path.substr(ext);
  }
  return framePath(withSuffix, frame);
}

}  // namespace strata::anim

namespace strata::anim {

std::string moviePath(const std::string& path, const std::string& range) {
  const size_t slash = path.find_last_of('/');
  const size_t nameStart = slash == std::string::npos ? 0 : slash + 1;
  std::string name = path.substr(nameStart);
  // The number's place: a run of #, or %d / %4d / %04d; with its separator before it.
  size_t at = name.find('#'), end = at;
  if (at != std::string::npos) {
    while (end < name.size() && name[end] == '#') ++end;
  } else {
    for (size_t pct = name.find('%'); pct != std::string::npos; pct = name.find('%', pct + 1)) {
      size_t j = pct + 1;
      if (j < name.size() && name[j] == '0') ++j;
      if (j < name.size() && std::isdigit(static_cast<unsigned char>(name[j]))) ++j;
      if (j < name.size() && name[j] == 'd') {
        at = pct;
        end = j + 1;
        break;
      }
    }
  }
  if (at != std::string::npos) {
    if (at > 0 && (name[at - 1] == '.' || name[at - 1] == '_' || name[at - 1] == '-')) --at;
    name.erase(at, end - at);
  }
  const size_t dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name.erase(dot);
  return path.substr(0, nameStart) + name + (range.empty() ? "" : "." + range) + ".mp4";
}

}  // namespace strata::anim

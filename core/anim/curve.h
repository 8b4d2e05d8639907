#pragma once
// An animation curve on one number: keys at frames, each with the interpolation of the segment
// that starts at it (Blender's F-curve model). GL-free; the graph's `animation:` tracks and the
// editor's timeline build on it.
//
// Every segment is a cubic in the frame (its handles sit at a third of the segment, so time runs
// linearly and a key's slope is the value's rate per frame):
//   constant     the key's value held up to the next key;
//   linear       a straight line;
//   bezier       (the default) auto-clamped handles: flat at a local extreme and at the curve's
//                ends, elsewhere the neighbours' slope limited so that neither handle leaves the
//                range of its segment's keys; the curve then never overshoots its keys (a cubic
//                stays inside its control points' hull);
//   catmull-rom  the neighbours' slope unclamped (one-sided at the ends): it passes through the
//                keys more naturally and can overshoot them, which range() reports exactly.
// An ease reshapes a segment's time (in: starts slow, out: ends slow, in-out: both) without
// changing the values it passes through. Before the first key and after the last the curve holds.
#include <string>
#include <vector>

namespace strata::anim {

enum class Interp { Constant, Linear, Bezier, CatmullRom };
enum class Ease { None, In, Out, InOut };

struct Key {
  double frame = 0;
  double value = 0;
  Interp interp = Interp::Bezier;  // of the segment from this key to the next
  Ease ease = Ease::None;
};

// "constant", "linear", "bezier", "catmull-rom"; "none", "in", "out", "in-out".
const char* interpName(Interp i);
const char* easeName(Ease e);
bool parseInterp(const std::string& s, Interp& out);
bool parseEase(const std::string& s, Ease& out);
// The names, for error messages: "constant, linear, bezier or catmull-rom".
std::string interpNames();
std::string easeNames();

// The segment's time warp: 0 -> 0, 1 -> 1, monotone.
double easeTime(Ease e, double t);

struct ValueRange {
  double min = 0, max = 0;
  double minFrame = 0, maxFrame = 0;  // where they are reached
};

class Curve {
 public:
  // "" when the keys make a curve, else what is wrong, naming the key by its index (0-based)
  // and frame: none at all, a frame that is not finite, frames not strictly increasing.
  static std::string check(const std::vector<Key>& keys);
  // Throws strata::Error with check()'s message.
  explicit Curve(std::vector<Key> keys);

  double at(double frame) const;
  // The exact extremes over every frame (between keys included): what a declared range must
  // hold.
  ValueRange range() const;
  const std::vector<Key>& keys() const { return keys_; }

 private:
  // The value's slope per frame at key i by the rule of the segment using it (bezier's
  // auto-clamped one, catmull-rom's).
  double slope(size_t i, Interp rule) const;
  // Segment i's cubic in Bernstein form over t in [0, 1] (before the ease).
  void bernstein(size_t i, double p[4]) const;

  std::vector<Key> keys_;
};

}  // namespace strata::anim

#include "anim/curve.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "graph/value.h"

namespace strata::anim {

namespace {

double bernsteinAt(const double p[4], double u) {
  const double v = 1 - u;
  return v * v * v * p[0] + 3 * v * v * u * p[1] + 3 * v * u * u * p[2] + u * u * u * p[3];
}

}  // namespace

const char* interpName(Interp i) {
  switch (i) {
    case Interp::Constant:
      return "constant";
    case Interp::Linear:
      return "linear";
    case Interp::Bezier:
      return "bezier";
    case Interp::CatmullRom:
      return "catmull-rom";
  }
  return "?";
}

const char* easeName(Ease e) {
  switch (e) {
    case Ease::None:
      return "none";
    case Ease::In:
      return "in";
    case Ease::Out:
      return "out";
    case Ease::InOut:
      return "in-out";
  }
  return "?";
}

bool parseInterp(const std::string& s, Interp& out) {
  for (Interp i : {Interp::Constant, Interp::Linear, Interp::Bezier, Interp::CatmullRom})
    if (s == interpName(i)) {
      out = i;
      return true;
    }
  return false;
}

bool parseEase(const std::string& s, Ease& out) {
  for (Ease e : {Ease::None, Ease::In, Ease::Out, Ease::InOut})
    if (s == easeName(e)) {
      out = e;
      return true;
    }
  return false;
}

std::string interpNames() {
  return "constant, linear, bezier or catmull-rom";
}
std::string easeNames() {
  return "none, in, out or in-out";
}

double easeTime(Ease e, double t) {
  switch (e) {
    case Ease::None:
      return t;
    case Ease::In:
      return t * t;
    case Ease::Out:
      return t * (2 - t);
    case Ease::InOut:
      return t * t * (3 - 2 * t);
  }
  return t;
}

std::string Curve::check(const std::vector<Key>& keys) {
  if (keys.empty()) return "a track needs at least one key";
  for (size_t i = 0; i < keys.size(); ++i) {
    if (!std::isfinite(keys[i].frame) || !std::isfinite(keys[i].value))
      return "key " + std::to_string(i) + ": frame and value must be finite numbers";
    if (i > 0 && !(keys[i].frame > keys[i - 1].frame))
      return "key " + std::to_string(i) + " (frame " + formatValue(Value(keys[i].frame)) + ") " +
             (keys[i].frame == keys[i - 1].frame ? "repeats the frame of key "
                                                 : "comes before key ") +
             std::to_string(i - 1) + " (frame " + formatValue(Value(keys[i - 1].frame)) +
             "): keys are listed by strictly increasing frame";
  }
  return "";
}

Curve::Curve(std::vector<Key> keys) : keys_(std::move(keys)) {
  if (const std::string why = check(keys_); !why.empty()) throw Error(why);
}

double Curve::slope(size_t i, Interp rule) const {
  const size_t n = keys_.size();
  auto delta = [&](size_t a) {  // the slope of the chord from key a to key a + 1
    return (keys_[a + 1].value - keys_[a].value) / (keys_[a + 1].frame - keys_[a].frame);
  };
  if (rule == Interp::CatmullRom) {
    if (i == 0) return delta(0);
    if (i == n - 1) return delta(n - 2);
    return (keys_[i + 1].value - keys_[i - 1].value) / (keys_[i + 1].frame - keys_[i - 1].frame);
  }
  // Auto-clamped: flat at the ends and at a local extreme (or a plateau's edge).
  if (i == 0 || i == n - 1) return 0;
  const double d0 = delta(i - 1), d1 = delta(i);
  if (!(d0 * d1 > 0)) return 0;
  const double m =
      (keys_[i + 1].value - keys_[i - 1].value) / (keys_[i + 1].frame - keys_[i - 1].frame);
  // A handle a third of its segment long stays within the segment's values when |m| is at
  // most three times that segment's chord slope.
  const double limit = 3 * std::min(std::abs(d0), std::abs(d1));
  return std::copysign(std::min(std::abs(m), limit), d0);
}

void Curve::bernstein(size_t i, double p[4]) const {
  const Key &a = keys_[i], &b = keys_[i + 1];
  const double h = b.frame - a.frame;
  p[0] = a.value;
  p[3] = b.value;
  switch (a.interp) {
    case Interp::Constant:
      p[1] = p[2] = p[3] = a.value;
      break;
    case Interp::Linear:
      p[1] = a.value + (b.value - a.value) / 3;
      p[2] = a.value + 2 * (b.value - a.value) / 3;
      break;
    case Interp::Bezier:
    case Interp::CatmullRom:
      p[1] = a.value + slope(i, a.interp) * h / 3;
      p[2] = b.value - slope(i + 1, a.interp) * h / 3;
      break;
  }
}

double Curve::at(double frame) const {
  if (frame <= keys_.front().frame) return keys_.front().value;
  if (frame >= keys_.back().frame) return keys_.back().value;
  // The segment whose start is the last key at or before `frame`.
  const auto next = std::upper_bound(keys_.begin(), keys_.end(), frame,
                                     [](double f, const Key& k) { return f < k.frame; });
  const size_t i = size_t(next - keys_.begin()) - 1;
  const Key& a = keys_[i];
  if (a.interp == Interp::Constant) return a.value;
  const double t = (frame - a.frame) / (keys_[i + 1].frame - a.frame);
  if (a.interp == Interp::Linear)
    return a.value + (keys_[i + 1].value - a.value) * easeTime(a.ease, t);
  double p[4];
  bernstein(i, p);
  return bernsteinAt(p, easeTime(a.ease, t));
}

ValueRange Curve::range() const {
  ValueRange r{keys_[0].value, keys_[0].value, keys_[0].frame, keys_[0].frame};
  auto see = [&](double v, double f) {
    if (v < r.min) {
      r.min = v;
      r.minFrame = f;
    }
    if (v > r.max) {
      r.max = v;
      r.maxFrame = f;
    }
  };
  for (size_t i = 0; i < keys_.size(); ++i) see(keys_[i].value, keys_[i].frame);
  for (size_t i = 0; i + 1 < keys_.size(); ++i) {
    if (keys_[i].interp == Interp::Constant || keys_[i].interp == Interp::Linear) continue;
    double p[4];
    bernstein(i, p);
    // B'(u)/3 = A u² + 2 B u + C with these coefficients; its roots in (0, 1) are the extremes.
    const double a = p[1] - p[0], b = p[2] - p[1], c = p[3] - p[2];
    const double A = a - 2 * b + c, B = b - a, C = a;
    std::vector<double> roots;
    if (std::abs(A) < 1e-12 * (std::abs(a) + std::abs(b) + std::abs(c) + 1e-300)) {
      if (B != 0) roots.push_back(-C / (2 * B));
    } else {
      const double disc = B * B - A * C;
      if (disc >= 0) {
        const double s = std::sqrt(disc);
        roots.push_back((-B + s) / A);
        roots.push_back((-B - s) / A);
      }
    }
    const double f0 = keys_[i].frame, h = keys_[i + 1].frame - f0;
    for (double u : roots) {
      if (!(u > 0 && u < 1)) continue;
      // The frame where the eased time reaches u: the ease is monotone, so bisect.
      double lo = 0, hi = 1;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (easeTime(keys_[i].ease, mid) < u ? lo : hi) = mid;
      }
      see(bernsteinAt(p, u), f0 + 0.5 * (lo + hi) * h);
    }
  }
  return r;
}

}  // namespace strata::anim

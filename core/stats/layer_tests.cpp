#include "stats/golden_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "base/error.h"
#include "io/image_compare.h"
#include "stats/moments.h"
#include "stats/student_t.h"

namespace strata::stats {

using detail::meanOf;
using detail::stddevOf;
using io::Image;
using io::pixelZ;

std::vector<uint8_t> layerCoverage(const Image& v, const std::vector<std::string>& chans) {
  std::vector<uint8_t> out(size_t(v.width) * v.height, 0);
  for (const auto& c : chans) {
    const int i = v.channelIndex(c);
    if (i < 0) continue;
    for (size_t p = 0; p < out.size(); ++p)
      if (!(v.pixels[p * v.channels.size() + i] == 0.0f)) out[p] = 1;  // NaN counts as covered
  }
  return out;
}

std::vector<MeanTest> layerMeanTests(const std::vector<const Image*>& tests, const Image& v,
                                     const ReferenceStats& s) {
  if (v.width != s.width || v.height != s.height)
    throw Error("the reference's layer statistics are for " + std::to_string(s.width) + "x" +
                std::to_string(s.height) + ", its variance image is " + std::to_string(v.width) +
                "x" + std::to_string(v.height));
  if (tests.empty()) throw Error("no test estimate to judge");
  for (const Image* a : tests)
    if (a->width != v.width || a->height != v.height)
      throw Error("the image is " + std::to_string(a->width) + "x" + std::to_string(a->height) +
                  ", the reference " + std::to_string(v.width) + "x" + std::to_string(v.height));
  const int R = int(tests.size());
  std::vector<MeanTest> out;
  std::vector<double> values;
  for (const auto& l : s.layers) {
    const std::vector<uint8_t> covered = layerCoverage(v, l.channels);
    const int64_t n = std::count(covered.begin(), covered.end(), uint8_t(1));
    if (n != l.covered)
      throw Error("layer '" + l.layer + "': the variance image covers " + std::to_string(n) +
                  " pixels, the layer statistics were taken over " + std::to_string(l.covered) +
                  " (files from different references?)");
    if (n == 0) continue;
    auto column = [&](const std::vector<std::vector<double>>& rows, size_t c) {
      std::vector<double> col;
      for (const auto& e : rows) col.push_back(e[c]);
      return col;
    };
    for (size_t c = 0; c < l.channels.size(); ++c) {
      bool same = false;  // a grey layer's G and B add no test of their own
      for (size_t d = 0; d < c && !same; ++d)
        same =
            column(l.mean, c) == column(l.mean, d) && column(l.trimmed, c) == column(l.trimmed, d);
      if (same) continue;
      for (const bool trimmed : {false, true}) {
        const std::vector<double> ref = column(trimmed ? l.trimmed : l.mean, c);
        MeanTest t;
        t.layer = l.layer;
        t.channel = l.channels[c];
        t.trimmed = trimmed;
        t.covered = n;
        t.estimates = s.estimates;
        t.testEstimates = R;
        t.refMean = meanOf(ref);
        t.refSpread = stddevOf(ref);
        if (!(t.refSpread > 0)) continue;  // no noise in this channel: the per-pixel test's
        double sum = 0;
        for (const Image* a : tests) {
          const int ia = a->channelIndex(l.channels[c]);
          if (ia < 0) {
            t.missing = true;
            break;
          }
          values.clear();
          for (size_t p = 0; p < covered.size(); ++p)
            if (covered[p]) values.push_back(a->pixels[p * a->channels.size() + size_t(ia)]);
          sum += trimmed ? trimmedMean(values, s.trim) : meanOf(values);
        }
        if (t.missing) {
          t.pass = false;
          t.t = std::numeric_limits<double>::infinity();
        } else {
          t.testMean = sum / R;
          t.t = (t.testMean - t.refMean) / (t.refSpread * std::sqrt(1.0 / R + 1.0 / s.estimates));
        }
        out.push_back(t);
      }
    }
  }
  return out;
}

void applyMeanBounds(std::vector<MeanTest>& tests, double falseAlarm, double power) {
  if (tests.empty()) return;
  const double each = falseAlarm / double(tests.size());
  std::map<int, std::pair<double, double>> byDof;  // bound and detectable shift, per M − 1
  for (auto& t : tests) {
    const int nu = t.estimates - 1;
    if (!byDof.count(nu)) {
      const double bound = stats::studentTQuantileUpper(0.5 * each, nu);
      byDof[nu] = {bound, stats::noncentralTDetectable(bound, nu, power)};
    }
    t.bound = byDof[nu].first;
    const double lambda = byDof[nu].second;
    t.detectableAbs = lambda * t.refSpread * std::sqrt(1.0 / t.testEstimates + 1.0 / t.estimates);
    t.detectableRel = t.refMean != 0 ? t.detectableAbs / std::fabs(t.refMean)
                                     : std::numeric_limits<double>::infinity();
    // A NaN statistic fails: !(|t| <= bound).
    t.pass = !t.missing && std::fabs(t.t) <= t.bound;
  }
}

std::vector<ReferenceShift> referenceShift(const ReferenceStats& before,
                                           const ReferenceStats& after) {
  std::vector<ReferenceShift> out;
  for (const auto& na : after.layers) {
    const auto ob = std::find_if(before.layers.begin(), before.layers.end(),
                                 [&](const LayerMeans& l) { return l.layer == na.layer; });
    if (ob == before.layers.end()) continue;
    for (size_t c = 0; c < na.channels.size(); ++c) {
      const auto oc = std::find(ob->channels.begin(), ob->channels.end(), na.channels[c]);
      if (oc == ob->channels.end()) continue;
      const size_t oi = size_t(oc - ob->channels.begin());
      std::vector<double> nm, om;
      for (const auto& e : na.mean) nm.push_back(e[c]);
      for (const auto& e : ob->mean) om.push_back(e[oi]);
      ReferenceShift r;
      r.layer = na.layer;
      r.channel = na.channels[c];
      r.oldMean = meanOf(om);
      r.newMean = meanOf(nm);
      r.oldCovered = ob->covered;
      r.newCovered = na.covered;
      r.relative = r.oldMean != 0 ? (r.newMean - r.oldMean) / std::fabs(r.oldMean) : 0;
      const double se =
          std::sqrt(std::pow(stddevOf(nm), 2) / nm.size() + std::pow(stddevOf(om), 2) / om.size());
      r.sigmas = se > 0 ? (r.newMean - r.oldMean) / se : (r.newMean == r.oldMean ? 0 : INFINITY);
      out.push_back(r);
    }
  }
  return out;
}

Image zMapImage(const Image& a, const Image& m, const Image& v, int estimates,
                const std::string& layer, double zLimit, int testEstimates) {
  Image out;
  out.width = m.width;
  out.height = m.height;
  out.channels = {"R", "G", "B"};
  out.pixels.assign(size_t(m.width) * m.height * 3, 0.0f);
  std::vector<std::string> chans;
  for (const auto& [name, cs] : layersOf(m))
    if (name == layer) chans = cs;
  for (size_t p = 0; p < size_t(m.width) * m.height; ++p) {
    double z = 0;
    for (const auto& c : chans) {
      const int ia = a.channelIndex(c), im = m.channelIndex(c), iv = v.channelIndex(c);
      if (ia < 0 || iv < 0) continue;
      const double zc =
          pixelZ(a.pixels[p * a.channels.size() + ia], m.pixels[p * m.channels.size() + im],
                 v.pixels[p * v.channels.size() + iv], estimates, testEstimates);
      if (!std::isfinite(zc) || std::fabs(zc) > std::fabs(z)) z = zc;
      if (!std::isfinite(z)) break;
    }
    float* o = &out.pixels[p * 3];
    if (!std::isfinite(z)) {
      o[0] = o[1] = o[2] = 1.0f;
    } else {
      const float s = float(std::min(1.0, std::fabs(z) / zLimit));
      (z > 0 ? o[0] : o[2]) = s;
      o[1] = std::fabs(z) > zLimit ? 0.35f : 0.0f;  // beyond the bound: a touch of green marks it
    }
  }
  return out;
}

}  // namespace strata::stats

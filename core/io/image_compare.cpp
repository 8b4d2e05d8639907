#include "io/image_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata::io {

std::vector<std::pair<std::string, std::vector<std::string>>> layersOf(const Image& img) {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (const auto& c : img.channels) {
    const auto dot = c.rfind('.');
    const std::string layer = dot == std::string::npos ? "beauty" : c.substr(0, dot);
    auto it = std::find_if(out.begin(), out.end(), [&](auto& l) { return l.first == layer; });
    if (it == out.end()) {
      out.push_back({layer, {}});
      it = out.end() - 1;
    }
    it->second.push_back(c);
  }
  return out;
}

Comparison compareImages(const Image& a, const Image& b) {
  Comparison cmp;
  if (a.width != b.width || a.height != b.height) {
    cmp.sizeMismatch = std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " +
                       std::to_string(b.width) + "x" + std::to_string(b.height);
    return cmp;
  }
  const auto la = layersOf(a), lb = layersOf(b);
  // (Lambdas capture a copy of the name: clang 14, the fuzz build's, cannot capture a binding.)
  for (const auto& [name, chans] : la)
    if (std::none_of(lb.begin(), lb.end(), [n = name](auto& l) { return l.first == n; }))
      cmp.onlyInA.push_back(name);
  for (const auto& [name, chans] : lb) {
    if (std::none_of(la.begin(), la.end(), [n = name](auto& l) { return l.first == n; })) {
      cmp.onlyInB.push_back(name);
      continue;
    }
    LayerError e;
    e.layer = name;
    double sum = 0, rel = 0, peak = 0;
    size_t n = 0;
    for (const auto& c : chans) {
      const int ia = a.channelIndex(c), ib = b.channelIndex(c);
      if (ia < 0) {
        cmp.onlyInB.push_back(c);
        continue;
      }
      e.channels.push_back(c);
      for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
          const double va = a.at(x, y, ia), vb = b.at(x, y, ib);
          // A NaN on either side is the largest possible error, never a silent pass.
          const double d = (std::isfinite(va) && std::isfinite(vb))
                               ? va - vb
                               : std::numeric_limits<double>::infinity();
          sum += d * d;
          rel += d * d / (vb * vb + 0.01);
          e.meanA += va;
          e.meanB += vb;
          e.maxAbs = std::max(e.maxAbs, std::fabs(d));
          if (std::isfinite(vb)) peak = std::max(peak, std::fabs(vb));
          ++n;
        }
    }
    if (n == 0) continue;
    e.rmse = std::sqrt(sum / n);
    e.meanA /= n;
    e.meanB /= n;
    e.relMse = rel / n;
    e.psnr = e.rmse > 0 ? 20.0 * std::log10(std::max(peak, 1.0) / e.rmse)
                        : std::numeric_limits<double>::infinity();
    cmp.layers.push_back(e);
  }
  return cmp;
}

double pixelZ(double a, double mean, double variance, int estimates, int testEstimates) {
  const double floor = 2e-3 * std::fabs(mean) + 1e-4;
  const double z =
      (a - mean) / std::sqrt(std::max(0.0, variance) *
                                 (1.0 / std::max(1, testEstimates) + 1.0 / std::max(1, estimates)) +
                             floor * floor);
  return std::isfinite(z) ? z : std::numeric_limits<double>::infinity();
}

std::vector<StatLayer> compareStatistical(const Image& a, const Image& m, const Image& v,
                                          int estimates, double zLimit, double maxOutlierFraction,
                                          int testEstimates) {
  std::vector<StatLayer> out;
  for (const auto& [name, chans] : layersOf(m)) {
    StatLayer l;
    l.layer = name;
    size_t n = 0, outliers = 0;
    for (const auto& c : chans) {
      const int ia = a.channelIndex(c), im = m.channelIndex(c), iv = v.channelIndex(c);
      if (ia < 0 || iv < 0) {
        l.pass = false;
        continue;
      }
      for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
          const double z =
              pixelZ(a.at(x, y, ia), m.at(x, y, im), v.at(x, y, iv), estimates, testEstimates);
          if (std::fabs(z) > zLimit) ++outliers;
          l.maxZ = std::max(l.maxZ, std::fabs(z));
          ++n;
        }
    }
    l.outlierFraction = n ? double(outliers) / n : 1.0;
    l.pass = l.pass && n > 0 && l.outlierFraction <= maxOutlierFraction;
    out.push_back(l);
  }
  return out;
}

Image differenceImage(const Image& a, const Image& b, double* scale, const std::string& layer) {
  Image d;
  d.width = a.width;
  d.height = a.height;
  d.channels = {"R", "G", "B"};
  d.pixels.assign(size_t(a.width) * a.height * 3, 0.0f);
  if (a.width != b.width || a.height != b.height) return d;
  std::vector<std::string> chans;
  for (const auto& [name, cs] : layersOf(b)) {
    if (!layer.empty() && name != layer) continue;
    for (const auto& c : cs)
      if (a.channelIndex(c) >= 0 && chans.size() < 3) chans.push_back(c);
    if (!chans.empty()) break;
  }
  double maxAbs = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (size_t c = 0; c < chans.size(); ++c) {
        const double v =
            std::fabs(a.at(x, y, a.channelIndex(chans[c])) - b.at(x, y, b.channelIndex(chans[c])));
        const float f = std::isfinite(v) ? float(v) : 1e30f;
        d.pixels[(size_t(y) * a.width + x) * 3 + c] = f;
        maxAbs = std::max(maxAbs, double(f));
      }
  const double s = maxAbs > 0 ? 1.0 / maxAbs : 1.0;
  for (auto& v : d.pixels) v = float(std::min(1.0, v * s));
  if (scale) *scale = s;
  return d;
}

}  // namespace strata::io

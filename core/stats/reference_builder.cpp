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

double trimmedMean(std::vector<double>& v, double trim) {
  if (v.empty()) return 0;
  const size_t cut = size_t(std::floor(trim * double(v.size())));
  const size_t lo = std::min(cut, (v.size() - 1) / 2), hi = v.size() - lo;
  // Only the kept values' sum matters, not their order: two partitions, no sort.
  std::nth_element(v.begin(), v.begin() + lo, v.end());
  std::nth_element(v.begin() + lo, v.begin() + (hi - 1), v.end());
  double s = 0;
  for (size_t i = lo; i < hi; ++i) s += v[i];
  return s / double(hi - lo);
}

ReferenceBuilder::ReferenceBuilder(double trim, std::string spillFile)
    : trim_(trim), spill_(std::move(spillFile)) {}

ReferenceBuilder::~ReferenceBuilder() {
  if (!spill_.empty() && count_ > 0) std::remove(spill_.c_str());
}

ReferenceBuilder::ReferenceBuilder(ReferenceBuilder&& o) noexcept
    : trim_(o.trim_),
      spill_(std::move(o.spill_)),
      count_(o.count_),
      first_(std::move(o.first_)),
      mean_(std::move(o.mean_)),
      m2_(std::move(o.m2_)),
      kept_(std::move(o.kept_)) {
  o.spill_.clear();
  o.count_ = 0;
}

ReferenceBuilder& ReferenceBuilder::operator=(ReferenceBuilder&& o) noexcept {
  if (this != &o) {
    if (!spill_.empty() && count_ > 0) std::remove(spill_.c_str());
    trim_ = o.trim_;
    spill_ = std::move(o.spill_);
    count_ = o.count_;
    first_ = std::move(o.first_);
    mean_ = std::move(o.mean_);
    m2_ = std::move(o.m2_);
    kept_ = std::move(o.kept_);
    o.spill_.clear();
    o.count_ = 0;
  }
  return *this;
}

void ReferenceBuilder::add(const Image& img, const std::string& label) {
  const size_t nc = img.channels.size();
  if (count_ == 0) {
    first_ = img;
    first_.pixels.clear();
    mean_.assign(img.pixels.size(), 0.0);
    m2_.assign(img.pixels.size(), 0.0);
  } else if (img.width != first_.width || img.height != first_.height ||
             img.channels != first_.channels) {
    throw Error(label + ": estimate " + std::to_string(count_ + 1) +
                " differs in size or channels from the first");
  }
  for (size_t k = 0; k < img.pixels.size(); ++k) {
    const double x = img.pixels[k];
    if (!std::isfinite(x)) {
      const size_t c = k % nc, p = k / nc;
      throw Error(label + ": estimate " + std::to_string(count_ + 1) + " has " +
                  (std::isnan(x) ? "NaN" : "an infinite value") + " in channel " + img.channels[c] +
                  " at pixel (" + std::to_string(p % img.width) + ", " +
                  std::to_string(p / img.width) + "): a reference needs finite estimates");
    }
    // Welford's update in double: stable for any number of estimates.
    const double m = mean_[k], m2 = m + (x - m) / (count_ + 1);
    m2_[k] += (x - m) * (x - m2);
    mean_[k] = m2;
  }
  if (spill_.empty()) {
    kept_.push_back(img.pixels);
  } else {
    std::FILE* f = std::fopen(spill_.c_str(), count_ == 0 ? "wb" : "ab");
    const size_t n = f ? std::fwrite(img.pixels.data(), sizeof(float), img.pixels.size(), f) : 0;
    if (!f || n != img.pixels.size() || std::fclose(f) != 0)
      throw Error(spill_ + ": cannot keep estimate " + std::to_string(count_ + 1) +
                  " there (disk full?)");
  }
  ++count_;
}

std::vector<float> ReferenceBuilder::estimate(int i) const {
  if (spill_.empty()) return kept_[size_t(i)];
  std::vector<float> px(mean_.size());
  std::FILE* f = std::fopen(spill_.c_str(), "rb");
  const bool ok = f && std::fseek(f, long(sizeof(float) * px.size() * size_t(i)), SEEK_SET) == 0 &&
                  std::fread(px.data(), sizeof(float), px.size(), f) == px.size();
  if (f) std::fclose(f);
  if (!ok) throw Error(spill_ + ": cannot read estimate " + std::to_string(i + 1) + " back");
  return px;
}

ReferenceBuilder::Result ReferenceBuilder::finish() const {
  if (count_ < 2) throw Error("a reference needs at least 2 estimates");
  Result r;
  r.mean = first_;
  r.mean.pixels.resize(mean_.size());
  r.mean.floatChannel.assign(first_.channels.size(), true);
  r.variance = r.mean;
  for (size_t k = 0; k < mean_.size(); ++k) {
    r.mean.pixels[k] = float(mean_[k]);
    r.variance.pixels[k] = float(m2_[k] / (count_ - 1));
  }
  r.mean.attributes["strata:estimates"] = r.variance.attributes["strata:estimates"] =
      std::to_string(count_);
  ReferenceStats& s = r.stats;
  s.estimates = count_;
  s.width = first_.width;
  s.height = first_.height;
  s.trim = trim_;
  const size_t nc = first_.channels.size(), npx = size_t(first_.width) * first_.height;
  struct Plan {
    std::vector<size_t> pixels;  // covered
    std::vector<int> channels;
  };
  std::vector<Plan> plans;
  for (const auto& [layer, chans] : layersOf(first_)) {
    LayerMeans l;
    l.layer = layer;
    l.channels = chans;
    // Coverage from the variance as stored (float), so a test reading the file finds it again.
    const std::vector<uint8_t> covered = layerCoverage(r.variance, chans);
    Plan p;
    for (size_t i = 0; i < npx; ++i)
      if (covered[i]) p.pixels.push_back(i);
    for (const auto& c : chans) p.channels.push_back(first_.channelIndex(c));
    l.covered = int64_t(p.pixels.size());
    s.layers.push_back(std::move(l));
    plans.push_back(std::move(p));
  }
  std::vector<double> values;
  for (int e = 0; e < count_; ++e) {
    const std::vector<float> px = estimate(e);
    for (size_t li = 0; li < plans.size(); ++li) {
      const Plan& p = plans[li];
      std::vector<double> mean(p.channels.size(), 0.0), trimmed(p.channels.size(), 0.0);
      for (size_t c = 0; c < p.channels.size() && !p.pixels.empty(); ++c) {
        values.clear();
        for (size_t i : p.pixels) values.push_back(px[i * nc + size_t(p.channels[c])]);
        mean[c] = meanOf(values);
        trimmed[c] = trimmedMean(values, trim_);
      }
      s.layers[li].mean.push_back(mean);
      s.layers[li].trimmed.push_back(trimmed);
    }
  }
  return r;
}

}  // namespace strata::stats

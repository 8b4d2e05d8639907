#include "io/golden_stats.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "base/atomic_file.h"
#include "base/error.h"
#include "io/image_compare.h"
#include "io/student_t.h"

namespace strata::io {

namespace {

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// Plain YAML scalars only: letters, digits and a few safe marks stay bare, anything else
// is double-quoted.
std::string scalar(const std::string& s) {
  const bool bare = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ||
           c == '/';
  });
  if (bare) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

double meanOf(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

double stddevOf(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = meanOf(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

}  // namespace

std::string statsPathFor(const std::string& exr) {
  std::string base = exr;
  for (const char* ext : {".var.exr", ".exr"})
    if (base.size() > std::strlen(ext) && base.ends_with(ext)) {
      base.resize(base.size() - std::strlen(ext));
      break;
    }
  return base + ".stats.yaml";
}

std::string formatReferenceStats(const ReferenceStats& s) {
  std::ostringstream o;
  o << "# Per-estimate layer statistics of a statistical golden reference (strata reference):\n"
       "# for each layer, each estimate's mean and trimmed mean over the layer's covered pixels,\n"
       "# per channel. strata compare --variance and strata test take the layer-mean tests'\n"
       "# variance from their spread.\n";
  o << "strata_reference_stats: 1\n";
  o << "estimates: " << s.estimates << "\n";
  o << "size: [" << s.width << ", " << s.height << "]\n";
  if (!s.info.empty()) {
    o << "info:\n";
    for (const auto& [k, v] : s.info) o << "  " << scalar(k) << ": " << scalar(v) << "\n";
  }
  o << "trim: " << num(s.trim) << "\n";
  o << "layers:\n";
  auto rows = [&](const char* key, const std::vector<std::vector<double>>& v) {
    o << "    " << key << ":\n";
    for (const auto& e : v) {
      o << "      - [";
      for (size_t c = 0; c < e.size(); ++c) o << (c ? ", " : "") << num(e[c]);
      o << "]\n";
    }
  };
  for (const auto& l : s.layers) {
    o << "  - layer: " << scalar(l.layer) << "\n    channels: [";
    for (size_t c = 0; c < l.channels.size(); ++c) o << (c ? ", " : "") << scalar(l.channels[c]);
    o << "]\n    covered: " << l.covered << "\n";
    rows("mean", l.mean);
    rows("trimmed", l.trimmed);
  }
  return o.str();
}

ReferenceStats parseReferenceStats(const std::string& text, const std::string& label) {
  ReferenceStats s;
  auto fail = [&](const YAML::Node& n, const std::string& what) -> Error {
    const auto m = n.Mark();
    return Error(
        label +
        (m.line >= 0 ? ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) : "") +
        ": " + what);
  };
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(label + ":" + std::to_string(e.mark.line + 1) + ":" +
                std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  try {
    if (!root.IsMap() || !root["strata_reference_stats"])
      throw fail(root, "not a reference stats file (no 'strata_reference_stats: 1')");
    if (root["strata_reference_stats"].as<int>() != 1)
      throw fail(root["strata_reference_stats"], "unknown stats version (this strata reads 1)");
    s.estimates = root["estimates"].as<int>();
    const YAML::Node size = root["size"];
    if (!size.IsSequence() || size.size() != 2) throw fail(size, "'size' is [width, height]");
    s.width = size[0].as<int>();
    s.height = size[1].as<int>();
    if (const YAML::Node info = root["info"])
      for (const auto& kv : info) s.info[kv.first.as<std::string>()] = kv.second.as<std::string>();
    if (root["trim"]) s.trim = root["trim"].as<double>();
    if (!(s.trim >= 0 && s.trim < 0.5)) throw fail(root["trim"], "'trim' must be in [0, 0.5)");
    for (const auto& ln : root["layers"]) {
      LayerMeans l;
      l.layer = ln["layer"].as<std::string>();
      l.channels = ln["channels"].as<std::vector<std::string>>();
      l.covered = ln["covered"].as<int64_t>();
      for (const char* key : {"mean", "trimmed"}) {
        auto& rows = std::string(key) == "mean" ? l.mean : l.trimmed;
        for (const auto& e : ln[key]) {
          auto row = e.as<std::vector<double>>();
          if (row.size() != l.channels.size())
            throw fail(e, "layer '" + l.layer + "': " + std::to_string(row.size()) +
                              " values for " + std::to_string(l.channels.size()) + " channels");
          rows.push_back(std::move(row));
        }
        if (int(rows.size()) != s.estimates)
          throw fail(ln, "layer '" + l.layer + "' has " + std::to_string(rows.size()) + " " + key +
                             " rows, the header says " + std::to_string(s.estimates) +
                             " estimates");
      }
      s.layers.push_back(std::move(l));
    }
  } catch (const YAML::Exception& e) {
    throw Error(label + ":" + std::to_string(e.mark.line + 1) + ":" +
                std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (s.estimates < 2) throw Error(label + ": a reference needs at least 2 estimates");
  return s;
}

ReferenceStats readReferenceStats(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open (a reference's per-estimate layer means)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseReferenceStats(ss.str(), path);
}

void writeReferenceStats(const std::string& path, const ReferenceStats& s) {
  writeTextAtomically(path, formatReferenceStats(s));
}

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

}  // namespace strata::io

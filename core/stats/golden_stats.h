#pragma once
// The statistical golden test's layer-mean statistic (GL-free).
//
// A reference is M independent estimates of a graph's layers. Beside their per-pixel mean and
// variance it keeps, for every estimate, each layer's mean over the layer's covered pixels (a
// small YAML sidecar, NAME.stats.yaml). One new estimate is judged per layer and channel by
//   t = (x − m) / (s · sqrt(1 + 1/M)),   M − 1 degrees of freedom,
// x its layer mean, m the mean of the M layer means and s their standard deviation. Pixels need
// not be independent: the paper's random vectors are shared across the image and a denoiser
// mixes neighbours, so Σσ²/n² would understate the layer mean's variance; s is measured on the
// layer means themselves and holds whatever the correlation is. A test may average R
// independent estimates (t then divides by s · sqrt(1/R + 1/M)): what a single estimate cannot
// resolve, because its noise is shared by all its pixels, R estimates can.
//
// Covered pixels: where any channel of the layer varies between the M estimates (its variance
// in the reference is not 0). Pixels that are identical in every estimate (background, depth,
// normals, an AO that is exactly 1) carry no noise; the per-pixel test judges them exactly.
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "io/image_io.h"

namespace strata::stats {

// What a reference keeps of each estimate, per layer and channel over the layer's covered
// pixels: the mean, and the trimmed mean (the values' mean after dropping the fraction `trim`
// at each end). The trimmed mean is the same statistic made robust: under a sun, a few pixels
// that caught it dominate the plain mean's spread (the preview's scatter layer: 24% relative
// spread of the mean, 1.5% of the trimmed mean), while a bias that scales the layer moves
// both by the same fraction.
struct LayerMeans {
  std::string layer;  // "beauty" for the bare R, G, B, A channels
  std::vector<std::string> channels;
  int64_t covered = 0;
  std::vector<std::vector<double>> mean, trimmed;  // [estimate][channel]
};

struct ReferenceStats {
  int estimates = 0;
  int width = 0, height = 0;
  double trim = 0.02;
  std::vector<LayerMeans> layers;
  std::map<std::string, std::string> info;  // provenance (graph, seed, frames), kept as text
};

std::string formatReferenceStats(const ReferenceStats& s);
// `label` names the text in errors (the file's path). Throws Error.
ReferenceStats parseReferenceStats(const std::string& text, const std::string& label);
ReferenceStats readReferenceStats(const std::string& path);
void writeReferenceStats(const std::string& path, const ReferenceStats& s);  // atomic
// NAME.stats.yaml beside NAME.exr or NAME.var.exr.
std::string statsPathFor(const std::string& referenceExr);

// The mean of `v` after dropping floor(trim · n) values at each end (v is reordered).
double trimmedMean(std::vector<double>& v, double trim);

// Builds a reference from estimates added one at a time: per pixel Welford's mean and variance
// in double; the layer statistics at the end, once the variance says which pixels are covered.
// The estimates wait for that in memory, or in `spillFile` when one is given (the size of all
// estimates together is then disk, not memory).
class ReferenceBuilder {
 public:
  explicit ReferenceBuilder(double trim = 0.02, std::string spillFile = "");
  ~ReferenceBuilder();
  ReferenceBuilder(ReferenceBuilder&&) noexcept;
  ReferenceBuilder& operator=(ReferenceBuilder&&) noexcept;
  // Throws Error when the estimate's size or channels differ from the first, or a value is
  // not finite (a reference must not carry NaN into every later test).
  void add(const io::Image& estimate, const std::string& label);
  int estimates() const { return count_; }

  struct Result {
    io::Image mean, variance;  // float channels; `strata:estimates` in both headers
    ReferenceStats stats;
  };
  Result finish() const;  // needs two estimates at least

 private:
  std::vector<float> estimate(int i) const;
  double trim_;
  std::string spill_;
  int count_ = 0;
  io::Image first_;                       // size, channels, attributes
  std::vector<double> mean_, m2_;         // per pixel and channel
  std::vector<std::vector<float>> kept_;  // the estimates, when not spilled
};

// A layer's covered pixels (1) in a reference variance image.
std::vector<uint8_t> layerCoverage(const io::Image& variance,
                                   const std::vector<std::string>& channels);

struct MeanTest {
  std::string layer, channel;
  bool trimmed = false;  // the trimmed mean's test, else the mean's
  int64_t covered = 0;
  int estimates = 0;         // M, the reference's
  int testEstimates = 1;     // R, averaged in the test
  double refMean = 0;        // m: mean of the M estimates' statistics
  double refSpread = 0;      // s: their standard deviation
  double testMean = 0;       // x: mean of the R test estimates' statistics
  double t = 0;              // (x − m) / (s · sqrt(1/R + 1/M)), M − 1 degrees of freedom
  double bound = 0;          // |t| beyond it fails
  double detectableAbs = 0;  // smallest |x − m| found with the stated power
  double detectableRel = 0;  // the same relative to |m| (inf when m = 0)
  bool missing = false;      // the estimate lacks the channel
  bool pass = true;
  double relBias() const { return refMean != 0 ? (testMean - refMean) / std::fabs(refMean) : 0; }
};

// The tests of R test estimates (each judged like one reference estimate, their statistics
// averaged): a mean and a trimmed-mean test per layer and channel whose statistics spread
// (s > 0), skipping a channel whose reference statistics equal an earlier channel's (a grey
// layer's G and B). Throws Error when `stats` does not belong to `variance` (size, coverage).
std::vector<MeanTest> layerMeanTests(const std::vector<const io::Image*>& estimates,
                                     const io::Image& variance, const ReferenceStats& stats);

// Two-sided bounds at family-wise false-alarm rate `falseAlarm` over the tests given,
// Bonferroni-corrected (each test at falseAlarm / count), and the smallest bias each detects
// with probability `power`, from the non-central t (exact, not the normal approximation).
void applyMeanBounds(std::vector<MeanTest>& tests, double falseAlarm, double power);

// How far a new reference's layer means moved from an old one's: per layer and channel, the
// change relative to the old mean and in standard errors of the difference.
struct ReferenceShift {
  std::string layer, channel;
  double oldMean = 0, newMean = 0, relative = 0, sigmas = 0;
  int64_t oldCovered = 0, newCovered = 0;
};
std::vector<ReferenceShift> referenceShift(const ReferenceStats& before,
                                           const ReferenceStats& after);

// Per-pixel z of `layer` against the reference (the channel with the largest |z|), as a
// picture: red above, blue below, black at 0, saturated at |z| = zLimit; white where z is
// not finite. The same z as compareStatistical's (`estimate` the mean of testEstimates).
io::Image zMapImage(const io::Image& estimate, const io::Image& mean, const io::Image& variance,
                    int estimates, const std::string& layer, double zLimit, int testEstimates = 1);

}  // namespace strata::stats

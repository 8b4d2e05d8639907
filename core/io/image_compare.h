#pragma once
// Layer-by-layer image comparison: what `strata compare` prints and golden tests check.
#include <string>
#include <vector>

#include "io/image_io.h"

namespace strata::io {

struct LayerError {
  std::string layer;  // "beauty" for the bare R, G, B, A channels
  std::vector<std::string> channels;
  double rmse = 0;
  double relMse = 0;  // mean of (a − b)² / (b² + 0.01): scale-free, as in Mitsuba's tests
  double maxAbs = 0;
  double psnr = 0;              // dB, against the reference's peak (at least 1); inf when identical
  double meanA = 0, meanB = 0;  // layer means: their ratio shows a bias that RMSE hides
};

struct Comparison {
  std::vector<LayerError> layers;
  std::vector<std::string> onlyInA, onlyInB;  // layers one image lacks
  std::string sizeMismatch;                   // non-empty when the images differ in size
};

// Monte-Carlo golden test, per pixel (after Mitsuba 3's): `a` is one estimate, `mean` a
// reference mean of `estimates` independent estimates and `variance` their per-pixel variance.
// Each pixel and channel gets z = pixelZ(...); a layer fails when more than
// `maxOutlierFraction` of its values have |z| > zLimit. This catches local breakage; a bias
// spread thinly over a whole layer is the layer-mean test's (stats/golden_stats.h).
struct StatLayer {
  std::string layer;
  double outlierFraction = 0;
  double maxZ = 0;
  bool pass = true;
};
// `a` may be the mean of `testEstimates` independent estimates.
std::vector<StatLayer> compareStatistical(const Image& a, const Image& mean, const Image& variance,
                                          int estimates, double zLimit, double maxOutlierFraction,
                                          int testEstimates = 1);

// z = (a − mean) / sqrt(variance · (1/testEstimates + 1/estimates) + floor²): the floor covers
// half-float storage (0.2% of the value, at least 1e-4), so deterministic values (variance 0)
// must match to that precision. Infinite where a value is not finite.
double pixelZ(double a, double mean, double variance, int estimates, int testEstimates = 1);

// Groups channels into layers by the text before the last '.'.
std::vector<std::pair<std::string, std::vector<std::string>>> layersOf(const Image& img);
Comparison compareImages(const Image& a, const Image& reference);
// |a − b| of `layer` (the first common layer when empty), up to three channels, scaled so
// the largest difference is white.
Image differenceImage(const Image& a, const Image& reference, double* scale,
                      const std::string& layer = "");

}  // namespace strata::io

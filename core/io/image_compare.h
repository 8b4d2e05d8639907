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
  double psnr = 0;    // dB, against the reference's peak (at least 1); inf when identical
};

struct Comparison {
  std::vector<LayerError> layers;
  std::vector<std::string> onlyInA, onlyInB;  // layers one image lacks
  std::string sizeMismatch;                   // non-empty when the images differ in size
};

// Groups channels into layers by the text before the last '.'.
std::vector<std::pair<std::string, std::vector<std::string>>> layersOf(const Image& img);
Comparison compareImages(const Image& a, const Image& reference);
// |a − b| of the first common layer (RGB), scaled so the largest difference is white.
Image differenceImage(const Image& a, const Image& reference, double* scale);

}  // namespace strata::io

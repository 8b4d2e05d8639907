#include "stats/temporal_error.h"

#include <cmath>

#include "base/error.h"
#include "io/image_compare.h"

namespace strata::stats {

namespace {

// Channel `name`'s values in every frame, or an empty list where a frame lacks it.
std::vector<const float*> column(const std::vector<io::Image>& seq, const std::string& name,
                                 std::vector<int>& index) {
  std::vector<const float*> out;
  index.clear();
  for (const auto& img : seq) {
    const int c = img.channelIndex(name);
    if (c < 0) return {};
    out.push_back(img.pixels.data());
    index.push_back(c);
  }
  return out;
}

}  // namespace

std::vector<SequenceLayer> compareSequences(const std::vector<io::Image>& frames,
                                            const std::vector<io::Image>& reference) {
  if (frames.size() < 2) throw Error("a sequence needs two frames at least");
  if (!reference.empty() && reference.size() != frames.size())
    throw Error("the sequences differ in length: " + std::to_string(frames.size()) + " and " +
                std::to_string(reference.size()) + " frames");
  for (const auto* seq : {&frames, &reference})
    for (const auto& img : *seq)
      if (img.width != frames[0].width || img.height != frames[0].height)
        throw Error("the frames differ in size: " + std::to_string(img.width) + "x" +
                    std::to_string(img.height) + " and " + std::to_string(frames[0].width) + "x" +
                    std::to_string(frames[0].height));
  const size_t pixels = size_t(frames[0].width) * frames[0].height;
  const size_t T = frames.size();
  std::vector<SequenceLayer> out;
  for (const auto& [layer, channels] : io::layersOf(frames[0])) {
    if (layer.size() > 4 && layer.compare(layer.size() - 4, 4, "_var") == 0) continue;
    SequenceLayer r;
    r.layer = layer;
    double frameSq = 0, temporalSq = 0, flicker = 0, refFlicker = 0;
    size_t n = 0, m = 0;
    // The variance channel of a channel: diffuse.R -> diffuse_var.R.
    auto varianceOf = [](const std::string& ch) {
      const size_t dot = ch.rfind('.');
      return dot == std::string::npos ? std::string() : ch.substr(0, dot) + "_var" + ch.substr(dot);
    };
    bool haveReference = !reference.empty(), haveVariance = haveReference;
    for (const std::string& ch : channels)
      for (const auto& img : reference) {
        haveReference = haveReference && img.channelIndex(ch) >= 0;
        haveVariance =
            haveVariance && !varianceOf(ch).empty() && img.channelIndex(varianceOf(ch)) >= 0;
      }
    haveVariance = haveVariance && haveReference;
    for (const std::string& ch : channels) {
      std::vector<int> ia, ir, iv;
      const auto a = column(frames, ch, ia);
      if (a.empty()) continue;  // a later frame lacks it
      const auto ref = haveReference ? column(reference, ch, ir) : std::vector<const float*>{};
      const auto var =
          haveVariance ? column(reference, varianceOf(ch), iv) : std::vector<const float*>{};
      for (size_t t = 0; t < T; ++t) {
        const size_t sr = haveReference ? reference[t].channels.size() : 0;
        for (size_t p = 0; p < pixels; ++p) {
          const double at = a[t][p * frames[t].channels.size() + ia[t]];
          if (t > 0) {
            const double before = a[t - 1][p * frames[t - 1].channels.size() + ia[t - 1]];
            flicker += std::fabs(at - before);
          }
          if (!haveReference) continue;
          const double rt = ref[t][p * sr + ir[t]];
          const double vt = var.empty() ? 0.0 : var[t][p * sr + iv[t]];
          frameSq += (at - rt) * (at - rt) - vt;
          ++n;
          if (t > 0) {
            const double ab = a[t - 1][p * frames[t - 1].channels.size() + ia[t - 1]],
                         rb = ref[t - 1][p * reference[t - 1].channels.size() + ir[t - 1]];
            const double vb =
                var.empty() ? 0.0 : var[t - 1][p * reference[t - 1].channels.size() + iv[t - 1]];
            const double d = (at - ab) - (rt - rb);
            temporalSq += d * d - (vt + vb);
            refFlicker += std::fabs(rt - rb);
            ++m;
          }
        }
      }
    }
    const double diffs = double(channels.size()) * double(pixels) * double(T - 1);
    r.flicker = flicker / diffs;
    if (haveReference && n > 0) {
      r.frameRmse = std::sqrt(std::max(0.0, frameSq / double(n)));
      r.temporalRmse = std::sqrt(std::max(0.0, temporalSq / double(m)));
      r.referenceFlicker = refFlicker / double(m);
      r.varianceSubtracted = haveVariance;
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace strata::stats

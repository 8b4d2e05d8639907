#include "exec/work_plan.h"

#include <algorithm>

namespace strata {

namespace {

// Room an invocation keeps below a driver's limit for its own cut check (a loop of two passes,
// shaders/common/work.glsl) and the few fixed loops around its samples.
constexpr int64_t kDriverMargin = 64;
constexpr int kGroup = 8;  // the passes' work groups are 8×8
// A dispatch this wide fills any GPU: larger images are tiled rather than cut into ever
// smaller sample ranges, each of whose chunks repeats every pixel's setup (its hit, its first
// sample, its partial sums). Measured: the preview's AO at 4096² in 32 full-image chunks of one
// ray took 130× its 512² time for 64× the pixels.
constexpr int64_t kWideDispatch = int64_t(1) << 18;

int roundDownToGroup(int64_t v) {
  return int(std::max<int64_t>(kGroup, v / kGroup * kGroup));
}

}  // namespace

WorkPlan planWork(const WorkShape& s, const WorkBudget& b) {
  WorkPlan plan;
  const int64_t samples = std::max<int64_t>(1, s.samples);
  const int64_t perSample = std::max<int64_t>(1, s.passesPerSample);
  const int64_t perChunk = std::max<int64_t>(0, s.passesPerChunk);
  const int64_t pixels = int64_t(std::max(1, s.width)) * std::max(1, s.height);

  // As many samples as the invocation budget allows, and no more than a full-image dispatch
  // within the dispatch budget holds; at least one.
  const int64_t byLoop = (b.loopPasses - perChunk) / perSample;
  const int64_t byDispatch =
      (b.dispatchPasses / std::min(pixels, kWideDispatch) - perChunk) / perSample;
  plan.fits = byLoop >= 1;
  int64_t n = std::min(byLoop, byDispatch);
  const int64_t align = std::max<int64_t>(1, s.alignment);
  if (align > 1 && byLoop >= align && samples > align) n = std::max(n, align) / align * align;
  plan.samplesPerChunk = std::clamp<int64_t>(n, 1, samples);
  plan.passesPerInvocation = perChunk + plan.samplesPerChunk * perSample;

  // Tiles: whole rows while they fit the dispatch budget, else parts of a row; 8×8 at least.
  const int64_t invocations = std::max<int64_t>(1, b.dispatchPasses / plan.passesPerInvocation);
  const int w = std::max(1, s.width), h = std::max(1, s.height);
  if (invocations >= pixels) {
    plan.tileWidth = w;
    plan.tileHeight = h;
  } else if (invocations >= int64_t(w) * kGroup) {
    plan.tileWidth = w;
    plan.tileHeight = std::min(h, roundDownToGroup(invocations / w));
  } else {
    plan.tileWidth = std::min(w, roundDownToGroup(invocations / kGroup));
    plan.tileHeight = std::min(h, kGroup);
  }

  // Tile by tile, each through all its sample ranges: the partial sums then need one tile's
  // storage, not the image's.
  for (int y = 0; y < h; y += plan.tileHeight)
    for (int x = 0; x < w; x += plan.tileWidth)
      for (int64_t begin = 0; begin < samples; begin += plan.samplesPerChunk)
        plan.chunks.push_back({begin, std::min(samples, begin + plan.samplesPerChunk), x, y,
                               std::min(plan.tileWidth, w - x), std::min(plan.tileHeight, h - y)});
  return plan;
}

WorkBudget effectiveBudget(const WorkBudget& asked, int64_t driverLoopLimit) {
  WorkBudget b = asked;
  if (driverLoopLimit > 0)
    b.loopPasses = std::min(b.loopPasses, std::max<int64_t>(1, driverLoopLimit - kDriverMargin));
  return b;
}

std::string checkWorkBudget(const WorkBudget& b) {
  if (b.loopPasses < 16 || b.loopPasses > (int64_t(1) << 31))
    return "the loop budget must be from 16 to 2^31 loop passes per invocation, got " +
           std::to_string(b.loopPasses);
  if (b.dispatchPasses < (int64_t(1) << 12) || b.dispatchPasses > (int64_t(1) << 40))
    return "the dispatch budget must be from 2^12 to 2^40 loop passes per dispatch, got " +
           std::to_string(b.dispatchPasses);
  if (b.dispatchPasses < b.loopPasses)
    return "the dispatch budget (" + std::to_string(b.dispatchPasses) +
           ") must be at least the loop budget (" + std::to_string(b.loopPasses) + ")";
  return "";
}

}  // namespace strata

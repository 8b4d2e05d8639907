#pragma once
// `strata bench CANDIDATE --against BASELINE`: does a denoised graph after one pass beat the
// undenoised baseline after many, and in how much of its time? Both measured side by side in
// one run, over several seeds, against a long render of the baseline: the composite's RMSE in
// linear HDR over the whole image, the GPU time of every pass (progressive accumulation counts
// deterministic passes once and stochastic ones per accumulation pass), a row per denoised
// layer with the
// filter's error split into bias and standard deviation, and a picture of noisy / denoised /
// baseline / reference side by side.
#include <string>

#include "cli/session.h"
#include "graph/graph.h"

namespace strata::app {

struct DenoiseTargetOptions {
  std::string reference;    // an EXR this command wrote before (reference.exr): reused
  std::string outDir;       // denoise.md, denoise.csv, denoise.png, reference.exr
  int baselinePasses = 32;  // what the candidate's one accumulation pass is measured against
  int referencePasses = 256;
  int seeds = 4;
};

int runDenoiseTarget(const Graph& candidate, const Graph& baseline, GpuSession& session,
                     const DenoiseTargetOptions& o);

}  // namespace strata::app

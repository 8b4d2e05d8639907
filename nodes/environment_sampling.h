#pragma once
// Importance sampling of a lat-long environment: a piecewise-constant distribution over a
// coarse grid of cells, each cell's probability its mean luminance times its solid angle, and
// directions uniform in solid angle inside a cell, so the density per steradian is simply the
// cell's luminance over the total (no pole singularity). Sampled on the GPU by binary search
// (common/environment_sampling.glsl).
#include <vector>

#include "exec/gpu_services.h"
#include "exec/resources.h"

namespace strata::nodes {

// `rgba`: the map, w × h, row 0 = zenith, already finite and non-negative.
void buildEnvironmentSampling(EnvironmentResource& env, const std::vector<float>& rgba, int w,
                              int h, GpuServices& gpu);

// The same distribution on the CPU, for tests: density per steradian of each cell (row-major,
// cells × rows), and the cell grid size.
struct EnvironmentDistribution {
  int cols = 0, rows = 0;
  std::vector<float> density;      // per steradian
  std::vector<float> marginal;     // rows + 1 entries, 0 .. 1
  std::vector<float> conditional;  // (cols + 1) × rows
};
EnvironmentDistribution environmentDistribution(const std::vector<float>& rgba, int w, int h);

}  // namespace strata::nodes

// The GPU estimators against the double-precision CPU reference, per pixel, inside a
// confidence bound with a multiple-comparison correction (after Mitsuba 3's render tests).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "exec/executor.h"
#include "nodes.h"
#include "reference/cpu_reference.h"
#include "sampling/paper_sampling.h"
#include "support/test_support.h"

using namespace strata;

namespace {

constexpr int kSize = 12;
constexpr int kDims = 32;

struct Moments {
  std::vector<glm::dvec3> mean, var;
  std::vector<bool> hit;
};

void add(Moments& m, size_t i, const glm::dvec3& x, int k) {  // Welford
  const glm::dvec3 d = x - m.mean[i];
  m.mean[i] += d / double(k + 1);
  m.var[i] += d * (x - m.mean[i]);
}

// Per-pixel z of two independent means; returns the number of (pixel, channel) pairs over the
// Bonferroni-corrected bound, and prints the worst.
int outliers(const Moments& gpu, int gpuRuns, const Moments& cpu, int cpuRuns, const char* what) {
  int tested = 0, bad = 0, pixels = 0;
  double worst = 0, signedSum = 0;
  for (size_t i = 0; i < gpu.mean.size(); ++i) {
    if (!gpu.hit[i]) continue;
    ++pixels;
    for (int c = 0; c < 3; ++c) {
      const double vg = gpu.var[i][c] / (gpuRuns - 1) / gpuRuns;
      const double vc = cpu.var[i][c] / (cpuRuns - 1) / cpuRuns;
      const double zs = (gpu.mean[i][c] - cpu.mean[i][c]) / std::sqrt(vg + vc + 1e-12);
      const double z = std::fabs(zs);
      signedSum += zs;
      worst = std::max(worst, z);
      ++tested;
      // Bonferroni at 1% family-wise over ~400 tests is |z| < 4.1; with variances estimated
      // from 96 runs the t tails are a little heavier, so 5.
      if (z > 5.0) ++bad;
    }
  }
  // A bias spread over the image shifts the mean z. The channels of one pixel share their
  // directions (nearly the same z), so the mean's standard error is 1/sqrt(pixels), not
  // 1/sqrt(values): the bound is 5 of those (it was 5/sqrt(values), under 3 of them).
  const double meanZ = signedSum / std::max(1, tested);
  std::cout << what << ": " << tested << " pixel-channels, worst |z| " << worst << ", " << bad
            << " over 5, mean z " << meanZ << "\n";
  EXPECT_GT(tested, 150);
  EXPECT_LT(std::fabs(meanZ), 5.0 / std::sqrt(double(pixels))) << what;
  return bad;
}

struct Gpu {
  test::TempDir dir;
  Graph graph;
  explicit Gpu(const std::string& nodes) {
    graph = test::graphFromText(
        "strata: 1\nname: ref\nnodes:\n"
        "  vol: {type: Volume, procedural: sphere, dims: [" +
            std::to_string(kDims) + ", " + std::to_string(kDims) + ", " + std::to_string(kDims) +
            "]}\n"
            "  cam: {type: Camera, width: " +
            std::to_string(kSize) + ", height: " + std::to_string(kSize) +
            ", azimuth: 20, elevation: 25, distance: 1.2}\n"
            "  sky: {type: Environment, kind: gradient}\n" +
            nodes,
        dir.path().string());
  }
  // Independent single-frame estimates (one seed each): the mean and variance of the estimator.
  Moments run(int runs, const std::string& node, const std::string& port,
              std::shared_ptr<const HitResource>* hitOut) {
    Moments m;
    m.mean.assign(kSize * kSize, glm::dvec3(0));
    m.var.assign(kSize * kSize, glm::dvec3(0));
    for (int r = 0; r < runs; ++r) {
      Executor exec(test::gpu(), builtinRegistry());
      exec.setGraph(graph);
      RunSettings rs;
      rs.seed = 100 + r;
      rs.outputDir = dir.path().string();
      exec.run(rs);
      const auto px = test::readBack(*exec.output(node, port));
      for (int i = 0; i < kSize * kSize; ++i)
        add(m, i, glm::dvec3(px.rgba[4 * i], px.rgba[4 * i + 1], px.rgba[4 * i + 2]), r);
      if (r == 0) *hitOut = std::dynamic_pointer_cast<const HitResource>(exec.output("hit", "hit"));
    }
    return m;
  }
};

}  // namespace

TEST(CpuReference, IsoBeautyDiffuseAndSpecular) {
  Gpu gpu(
      "  surf: {type: Surfaces, iso: [0.5], kd: 0.8, ks: 0.6, shininess: 12}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 4, "
      "specular_samples: 4}\n"
      "  comp: {type: Composite, layers: [beauty.diffuse, beauty.specular]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n");
  const int runs = 96, cpuRuns = 4000;
  std::shared_ptr<const HitResource> hit;
  Moments gd = gpu.run(runs, "beauty", "diffuse", &hit);
  Moments gs = gpu.run(runs, "beauty", "specular", &hit);
  const auto pos = test::readTexture(*hit->position);
  const auto nrm = test::readTexture(*hit->normal);
  reference::Gradient env;
  reference::Material mat;
  mat.kd = 0.8;
  mat.ks = 0.6;
  mat.shininess = 12;
  mat.alphaSpec = sampling::focusWeight(12, 0.1);
  Moments cd = gd, cs = gs;
  sampling::Pcg32 rng(77);
  for (int i = 0; i < kSize * kSize; ++i) {
    gd.hit.push_back(pos.rgba[4 * i + 3] >= 0);
    gs.hit.push_back(pos.rgba[4 * i + 3] >= 0);
    cd.mean[i] = cd.var[i] = cs.mean[i] = cs.var[i] = glm::dvec3(0);
    if (!gd.hit[i]) continue;
    const glm::dvec3 p(pos.rgba[4 * i], pos.rgba[4 * i + 1], pos.rgba[4 * i + 2]);
    const glm::dvec3 n(nrm.rgba[4 * i], nrm.rgba[4 * i + 1], nrm.rgba[4 * i + 2]);
    const glm::dvec3 v = glm::normalize(glm::dvec3(hit->camera->position) - p);
    for (int k = 0; k < cpuRuns; ++k) {
      add(cd, i, reference::diffuseEstimate(n, 4, env, mat, rng), k);
      add(cs, i, reference::specularEstimate(n, v, 4, env, mat, rng), k);
    }
  }
  EXPECT_LE(outliers(gd, runs, cd, cpuRuns, "diffuse"), 2);
  EXPECT_LE(outliers(gs, runs, cs, cpuRuns, "specular"), 2);
}

TEST(CpuReference, ScatterThroughAnAttenuatingShell) {
  const double opacity = 0.03;
  Gpu gpu(
      "  surf: {type: Surfaces, iso: [0.3, 0.6], kd: [0.8, 0.7], kt: 0.9, q: 6}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  tf: {type: TransferFunction, opacity: [[0, 0.03], [1, 0.03]]}\n"
      "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 4, secondary: 2, "
      "step: 0.5}\n"
      "  comp: {type: Composite, layers: [sc]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n");
  const int runs = 96, cpuRuns = 1500;
  std::shared_ptr<const HitResource> hit;
  Moments g = gpu.run(runs, "sc", "scatter", &hit);
  const auto pos = test::readTexture(*hit->position);
  const auto nrm = test::readTexture(*hit->normal);
  reference::SphereVolume vol(kDims);
  reference::ScatterScene s;
  s.volume = &vol;
  s.isoTo = vol.normalizeRaw(0.6);
  s.sigma = -std::log(1 - opacity) / vol.voxel();
  s.step = 0.5 * vol.voxel();
  s.first.kt = 0.9;
  s.first.q = 6;
  s.first.alphaT = sampling::focusWeight(6, 0.1);
  s.second.kd = 0.7;
  Moments c = g;
  sampling::Pcg32 rng(91);
  for (int i = 0; i < kSize * kSize; ++i) {
    g.hit.push_back(pos.rgba[4 * i + 3] >= 0);
    c.mean[i] = c.var[i] = glm::dvec3(0);
    if (!g.hit[i]) continue;
    const glm::dvec3 p(pos.rgba[4 * i], pos.rgba[4 * i + 1], pos.rgba[4 * i + 2]);
    const glm::dvec3 n(nrm.rgba[4 * i], nrm.rgba[4 * i + 1], nrm.rgba[4 * i + 2]);
    const glm::dvec3 v = glm::normalize(glm::dvec3(hit->camera->position) - p);
    for (int k = 0; k < cpuRuns; ++k)
      add(c, i, reference::scatterEstimate(s, p, n, v, 4, 2, rng), k);
  }
  EXPECT_LE(outliers(g, runs, c, cpuRuns, "scatter"), 2);
}

// Denoise keeps the light of a sun: under a map whose energy comes mostly from a small, bright
// source that few samples see, every denoised layer's mean stays within 1% of its noisy input's
// at every view of a camera move (a bias that changes with the view is a flicker of its own).
// Edge-stopping weights that trust a pixel's own variance more than its neighbour's turn the
// rare bright samples down: under the forest HDR that lost 2-8% (issue 21).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "exec/executor.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

struct View {
  double azimuth, elevation, distance;
};

// A procedural sphere (two nested surfaces, the inner seen through the outer by Scatter) lit by a
// dim sky and a sun of 5×5 texels at 400 times the sky: the sun's 25 texels carry about three
// quarters of the map's light, and a cosine-lobe sample sees it about once in 60 draws, so most
// pixels' diffuse estimate is the sky alone and a few carry the sun many times over.
std::string sunGraph(const View& v, const std::string& firefly) {
  char cam[160];
  std::snprintf(cam, sizeof cam,
                "  cam: {type: Camera, width: 96, height: 96, azimuth: %g, elevation: %g, "
                "distance: %g}\n",
                v.azimuth, v.elevation, v.distance);
  return std::string(
             "strata: 1\nname: sun\nnodes:\n"
             "  vol: {type: Volume, procedural: sphere, dims: [48, 48, 48]}\n"
             "  sky: {type: Environment, path: sun.exr}\n") +
         cam +
         "  tf: {type: TransferFunction, opacity: [[0, 0], [0.3, 0], [0.6, 0.1], [1, 0.2]]}\n"
         "  surf: {type: Surfaces, units: normalized, iso: [0.35, 0.6], kd: [0.9, 0.8], "
         "ks: [0.3, 0.2], shininess: [20, 10], kt: [0.8, 0.5], q: [4, 4]}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         // The estimators and filters of graphs/preview-denoised.yaml.
         "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 32, "
         "specular_samples: 32, sampler: importance, random: r2}\n"
         "  ao: {type: AmbientOcclusion, hit: hit, rays: 64, steps: 10, random: r2}\n"
         "  sss: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 8, "
         "secondary: 2, random: r2}\n"
         "  diffuse_dn: {type: Denoise, layer: beauty.diffuse, hit: hit, albedo: hit.albedo, "
         "iterations: 4, sigma_normal: 16, sigma_luminance: 16}\n"
         "  specular_dn: {type: Denoise, layer: beauty.specular, hit: hit, iterations: 4, "
         "sigma_normal: 64, sigma_luminance: 4}\n"
         "  ao_dn: {type: Denoise, layer: ao, hit: hit, iterations: 4, sigma_normal: 32, "
         "sigma_luminance: 4}\n"
         "  sss_dn: {type: Denoise, layer: sss, hit: hit, iterations: 4, sigma_normal: 32, "
         "sigma_luminance: 16" +
         firefly +
         "}\n"
         "  comp: {type: Composite, layers: [diffuse_dn, specular_dn, ao_dn, sss_dn]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

// Mean luminance over the pixels FirstHit found a surface in.
double surfaceMean(const test::Pixels& img, const test::Pixels& position) {
  double s = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (position.at(x, y)[3] >= 0) {
        const float* c = img.at(x, y);
        s += 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        ++n;
      }
  return n ? s / n : 0.0;
}

struct LayerPair {
  const char *noisyNode, *noisyPort, *denoised;
};
const LayerPair kLayers[] = {{"beauty", "diffuse", "diffuse_dn"},
                             {"beauty", "specular", "specular_dn"},
                             {"ao", "ao", "ao_dn"},
                             {"sss", "scatter", "sss_dn"}};

// Denoised over noisy mean, per layer, for one view and seed.
std::vector<double> meanRatios(const View& v, uint32_t seed, const std::string& firefly = "") {
  test::TempDir dir;
  test::writeSunMap(dir, {400.0f, 380.0f, 350.0f}, {0.1f, 0.15f, 0.3f}, 2);
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(sunGraph(v, firefly), dir.path().string()));
  RunSettings rs;
  rs.seed = seed;
  rs.graphDir = rs.outputDir = dir.path().string();
  rs.writeOutputs = false;
  exec.run(rs);
  const test::Pixels position = test::readBack(*exec.output("hit", "position"));
  std::vector<double> ratios;
  for (const auto& l : kLayers) {
    const double noisy =
        surfaceMean(test::readBack(*exec.output(l.noisyNode, l.noisyPort)), position);
    const double denoised =
        surfaceMean(test::readBack(*exec.output(l.denoised, "image")), position);
    ratios.push_back(denoised / noisy);
  }
  return ratios;
}

const View kViews[] = {{35, 2, 2.1}, {120, -20, 2.2}, {270, 40, 2.6}, {200, 10, 1.8}};

}  // namespace

TEST(DenoiseUnderASun, EveryLayerKeepsItsMeanAtEveryView) {
  // A filter whose luminance weights steer by the centre pixel's variance alone loses 3-10% of
  // the diffuse and specular light here (the bright samples average away where they are and are
  // refused by their quiet neighbours); one that does not favour dark or bright samples keeps
  // every layer within the stated 1%, at each of the four views and two seeds.
  for (const View& v : kViews)
    for (uint32_t seed : {1u, 7u}) {
      const auto ratios = meanRatios(v, seed);
      for (size_t i = 0; i < ratios.size(); ++i) {
        std::cout << "view " << v.azimuth << "/" << v.elevation << "/" << v.distance << " seed "
                  << seed << " " << kLayers[i].denoised << ": " << ratios[i] << "\n";
        EXPECT_NEAR(ratios[i], 1.0, 0.01)
            << kLayers[i].denoised << " at azimuth " << v.azimuth << ", seed " << seed;
      }
    }
}

// Numerical sanity of the scattering layers' new parameters: every estimator, the light cache
// at the ends of its declared ranges, an environment black but for one texel, a sun of 10⁶. No
// layer may hold a NaN or an Inf, and light must arrive where light must arrive.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "exec/executor.h"
#include "io/image_io.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

struct Layers {
  int nonFinite = 0;
  double transmissionSum = 0, scatterSum = 0;
};

// The camera looks straight down (elevation 89) on a shell of attenuation: the transmission
// lobe points down through it, to the nadir.
struct Estimator {
  std::string scatter, fast, transmission;  // each pass's parameters
};
const Estimator kEstimators[] = {
    {", lobe: paper, sampler: paper", ", lobe: paper", ", lobe: paper, sampler: paper"},
    {", lobe: phong, sampler: importance", ", lobe: phong, way_out: irradiance",
     ", lobe: phong, sampler: paper"},
    {", lobe: phong, sampler: mis", ", lobe: phong", ", lobe: phong, sampler: mis"},
    {", lobe: paper, sampler: mis", ", lobe: paper, way_out: irradiance",
     ", lobe: paper, sampler: paper"},
};
const Estimator& kMis = kEstimators[2];

Layers render(const std::string& env, const Estimator& e, const std::string& cache,
              const test::TempDir& dir) {
  const std::string link = cache.empty() ? "" : ", light_cache: cache";
  Executor exec(test::gpu(), builtinRegistry());
  const std::string yaml =
      "strata: 1\nname: grid\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [24, 24, 24]}\n"
      "  cam: {type: Camera, width: 16, height: 16, azimuth: 25, elevation: 89, distance: 1.3}\n"
      "  sky: {type: Environment, " +
      env +
      "}\n"
      "  tf: {type: TransferFunction, opacity: [[0, 0], [0.2, 0], [0.3, 0.05], [1, 0.05]]}\n"
      "  surf: {type: Surfaces, iso: [0.3, 0.6], kt: 0.9, q: 4}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n" +
      (cache.empty() ? std::string()
                     : "  cache: {type: LightCache, volume: vol, transfer: tf, environment: sky" +
                           cache + "}\n") +
      "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 2, secondary: "
      "2" +
      e.scatter + link +
      "}\n"
      "  fast: {type: FastScatter, hit: hit, environment: sky, transfer: tf, primary: 2" +
      e.fast + link +
      "}\n"
      "  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf, primary: 4" +
      e.transmission + link +
      "}\n"
      "  comp: {type: Composite, layers: [sc, fast, glow]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n";
  exec.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  exec.run(rs);
  Layers l;
  for (const auto& [node, port] :
       std::vector<std::pair<std::string, std::string>>{{"sc", "scatter"},
                                                        {"sc", "attenuation"},
                                                        {"fast", "scatter"},
                                                        {"glow", "transmission"},
                                                        {"glow", "attenuation"},
                                                        {"comp", "image"}}) {
    const auto px = test::readBack(*exec.output(node, port));
    for (size_t i = 0; i < px.rgba.size(); ++i) {
      l.nonFinite += !std::isfinite(px.rgba[i]);
      if (i % 4 == 3) continue;
      if (node == "glow" && port == "transmission") l.transmissionSum += px.rgba[i];
      if (node == "sc" && port == "scatter") l.scatterSum += px.rgba[i];
    }
  }
  return l;
}

// A 64 × 32 map, black but for `texels` at row `row` (row 31: the nadir), of radiance `value`,
// over a sky of radiance `sky`.
std::string writeMap(const test::TempDir& dir, const std::string& name, float value, float sky,
                     int row, int width = 1) {
  io::Image img;
  img.width = 64;
  img.height = 32;
  img.channels = {"R", "G", "B"};
  img.floatChannel = {true, true, true};
  img.pixels.assign(size_t(img.width) * img.height * 3, sky);
  for (int x = 20; x < 20 + width; ++x)
    for (int y = row; y < std::min(img.height, row + width); ++y)
      for (int c = 0; c < 3; ++c) img.pixels[(size_t(y) * img.width + x) * 3 + c] = value;
  const std::string path = dir.file(name);
  io::writeImage(path, img);
  return path;
}

}  // namespace

TEST(StabilityScatter, LightCacheAtTheEndsOfItsRanges) {
  test::TempDir dir;
  for (const char* cache :
       {", resolution: 2, directions: 16", ", resolution: 64, directions: 16, step: 16",
        ", resolution: 2, directions: 4096, step: 0.25",
        ", resolution: 3, directions: 16, "
        "skip_empty: false"})
    for (const Estimator& e : kEstimators) {
      const Layers l = render("kind: gradient", e, cache, dir);
      EXPECT_EQ(l.nonFinite, 0) << cache << " " << e.scatter;
      EXPECT_GT(l.transmissionSum, 0.0) << cache << " " << e.scatter;
      EXPECT_GT(l.scatterSum, 0.0) << cache << " " << e.scatter;
    }
}

TEST(StabilityScatter, EnvironmentBlackButForOneTexel) {
  // All the light in one texel at the nadir: the environment sampler puts every sample there
  // (its density is that of one tiny polar cell), the cosine and lobe samples almost never
  // find it. Every layer stays finite; MIS and the light cache must find the light through the
  // shell below (the lobe points down); the paper's and importance's may miss it.
  test::TempDir dir;
  const std::string map = writeMap(dir, "one.exr", 1.0f, 0.0f, 31);
  for (const Estimator& e : kEstimators) {
    const Layers l = render("path: " + map, e, "", dir);
    EXPECT_EQ(l.nonFinite, 0) << e.scatter;
    if (&e == &kMis) {
      EXPECT_GT(l.transmissionSum, 0.0);
    }
  }
  const Layers cached = render("path: " + map, kMis, ", resolution: 8, directions: 64", dir);
  EXPECT_EQ(cached.nonFinite, 0);
  EXPECT_GT(cached.transmissionSum, 0.0);
}

TEST(StabilityScatter, ASunOfAMillion) {
  // A 3 × 3 sun of radiance 10⁶ over a dim sky, at the nadir and at the horizon, with every
  // estimator, the prefiltered FastScatter and the cache: finite everywhere, and light arrives.
  test::TempDir dir;
  for (int row : {29, 15}) {
    const std::string map =
        writeMap(dir, "sun" + std::to_string(row) + ".exr", 1e6f, 0.05f, row, 3);
    for (const Estimator& e : kEstimators) {
      const Layers l = render("path: " + map, e, "", dir);
      EXPECT_EQ(l.nonFinite, 0) << e.scatter << " row " << row;
      EXPECT_GT(l.transmissionSum, 0.0) << e.scatter;
      EXPECT_GT(l.scatterSum, 0.0) << e.scatter;
    }
    const Layers cached = render("path: " + map, kMis, ", resolution: 6, directions: 32", dir);
    EXPECT_EQ(cached.nonFinite, 0) << "row " << row;
    EXPECT_GT(cached.transmissionSum, 0.0);
    // FastScatter's prefiltered way out under the same sun (only FastScatter has way_out).
    Executor exec(test::gpu(), builtinRegistry());
    const std::string yaml =
        "strata: 1\nname: pre\nnodes:\n"
        "  vol: {type: Volume, procedural: sphere, dims: [24, 24, 24]}\n"
        "  cam: {type: Camera, width: 16, height: 16, elevation: 89, distance: 1.3}\n"
        "  sky: {type: Environment, path: " +
        map +
        ", intensity: 1e6}\n"
        "  tf: {type: TransferFunction, opacity: [[0, 0], [0.2, 0], [0.3, 0.05], [1, 0.05]]}\n"
        "  surf: {type: Surfaces, iso: [0.3, 0.6]}\n"
        "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
        "  fast: {type: FastScatter, hit: hit, environment: sky, transfer: tf, way_out: "
        "irradiance}\n"
        "  comp: {type: Composite, layers: [fast]}\n"
        "  out: {type: Output, image: comp, path: o.exr}\n";
    exec.setGraph(test::graphFromText(yaml, dir.path().string()));
    RunSettings rs;
    rs.graphDir = rs.outputDir = dir.path().string();
    exec.run(rs);
    const auto px = test::readBack(*exec.output("fast", "scatter"));
    double sum = 0;
    for (float v : px.rgba) {
      ASSERT_TRUE(std::isfinite(v));
      sum += v;
    }
    EXPECT_GT(sum, 0.0);
  }
}

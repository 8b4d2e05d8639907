// White furnace: a uniform environment of radiance 1 pins IsoBeauty's normalization.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "environment_sampling.h"
#include "exec/executor.h"
#include "io/image_io.h"
#include "nodes.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

struct Layer {
  std::vector<double> values;  // hit pixels only (red channel)
  double mean() const {
    double s = 0;
    for (double v : values) s += v;
    return s / values.size();
  }
  double stddev() const {
    const double m = mean();
    double s = 0;
    for (double v : values) s += (v - m) * (v - m);
    return std::sqrt(s / (values.size() - 1));
  }
};

std::pair<Layer, Layer> furnace(const std::string& surfaces, int diffuse, int specular,
                                int size = 64, uint32_t seed = 1) {
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(
      test::graphFromText(test::sphereScene(surfaces, "kind: uniform, color: 1", size,
                                            test::kTwoLayerComposite, "", diffuse, specular),
                          dir.path().string()));
  RunSettings rs;
  rs.seed = seed;
  rs.outputDir = dir.path().string();
  exec.run(rs);
  const test::Pixels d = test::readBack(*exec.output("beauty", "diffuse"));
  const test::Pixels s = test::readBack(*exec.output("beauty", "specular"));
  Layer ld, ls;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      if (d.at(x, y)[3] > 0) {
        ld.values.push_back(d.at(x, y)[0]);
        ls.values.push_back(s.at(x, y)[0]);
      }
  return {ld, ls};
}

// The diffuse estimator is 2/N Σ cos θi with θ uniform on the hemisphere: cos θ ~ U(0, 1), so
// each term 2 cos θ has mean 1 and variance 4 · 1/12 = 1/3, and a pixel's estimate has σ =
// sqrt(1/(3N)).
double sigma(int n) {
  return std::sqrt(1.0 / (3.0 * n));
}

}  // namespace

TEST(Furnace, DiffuseIsKdEverywhere) {
  const int N = 64;
  const auto [d, s] = furnace("iso: [0.5], kd: 1, ks: 0", N, 1);
  const size_t M = d.values.size();
  ASSERT_GT(M, 500u);
  // Mean over M pixels: 4 standard errors.
  EXPECT_NEAR(d.mean(), 1.0, 4 * sigma(N) / std::sqrt(double(M)));
  // Every pixel: Bonferroni over M pixels at 1% family-wise error → z ≈ 4.6.
  for (double v : d.values) EXPECT_NEAR(v, 1.0, 4.6 * sigma(N));
  // The spread itself is the derived σ (within 10%).
  EXPECT_NEAR(d.stddev(), sigma(N), 0.1 * sigma(N));
  for (double v : s.values) EXPECT_EQ(v, 0.0);
  std::cout << "furnace: diffuse mean " << d.mean() << " over " << M << " pixels, per-pixel sigma "
            << d.stddev() << " (derived " << sigma(N) << ")\n";
}

TEST(Furnace, DiffuseScalesWithKdAndNoiseFallsAsOneOverRootN) {
  // 64² images: some 1100 hit pixels, so each spread is known to 2.1% (1/sqrt(2n)) and their
  // ratio to 3%: the ±0.5 bound below is 4 of those.
  const auto [a, sa] = furnace("iso: [0.5], kd: 0.5, ks: 0", 16, 1, 64);
  const auto [b, sb] = furnace("iso: [0.5], kd: 0.5, ks: 0", 256, 1, 64);
  ASSERT_GT(a.values.size(), 1000u);
  EXPECT_NEAR(a.mean(), 0.5, 4 * 0.5 * sigma(16) / std::sqrt(double(a.values.size())));
  EXPECT_NEAR(b.mean(), 0.5, 4 * 0.5 * sigma(256) / std::sqrt(double(b.values.size())));
  // 16× the samples: a quarter of the noise.
  EXPECT_NEAR(a.stddev() / b.stddev(), 4.0, 0.5);
}

TEST(Furnace, SpecularNeverExceedsKsAndReachesItFacingTheViewer) {
  for (double shininess : {0.0, 1.0, 40.0, 1e4}) {
    const auto [d, s] =
        furnace("iso: [0.5], kd: 0, ks: 1, shininess: " + std::to_string(shininess), 1, 32);
    double maxv = 0;
    for (double v : s.values) {
      ASSERT_TRUE(std::isfinite(v));
      maxv = std::max(maxv, v);
    }
    EXPECT_LE(maxv, 1.0 + 1e-5) << shininess;
    EXPECT_GT(maxv, 0.99) << shininess;  // the lobe fits above the surface near the centre
    for (double v : d.values) EXPECT_EQ(v, 0.0);
  }
}

TEST(Furnace, NeverAboveOneBeyondItsNoise) {
  const int N = 8;
  const auto [d, s] = furnace("iso: [0.5], kd: 1, ks: 1, shininess: 5", N, 8);
  for (double v : d.values) EXPECT_LE(v, 1.0 + 4.6 * sigma(N));
  for (double v : s.values) EXPECT_LE(v, 1.0 + 1e-5);
}

// Every random source under both estimators keeps the furnace: diffuse = kd on average (the
// paper's estimator within its derived noise; importance sampling exactly, since cos θ / pdf is
// constant), and the specular layer at most ks with a lobe facing the viewer.
class FurnaceSamplers : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(FurnaceSamplers, DiffuseIsKdAndSpecularAtMostKs) {
  const auto [sampler, random] = GetParam();
  const int N = 32;
  const std::string extra = std::string(", sampler: ") + sampler + ", random: " + random;
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  std::string yaml =
      test::sphereScene("iso: [0.5], kd: 1, ks: 0.5, shininess: 30", "kind: uniform, color: 1", 48,
                        test::kTwoLayerComposite, "", N, N);
  yaml.replace(yaml.find("specular_samples: 32"), 20, "specular_samples: 32" + extra);
  exec.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings rs;
  rs.outputDir = dir.path().string();
  exec.run(rs);
  const test::Pixels d = test::readBack(*exec.output("beauty", "diffuse"));
  const test::Pixels s = test::readBack(*exec.output("beauty", "specular"));
  Layer ld, ls;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x)
      if (d.at(x, y)[3] > 0) {
        ld.values.push_back(d.at(x, y)[0]);
        ASSERT_TRUE(std::isfinite(s.at(x, y)[0]));
        // The paper's and importance sampling's specular are lobe means, at most ks; MIS's is
        // a plain sum of weighted samples, at most ks on average.
        if (std::string(sampler) != "mis") {
          EXPECT_LE(s.at(x, y)[0], 0.5f + 1e-5f);
        }
        EXPECT_GE(s.at(x, y)[0], 0.0f);
        ls.values.push_back(s.at(x, y)[0]);
      }
  ASSERT_GT(ld.values.size(), 300u);
  EXPECT_LE(ls.mean(), 0.5 + 4 * ls.stddev() / std::sqrt(double(ls.values.size())));
  // Where the mirror direction is the normal (the pixels facing the camera, 5×5 around the
  // image centre: normals within 8° of the view), the lobe lies above the surface, so the
  // specular reaches ks: exactly for importance sampling (every lobe sample counts, L = 1),
  // on average within its noise for MIS.
  if (std::string(sampler) != "paper") {
    std::vector<double> centre;
    for (int y = 22; y <= 26; ++y)
      for (int x = 22; x <= 26; ++x) centre.push_back(s.at(x, y)[0]);
    Layer c{centre};
    if (std::string(sampler) == "importance") {
      for (double v : centre) EXPECT_GE(v, 0.99 * 0.5) << random;
    } else {
      EXPECT_GE(c.mean(), 0.99 * 0.5 - 4 * c.stddev() / std::sqrt(double(centre.size()))) << random;
    }
  }
  if (std::string(sampler) == "importance") {  // cos θ / pdf is constant: no noise at all
    for (double v : ld.values) ASSERT_NEAR(v, 1.0, 1e-4);
  } else {
    EXPECT_NEAR(ld.mean(), 1.0, 4 * sigma(N) / std::sqrt(double(ld.values.size())));
    // Stratified (r2) samples are no noisier than independent ones: the spread of ~600 pixels
    // is known to 2.9% (1/sqrt(2n)), so 15% above the derived σ is 5 of those.
    EXPECT_LT(ld.stddev(), 1.15 * sigma(N));
  }
}

INSTANTIATE_TEST_SUITE_P(AllSources, FurnaceSamplers,
                         ::testing::Combine(::testing::Values("paper", "importance", "mis"),
                                            ::testing::Values("paper", "independent", "r2")));

namespace {

// A lat-long map: a dim blue sky and a 3×3-texel sun 20000 times brighter, the case where
// sampling the light beats sampling the lobe. The sun carries about 97% of the power.
std::string writeSunMap(const test::TempDir& dir) {
  return test::writeSunMap(dir, {4000.0f, 3800.0f, 3500.0f}, {0.1f, 0.15f, 0.3f});
}

Layer diffuseUnder(const std::string& map, const std::string& sampler, int samples, uint32_t seed,
                   const test::TempDir& dir) {
  Executor exec(test::gpu(), builtinRegistry());
  std::string yaml = test::sphereScene("iso: [0.5], kd: 1, ks: 0", "path: " + map, 32,
                                       test::kTwoLayerComposite, "", samples, 1);
  yaml.replace(yaml.find("specular_samples: 1"), 19,
               "specular_samples: 1, random: independent, sampler: " + sampler);
  exec.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings rs;
  rs.seed = seed;
  rs.outputDir = dir.path().string();
  exec.run(rs);
  const test::Pixels d = test::readBack(*exec.output("beauty", "diffuse"));
  Layer l;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      if (d.at(x, y)[3] > 0) l.values.push_back(d.at(x, y)[0]);
  return l;
}

}  // namespace

TEST(EnvironmentSampling, DistributionIsNormalizedAndFollowsTheLight) {
  test::TempDir dir;
  const io::Image img = io::readImage(writeSunMap(dir));
  std::vector<float> rgba(size_t(img.width) * img.height * 4, 1.0f);
  for (size_t i = 0; i < size_t(img.width) * img.height; ++i)
    for (int c = 0; c < 3; ++c) rgba[i * 4 + c] = img.pixels[i * 3 + c];
  const auto d = nodes::environmentDistribution(rgba, img.width, img.height);
  // ∫ density dω = 1 over the sphere, cell by cell.
  double integral = 0, sunMass = 0;
  const double pi = 3.14159265358979323846;
  for (int j = 0; j < d.rows; ++j) {
    const double omega =
        (2 * pi / d.cols) * (std::cos(pi * j / d.rows) - std::cos(pi * (j + 1) / d.rows));
    for (int i = 0; i < d.cols; ++i) {
      integral += d.density[size_t(j) * d.cols + i] * omega;
      if (std::abs(i - 40) <= 1 && std::abs(j - 20) <= 1)
        sunMass += d.density[size_t(j) * d.cols + i] * omega;
    }
  }
  EXPECT_NEAR(integral, 1.0, 1e-4);
  EXPECT_GT(sunMass, 0.95);  // the sun carries nearly all the light, so nearly all samples
  for (int j = 0; j < d.rows; ++j)
    for (int i = 0; i < d.cols; ++i)
      ASSERT_LE(d.conditional[size_t(j) * (d.cols + 1) + i],
                d.conditional[size_t(j) * (d.cols + 1) + i + 1]);
  EXPECT_EQ(d.marginal.front(), 0.0f);
  EXPECT_EQ(d.marginal.back(), 1.0f);
  // A black map falls back to the uniform sphere: density 1/4π everywhere.
  const auto black = nodes::environmentDistribution(std::vector<float>(16 * 8 * 4, 0.0f), 16, 8);
  for (float v : black.density) EXPECT_NEAR(v, 1.0 / (4 * pi), 1e-6);
}

TEST(EnvironmentSampling, MisAgreesWithImportanceSamplingAndIsQuieterUnderASun) {
  test::TempDir dir;
  const std::string map = writeSunMap(dir);
  // Unbiased both: the means over many estimates (several seeds) agree within their errors.
  const int N = 16;
  Layer imp, mis;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    for (double v : diffuseUnder(map, "importance", N, seed, dir).values) imp.values.push_back(v);
    for (double v : diffuseUnder(map, "mis", N, seed, dir).values) mis.values.push_back(v);
  }
  ASSERT_GT(imp.values.size(), 1000u);
  const double se = std::sqrt(imp.stddev() * imp.stddev() / imp.values.size() +
                              mis.stddev() * mis.stddev() / mis.values.size());
  // The pixels differ (the sphere's shading), so this compares image means: z < 4.
  EXPECT_NEAR(mis.mean(), imp.mean(), 4 * se + 0.02 * imp.mean())
      << "importance " << imp.mean() << " mis " << mis.mean();
  // Per pixel, across seeds: sampling the sun cuts the noise several times.
  auto perPixelSpread = [&](const std::string& sampler) {
    std::vector<Layer> seeds;
    for (uint32_t seed = 1; seed <= 6; ++seed)
      seeds.push_back(diffuseUnder(map, sampler, N, seed, dir));
    double var = 0;
    for (size_t p = 0; p < seeds[0].values.size(); ++p) {
      double m = 0, q = 0;
      for (const auto& s : seeds) m += s.values[p] / seeds.size();
      for (const auto& s : seeds) q += (s.values[p] - m) * (s.values[p] - m) / (seeds.size() - 1);
      var += q / seeds[0].values.size();
    }
    return std::sqrt(var);
  };
  const double spreadImp = perPixelSpread("importance"), spreadMis = perPixelSpread("mis");
  std::cout << "sun map, diffuse, " << N << " samples: per-pixel sigma importance " << spreadImp
            << ", mis " << spreadMis << "\n";
  EXPECT_LT(spreadMis, 0.5 * spreadImp);
}

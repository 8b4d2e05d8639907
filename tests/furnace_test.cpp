// White furnace: a uniform environment of radiance 1 pins IsoBeauty's normalization.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "exec/executor.h"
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
  const auto [a, sa] = furnace("iso: [0.5], kd: 0.5, ks: 0", 16, 1, 48);
  const auto [b, sb] = furnace("iso: [0.5], kd: 0.5, ks: 0", 256, 1, 48);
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
  Layer ld;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x)
      if (d.at(x, y)[3] > 0) {
        ld.values.push_back(d.at(x, y)[0]);
        ASSERT_TRUE(std::isfinite(s.at(x, y)[0]));
        EXPECT_LE(s.at(x, y)[0], 0.5f + 1e-5f);
        EXPECT_GE(s.at(x, y)[0], 0.0f);
      }
  ASSERT_GT(ld.values.size(), 300u);
  if (std::string(sampler) == "importance") {
    for (double v : ld.values) ASSERT_NEAR(v, 1.0, 1e-4);
  } else {
    EXPECT_NEAR(ld.mean(), 1.0, 4 * sigma(N) / std::sqrt(double(ld.values.size())));
    // Stratified (r2) samples are no noisier than independent ones.
    EXPECT_LT(ld.stddev(), 1.1 * sigma(N));
  }
}

INSTANTIATE_TEST_SUITE_P(AllSources, FurnaceSamplers,
                         ::testing::Combine(::testing::Values("paper", "importance"),
                                            ::testing::Values("paper", "independent", "r2")));

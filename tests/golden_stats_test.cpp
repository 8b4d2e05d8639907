// The golden test's statistics without GL: Student's t against its closed forms, the
// non-central t against simulation, the reference builder against a direct computation, and
// the whole layer-mean test on synthetic images whose pixels share their noise — its false
// alarms at the stated rate and its detections at the stated power.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "io/image_compare.h"
#include "sampling/rng.h"
#include "stats/golden_stats.h"
#include "stats/student_t.h"
#include "support/test_support.h"

using namespace strata;
using namespace strata::io;
using namespace strata::stats;

namespace {

double normal(sampling::Pcg32& rng) {  // Box–Muller
  const double u = 1.0 - rng.uniform(), v = rng.uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
}

// Binomial bound: |observed − p| within 4 standard deviations of n trials.
double binomialSlack(double p, int n) {
  return 4 * std::sqrt(p * (1 - p) / n);
}

}  // namespace

TEST(StudentT, TailsMatchTheClosedFormsForOneAndTwoDegrees) {
  // nu = 1 is Cauchy: P(T > t) = atan(1/t)/π for t > 0; nu = 2: 1/2 − t / (2 sqrt(2 + t²)).
  for (double t : {0.0, 0.3, 1.0, 2.5, 10.0, 1e3, 1e6}) {
    const double cauchy = t == 0 ? 0.5 : std::atan(1 / t) / M_PI;
    EXPECT_NEAR(stats::studentTUpperTail(t, 1) / cauchy, 1.0, 1e-9) << t;
    const double two = 0.5 - t / (2 * std::sqrt(2 + t * t));
    // Far out the closed form itself cancels; compare with its stable form 1/(sqrt(2+t²)(...)).
    const double twoStable = 1.0 / (std::sqrt(2 + t * t) * (std::sqrt(2 + t * t) + t));
    EXPECT_NEAR(stats::studentTUpperTail(t, 2) / twoStable, 1.0, 1e-9) << t;
    EXPECT_NEAR(two, twoStable, 1e-12);
    EXPECT_NEAR(stats::studentTUpperTail(-t, 1), 1 - cauchy, 1e-12);
  }
  // Many degrees of freedom: the normal's tail.
  for (double t : {1.0, 3.0, 5.0})
    EXPECT_NEAR(stats::studentTUpperTail(t, 1e7) / stats::normalUpperTail(t), 1.0, 1e-4) << t;
}

TEST(StudentT, QuantilesInvertTheTails) {
  for (double p : {0.4, 0.05, 1e-3, 1e-6, 1e-9}) {
    // Inverting the closed forms, written without cancellation: cot(πp), and for nu = 2
    // (1 − 2p) / sqrt(2p(1 − p)).
    const double one = 1 / std::tan(M_PI * p), two = (1 - 2 * p) / std::sqrt(2 * p * (1 - p));
    EXPECT_NEAR(stats::studentTQuantileUpper(p, 1), one, 1e-8 * one) << p;
    EXPECT_NEAR(stats::studentTQuantileUpper(p, 2), two, 1e-8 * two) << p;
    for (double nu : {5.0, 31.0, 127.0})
      EXPECT_NEAR(stats::studentTUpperTail(stats::studentTQuantileUpper(p, nu), nu) / p, 1.0, 1e-9);
  }
  // The two-sided 5% point of t with 10 degrees of freedom, from every table: 2.228.
  EXPECT_NEAR(stats::studentTQuantileUpper(0.025, 10), 2.2281, 1e-4);
  EXPECT_NEAR(stats::normalQuantileUpper(0.025), 1.95996, 1e-5);
}

TEST(StudentT, NoncentralPowerAgreesWithSimulation) {
  // T = (Z + λ) / sqrt(V/ν) drawn directly: the fraction beyond ±c is the power.
  sampling::Pcg32 rng(2024);
  for (const auto& [nu, lambda, c] : std::vector<std::tuple<int, double, double>>{
           {5, 0.0, 2.571}, {5, 3.0, 2.571}, {31, 4.0, 3.5}, {3, -2.0, 1.5}}) {
    const int n = 100000;
    int beyond = 0;
    for (int i = 0; i < n; ++i) {
      double v = 0;
      for (int k = 0; k < nu; ++k) v += std::pow(normal(rng), 2);
      const double t = (normal(rng) + lambda) / std::sqrt(v / nu);
      beyond += std::fabs(t) > c;
    }
    const double p = stats::noncentralTTwoSidedPower(c, nu, lambda);
    EXPECT_NEAR(double(beyond) / n, p, binomialSlack(p, n)) << nu << " " << lambda;
  }
  // λ = 0 is the central two-sided tail; many degrees of freedom, the normal's.
  EXPECT_NEAR(stats::noncentralTTwoSidedPower(2.0, 7, 0), 2 * stats::studentTUpperTail(2.0, 7),
              1e-7);
  EXPECT_NEAR(stats::noncentralTTwoSidedPower(3.0, 1e5, 4.0),
              stats::normalUpperTail(-1.0) + stats::normalUpperTail(7.0), 1e-4);
  // The detectable shift reaches the asked power, and grows with the bound.
  const double l = stats::noncentralTDetectable(5.0, 63, 0.9);
  EXPECT_NEAR(stats::noncentralTTwoSidedPower(5.0, 63, l), 0.9, 1e-6);
  EXPECT_GT(stats::noncentralTDetectable(6.0, 63, 0.9), l + 0.9);
}

TEST(GoldenStats, TrimmedMeanDropsTheEnds) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(trimmedMean(v, 0.02), 50.5);  // 3 .. 98
  std::vector<double> spike = {1, 2, 3, 1000};
  EXPECT_DOUBLE_EQ(trimmedMean(spike, 0.25), 2.5);
  std::vector<double> plain = {1, 2, 3, 1000};
  EXPECT_DOUBLE_EQ(trimmedMean(plain, 0.0), 251.5);
  std::vector<double> two = {4, 8};
  EXPECT_DOUBLE_EQ(trimmedMean(two, 0.49), 6.0);  // never drops everything
}

namespace {

// A synthetic estimate: a "beauty" layer (R, G, B and a constant A) and a grey "ao" layer,
// 16×12 pixels, the left quarter background (0 in every estimate). Each value is
// signal · (1 + bias) + shared + own noise: `shared` is one number for the whole image, as
// the paper's vector texture and a denoiser make it.
Image synthetic(sampling::Pcg32& rng, double bias, double sharedSigma, double ownSigma) {
  Image img;
  img.width = 16;
  img.height = 12;
  img.channels = {"R", "G", "B", "A", "ao.R", "ao.G", "ao.B"};
  img.pixels.resize(size_t(img.width) * img.height * img.channels.size());
  const double shared = sharedSigma * normal(rng);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      float* p = &img.pixels[(size_t(y) * img.width + x) * img.channels.size()];
      if (x < 4) {
        std::fill(p, p + img.channels.size(), 0.0f);
        continue;
      }
      const double signal = (1 + bias) * (0.5 + 0.02 * x);
      for (int c = 0; c < 3; ++c)
        p[c] = float(signal * (1 + 0.1 * c) + shared + ownSigma * normal(rng));
      p[3] = 1.0f;
      const float ao = float((1 + bias) * 0.8 + shared + ownSigma * normal(rng));
      p[4] = p[5] = p[6] = ao;
    }
  return img;
}

}  // namespace

TEST(GoldenStats, ReferenceBuilderMatchesADirectComputation) {
  sampling::Pcg32 rng(5);
  std::vector<Image> est;
  for (int i = 0; i < 6; ++i) est.push_back(synthetic(rng, 0, 0.05, 0.2));
  test::TempDir dir;
  ReferenceBuilder inMemory(0.1), spilled(0.1, dir.file("spill.bin"));
  for (const auto& e : est) {
    inMemory.add(e, "e");
    spilled.add(e, "e");
  }
  const auto r = inMemory.finish();
  const auto s = spilled.finish();
  const size_t nc = est[0].channels.size();
  for (size_t k = 0; k < est[0].pixels.size(); ++k) {
    double m = 0, q = 0;
    for (const auto& e : est) m += e.pixels[k] / 6.0;
    for (const auto& e : est) q += (e.pixels[k] - m) * (e.pixels[k] - m) / 5.0;
    ASSERT_NEAR(r.mean.pixels[k], m, 1e-6);
    ASSERT_NEAR(r.variance.pixels[k], q, 1e-6);
  }
  ASSERT_EQ(r.stats.layers.size(), 2u);
  const LayerMeans& beauty = r.stats.layers[0];
  EXPECT_EQ(beauty.layer, "beauty");
  EXPECT_EQ(beauty.covered, 12 * 12);  // the background never varies
  EXPECT_EQ(r.stats.layers[1].covered, 12 * 12);
  for (int e = 0; e < 6; ++e)
    for (size_t c = 0; c < 4; ++c) {
      std::vector<double> covered;
      for (int y = 0; y < 12; ++y)
        for (int x = 4; x < 16; ++x) covered.push_back(est[e].pixels[(y * 16 + x) * nc + c]);
      double mean = 0;
      for (double v : covered) mean += v / covered.size();
      std::sort(covered.begin(), covered.end());
      double trimmed = 0;  // 144 values, 10%: 14 off each end
      for (size_t i = 14; i < 130; ++i) trimmed += covered[i] / 116.0;
      EXPECT_NEAR(beauty.mean[e][c], mean, 1e-6);
      EXPECT_NEAR(beauty.trimmed[e][c], trimmed, 1e-6);
      EXPECT_EQ(s.stats.layers[0].mean[e][c], beauty.mean[e][c]);
      EXPECT_EQ(s.stats.layers[0].trimmed[e][c], beauty.trimmed[e][c]);
    }
  EXPECT_EQ(r.mean.attributes.at("strata:estimates"), "6");
  // A sidecar survives its text form exactly.
  const ReferenceStats back = parseReferenceStats(formatReferenceStats(r.stats), "x");
  EXPECT_EQ(back.estimates, 6);
  EXPECT_EQ(back.trim, 0.1);
  EXPECT_EQ(back.layers[1].trimmed, r.stats.layers[1].trimmed);
  EXPECT_EQ(back.layers[0].mean, r.stats.layers[0].mean);
}

TEST(GoldenStats, BadEstimatesAndStatsFilesAreClearErrors) {
  sampling::Pcg32 rng(6);
  ReferenceBuilder b;
  Image e = synthetic(rng, 0, 0, 0.1);
  b.add(e, "x.exr");
  e.pixels[7 * 30 + 2] = std::nanf("");
  try {
    b.add(e, "x.exr");
    FAIL() << "a NaN was accepted";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("x.exr: estimate 2 has NaN in channel"),
              std::string::npos)
        << err.what();
  }
  EXPECT_THROW(b.finish(), Error);  // one estimate is no reference
  try {
    parseReferenceStats(
        "strata_reference_stats: 1\nestimates: 2\nsize: [1, 1]\nlayers:\n"
        "  - layer: ao\n    channels: [ao.R]\n    covered: 1\n    mean:\n      - [1, 2]\n"
        "      - [1]\n    trimmed:\n      - [1]\n      - [1]\n",
        "s.yaml");
    FAIL();
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("s.yaml:9:9: layer 'ao': 2 values for 1 channels"),
              std::string::npos)
        << err.what();
  }
}

// The whole layer-mean test, on images whose pixels share most of their noise. Its variance
// must come from the estimates' own layer means: Σσ²/n² would see only the pixels' own noise.
TEST(GoldenStats, LayerMeanTestHoldsItsFalseAlarmRateAndItsPowerUnderSharedNoise) {
  const int M = 24, trials = 3000;
  const double shared = 0.06, own = 0.1, alpha = 0.1, power = 0.9;
  sampling::Pcg32 rng(99);
  int falseAlarms = 0, naiveAlarms = 0, detections = 0, tests = 0;
  double lambda = 0, bound = 0;
  for (int trial = 0; trial < trials; ++trial) {
    ReferenceBuilder b(0.02);
    for (int i = 0; i < M; ++i) b.add(synthetic(rng, 0, shared, own), "e");
    const auto ref = b.finish();
    const Image same = synthetic(rng, 0, shared, own);
    std::vector<MeanTest> t = layerMeanTests({&same}, ref.variance, ref.stats);
    // beauty R, G, B (A never varies) and ao once (G, B repeat R): 4 channels, 2 statistics.
    ASSERT_EQ(t.size(), 8u);
    tests = int(t.size());
    if (trial == 0) {  // the bound depends on the family only; the power integral is not cheap
      applyMeanBounds(t, alpha, power);
      bound = t[0].bound;
      lambda = stats::noncentralTDetectable(bound, M - 1, power);
    }
    falseAlarms += std::any_of(t.begin(), t.end(),
                               [&](const MeanTest& m) { return !(std::fabs(m.t) <= bound); });
    // The naive variance: the pixels' own, as if they were independent.
    const MeanTest& r0 = t[0];
    double varSum = 0;
    for (size_t p = 0; p < 16 * 12; ++p) varSum += ref.variance.pixels[p * 7];
    const double naiveSe = std::sqrt(varSum * (1 + 1.0 / M)) / r0.covered;
    naiveAlarms += std::fabs(r0.testMean - r0.refMean) / naiveSe > bound;
    // A bias of the detectable size (from the true spread of the layer mean of R): the test
    // must find it with the stated power. True spread: shared noise and own noise / n.
    const double trueSpread = std::sqrt(shared * shared + own * own / 144.0);
    const double signalR = 0.5 + 0.02 * 9.5;  // mean of R over the covered columns 4..15
    const double bias = lambda * trueSpread * std::sqrt(1 + 1.0 / M) / signalR;
    const Image biased = synthetic(rng, bias, shared, own);
    const std::vector<MeanTest> tb = layerMeanTests({&biased}, ref.variance, ref.stats);
    detections += !(std::fabs(tb[0].t) <= bound);  // the plain mean of R
  }
  // Bonferroni keeps the family's rate at most alpha; the channels here are correlated (one
  // shared term), so it is well below.
  EXPECT_LE(double(falseAlarms) / trials, alpha + binomialSlack(alpha, trials)) << tests;
  EXPECT_GT(double(falseAlarms) / trials, 0.01);  // and the test is not blind either
  EXPECT_GT(double(naiveAlarms) / trials, 0.5) << "the naive variance should fail here";
  // The bias scales the signal and the noise alike, so a shade more than the target power.
  EXPECT_NEAR(double(detections) / trials, power, binomialSlack(power, trials) + 0.02);
}

TEST(GoldenStats, AveragingTestEstimatesNarrowsTheBound) {
  // R test estimates: t divides by s · sqrt(1/R + 1/M); the detectable bias shrinks by that.
  sampling::Pcg32 rng(7);
  ReferenceBuilder b;
  for (int i = 0; i < 32; ++i) b.add(synthetic(rng, 0, 0.03, 0.2), "e");
  const auto ref = b.finish();
  std::vector<Image> test;
  for (int i = 0; i < 8; ++i) test.push_back(synthetic(rng, 0, 0.03, 0.2));
  std::vector<const Image*> one = {&test[0]}, eight;
  for (const auto& t : test) eight.push_back(&t);
  auto a = layerMeanTests(one, ref.variance, ref.stats);
  auto c = layerMeanTests(eight, ref.variance, ref.stats);
  applyMeanBounds(a, 1e-3, 0.9);
  applyMeanBounds(c, 1e-3, 0.9);
  EXPECT_NEAR(c[0].detectableAbs / a[0].detectableAbs,
              std::sqrt((1.0 / 8 + 1.0 / 32) / (1.0 + 1.0 / 32)), 1e-12);
  double mean = 0;
  for (const auto& t : test) {
    std::vector<double> v;
    for (int y = 0; y < 12; ++y)
      for (int x = 4; x < 16; ++x) v.push_back(t.pixels[(y * 16 + x) * 7]);
    for (double x : v) mean += x / v.size() / 8;
  }
  EXPECT_NEAR(c[0].testMean, mean, 1e-6);
}

TEST(GoldenStats, MismatchedFilesAreRefused) {
  sampling::Pcg32 rng(8);
  ReferenceBuilder b;
  for (int i = 0; i < 4; ++i) b.add(synthetic(rng, 0, 0.01, 0.1), "e");
  auto ref = b.finish();
  const Image a = synthetic(rng, 0, 0.01, 0.1);
  ref.variance.pixels[0] = 1.0f;  // one more covered pixel than the stats were taken over
  try {
    layerMeanTests({&a}, ref.variance, ref.stats);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("covers 145 pixels"), std::string::npos) << e.what();
  }
}

TEST(GoldenStats, ZMapShowsSignAndSaturation) {
  Image m;
  m.width = 3;
  m.height = 1;
  m.channels = {"x.R"};
  m.pixels = {1, 1, 1};
  Image v = m;
  v.pixels = {0.04f, 0.04f, 0.04f};  // σ = 0.2, so with M → ∞ z = (a − 1) / 0.2
  Image a = m;
  a.pixels = {1.5f, 0.8f, std::nanf("")};
  const Image z = zMapImage(a, m, v, 1000000, "x", 5.0);
  // z ≈ +2.5 (floor included): red at half; z ≈ −1: blue at a fifth; NaN: white.
  EXPECT_NEAR(z.pixels[0], 2.5 / 5, 0.01);
  EXPECT_EQ(z.pixels[2], 0.0f);
  EXPECT_NEAR(z.pixels[5], 1.0 / 5, 0.01);
  EXPECT_EQ(z.pixels[3], 0.0f);
  EXPECT_EQ(z.pixels[6] + z.pixels[7] + z.pixels[8], 3.0f);
}

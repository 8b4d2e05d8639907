// The paper's sampling equations (6–10) against their closed forms, limits included.
#include <gtest/gtest.h>

#include <cmath>

#include "exec/gpu_services.h"
#include "sampling/paper_sampling.h"
#include "sampling/rng.h"

using namespace strata::sampling;

TEST(PaperSampling, MaxLobeAngleIsArccosOfTheRootOfT) {
  EXPECT_NEAR(maxLobeAngle(1, 0.5), M_PI / 3, 1e-12);
  EXPECT_NEAR(maxLobeAngle(2, 0.25), M_PI / 3, 1e-12);
  EXPECT_NEAR(maxLobeAngle(30, 0.1), std::acos(std::pow(0.1, 1.0 / 30)), 1e-12);
}

TEST(PaperSampling, MaxLobeAngleLimitsAreFinite) {
  EXPECT_DOUBLE_EQ(maxLobeAngle(0, 0.1), M_PI / 2);       // flat lobe: the hemisphere
  EXPECT_NEAR(maxLobeAngle(1e-6, 0.1), M_PI / 2, 1e-12);  // T^(1e6) underflows to 0
  EXPECT_DOUBLE_EQ(maxLobeAngle(30, 0), M_PI / 2);        // no threshold: everything
  EXPECT_DOUBLE_EQ(maxLobeAngle(30, 1), 0.0);             // threshold 1: only the peak
  // s → ∞: γ ≈ sqrt(−2 ln T / s).
  EXPECT_NEAR(maxLobeAngle(1e6, 0.1), std::sqrt(2 * std::log(10.0) / 1e6), 1e-8);
  EXPECT_NEAR(maxLobeAngle(1, 1 - 1e-7), std::sqrt(2e-7), 1e-9);
  for (double s : {0.0, 1e-6, 1.0, 1e3, 1e6})
    for (double T : {0.0, 1e-12, 0.5, 1 - 1e-7, 1.0}) {
      const double g = maxLobeAngle(s, T);
      EXPECT_TRUE(std::isfinite(g) && g >= 0 && g <= M_PI / 2) << s << " " << T;
      const double a = focusWeight(s, T);
      EXPECT_TRUE(std::isfinite(a) && a >= 0 && a <= 1) << s << " " << T;
    }
}

TEST(PaperSampling, FocusWeightOfEq10) {
  EXPECT_NEAR(focusWeight(0.0), 0.0, 1e-15);
  EXPECT_NEAR(focusWeight(M_PI / 4), 0.5, 1e-15);
  EXPECT_NEAR(focusWeight(M_PI / 2), 1.0, 1e-15);
  // Monotone: a wider cone needs a larger weight.
  for (double g = 0; g < M_PI / 2; g += 0.01) EXPECT_LE(focusWeight(g), focusWeight(g + 0.01));
}

TEST(PaperSampling, FocusedConeHasTheAngleEq10WasDerivedFor) {
  // Fig. 2: the widest focused direction comes from rH ⟂ h, and its angle to h must be γmax.
  const glm::dvec3 h(0, 0, 1), perp(1, 0, 0);
  for (double g : {0.05, 0.3, M_PI / 4, 1.2, 1.5}) {
    const glm::dvec3 d = focusDirection(perp, h, focusWeight(g));
    EXPECT_NEAR(std::acos(glm::dot(d, h)), g, 1e-9) << g;
  }
  // No focused sample leaves that cone.
  Pcg32 rng(3);
  const double gmax = 0.4, a = focusWeight(gmax);
  for (int i = 0; i < 10000; ++i) {
    const glm::dvec3 rH = foldToHemisphere(uniformSphere(rng.uniform(), rng.uniform()), h);
    EXPECT_LE(std::acos(std::min(1.0, glm::dot(focusDirection(rH, h, a), h))), gmax + 1e-9);
  }
}

TEST(PaperSampling, FocusDirectionSurvivesCancellation) {
  const glm::dvec3 h(0, 0, 1);
  const glm::dvec3 d = focusDirection(-h, h, 0.5);  // the sum is exactly zero
  EXPECT_EQ(d, h);
  EXPECT_EQ(focusDirection(glm::dvec3(1, 0, 0), h, 0.0), h);                    // α = 0: the peak
  EXPECT_EQ(focusDirection(glm::dvec3(1, 0, 0), h, 1.0), glm::dvec3(1, 0, 0));  // α = 1: as is
}

TEST(PaperSampling, SignFoldGivesTheUniformHemisphere) {
  // Uniform on the hemisphere: cos θ is uniform on [0, 1], so E[cos] = 1/2, E[cos²] = 1/3.
  Pcg32 rng(11);
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
  const int N = 200000;
  double m1 = 0, m2 = 0;
  for (int i = 0; i < N; ++i) {
    const double c = glm::dot(foldToHemisphere(uniformSphere(rng.uniform(), rng.uniform()), n), n);
    ASSERT_GE(c, 0.0);
    m1 += c;
    m2 += c * c;
  }
  m1 /= N;
  m2 /= N;
  // Standard errors: sqrt(1/12 / N) and sqrt(4/45 / N); bound at 5 sigma.
  EXPECT_NEAR(m1, 0.5, 5 * std::sqrt(1.0 / 12 / N));
  EXPECT_NEAR(m2, 1.0 / 3, 5 * std::sqrt(4.0 / 45 / N));
}

TEST(PaperSampling, LobeWeightCornersAreFinite) {
  EXPECT_EQ(lobeWeight(0.0, 0.0), 1.0);  // 0^0 = 1: the flat lobe
  EXPECT_EQ(lobeWeight(-0.1, 0.0), 0.0);
  EXPECT_EQ(lobeWeight(1.0, 1e7), 1.0);
  EXPECT_EQ(lobeWeight(0.5, 1e7), 0.0);
  EXPECT_NEAR(lobeWeight(0.5, 2), 0.25, 1e-15);
  EXPECT_EQ(lobeWeight(0.0, 5), 0.0);
}

TEST(PaperSampling, RandomVectorTextureIsUniformOnTheSphere) {
  const int size = 32;
  const auto v = strata::makeRandomVectors(5, size);
  const size_t n = v.size() / 4;
  glm::dvec3 mean(0);
  double zz = 0;
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 d(v[4 * i], v[4 * i + 1], v[4 * i + 2]);
    ASSERT_NEAR(glm::length(d), 1.0, 1e-6);
    mean += d;
    zz += d.z * d.z;
  }
  mean /= double(n);
  const double se = std::sqrt(1.0 / 3 / n);
  EXPECT_NEAR(mean.x, 0, 5 * se);
  EXPECT_NEAR(mean.y, 0, 5 * se);
  EXPECT_NEAR(mean.z, 0, 5 * se);
  EXPECT_NEAR(zz / n, 1.0 / 3, 5 * std::sqrt(4.0 / 45 / n));
  EXPECT_NE(strata::makeRandomVectors(6, size), v);  // the seed matters
}

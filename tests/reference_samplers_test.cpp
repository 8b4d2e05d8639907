// IsoBeauty's other estimators against their expectations, per pixel: importance sampling and
// MIS are unbiased for  diffuse = kd·colour·(1/π)∫ L(ω) (n·ω)⁺ dω  and
// specular = ks·∫ L(ω) p(ω) [n·ω > 0] dω  (p the normalized Phong lobe about the mirror
// direction), which this test integrates itself by quadrature, in double precision; the
// paper's estimator under the other random sources against the CPU reference's own Monte Carlo
// (tests/reference/). Each GPU pixel mean over independent runs must agree within its error.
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
const glm::dvec3 kColor(0.9, 0.6, 0.4);
constexpr double kKd = 0.8, kKs = 0.6, kShininess = 12;

glm::dvec3 eyeOfCamera() {  // azimuth 20, elevation 25, distance 1.2 (README: 0 looks from +Y)
  const double az = 20 * M_PI / 180, el = 25 * M_PI / 180;
  return 1.2 * glm::dvec3(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
}

void frame(const glm::dvec3& a, glm::dvec3& t, glm::dvec3& b) {
  t = glm::normalize(std::fabs(a.x) < 0.9 ? glm::cross(a, glm::dvec3(1, 0, 0))
                                          : glm::cross(a, glm::dvec3(0, 1, 0)));
  b = glm::cross(a, t);
}

// E[L] over cosine-weighted directions about n (= (1/π)∫ L cos), midpoint rule in the
// variables that make the density uniform: sin²θ and φ.
glm::dvec3 cosineMean(const glm::dvec3& n, const reference::Gradient& env) {
  glm::dvec3 t, b, sum(0);
  frame(n, t, b);
  const int N = 256;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double s2 = (i + 0.5) / N, phi = 2 * M_PI * (j + 0.5) / N;
      const double st = std::sqrt(s2), ct = std::sqrt(1 - s2);
      sum += env(st * std::cos(phi) * t + st * std::sin(phi) * b + ct * n);
    }
  return sum / double(N * N);
}

// ∫ L p [n·ω > 0] over the normalized lobe p = (s+1)/2π (r·ω)^s: midpoint rule in
// (cos α)^(s+1) and φ, in which p is uniform.
glm::dvec3 lobeMean(const glm::dvec3& r, const glm::dvec3& n, double s,
                    const reference::Gradient& env) {
  glm::dvec3 t, b, sum(0);
  frame(r, t, b);
  const int N = 512;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double ca = std::pow((i + 0.5) / N, 1 / (s + 1)), sa = std::sqrt(1 - ca * ca);
      const double phi = 2 * M_PI * (j + 0.5) / N;
      const glm::dvec3 w = sa * std::cos(phi) * t + sa * std::sin(phi) * b + ca * r;
      if (glm::dot(n, w) > 0) sum += env(w);
    }
  return sum / double(N * N);
}

struct Moments {
  std::vector<glm::dvec3> mean, var;  // var: of one run
  std::vector<bool> hit;
  std::vector<glm::dvec3> position, normal;
};

Moments gpuRuns(const std::string& sampler, const std::string& random, const std::string& port,
                int runs, int samples) {
  const std::string n = std::to_string(samples);
  test::TempDir dir;
  const Graph g = test::graphFromText(
      "strata: 1\nname: ref\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
      "  cam: {type: Camera, width: 12, height: 12, azimuth: 20, elevation: 25, distance: 1.2}\n"
      "  sky: {type: Environment, kind: gradient}\n"
      "  surf: {type: Surfaces, iso: [0.5], kd: 0.8, ks: 0.6, shininess: 12, color: [[0.9, "
      "0.6, 0.4]]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: " +
          n + ", specular_samples: " + n + ", sampler: " + sampler + ", random: " + random +
          "}\n"
          "  comp: {type: Composite, layers: [beauty.diffuse, beauty.specular]}\n"
          "  out: {type: Output, image: comp, path: o.exr}\n",
      dir.path().string());
  Moments m;
  m.mean.assign(kSize * kSize, glm::dvec3(0));
  m.var.assign(kSize * kSize, glm::dvec3(0));
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(g);
  for (int k = 0; k < runs; ++k) {
    RunSettings rs;
    rs.seed = 300 + uint32_t(k);
    rs.outputDir = dir.path().string();
    rs.writeOutputs = false;
    exec.run(rs);
    const auto px = test::readBack(*exec.output("beauty", port));
    for (int i = 0; i < kSize * kSize; ++i) {  // Welford
      const glm::dvec3 x(px.rgba[4 * i], px.rgba[4 * i + 1], px.rgba[4 * i + 2]);
      const glm::dvec3 d = x - m.mean[i];
      m.mean[i] += d / double(k + 1);
      m.var[i] += d * (x - m.mean[i]);
    }
    if (k == 0) {
      auto hit = std::dynamic_pointer_cast<const HitResource>(exec.output("hit", "hit"));
      const auto pos = test::readTexture(*hit->position), nrm = test::readTexture(*hit->normal);
      for (int i = 0; i < kSize * kSize; ++i) {
        m.hit.push_back(pos.rgba[4 * i + 3] >= 0);
        m.position.emplace_back(pos.rgba[4 * i], pos.rgba[4 * i + 1], pos.rgba[4 * i + 2]);
        m.normal.emplace_back(nrm.rgba[4 * i], nrm.rgba[4 * i + 1], nrm.rgba[4 * i + 2]);
      }
    }
  }
  for (auto& v : m.var) v /= double(runs - 1);
  return m;
}

// Per pixel and channel z = (GPU mean − expected) / its standard error (plus the expected
// value's own, `refVar`, and a 1e-4 floor for the quadrature). With 96 runs, |z| > 5 has odds
// near 1e-5 per value; at most 2 of ~400 may exceed it. The mean z catches a thin bias: the
// three channels of a pixel share their directions, so its bound counts pixels, not values.
void expectAgreement(const Moments& g, int runs, const std::vector<glm::dvec3>& expected,
                     const std::vector<glm::dvec3>& refVar, const std::string& what) {
  int tested = 0, pixels = 0, bad = 0;
  double worst = 0, sumZ = 0;
  for (size_t i = 0; i < g.mean.size(); ++i) {
    if (!g.hit[i]) continue;
    ++pixels;
    for (int c = 0; c < 3; ++c) {
      const double se = std::sqrt(g.var[i][c] / runs + refVar[i][c] + 1e-8);
      const double z = (g.mean[i][c] - expected[i][c]) / se;
      worst = std::max(worst, std::fabs(z));
      bad += std::fabs(z) > 5;
      if (std::fabs(z) > 5)
        std::cout << "  pixel " << i << " channel " << c << ": " << g.mean[i][c] << " vs "
                  << expected[i][c] << ", standard error " << se << "\n";
      sumZ += z;
      ++tested;
    }
  }
  const double meanZ = sumZ / std::max(1, tested);
  std::cout << what << ": " << pixels << " pixels, worst |z| " << worst << ", " << bad
            << " beyond 5, mean z " << meanZ << "\n";
  EXPECT_GT(pixels, 60) << what;
  EXPECT_LE(bad, 2) << what;
  EXPECT_LT(std::fabs(meanZ), 5.0 / std::sqrt(double(pixels))) << what;
}

}  // namespace

class UnbiasedSamplers : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(UnbiasedSamplers, MatchTheirIntegralsPerPixel) {
  // 64 samples a run: where only a rare direction (a lobe's tail below the horizon) changes
  // the value, 4 samples × 96 runs would see it a handful of times, too few for the runs'
  // spread to estimate the error. The expectation does not depend on the count.
  const auto [sampler, random] = GetParam();
  const int runs = 96, samples = 64;
  const reference::Gradient env;
  const glm::dvec3 eye = eyeOfCamera();
  for (const char* port : {"diffuse", "specular"}) {
    const Moments g = gpuRuns(sampler, random, port, runs, samples);
    std::vector<glm::dvec3> expect(g.mean.size(), glm::dvec3(0)), none = expect;
    for (size_t i = 0; i < g.mean.size(); ++i) {
      if (!g.hit[i]) continue;
      const glm::dvec3 n = glm::normalize(g.normal[i]);
      const glm::dvec3 v = glm::normalize(eye - g.position[i]);
      const glm::dvec3 r = 2.0 * glm::dot(n, v) * n - v;
      expect[i] = std::string(port) == "diffuse" ? kKd * kColor * cosineMean(n, env)
                                                 : kKs * lobeMean(r, n, kShininess, env);
    }
    expectAgreement(g, runs, expect, none, std::string(sampler) + "/" + random + " " + port);
  }
}

INSTANTIATE_TEST_SUITE_P(ImportanceAndMis, UnbiasedSamplers,
                         ::testing::Values(std::tuple{"importance", "paper"},
                                           std::tuple{"importance", "r2"},
                                           std::tuple{"mis", "independent"},
                                           std::tuple{"mis", "r2"}));

TEST(PaperSampler, UnderTheOtherRandomSourcesMatchesTheCpuReference) {
  // The paper's estimator is biased where its focusing density departs from the lobe, so its
  // expectation is the CPU reference's Monte Carlo of the same estimator (same 4 samples), not
  // an integral. Its specular is a ratio (Σ L w / Σ w), whose expectation at 4 samples depends
  // on how the samples are spread, not only on their distribution: with r2's stratified
  // samples it is not the CPU reference's (iid) expectation (measured: mean z −0.7 over the
  // image), so r2 is checked on the diffuse layer, which is linear in the samples.
  const int runs = 96, cpuRuns = 3000;
  const glm::dvec3 eye = eyeOfCamera();
  reference::Gradient env;
  reference::Material mat;
  mat.kd = kKd;
  mat.ks = kKs;
  mat.shininess = kShininess;
  mat.alphaSpec = sampling::focusWeight(kShininess, 0.1);
  for (const char* random : {"independent", "r2"}) {
    for (const char* port : {"diffuse", "specular"}) {
      if (std::string(random) == "r2" && std::string(port) == "specular") continue;
      const Moments g = gpuRuns("paper", random, port, runs, 4);
      std::vector<glm::dvec3> expect(g.mean.size(), glm::dvec3(0)), refVar = expect;
      sampling::Pcg32 rng(91);
      for (size_t i = 0; i < g.mean.size(); ++i) {
        if (!g.hit[i]) continue;
        const glm::dvec3 n = glm::normalize(g.normal[i]);
        const glm::dvec3 v = glm::normalize(eye - g.position[i]);
        glm::dvec3 m(0), q(0);
        for (int k = 0; k < cpuRuns; ++k) {
          const glm::dvec3 x = std::string(port) == "diffuse"
                                   ? reference::diffuseEstimate(n, 4, env, mat, rng) * kColor
                                   : reference::specularEstimate(n, v, 4, env, mat, rng);
          const glm::dvec3 d = x - m;
          m += d / double(k + 1);
          q += d * (x - m);
        }
        expect[i] = m;
        refVar[i] = q / double(cpuRuns - 1) / double(cpuRuns);
      }
      expectAgreement(g, runs, expect, refVar, std::string("paper/") + random + " " + port);
    }
  }
}

// The scattering layers' estimators (Scatter, FastScatter, Transmission × sampler paper |
// importance | mis × every random source, FastScatter's prefiltered way out): the white furnace
// at the value each derives, MIS and importance against the double-precision CPU reference,
// MIS against importance under a sun, and empty-space skipping's identity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>

#include "exec/executor.h"
#include "io/image_io.h"
#include "nodes.h"
#include "paper_lobe.h"
#include "reference/cpu_reference.h"
#include "sampling/paper_sampling.h"
#include "spherical_harmonics.h"
#include "support/test_support.h"

using namespace strata;
namespace sh = strata::nodes::sh;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Render {
  test::TempDir dir;
  Executor exec{test::gpu(), builtinRegistry()};
  RunReport report;
  explicit Render(const std::string& yaml, uint32_t seed = 1) {
    exec.setGraph(test::graphFromText(yaml, dir.path().string()));
    RunSettings rs;
    rs.seed = seed;
    rs.graphDir = rs.outputDir = dir.path().string();
    report = exec.run(rs);
  }
  test::Pixels image(const std::string& node, const std::string& port) {
    return test::readBack(*exec.output(node, port));
  }
};

// Hit pixels' red channel.
std::vector<double> covered(const test::Pixels& px) {
  std::vector<double> v;
  for (size_t i = 0; i < px.rgba.size(); i += 4)
    if (px.rgba[i + 3] > 0) v.push_back(px.rgba[i]);
  return v;
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / double(v.size());
}
double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

// The furnace scene: the camera at the centre of two concentric spheres (r = 0.35, iso 0.3, and
// r = 0.45, iso 0.1), no attenuation, a uniform sky of radiance 1. Every camera ray meets the
// inner sphere along its normal, so the transmission lobe about −v lies wholly beyond it
// (d·n1 < 0 for every direction within 90° of the axis); every transmitted ray then meets the
// outer sphere, and every way out from there reaches the sky unattenuated.
constexpr double kKt = 0.8, kKd = 0.6;
std::string furnaceScene(const std::string& pass, const std::string& extra,
                         const std::string& cacheParams = "") {
  std::string yaml =
      "strata: 1\nname: furnace\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [64, 64, 64]}\n"
      "  cam: {type: Camera, width: 32, height: 32, azimuth: 10, elevation: 5, distance: 0.001, "
      "fov: 80}\n"
      "  sky: {type: Environment, kind: uniform, color: 1}\n"
      "  tf: {type: TransferFunction, opacity: [[0, 0], [1, 0]]}\n"
      "  surf: {type: Surfaces, iso: [0.3, 0.1], kt: 0.8, kd: [1, 0.6], q: 8}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  sc: {type: " +
      pass + ", hit: hit, environment: sky, transfer: tf" + extra + "}\n";
  if (!cacheParams.empty())
    yaml += "  cache: {type: LightCache, volume: vol, transfer: tf, environment: sky" +
            cacheParams + "}\n";
  return yaml +
         "  comp: {type: Composite, layers: [sc]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

// The light cache's coefficients in the furnace, by the test's own arithmetic: the Fibonacci
// directions the cache uses (a uniform sky: no environment directions), each weighting 4π/N.
sh::Coeffs fibonacciFurnace(int n) {
  sh::Coeffs c{};
  for (int j = 0; j < n; ++j) {
    const double z = 1 - (2.0 * j + 1) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
    const double phi = j * 2.39996322972865;
    const auto y = sh::basis({r * std::cos(phi), r * std::sin(phi), z});
    for (int k = 0; k < sh::kCoeffs; ++k) c[k] += glm::dvec3(y[k] * 4 * kPi / n);
  }
  return c;
}

// The largest |Σ_{l≥1} Λ_l Σ_m c_lm Y_lm(a)| over all axes a: by Cauchy–Schwarz and the
// addition theorem (Σ_m Y_lm² = (2l+1)/4π), at most Σ_l Λ_l |c_l| sqrt((2l+1)/4π).
double higherBandBound(const sh::Coeffs& c, const glm::dvec3& bands) {
  double b1 = 0, b2 = 0;
  for (int k = 1; k < 4; ++k) b1 += c[k].x * c[k].x;
  for (int k = 4; k < 9; ++k) b2 += c[k].x * c[k].x;
  return bands.y * std::sqrt(b1 * 3 / (4 * kPi)) + bands.z * std::sqrt(b2 * 5 / (4 * kPi));
}

}  // namespace

// The paper's focused lobe as a density: it integrates to 1, and it is the density of the
// directions eqs. 6–7 actually draw (a histogram over cos θ bins of a million focused samples);
// Z is the mean weight of those samples. A wrong root, a missing t² or α would fail all three.
TEST(PaperLobe, FocusDensityIsTheFocusingsOwnAndZIsItsMeanWeight) {
  sampling::Pcg32 rng(5);
  for (double q : {4.0, 8.0, 40.0}) {
    const double alpha = sampling::focusWeight(q, 0.1);
    double integral = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) / n * kPi / 2;
      integral += nodes::focusDensity(std::cos(t), alpha) * std::sin(t) * 2 * kPi * (kPi / 2 / n);
    }
    EXPECT_NEAR(integral, 1.0, 1e-3) << q;
    // The focused directions fill the cone sin θ ≤ α/(1 − α) (α < ½) or the hemisphere.
    const double c0 = alpha >= 0.5 ? 0.0 : std::cos(std::asin(alpha / (1 - alpha)));
    const int m = 1000000, bins = 10;
    std::vector<double> count(bins, 0);
    double wsum = 0;
    for (int k = 0; k < m; ++k) {
      const glm::dvec3 d = sampling::focusDirection(
          sampling::foldToHemisphere(sampling::uniformSphere(rng.uniform(), rng.uniform()),
                                     glm::dvec3(0, 0, 1)),
          glm::dvec3(0, 0, 1), alpha);
      wsum += sampling::lobeWeight(d.z, q);
      const int b = std::min(bins - 1, int((d.z - c0) / (1 - c0) * bins));
      if (b >= 0) count[b] += 1;
    }
    for (int b = 0; b < bins; ++b) {
      double expect = 0;  // ∫ p_f dω over the bin, 2π ∫ p_f dcos
      const int k = 2000;
      for (int i = 0; i < k; ++i) {
        const double c = c0 + (1 - c0) * (b + (i + 0.5) / k) / bins;
        expect += nodes::focusDensity(c, alpha) * 2 * kPi * (1 - c0) / bins / k;
      }
      const double got = count[b] / m;
      EXPECT_NEAR(got, expect, 4 * std::sqrt(expect / m) + 2e-4) << "q " << q << " bin " << b;
    }
    EXPECT_NEAR(nodes::focusedLobeNormalization(q, alpha), wsum / m, 4e-3) << q;
  }
}

// Scatter, FastScatter, Transmission under every lobe, estimator and random source.
struct FurnaceCase {
  const char* pass;
  const char* params;  // lobe and sampler
};
class ScatterFurnace : public ::testing::TestWithParam<std::tuple<FurnaceCase, const char*>> {};

TEST_P(ScatterFurnace, EachEstimatorGivesTheValueItDerives) {
  const auto [c, random] = GetParam();
  const std::string p = c.pass, params = c.params;
  Render r(furnaceScene(c.pass, std::string(", primary: 8, ") + params + ", random: " + random +
                                    (p == "Scatter" ? ", secondary: 4" : "")));
  const auto v = covered(r.image("sc", p == "Transmission" ? "transmission" : "scatter"));
  ASSERT_EQ(v.size(), 32u * 32u);  // every pixel sees the inner sphere
  for (double x : v) ASSERT_TRUE(std::isfinite(x));
  // Scatter and FastScatter: k_t · k_d of the outer surface; Transmission: k_t.
  const double expect = p == "Transmission" ? kKt : kKt * kKd;
  // Exact (no noise at all) where every sample weighs the same: a cosine-weighted way out
  // (cos/pdf is constant) under either lobe (the paper's self-normalizes to the same k_d),
  // FastScatter's one lookup, Transmission's lobe alone under a constant sky.
  const bool mis = params.find("sampler: mis") != std::string::npos;
  const bool exact = p == "FastScatter" || (p == "Transmission" && !mis) ||
                     params.find("sampler: importance") != std::string::npos;
  if (exact) {
    for (double x : v) ASSERT_NEAR(x, expect, 2e-5 * expect) << p << " " << params;
  } else {
    // Unbiased in expectation: the mean over 1024 pixels within 4 standard errors; the paper's
    // self-normalized lobe is at most k_t·k_d and here, all inward, at it.
    EXPECT_NEAR(mean(v), expect, 4 * stddev(v) / std::sqrt(double(v.size())))
        << p << " " << params << " " << random;
    EXPECT_GT(stddev(v), 0.0);  // the way out (or the MIS read) is noisy here; a stuck 0 is not
  }
  std::cout << p << " / " << params << " / " << random << ": mean " << mean(v) << " (expect "
            << expect << "), std " << stddev(v) << "\n";
}

INSTANTIATE_TEST_SUITE_P(
    AllEstimators, ScatterFurnace,
    ::testing::Combine(::testing::Values(FurnaceCase{"Scatter", "lobe: paper, sampler: paper"},
                                         FurnaceCase{"Scatter", "lobe: paper, sampler: importance"},
                                         FurnaceCase{"Scatter", "lobe: paper, sampler: mis"},
                                         FurnaceCase{"Scatter", "lobe: phong, sampler: paper"},
                                         FurnaceCase{"Scatter", "lobe: phong, sampler: importance"},
                                         FurnaceCase{"Scatter", "lobe: phong, sampler: mis"},
                                         FurnaceCase{"FastScatter", "lobe: paper"},
                                         FurnaceCase{"FastScatter", "lobe: phong"},
                                         FurnaceCase{"Transmission", "lobe: paper, sampler: paper"},
                                         FurnaceCase{"Transmission", "lobe: paper, sampler: mis"},
                                         FurnaceCase{"Transmission", "lobe: phong, sampler: paper"},
                                         FurnaceCase{"Transmission", "lobe: phong, sampler: mis"}),
                       ::testing::Values("paper", "independent", "r2")));

TEST(ScatterFurnace, FastScatterPrefilteredWayOutIsTheIrradiance) {
  // The uniform sky's irradiance is π about any normal: E/π = 1, so k_t · k_d, with no noise.
  for (const char* random : {"paper", "r2"}) {
    Render r(furnaceScene("FastScatter",
                          std::string(", primary: 4, way_out: irradiance, random: ") + random));
    for (double x : covered(r.image("sc", "scatter"))) ASSERT_NEAR(x, kKt * kKd, 1e-3);
    EXPECT_NE(r.report.samples.at("sc.way_out.irradiance"), 0);
  }
}

TEST(ScatterFurnace, FastScatterIrradianceIsTheSkysOrderTwoIrradiance) {
  // The furnace scene under the gradient sky, a straight lobe (q = 10⁶): each pixel's ray goes
  // radially out to the outer sphere, whose normal there (facing the ray) points back to the
  // centre, n2 = −d. The layer is k_t k_d E(n2)/π with E the order-2 irradiance of the sky,
  // Σ_l Λ_l Σ_m c_lm Y_lm(n2) — band 1 carries the zenith-to-ground gradient, so a wrong Λ_1
  // or a flipped axis shows.
  std::string yaml = furnaceScene("FastScatter", ", primary: 1, way_out: irradiance");
  yaml.replace(yaml.find("kind: uniform, color: 1"), 23, "kind: gradient");
  yaml.replace(yaml.find("q: 8"), 4, "q: 1e6");
  Render r(yaml);
  const auto img = r.image("sc", "scatter");
  auto hit = std::dynamic_pointer_cast<const HitResource>(r.exec.output("hit", "hit"));
  const auto pos = test::readTexture(*hit->position);
  // The sky's harmonics by the test's own quadrature (reference::Gradient is the node's sky).
  const reference::Gradient sky;
  sh::Coeffs c{};
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 512; ++i) {
      const glm::dvec3 d = sh::latLongDirection(i, j, 512, 256);
      const auto y = sh::basis(d);
      for (int k = 0; k < sh::kCoeffs; ++k)
        c[k] += sky(d) * (y[k] * sh::latLongSolidAngle(j, 512, 256));
    }
  double worst = 0;
  int n = 0;
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    if (img.rgba[i + 3] <= 0) continue;
    const glm::dvec3 d = glm::normalize(glm::dvec3(pos.rgba[i], pos.rgba[i + 1], pos.rgba[i + 2]) -
                                        glm::dvec3(hit->camera->position));
    const glm::dvec3 e = kKt * kKd * sh::convolve(c, -d, sh::cosineBands()) / kPi;
    for (int ch = 0; ch < 3; ++ch) {
      worst = std::max(worst, std::fabs(img.rgba[i + ch] - e[ch]) / e[ch]);
      ++n;
    }
  }
  std::cout << "prefiltered way out against the sky's own harmonics: " << n
            << " pixel-channels, worst relative error " << worst << "\n";
  EXPECT_GT(n, 3000);
  // The GPU's projection (a 256 × 128 grid of environment()) and the normals (central
  // differences, within 0.3°) leave a few parts in a thousand.
  EXPECT_LT(worst, 5e-3);
}

TEST(ScatterFurnace, WayOutFromTheLightCacheKeepsTheFurnace) {
  // No attenuation: the cache holds the sky's own harmonics, by its Fibonacci quadrature. Scatter
  // and FastScatter read k_d·E/π: k_t·k_d within what the quadrature leaves in bands 1 and 2;
  // Transmission reads the lobe-convolved light, k_t (the cache does not know which directions
  // point back out; here none do).
  const int n = 64;
  const sh::Coeffs c = fibonacciFurnace(n);
  const double band0 = c[0].x * sh::basis({0, 0, 1})[0];  // 1 up to rounding
  ASSERT_NEAR(band0, 1.0, 1e-9);
  const double cosineSlack = higherBandBound(c, sh::cosineBands() / kPi);
  const double lobeSlack = higherBandBound(c, sh::phongBands(8));
  std::cout << "cache furnace slack: cosine " << cosineSlack << ", lobe " << lobeSlack << "\n";
  for (const char* pass : {"Scatter", "FastScatter", "Transmission"}) {
    for (const char* lobe : {"paper", "phong"}) {
      const std::string p = pass;
      Render r(furnaceScene(pass, std::string(", primary: 4, light_cache: cache, lobe: ") + lobe,
                            ", resolution: 5, directions: " + std::to_string(n)));
      const double expect = p == "Transmission" ? kKt : kKt * kKd;
      const double slack = (p == "Transmission" ? lobeSlack : cosineSlack) * expect + 2e-5;
      for (double x : covered(r.image("sc", p == "Transmission" ? "transmission" : "scatter")))
        ASSERT_NEAR(x, expect, slack) << pass << " " << lobe;
      EXPECT_EQ(r.report.samples.at("sc.light_cache"), 1);
    }
  }
}

namespace {

// GPU estimates against the CPU reference, pixel by pixel (after reference_test.cpp).
constexpr int kSize = 12, kDims = 32;

struct Moments {
  std::vector<glm::dvec3> mean, var;
  std::vector<bool> hit;
  void add(size_t i, const glm::dvec3& x, int k) {  // Welford
    const glm::dvec3 d = x - mean[i];
    mean[i] += d / double(k + 1);
    var[i] += d * (x - mean[i]);
  }
};

// (pixel, channel) pairs beyond |z| = 5 of the two means, and the mean z within its bound.
int outliers(const Moments& g, int gRuns, const Moments& c, int cRuns, const std::string& what) {
  int tested = 0, bad = 0;
  double worst = 0, sum = 0;
  for (size_t i = 0; i < g.mean.size(); ++i) {
    if (!g.hit[i]) continue;
    for (int ch = 0; ch < 3; ++ch) {
      const double vg = g.var[i][ch] / (gRuns - 1) / gRuns, vc = c.var[i][ch] / (cRuns - 1) / cRuns;
      const double z = (g.mean[i][ch] - c.mean[i][ch]) / std::sqrt(vg + vc + 1e-12);
      sum += z;
      worst = std::max(worst, std::fabs(z));
      ++tested;
      if (std::fabs(z) > 5.0) ++bad;
    }
  }
  const double meanZ = sum / std::max(1, tested);
  std::cout << what << ": " << tested << " pixel-channels, worst |z| " << worst << ", " << bad
            << " over 5, mean z " << meanZ << "\n";
  EXPECT_GT(tested, 150);
  EXPECT_LT(std::fabs(meanZ), 5.0 / std::sqrt(double(tested))) << what;
  return bad;
}

void scatterAgainstCpu(const std::string& lobe, const std::string& sampler,
                       reference::WayOut wayOut, int secondary) {
  const double opacity = 0.03;
  test::TempDir dir;
  const std::string yaml =
      "strata: 1\nname: ref\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
      "  cam: {type: Camera, width: 12, height: 12, azimuth: 20, elevation: 25, distance: 1.2}\n"
      "  sky: {type: Environment, kind: gradient}\n"
      "  surf: {type: Surfaces, iso: [0.3, 0.6], kd: [0.8, 0.7], kt: 0.9, q: 6}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  tf: {type: TransferFunction, opacity: [[0, 0.03], [1, 0.03]]}\n"
      "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 4, secondary: " +
      std::to_string(secondary) + ", step: 0.5, lobe: " + lobe + ", sampler: " + sampler +
      ", random: independent}\n"
      "  comp: {type: Composite, layers: [sc]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n";
  const Graph graph = test::graphFromText(yaml, dir.path().string());
  const int runs = 96, cpuRuns = 1500;
  Moments g{std::vector<glm::dvec3>(kSize * kSize), std::vector<glm::dvec3>(kSize * kSize), {}};
  std::shared_ptr<const HitResource> hit;
  for (int r = 0; r < runs; ++r) {
    Executor exec(test::gpu(), builtinRegistry());
    exec.setGraph(graph);
    RunSettings rs;
    rs.seed = 300 + r;
    rs.outputDir = dir.path().string();
    exec.run(rs);
    const auto px = test::readBack(*exec.output("sc", "scatter"));
    for (int i = 0; i < kSize * kSize; ++i)
      g.add(i, glm::dvec3(px.rgba[4 * i], px.rgba[4 * i + 1], px.rgba[4 * i + 2]), r);
    if (r == 0) hit = std::dynamic_pointer_cast<const HitResource>(exec.output("hit", "hit"));
  }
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
  s.phongLobe = lobe == "phong";
  s.wayOut = wayOut;
  s.lobeNorm = nodes::focusedLobeNormalization(6, s.first.alphaT);
  Moments c = g;
  sampling::Pcg32 rng(123);
  for (int i = 0; i < kSize * kSize; ++i) {
    g.hit.push_back(pos.rgba[4 * i + 3] >= 0);
    c.mean[i] = c.var[i] = glm::dvec3(0);
    if (!g.hit[i]) continue;
    const glm::dvec3 p(pos.rgba[4 * i], pos.rgba[4 * i + 1], pos.rgba[4 * i + 2]);
    const glm::dvec3 n(nrm.rgba[4 * i], nrm.rgba[4 * i + 1], nrm.rgba[4 * i + 2]);
    const glm::dvec3 v = glm::normalize(glm::dvec3(hit->camera->position) - p);
    for (int k = 0; k < cpuRuns; ++k)
      c.add(i, reference::scatterEstimate(s, p, n, v, 4, secondary, rng), k);
  }
  EXPECT_LE(
      outliers(g, runs, c, cpuRuns, lobe + " / " + sampler + " x" + std::to_string(secondary)), 2);
}

}  // namespace

// A wrong MIS weight (a missing ½, p_e in the wrong units, the cosine in the numerator twice)
// or a lobe density off by (q + 1) moves the per-pixel means by far more than 5 σ.
TEST(ScatterCpuReference, PhongLobeAndCosineWayOut) {
  scatterAgainstCpu("phong", "importance", reference::WayOut::Cosine, 2);
}
TEST(ScatterCpuReference, PhongLobeAndMisWayOutTwoSamples) {
  scatterAgainstCpu("phong", "mis", reference::WayOut::Mis, 2);
}
TEST(ScatterCpuReference, PaperLobeAndMisWayOutOneSampleByACoin) {
  scatterAgainstCpu("paper", "mis", reference::WayOut::Mis, 1);
}

namespace {

// A dim sky and a sun of (2r + 1)² texels: with r = 1 and 40000 times the sky (as
// furnace_test.cpp's), nearly all the light comes from a direction the cosine lobe rarely draws.
std::string writeSun(const test::TempDir& dir, float sun = 4000.0f, float sky = 0.1f, int r = 1) {
  return test::writeSunMap(dir, {sun, sun, sun}, {sky, sky, sky}, r);
}

// The default transfer function attenuates nearly everywhere; `air` leaves all but the core
// (normalized value ≥ 0.55, inside the second surface's neighbourhood) clear, for skipping.
std::string sunScene(const std::string& map, const std::string& pass, const std::string& extra,
                     bool air = false) {
  return "strata: 1\nname: sun\nnodes:\n"
         "  vol: {type: Volume, procedural: sphere, dims: [" +
         std::string(air ? "64, 64, 64" : "32, 32, 32") +
         "]}\n"
         "  cam: {type: Camera, width: 24, height: 24, azimuth: 30, elevation: 10, distance: "
         "1.3}\n"
         // The sun at texel (40, 20) is 67° from +X towards +Y and 32° up in Blender's layout;
         // rotate 180 turns it to where these tests were tuned (before the layout was fixed):
         // without it the second surface hardly sees the sun and MIS has nothing to gain.
         "  sky: {type: Environment, rotate: 180, path: " +
         map + "}\n" +
         (air ? "  tf: {type: TransferFunction, opacity: [[0, 0], [0.55, 0], [0.6, 0.05], [1, "
                "0.05]]}\n"
              : "  tf: {type: TransferFunction, opacity: [[0, 0], [0.2, 0], [0.3, 0.02], [1, "
                "0.02]]}\n") +
         "  surf: {type: Surfaces, iso: [0.3, 0.6], kt: 0.8, kd: [0.8, 0.7], q: 4}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  sc: {type: " +
         pass + ", hit: hit, environment: sky, transfer: tf" + extra +
         "}\n"
         "  comp: {type: Composite, layers: [sc]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

// Per-pixel mean and variance over independent estimates (seeds).
struct PerPixel {
  std::vector<double> sum, sumSq;
  int n = 0;
  void add(const test::Pixels& px) {
    sum.resize(px.rgba.size() / 4);
    sumSq.resize(sum.size());
    for (size_t i = 0; i < sum.size(); ++i) {
      sum[i] += px.rgba[4 * i];
      sumSq[i] += double(px.rgba[4 * i]) * px.rgba[4 * i];
    }
    ++n;
  }
  double imageMean() const {
    double s = 0;
    for (double x : sum) s += x / n;
    return s / double(sum.size());
  }
  // The image mean's standard error, from the per-pixel variances (pixels independent).
  double imageMeanError() const {
    double v = 0;
    for (size_t i = 0; i < sum.size(); ++i) v += (sumSq[i] - sum[i] * sum[i] / n) / (n - 1);
    return std::sqrt(v / n) / double(sum.size());
  }
  double rmsNoise() const {  // one estimate's per-pixel standard deviation, RMS over pixels
    double v = 0;
    for (size_t i = 0; i < sum.size(); ++i) v += (sumSq[i] - sum[i] * sum[i] / n) / (n - 1);
    return std::sqrt(v / double(sum.size()));
  }
};

}  // namespace

TEST(ScatterUnderASun, MisAgreesWithImportanceAndIsQuieter) {
  // Same lobe, two unbiased ways out: their image means over seeds agree within the error of
  // the means, and MIS's per-pixel noise is lower, since it draws the sun on purpose. (Rays
  // that miss the second surface give nothing: the sun seen straight through would be noise
  // both share.) A wide sun (9 × 9 texels, 25°, 2000 times the sky) that the cosine lobe still
  // finds often enough for its mean over 12 seeds to mean something; the small one of the
  // other tests would leave importance sampling's mean to a handful of rare hits.
  test::TempDir dir;
  const std::string map = writeSun(dir, 200.0f, 0.1f, 4);
  PerPixel imp, mis;
  for (int k = 0; k < 12; ++k)
    for (const char* s : {"importance", "mis"}) {
      Render r(sunScene(map, "Scatter",
                        std::string(", primary: 2, secondary: 4, random: independent, miss: "
                                    "none, sampler: ") +
                            s),
               uint32_t(50 + k));
      (std::string(s) == "mis" ? mis : imp).add(r.image("sc", "scatter"));
    }
  const double d = mis.imageMean() - imp.imageMean();
  const double se = std::hypot(mis.imageMeanError(), imp.imageMeanError());
  std::cout << "sun: image mean importance " << imp.imageMean() << ", mis " << mis.imageMean()
            << " (± " << se << "); per-pixel noise " << imp.rmsNoise() << " vs " << mis.rmsNoise()
            << "\n";
  EXPECT_LT(std::fabs(d), 4 * se);
  EXPECT_GT(mis.imageMean(), 0.0);
  EXPECT_LT(mis.rmsNoise(), 0.5 * imp.rmsNoise());
}

TEST(ScatterUnderASun, TransmissionMisAgreesWithImportanceAndIsQuieter) {
  test::TempDir dir;
  const std::string map = writeSun(dir);
  PerPixel imp, mis;
  for (int k = 0; k < 12; ++k)
    for (const char* s : {"paper", "mis"}) {
      Render r(
          sunScene(map, "Transmission",
                   std::string(", primary: 4, random: independent, lobe: phong, sampler: ") + s),
          uint32_t(70 + k));
      (std::string(s) == "mis" ? mis : imp).add(r.image("sc", "transmission"));
    }
  const double se = std::hypot(mis.imageMeanError(), imp.imageMeanError());
  std::cout << "sun, transmission: importance " << imp.imageMean() << ", mis " << mis.imageMean()
            << " (± " << se << "); per-pixel noise " << imp.rmsNoise() << " vs " << mis.rmsNoise()
            << "\n";
  EXPECT_LT(std::fabs(mis.imageMean() - imp.imageMean()), 4 * se);
  EXPECT_LT(mis.rmsNoise(), imp.rmsNoise());
}

// Skipping bricks without extinction must not change a single bit: the same samples where it
// matters, on the same integer step grid. (llvmpipe guarantees the identical arithmetic; see
// common/scatter_march.glsl.) It must also actually skip: fewer samples per ray.
TEST(ScatterSkipping, SameResultBitForBitAndFewerSamples) {
  test::TempDir dir;
  const std::string map = writeSun(dir, 50.0f, 0.5f);
  const std::pair<const char*, const char*> cases[] = {
      {"Scatter", "lobe: paper, sampler: paper, secondary: 2"},
      {"Scatter", "lobe: phong, sampler: mis, secondary: 2"},
      {"FastScatter", "lobe: paper"},
      {"FastScatter", "lobe: phong"},
      {"Transmission", "lobe: paper, sampler: paper"},
      {"Transmission", "lobe: phong, sampler: mis"},
  };
  for (const auto& [pass, sampler] : cases) {
    const std::string p = pass;
    const std::string port = p == "Transmission" ? "transmission" : "scatter";
    const std::string common = std::string(", primary: 3, ") + sampler + ", skip_empty: ";
    Render off(sunScene(map, pass, common + "false", true), 5);
    Render on(sunScene(map, pass, common + "true", true), 5);
    for (const char* port2 : {port.c_str(), "attenuation"}) {
      const auto a = off.image("sc", port2), b = on.image("sc", port2);
      ASSERT_EQ(a.rgba.size(), b.rgba.size());
      EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0)
          << pass << " " << sampler << " " << port2;
    }
    const int64_t withSkip = on.report.samples.at("sc.volume_samples_per_ray");
    const int64_t without = off.report.samples.at("sc.volume_samples_per_ray");
    std::cout << pass << " / " << sampler << ": samples per ray " << without << " -> " << withSkip
              << "\n";
    EXPECT_LT(withSkip, without) << pass << " " << sampler;
  }
}

// The scattering layer goes out as an estimate: its variance of the mean from the spread
// between frames, unknown (negative) before the fourth, then falling as 1/n. Over the covered
// pixels the mean published variance at 32 frames is a quarter of that at 8 (a variance of the
// frames instead of their mean stays level; one divided by n twice falls 16-fold). Each pixel's
// s² over n frames has a relative spread near sqrt(2/(n−1)) for these light-tailed values, and
// several hundred pixels bring the ratio's spread to a few per cent: [3, 5.3] is over 5σ.
TEST(ScatterVariance, PublishedFromTheFramesSpreadFallingAsOneOverN) {
  const std::string yaml =
      "strata: 1\nname: var\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
      "  cam: {type: Camera, width: 24, height: 24, azimuth: 30, elevation: 10, distance: 1.3}\n"
      "  sky: {type: Environment, kind: gradient}\n"
      "  tf: {type: TransferFunction, opacity: [[0, 0], [0.2, 0], [0.3, 0.05], [1, 0.05]]}\n"
      "  surf: {type: Surfaces, iso: [0.3, 0.6], kt: 0.8, kd: [0.8, 0.7]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 2, secondary: 1, "
      "random: independent}\n"
      "  comp: {type: Composite, layers: [sc]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n";
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  rs.writeOutputs = false;
  auto published = [&](int* negative, int* covered) {
    auto img = std::dynamic_pointer_cast<const ImageResource>(exec.output("sc", "scatter"));
    EXPECT_FALSE(img->hit.expired()) << "the layer names the hit it was computed on";
    const test::Pixels v = test::readTexture(*img->variance);
    const test::Pixels layer = test::readBack(*img);
    double sum = 0;
    *negative = *covered = 0;
    for (size_t i = 0; i < layer.rgba.size(); i += 4)
      if (layer.rgba[i + 3] > 0 && layer.rgba[i] > 0) {
        ++*covered;
        if (v.rgba[i] < 0) ++*negative;
        sum += std::max(0.0f, v.rgba[i]);
      }
    return sum / std::max(1, *covered);
  };
  int negative = 0, covered = 0;
  double at8 = 0, at32 = 0;
  for (int f = 0; f < 32; ++f) {
    rs.frame = f;
    exec.run(rs);
    if (f == 0) {
      published(&negative, &covered);
      EXPECT_GT(covered, 100);
      EXPECT_EQ(negative, covered) << "one frame: unknown";
    }
    if (f == 7) at8 = published(&negative, &covered);
    if (f == 31) at32 = published(&negative, &covered);
  }
  EXPECT_EQ(negative, 0);
  std::cout << "scatter: mean published variance " << at8 << " at 8 frames, " << at32
            << " at 32 (ratio " << at8 / at32 << ")\n";
  EXPECT_GT(at32, 0.0);
  EXPECT_GT(at8 / at32, 3.0);
  EXPECT_LT(at8 / at32, 5.3);
}

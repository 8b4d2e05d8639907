// What the docs say about the passes and the executor, checked with this test's own math:
// AO where it is partial (the inner wall of a sphere), Transmission's attenuation straight and
// refracted by Snell's law, total internal reflection, Composite's multiply at other gains,
// accumulation of varying frames against a double-precision mean, and the cache noticing that
// an input file changed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "exec/accumulator.h"
#include "exec/executor.h"
#include "io/image_io.h"
#include "nodes.h"
#include "sampling/rng.h"
#include "support/scene_run.h"
#include "support/test_support.h"

using namespace strata;

namespace {

using test::boxExit;
using test::eyeAt;
using test::Scene;

}  // namespace

TEST(Claims, AmbientOcclusionOnTheInnerWallOfASphereIsOneMinusReachOverDiameter) {
  // From the inner wall of a sphere of radius R, a ray at angle θ to the inward normal meets
  // the wall again after the chord 2R cos θ; uniform hemisphere rays have cos θ uniform, so
  // a reach L < 2R blocks the fraction L / 2R. With the start offset ε along the normal (the
  // origin at R − ε) the chord is c = (R−ε)cos θ + sqrt((R−ε)² cos² θ + 2Rε − ε²) and the
  // blocked fraction κ = (L² − 2Rε + ε²) / (2L(R − ε)). Steps add nothing: the crossing is
  // found at the first sample past the wall, and the last sample sits at exactly L.
  const double R = 0.35, voxel = 1.0 / 96, eps = 1.0 * voxel;  // iso 0.3; offset 1 voxel
  const int rays = 64, steps = 16;
  for (double fraction : {0.2, 0.5, 0.8}) {
    const double L = fraction * 2 * R, stepVoxels = L / steps / voxel;
    const double kappa = (L * L - 2 * R * eps + eps * eps) / (2 * L * (R - eps));
    char ao[200];
    std::snprintf(ao, sizeof ao,
                  "  ao: {type: AmbientOcclusion, hit: hit, rays: %d, steps: %d, step_length: "
                  "%.9g, random: independent}\n",
                  rays, steps, stepVoxels);
    Scene s(std::string("  surf: {type: Surfaces, iso: [0.3]}\n"
                        "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n") +
                ao +
                "  comp: {type: Composite, layers: [ao]}\n"
                "  out: {type: Output, image: comp, path: o.exr}\n",
            "azimuth: 10, elevation: 5, distance: 0.01, fov: 90");
    const auto img = s.image("ao", "ao");
    double sum = 0, sq = 0;
    int n = 0;
    for (size_t i = 0; i < img.rgba.size(); i += 4) {
      ASSERT_GT(img.rgba[i + 3], 0.0f);
      sum += img.rgba[i];
      sq += img.rgba[i] * img.rgba[i];
      ++n;
    }
    const double mean = sum / n, var = sq / n - mean * mean;
    // Every pixel sees the same wall: its AO is binomial(rays, 1 − κ) / rays, independent
    // across pixels with independent random numbers.
    const double binomialVar = kappa * (1 - kappa) / rays;
    std::cout << "AO inner wall, L/2R = " << fraction << ": mean " << mean << " (expected "
              << 1 - kappa << "), per-pixel variance " << var << " (binomial " << binomialVar
              << ")\n";
    EXPECT_NEAR(mean, 1 - kappa, 5 * std::sqrt(binomialVar / n)) << fraction;
    // The spread is the binomial's: a variance estimate from n pixels, within 5 of its
    // standard errors (sqrt(2/n) relative, for near-normal counts).
    EXPECT_NEAR(var / binomialVar, 1.0, 5 * std::sqrt(2.0 / n)) << fraction;
  }
}

namespace {

// Nested spheres (iso 0.3 and 0.7) in a medium of constant opacity a per voxel, seen from
// outside; Transmission with a lobe so narrow that every sample is its axis (q 1e6 cut at
// threshold 0.99: within 1.4e-4 rad of it).
std::string transmission(double ior, const std::string& env) {
  return "  surf: {type: Surfaces, iso: [0.3, 0.7], kt: 0.8, q: 1e6, threshold: 0.99, ior: " +
         std::to_string(ior) +
         "}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  tf: {type: TransferFunction, opacity: [[0, 0.02], [1, 0.02]]}\n"
         "  sky: {type: Environment, " +
         env +
         "}\n"
         "  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf, primary: 4, "
         "step: 0.25}\n"
         "  comp: {type: Composite, layers: [glow]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

}  // namespace

TEST(Claims, TransmissionIsKtTimesExpMinusSigmaChordTimesLStraightAndRefracted) {
  // Straight through at ior 1; bent by Snell's law (n1 sin θ1 = n2 sin θ2, from outside into
  // a medium of index `ior`) otherwise; beyond the critical angle (ior < 1) exactly nothing.
  // The ray then crosses the whole box: T = exp(−σ · distance to the box's exit), σ =
  // −ln(1 − a) per voxel; the layer is kt · T · L for a uniform sky L.
  const double sigma = -std::log(1 - 0.02) * 96, kt = 0.8;
  const glm::dvec3 L(1.0, 0.5, 0.25);
  const std::string camera = "azimuth: 30, elevation: 20, distance: 1.6";
  const glm::dvec3 eye = eyeAt(30, 20, 1.6);
  for (double ior : {1.0, 1.33, 0.7}) {
    Scene s(transmission(ior, "kind: uniform, color: [1, 0.5, 0.25]"), camera);
    const auto img = s.image("glow", "transmission");
    auto hit = s.hit();
    const auto pos = test::readTexture(*hit->position);
    const auto nrm = test::readTexture(*hit->normal);
    int hits = 0, total = 0, bent = 0;
    double worst = 0;
    for (int y = 0; y < 33; ++y)
      for (int x = 0; x < 33; ++x) {
        const float* p4 = pos.at(x, y);
        if (p4[3] < 0) continue;
        const glm::dvec3 p(p4[0], p4[1], p4[2]);
        const glm::dvec3 n =
            glm::normalize(glm::dvec3(nrm.at(x, y)[0], nrm.at(x, y)[1], nrm.at(x, y)[2]));
        const glm::dvec3 i = glm::normalize(p - eye);
        // Snell, written out: η = 1/ior, cos θ1 = −n·i, the transmitted direction
        // η i + (η cos θ1 − cos θ2) n with cos² θ2 = 1 − η² (1 − cos² θ1).
        const double eta = 1 / ior, c1 = -glm::dot(n, i), k = 1 - eta * eta * (1 - c1 * c1);
        const float* v = img.at(x, y);
        ++hits;
        if (k < 0) {  // total internal reflection: nothing is transmitted
          ++total;
          for (int c = 0; c < 3; ++c) EXPECT_EQ(v[c], 0.0f) << x << ", " << y;
          continue;
        }
        const glm::dvec3 t = glm::normalize(eta * i + (eta * c1 - std::sqrt(k)) * n);
        bent += glm::length(t - i) > 0.05;
        const double T = std::exp(-sigma * boxExit(p, t));
        for (int c = 0; c < 3; ++c) {
          const double expect = kt * T * L[c];
          // The hit lies within 2.5e-4 of the surface (FirstHit's test): σ · 5e-4 of optical
          // depth at most, 0.1%, and float sums along the march.
          const double rel = std::fabs(v[c] - expect) / expect;
          worst = std::max(worst, rel);
          EXPECT_LT(rel, 1e-3) << "ior " << ior << " pixel " << x << ", " << y << " channel " << c
                               << ": " << v[c] << " vs " << expect;
        }
      }
    std::cout << "transmission ior " << ior << ": " << hits << " hits, " << total
              << " totally reflected, " << bent << " bent, worst relative error " << worst << "\n";
    EXPECT_GT(hits, 200);
    if (ior == 1.0) {
      EXPECT_EQ(bent, 0);
    } else if (ior == 1.33) {
      EXPECT_GT(bent, hits / 2);
    } else {
      EXPECT_GT(total, 20);
    }
  }
}

TEST(Claims, CompositeMultiplyAtGainsHalfAndTwo) {
  // acc *= 1 + gain · (layer − 1), per channel, for gains other than the 0 and 1 the
  // identities cover.
  for (double gain : {0.5, 2.0}) {
    Scene s(
        "  surf: {type: Surfaces, iso: [0.5], ks: 0.5}\n"
        "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
        "  sky: {type: Environment, kind: gradient}\n"
        "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 4, "
        "specular_samples: 4}\n"
        "  comp: {type: Composite, layers: [beauty.diffuse, {input: beauty.specular, mode: "
        "multiply, gain: " +
            std::to_string(gain) +
            "}]}\n"
            "  out: {type: Output, image: comp, path: o.exr}\n",
        "azimuth: 30, elevation: 20, distance: 1.6", 24);
    const auto d = s.image("beauty", "diffuse"), sp = s.image("beauty", "specular"),
               c = s.image("comp", "image");
    int lit = 0;
    for (size_t i = 0; i < c.rgba.size(); i += 4)
      for (int k = 0; k < 3; ++k) {
        const float expect = d.rgba[i + k] * (1.0f + float(gain) * (sp.rgba[i + k] - 1.0f));
        ASSERT_NEAR(c.rgba[i + k], expect, 1e-6f * std::fabs(expect) + 1e-7f) << gain;
        lit += d.rgba[i + k] > 0 && sp.rgba[i + k] > 0;
      }
    EXPECT_GT(lit, 100);
  }
}

TEST(Claims, AccumulationOfVaryingFramesMatchesADoublePrecisionMean) {
  // Frames whose values differ from texel to texel and frame to frame: a float running mean
  // m += (x − m)/n drifts by about sqrt(n)·1e-7 (some 2e-5 here), a float sum by n·6e-8; the
  // compensated sums must stay within 1e-6 of the mean taken in double.
  GpuServices& gpu = test::gpu();
  const int kinds = 8, N = 30000;
  std::vector<gl::Texture> frames;
  std::vector<std::vector<float>> values;
  sampling::Pcg32 rng(42);
  for (int k = 0; k < kinds; ++k) {
    std::vector<float> v(16 * 4);
    for (float& x : v) x = float(rng.uniform());
    frames.push_back(gl::Texture::create2D(GL_RGBA32F, 4, 4));
    glTextureSubImage2D(frames.back().id(), 0, 0, 0, 4, 4, GL_RGBA, GL_FLOAT, v.data());
    values.push_back(v);
  }
  Accumulator acc;
  std::shared_ptr<gl::Texture> mean;
  std::vector<double> exact(16 * 4, 0.0);
  for (int i = 0; i < N; ++i) {
    const int k = int(rng.next() % kinds);  // an irregular order
    mean = acc.add(gpu, frames[size_t(k)], i == 0, "test");
    for (size_t j = 0; j < exact.size(); ++j) exact[j] += values[size_t(k)][j];
  }
  const auto px = test::readTexture(*mean);
  double worst = 0;
  for (size_t j = 0; j < exact.size(); ++j)
    worst = std::max(worst, std::fabs(px.rgba[j] - exact[j] / N));
  std::cout << "accumulation of " << N << " varying frames: worst error " << worst << "\n";
  EXPECT_LT(worst, 1e-6);
}

TEST(Claims, ChangingAnInputFilesTimeInvalidatesTheCache) {
  // README: results are cached under the input files' modification times too. A raw volume
  // and an environment map, each touched in turn: what reads them runs again, nothing else.
  test::TempDir dir;
  std::vector<float> v(8 * 8 * 8);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(i % 8);
  std::ofstream(dir.file("v.raw"), std::ios::binary)
      .write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * 4));
  io::Image env;
  env.width = 8;
  env.height = 4;
  env.channels = {"R", "G", "B"};
  env.floatChannel = {true, true, true};
  env.pixels.assign(8 * 4 * 3, 0.5f);
  io::writeImage(dir.file("sky.exr"), env);
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(
      "strata: 1\nname: c\nnodes:\n"
      "  vol: {type: Volume, path: v.raw, dims: [8, 8, 8], voxel: float32}\n"
      "  sky: {type: Environment, path: sky.exr}\n"
      "  cam: {type: Camera, width: 8, height: 8}\n"
      "  surf: {type: Surfaces, iso: [3.5]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 1, "
      "specular_samples: 1}\n"
      "  comp: {type: Composite, layers: [beauty.diffuse]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n",
      dir.path().string()));
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  auto ran = [&] {
    std::vector<std::string> ids;
    for (const auto& n : exec.run(rs).nodes)
      if (n.executed) ids.push_back(n.id);
    return ids;
  };
  ran();
  EXPECT_TRUE(ran().empty());
  namespace fs = std::filesystem;
  fs::last_write_time(dir.file("v.raw"),
                      fs::last_write_time(dir.file("v.raw")) + std::chrono::seconds(5));
  EXPECT_EQ(ran(), (std::vector<std::string>{"vol", "hit", "beauty", "comp", "out"}));
  fs::last_write_time(dir.file("sky.exr"),
                      fs::last_write_time(dir.file("sky.exr")) + std::chrono::seconds(5));
  EXPECT_EQ(ran(), (std::vector<std::string>{"sky", "beauty", "comp", "out"}));
  EXPECT_TRUE(ran().empty());
}

TEST(Claims, ASecondProgressiveRenderInOneExecutorStartsOverAtFrameZero) {
  // Frame 0 begins a progressive sequence: rendering the same graph and seed again in the same
  // executor (strata test renders every estimate and variant in one) gives the same estimate,
  // not one that keeps accumulating onto the last.
  Scene s(
      "  surf: {type: Surfaces, iso: [0.5]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  sky: {type: Environment, kind: gradient}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 2, "
      "specular_samples: 2}\n"
      "  comp: {type: Composite, layers: [beauty.diffuse]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n",
      "azimuth: 30, elevation: 20, distance: 1.6", 16);
  auto sequence = [&] {
    for (int f = 0; f < 4; ++f) {
      s.rs.frame = f;
      s.exec.run(s.rs);
    }
    return s.image("beauty", "diffuse").rgba;
  };
  const auto first = sequence();
  EXPECT_EQ(s.exec.frames("beauty"), 4);
  const auto second = sequence();
  EXPECT_EQ(s.exec.frames("beauty"), 4);
  EXPECT_EQ(first, second);
}

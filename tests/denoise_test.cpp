// Denoise on analytic scenes: a constant input stays constant, nothing crosses a silhouette
// between two surfaces, each surface keeps its mean, the filter really removes noise, and the
// variance a pass publishes with its layer is the one its samples have.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "exec/executor.h"
#include "io/image_io.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

// Two touching spheres of radius 0.2 side by side along x (world units, box side 1), A at
// x = −0.19 and B at x = +0.19, in one 64³ uint8 field: 0.5 outside both, rising to 1 inside
// A and falling to 0 inside B (a linear ramp of 2 voxels across each surface), each half
// space x < 0 / x > 0 belonging to its own sphere, so they meet along the plane x = 0 and
// show on screen as two discs touching along a line. Iso 0.75 (surface 0) is A and iso 0.25
// (surface 1) is B, and a ray into either meets only its own surface first.
void writeTwoSpheres(const std::string& path) {
  const int n = 64;
  std::vector<unsigned char> v(size_t(n) * n * n);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double px = (x + 0.5) / n - 0.5, py = (y + 0.5) / n - 0.5, pz = (z + 0.5) / n - 0.5;
        const double ramp = 2.0 / n;
        auto inside = [&](double cx) {
          const double d = std::sqrt((px - cx) * (px - cx) + py * py + pz * pz);
          return std::clamp((0.2 - d) / ramp + 0.5, 0.0, 1.0);
        };
        const double f = px < 0 ? 0.5 + 0.5 * inside(-0.19) : 0.5 - 0.5 * inside(0.19);
        v[(size_t(z) * n + y) * n + x] = static_cast<unsigned char>(std::lround(255 * f));
      }
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(v.data()), v.size());
}

std::string twoSpheres(const std::string& kd, const std::string& sampler, int samples,
                       const std::string& denoise) {
  return "strata: 1\nname: two\nnodes:\n"
         "  vol: {type: Volume, path: two.raw, dims: [64, 64, 64], voxel: uint8}\n"
         "  sky: {type: Environment, kind: uniform, color: 1}\n"
         "  cam: {type: Camera, width: 128, height: 64, azimuth: 0, elevation: 0, distance: 1.2}\n"
         "  surf: {type: Surfaces, units: normalized, iso: [0.75, 0.25], kd: " +
         kd +
         ", ks: 0}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  beauty: {type: IsoBeauty, hit: hit, environment: sky, sampler: " +
         sampler + ", diffuse_samples: " + std::to_string(samples) +
         ", specular_samples: 1}\n"
         "  dn: {type: Denoise, layer: beauty.diffuse, hit: hit" +
         denoise +
         "}\n"
         "  comp: {type: Composite, layers: [dn]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

struct Render {
  test::Pixels position, noisy, denoised, variance;
};

Render render(const std::string& yaml, uint32_t seed = 1) {
  test::TempDir dir;
  writeTwoSpheres(dir.file("two.raw"));
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings rs;
  rs.seed = seed;
  rs.graphDir = rs.outputDir = dir.path().string();
  exec.run(rs);
  Render r;
  r.position = test::readBack(*exec.output("hit", "position"));
  r.noisy = test::readBack(*exec.output("beauty", "diffuse"));
  r.denoised = test::readBack(*exec.output("dn", "image"));
  auto img = std::dynamic_pointer_cast<const ImageResource>(exec.output("beauty", "diffuse"));
  r.variance = test::readTexture(*img->variance);
  return r;
}

int surfaceAt(const test::Pixels& position, int x, int y) {
  const float w = position.at(x, y)[3];
  return w < 0 ? -1 : int(w + 0.5f);
}

// Mean red value over the pixels of surface `k`.
double surfaceMean(const test::Pixels& img, const test::Pixels& position, int k,
                   int* count = nullptr) {
  double s = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (surfaceAt(position, x, y) == k) {
        s += img.at(x, y)[0];
        ++n;
      }
  if (count) *count = n;
  return s / n;
}

}  // namespace

TEST(Denoise, AConstantLayerStaysAtItsValue) {
  // The furnace with importance sampling: diffuse = k_d · colour exactly, with zero variance,
  // on both surfaces. Filtering must leave every hit pixel at its value (a dropped albedo
  // factor, a kernel that does not sum to one, or a miss pixel mixed in at the rim fails), with
  // and without the albedo divided out, and leave misses alone.
  for (const char* albedo : {"", ", albedo: hit.albedo"}) {
    const Render r = render(twoSpheres("[0.8, 0.3]", "importance", 4, albedo));
    int hits[2] = {0, 0};
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 128; ++x) {
        const int k = surfaceAt(r.position, x, y);
        const float* d = r.denoised.at(x, y);
        if (k < 0) {
          for (int c = 0; c < 4; ++c) ASSERT_EQ(d[c], 0.0f) << x << "," << y;
          continue;
        }
        ++hits[k];
        const float expected = k == 0 ? 0.8f : 0.3f;
        ASSERT_NEAR(r.noisy.at(x, y)[0], expected, 1e-5f);
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(d[c], expected, 1e-5f) << x << "," << y << albedo;
        ASSERT_EQ(d[3], 1.0f);
      }
    EXPECT_GT(hits[0], 200);
    EXPECT_GT(hits[1], 200);
  }
}

TEST(Denoise, NothingLeaksAcrossTheSilhouetteBetweenTwoSurfaces) {
  // Noisy diffuse (the paper's sampler, 4 samples) on two touching spheres. Render it twice
  // with the same seed, B's albedo 0.1 and then 0.9: A's samples are the same numbers both
  // times, so whatever changes in A's denoised pixels came from B. Stated bound: 1e-4 of the
  // albedo contrast (float rounding only); without the surface-id test A's pixels move by
  // 6e-3 (measured) along the contact, where depth and normals alone do not separate them.
  const Render dark = render(twoSpheres("[0.9, 0.1]", "paper", 4, ", iterations: 5"));
  const Render bright = render(twoSpheres("[0.9, 0.9]", "paper", 4, ", iterations: 5"));
  double leak = 0;
  int border = 0;
  for (int y = 1; y < 63; ++y)
    for (int x = 1; x < 127; ++x) {
      if (surfaceAt(dark.position, x, y) != 0) continue;
      ASSERT_EQ(dark.noisy.at(x, y)[0], bright.noisy.at(x, y)[0]);  // same samples on A
      leak =
          std::max(leak, double(std::abs(dark.denoised.at(x, y)[0] - bright.denoised.at(x, y)[0])));
      bool nextToB = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) nextToB |= surfaceAt(dark.position, x + dx, y + dy) == 1;
      border += nextToB;
    }
  EXPECT_GT(border, 5) << "the spheres must touch on screen";
  std::cout << "A's pixels next to B: " << border << ", largest change from B's albedo: " << leak
            << "\n";
  EXPECT_LE(leak, 1e-4 * 0.8) << "A's pixels moved by " << leak << " when only B changed";
}

TEST(Denoise, EachSurfaceKeepsItsMeanAndLosesMostOfItsNoise) {
  // Per surface, the denoised mean stays within 1% of the noisy mean (the stated tolerance; a
  // firefly clamp left on, or weights that favour dark samples, shift it more), and the noise
  // around the known value k_d falls at least 3x (5 levels average over many pixels; a filter
  // that does nothing or stops at every luminance difference fails).
  const Render r = render(twoSpheres("[0.9, 0.4]", "paper", 4, ""));
  for (int k = 0; k < 2; ++k) {
    const double kd = k == 0 ? 0.9 : 0.4;
    int n = 0;
    const double noisy = surfaceMean(r.noisy, r.position, k, &n);
    const double denoised = surfaceMean(r.denoised, r.position, k);
    EXPECT_NEAR(denoised, noisy, 0.01 * noisy) << "surface " << k;
    double e0 = 0, e1 = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 128; ++x)
        if (surfaceAt(r.position, x, y) == k) {
          e0 += (r.noisy.at(x, y)[0] - kd) * (r.noisy.at(x, y)[0] - kd);
          e1 += (r.denoised.at(x, y)[0] - kd) * (r.denoised.at(x, y)[0] - kd);
        }
    const double rmseNoisy = std::sqrt(e0 / n), rmseDenoised = std::sqrt(e1 / n);
    // The noisy error is the estimator's σ = k_d·sqrt(1/(3·4)) (furnace_test derives it).
    EXPECT_NEAR(rmseNoisy, kd * std::sqrt(1.0 / 12.0), 0.15 * kd * std::sqrt(1.0 / 12.0));
    EXPECT_LT(rmseDenoised, rmseNoisy / 3) << "surface " << k;
    std::cout << "surface " << k << ": mean " << noisy << " -> " << denoised << ", RMSE "
              << rmseNoisy << " -> " << rmseDenoised << " (" << n << " px)\n";
  }
}

TEST(Denoise, IsDeterministic) {
  const Render a = render(twoSpheres("[0.9, 0.4]", "paper", 4, ""));
  const Render b = render(twoSpheres("[0.9, 0.4]", "paper", 4, ""));
  ASSERT_EQ(a.denoised.rgba, b.denoised.rgba);
}

TEST(Denoise, PassesPublishTheVarianceOfTheirOwnSamples) {
  // The paper's diffuse in the furnace: each term k_d·2cosθ has variance k_d²/3, so a pixel of
  // N samples has the variance of its mean k_d²/(3N), and the per-pixel estimate s²/N is
  // unbiased for it. One s² has the relative standard deviation sqrt((κ − (N−3)/(N−1))/N)
  // with κ = 1.8 the kurtosis of U(0, 1); over M independent pixels that falls by sqrt(M), and
  // 4 of those is the tolerance (a variance left undivided by N, or by N−1 instead, fails).
  const int N = 16;
  const Render r = render(twoSpheres("[1, 0.5]", "paper", N, ""));
  for (int k = 0; k < 2; ++k) {
    const double kd = k == 0 ? 1.0 : 0.5;
    int n = 0;
    const double v = surfaceMean(r.variance, r.position, k, &n);
    const double expected = kd * kd / (3.0 * N);
    const double rel = 4 * std::sqrt((1.8 - double(N - 3) / (N - 1)) / N) / std::sqrt(double(n));
    EXPECT_NEAR(v, expected, rel * expected) << "surface " << k << " over " << n << " px";
    EXPECT_EQ(r.variance.at(40, 32)[3], 1.0f) << "one frame of history";
  }
}

TEST(Denoise, AtRunTimeALayerOfAnotherSizeOrFirstHitIsAClearError) {
  // A Composite of two layers as the layer: the validation's walk up single links stops at
  // its list, so the run checks what the images carry — their size, and the G-buffer they
  // were rendered from.
  auto run = [](const std::string& cam2, const std::string& denoise) {
    test::TempDir dir;
    Executor exec(test::gpu(), builtinRegistry());
    exec.setGraph(test::graphFromText(
        "strata: 1\nname: t\nnodes:\n"
        "  vol: {type: Volume, procedural: sphere, dims: [16, 16, 16]}\n"
        "  sky: {type: Environment, kind: uniform}\n"
        "  cam: {type: Camera, width: 16, height: 16}\n"
        "  cam2: {type: Camera, " +
            cam2 +
            "}\n"
            "  surf: {type: Surfaces, iso: [0.5]}\n"
            "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
            "  hit2: {type: FirstHit, volume: vol, camera: cam2, surfaces: surf}\n"
            "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 1}\n"
            "  both: {type: Composite, layers: [beauty.diffuse, beauty.specular]}\n" +
            denoise + "  out: {type: Output, image: dn, path: o.exr}\n",
        dir.path().string()));
    RunSettings rs;
    rs.outputDir = dir.path().string();
    try {
      exec.run(rs);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string size =
      run("width: 32, height: 24", "  dn: {type: Denoise, layer: both, hit: hit2}\n");
  EXPECT_NE(size.find("node 'dn': layer 'both.image' is 16x16 but the hit bundle is 32x24"),
            std::string::npos)
      << size;
  // The same size, but a layer (a Denoise of the stack, which says which G-buffer guided it)
  // from the other FirstHit.
  const std::string other = run("width: 16, height: 16",
                                "  first: {type: Denoise, layer: both, hit: hit}\n"
                                "  dn: {type: Denoise, layer: first, hit: hit2}\n");
  EXPECT_NE(other.find("node 'dn': layer 'first.image' was rendered from another FirstHit than "
                       "the hit bundle"),
            std::string::npos)
      << other;
}

TEST(Denoise, TheExrCarriesNoisyDenoisedAndVarianceSideBySideWithTheSettings) {
  test::TempDir dir;
  writeTwoSpheres(dir.file("two.raw"));
  std::string yaml = twoSpheres("[0.9, 0.4]", "paper", 4, ", iterations: 3, firefly: 6");
  yaml.replace(yaml.find("path: o.exr}"), 12,
               "path: o.exr, layers: [beauty.diffuse, {input: beauty.diffuse, name: noisy, "
               "variance: true}, {input: dn, variance: true}]}");
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  exec.run(rs);
  const io::Image exr = io::readImage(dir.file("o.exr"));
  for (const char* c : {"diffuse.R", "noisy.R", "noisy_var.R", "noisy_var.B", "dn.R", "dn_var.G"})
    EXPECT_GE(exr.channelIndex(c), 0) << c;
  EXPECT_EQ(exr.attributes.at("strata:dn.denoise"),
            "a-trous layer=beauty.diffuse iterations=3 sigma_luminance=8 sigma_normal=32 "
            "sigma_depth=1 firefly=6 variance=layer albedo=none");
  // The variance channels are the textures the images carry (float, not half).
  auto img = std::dynamic_pointer_cast<const ImageResource>(exec.output("beauty", "diffuse"));
  const test::Pixels v = test::readTexture(*img->variance);
  const int ch = exr.channelIndex("noisy_var.R");
  for (int y = 0; y < 64; y += 7)
    for (int x = 0; x < 128; x += 7) ASSERT_EQ(exr.at(x, y, ch), v.at(x, y)[0]);
}

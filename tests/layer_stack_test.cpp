// AmbientOcclusion, Scatter, FastScatter and accumulation on analytic scenes with closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "exec/accumulator.h"
#include "exec/executor.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

// The procedural sphere field is 1 − 2|x|: isovalue c is the sphere of radius (1 − c)/2.
struct Scene {
  test::TempDir dir;
  Executor exec{test::gpu(), builtinRegistry()};
  RunSettings rs;
  RunReport report;
  explicit Scene(const std::string& nodes,
                 const std::string& camera = "azimuth: 0, elevation: 0, distance: 1.6",
                 int size = 33) {
    const std::string yaml =
        "strata: 1\nname: s\nnodes:\n"
        "  vol: {type: Volume, procedural: sphere, dims: [96, 96, 96]}\n"
        "  cam: {type: Camera, width: " +
        std::to_string(size) + ", height: " + std::to_string(size) + ", " + camera + "}\n" + nodes;
    exec.setGraph(test::graphFromText(yaml, dir.path().string()));
    rs.outputDir = dir.path().string();
    report = exec.run(rs);
  }
  test::Pixels image(const std::string& node, const std::string& port) {
    return test::readBack(*exec.output(node, port));
  }
};

const char* kHitOneSurface =
    "  surf: {type: Surfaces, iso: [0.5]}\n"
    "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n";

}  // namespace

TEST(AmbientOcclusion, OutsideAConvexSphereIsExactlyOne) {
  Scene s(
      std::string(kHitOneSurface) +
      "  ao: {type: AmbientOcclusion, hit: hit, rays: 64, steps: 20, step_length: 2}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n  comp: {type: Composite, layers: [ao]}\n");
  const auto ao = s.image("ao", "ao");
  int hits = 0;
  for (size_t i = 0; i < ao.rgba.size(); i += 4)
    if (ao.rgba[i + 3] > 0) {
      ++hits;
      ASSERT_EQ(ao.rgba[i], 1.0f);
    }
  EXPECT_GT(hits, 100);
}

TEST(AmbientOcclusion, InsideAClosedSphereIsZero) {
  // The camera sits inside the sphere: every first hit is the inner wall, and every ray over
  // its hemisphere crosses the sphere again within 20 × 4 voxels (the diameter is 48 voxels).
  Scene s(std::string(kHitOneSurface) +
              "  ao: {type: AmbientOcclusion, hit: hit, rays: 64, steps: 20, step_length: 4}\n"
              "  out: {type: Output, image: comp, path: o.exr}\n  comp: {type: Composite, layers: "
              "[ao]}\n",
          "azimuth: 10, elevation: 5, distance: 0.01, fov: 90");
  const auto ao = s.image("ao", "ao");
  int hits = 0;
  for (size_t i = 0; i < ao.rgba.size(); i += 4) {
    ASSERT_GT(ao.rgba[i + 3], 0.0f);  // all directions meet the wall
    ++hits;
    ASSERT_EQ(ao.rgba[i], 0.0f);
  }
  EXPECT_EQ(hits, 33 * 33);
}

namespace {

// Nested spheres r1 = 0.35 (iso 0.3) and r2 = 0.15 (iso 0.7) in a medium of constant opacity a
// per voxel. A straight, unspread lobe (q huge ⇒ α = 0) from the centre pixel travels radially:
// its attenuation to the inner sphere is exp(−σ (r1 − r2)), σ = −ln(1 − a) / voxel.
std::string nested(double opacity, const std::string& pass, const std::string& env) {
  const std::string a = std::to_string(opacity);
  return "  surf: {type: Surfaces, iso: [0.3, 0.7], kt: 1, kd: [1, 1], q: 1e6}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  tf: {type: TransferFunction, opacity: [[0, " +
         a + "], [1, " + a +
         "]]}\n"
         "  sky: {type: Environment, " +
         env +
         "}\n"
         "  sc: {type: " +
         pass +
         ", hit: hit, environment: sky, transfer: tf, step: 0.25}\n"
         "  comp: {type: Composite, layers: [sc]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

}  // namespace

TEST(Scatter, AttenuationThroughNestedSpheresIsExpMinusSigmaD) {
  for (double a : {0.01, 0.05, 0.2}) {
    Scene s(nested(a, "FastScatter", "kind: uniform"));
    const auto att = s.image("sc", "attenuation");
    const auto fast = s.image("sc", "scatter");
    const double voxel = 1.0 / 96, sigma = -std::log(1 - a) / voxel, d = 0.35 - 0.15;
    const double expect = std::exp(-sigma * d);
    const float* c = att.at(16, 16);
    EXPECT_NEAR(c[0], expect, 0.01 * expect + 1e-6) << "a = " << a;
    // FastScatter squares it: kt · kd · L · T².
    EXPECT_NEAR(fast.at(16, 16)[0], expect * expect, 0.02 * expect * expect + 1e-6) << "a = " << a;
  }
}

TEST(Scatter, FastEqualsFullWhereItsAssumptionHoldsExactly) {
  // No attenuation and a uniform environment: the way out sees what the way in saw (T = 1 both
  // ways), so FastScatter's shortcut is exact: both are kt · kd · L = 1 on every hit.
  Scene fast(nested(0.0, "FastScatter", "kind: uniform"));
  Scene full(nested(0.0, "Scatter", "kind: uniform"));
  const auto f = fast.image("sc", "scatter");
  const auto g = full.image("sc", "scatter");
  int n = 0;
  for (size_t i = 0; i < f.rgba.size(); i += 4)
    if (f.rgba[i + 3] > 0 && g.rgba[i] > 0) {
      ++n;
      EXPECT_NEAR(f.rgba[i], 1.0, 1e-5);
      // Scatter's secondary estimate is 2/N Σ cos: its noise is sqrt(1/(3N)) per primary.
      EXPECT_NEAR(g.rgba[i], 1.0, 4.6 * std::sqrt(1.0 / (3.0 * 4 * 4)));
    }
  EXPECT_GT(n, 200);
}

TEST(Scatter, MissParameterDecidesRaysThatNeverMeetTheSecondSurface) {
  // Only one surface is hit by the edge rays: aim past the inner sphere.
  const std::string env = "kind: uniform, color: 1";
  Scene a(
      nested(0.0, "Scatter", env)
          .replace(nested(0.0, "Scatter", env).find("step: 0.25"), 10, "step: 0.25, miss: none"));
  Scene b(nested(0.0, "Scatter", env));
  const auto none = a.image("sc", "scatter");
  const auto envImg = b.image("sc", "scatter");
  // A pixel near the rim of the outer sphere: its straight ray misses the inner sphere.
  int rim = 0;
  for (int x = 0; x < 33; ++x) {
    const float* p = none.at(x, 16);
    const float* q = envImg.at(x, 16);
    if (p[3] > 0 && std::fabs(x - 16) > 9) {
      ++rim;
      EXPECT_EQ(p[0], 0.0f);
      EXPECT_NEAR(q[0], 1.0, 1e-5);  // the environment, unattenuated
    }
  }
  EXPECT_GT(rim, 0);
}

TEST(Accumulation, FramesAverageAndResetWhenUpstreamChanges) {
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  Graph g = test::graphFromText(
      "strata: 1\nname: acc\nnodes:\n"
      "  vol: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
      "  cam: {type: Camera, width: 48, height: 48, distance: 1.6}\n"
      "  sky: {type: Environment, kind: uniform}\n"
      "  surf: {type: Surfaces, iso: [0.5], kd: 1, ks: 0}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 1, "
      "specular_samples: 1}\n"
      "  comp: {type: Composite, layers: [beauty.diffuse]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n",
      dir.path().string());
  exec.setGraph(g);
  RunSettings rs;
  rs.outputDir = dir.path().string();
  double spread1 = 0, spread64 = 0;
  int hits = 0;
  for (int f = 0; f < 64; ++f) {
    rs.frame = f;
    exec.run(rs);
    const auto d = test::readBack(*exec.output("beauty", "diffuse"));
    double s = 0;
    int n = 0;
    for (size_t i = 0; i < d.rgba.size(); i += 4)
      if (d.rgba[i + 3] > 0) {
        s += (d.rgba[i] - 1) * (d.rgba[i] - 1);
        ++n;
      }
    if (f == 0) spread1 = std::sqrt(s / n);
    if (f == 63) spread64 = std::sqrt(s / n);
    hits = n;
  }
  EXPECT_EQ(exec.frames("beauty"), 64);
  EXPECT_EQ(exec.executions("hit"), 1);  // deterministic passes do not re-run per frame
  // 64 frames: an eighth of the noise. Each spread is a standard deviation over the ~600 hit
  // pixels: one sample's estimate 2 cos θ is uniform (kurtosis 1.8), so its spread has a
  // relative error sqrt(0.8/n)/2; 64 frames' is near normal, sqrt(1/(2n)). Their ratio: about
  // 3.5% at n = 600; the bound is 4.5 of those.
  ASSERT_GT(hits, 500);
  const double relErr = std::sqrt(0.8 / hits / 4 + 0.5 / hits);
  EXPECT_NEAR(spread1 / spread64, 8.0, 4.5 * relErr * 8.0);
  // An upstream edit starts the estimate over.
  g.find("surf")->setParam("kd", 0.5);
  exec.setGraph(g);
  rs.frame = 64;
  exec.run(rs);
  EXPECT_EQ(exec.frames("beauty"), 1);
}

TEST(Accumulation, PrecisionHoldsAtAHundredThousandFrames) {
  GpuServices& gpu = test::gpu();
  auto frame = gl::Texture::create2D(GL_RGBA32F, 4, 4);
  // 0.1 is not representable: a plain float sum drifts by ~1e-3 relative at 1e5 terms.
  const std::vector<float> v(16 * 4, 0.1f);
  glTextureSubImage2D(frame.id(), 0, 0, 0, 4, 4, GL_RGBA, GL_FLOAT, v.data());
  Accumulator acc;
  std::shared_ptr<gl::Texture> mean;
  const int N = 100000;
  for (int i = 0; i < N; ++i) mean = acc.add(gpu, frame, i == 0, "test");
  EXPECT_EQ(acc.frames(), N);
  const auto px = test::readTexture(*mean);
  for (float x : px.rgba) EXPECT_NEAR(x, 0.1f, 1e-7f);
}

TEST(Shade, HeadlightPhongOnTheSphereMatchesItsFormula) {
  // Facing the camera the normal is the view direction: n·l = 1 and r·v = 1, so the centre is
  // albedo · (ambient + diffuse) + specular; towards the rim n·l falls and so does the shade.
  Scene s(
      "  surf: {type: Surfaces, iso: [0.5], color: [[0.5, 0.25, 1]]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  shade: {type: Shade, hit: hit, ambient: 0.1, diffuse: 0.6, specular: 0.25, "
      "shininess: 20}\n"
      "  out: {type: Output, image: shade, path: o.exr}\n");
  const auto img = s.image("shade", "image");
  const float* c = img.at(16, 16);
  EXPECT_NEAR(c[0], 0.5f * 0.7f + 0.25f, 2e-3f);
  EXPECT_NEAR(c[1], 0.25f * 0.7f + 0.25f, 2e-3f);
  EXPECT_NEAR(c[2], 1.0f * 0.7f + 0.25f, 2e-3f);
  EXPECT_EQ(c[3], 1.0f);
  // Half way to the rim (the sphere's radius is about 10 px here) it is darker, and a miss is
  // transparent black.
  EXPECT_LT(img.at(21, 16)[2], c[2] - 0.05f);
  const float* miss = img.at(0, 0);
  EXPECT_EQ(miss[0] + miss[1] + miss[2] + miss[3], 0.0f);
  for (float v : img.rgba) ASSERT_TRUE(std::isfinite(v));
}

TEST(AmbientOcclusion, EmptySpaceSkippingChangesNothingButTheSampleCount) {
  // Two nested spheres with fine steps, so whole bricks lie between the surfaces and outside.
  // Bit for bit: llvmpipe evaluates both variants' shared arithmetic identically; a GPU
  // compiler may contract or reorder it differently per variant, so elsewhere compare within
  // a rounding error.
  const std::string nodes =
      "  surf: {type: Surfaces, iso: [0.3, 0.7]}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
      "  ao: {type: AmbientOcclusion, hit: hit, rays: 16, steps: 120, step_length: 0.5, "
      "skip_empty: SKIP}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n  comp: {type: Composite, layers: [ao]}\n";
  auto with = [&](const char* skip) {
    std::string n = nodes;
    n.replace(n.find("SKIP"), 4, skip);
    return n;
  };
  Scene on(with("true")), off(with("false"));
  const auto a = on.image("ao", "ao"), b = off.image("ao", "ao");
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  for (size_t i = 0; i < a.rgba.size(); ++i) ASSERT_EQ(a.rgba[i], b.rgba[i]) << i;
  const int64_t skipped = on.report.samples.at("ao.volume_samples_per_ray");
  const int64_t plain = off.report.samples.at("ao.volume_samples_per_ray");
  EXPECT_LT(skipped, plain * 3 / 4) << skipped << " vs " << plain;
}

TEST(AmbientOcclusion, EveryRandomSourceKeepsTheClosedForms) {
  // Outside a convex sphere nothing blocks (AO = 1); the random source cannot change that, and
  // its estimate of a partly open hemisphere stays in [0, 1].
  for (const char* random : {"paper", "independent", "r2"}) {
    Scene s(std::string(kHitOneSurface) +
            "  ao: {type: AmbientOcclusion, hit: hit, rays: 16, steps: 20, step_length: 2, "
            "random: " +
            random +
            "}\n"
            "  out: {type: Output, image: comp, path: o.exr}\n  comp: {type: Composite, layers: "
            "[ao]}\n");
    const auto ao = s.image("ao", "ao");
    for (size_t i = 0; i < ao.rgba.size(); i += 4)
      if (ao.rgba[i + 3] > 0) {
        ASSERT_EQ(ao.rgba[i], 1.0f) << random;
      }
  }
}

// The light cache: against brute force on an analytic scene within a bound derived from its
// resolution; kept by the executor across orbits, gains and frames (counted); clear errors for a
// cache of another scene and for resolutions out of range; its settings in the EXR header.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>

#include "exec/executor.h"
#include "graph/compiler.h"
#include "graph/graph_yaml.h"
#include "io/image_io.h"
#include "light_cache.h"
#include "nodes.h"
#include "reference/cpu_reference.h"
#include "spherical_harmonics.h"
#include "support/test_support.h"

using namespace strata;
namespace sh = strata::nodes::sh;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A ball of constant extinction σ (normalized value ≥ 0.2 of the procedural sphere: radius R) in
// clear air under the gradient sky; the first surface (raw iso 0.7, r = 0.15) lies inside it,
// deep enough that every grid point around it is inside the ball too, where c_lm is smooth.
// Transmission with the cache reads, at the first hit p1 and the lobe axis a = −v,
//   k_t Σ_l Λ_l(q) c_lm(p1) Y_lm(a),  c_lm(x) = ∫ L(ω) T(x, ω) Y_lm(ω) dω,
// and T(x, ω) = exp(−σ · chord) has a closed form, so the test integrates c_lm itself.
constexpr int kDims = 64, kSize = 24;
constexpr double kOpacity = 0.03, kQ = 4;

std::string ballScene(int resolution, int directions, const std::string& cacheExtra = "") {
  return "strata: 1\nname: ball\nnodes:\n"
         "  vol: {type: Volume, procedural: sphere, dims: [64, 64, 64]}\n"
         "  cam: {type: Camera, width: 24, height: 24, azimuth: 40, elevation: 20, distance: "
         "1.1, fov: 30}\n"
         "  sky: {type: Environment, kind: gradient}\n"
         "  tf: {type: TransferFunction, opacity: [[0, 0], [0.2, 0], [0.2, 0.03], [1, 0.03]], "
         "resolution: 4096}\n"
         "  surf: {type: Surfaces, iso: [0.7], kt: 1, q: 4}\n"
         "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
         "  cache: {type: LightCache, volume: vol, transfer: tf, environment: sky, resolution: " +
         std::to_string(resolution) + ", directions: " + std::to_string(directions) +
         ", step: 0.25" + cacheExtra +
         "}\n"
         "  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf, light_cache: "
         "cache}\n"
         "  comp: {type: Composite, layers: [glow]}\n"
         "  out: {type: Output, image: comp, path: o.exr}\n";
}

struct Ball {
  double radius, sigma;
  reference::Gradient sky;
  double chord(const glm::dvec3& x, const glm::dvec3& w) const {  // inside the ball
    const double b = glm::dot(x, w), c = glm::dot(x, x) - radius * radius;
    return -b + std::sqrt(std::max(0.0, b * b - c));
  }
  // c_lm(x) by a fine lat-long quadrature (every band: RGB in xyz).
  sh::Coeffs coeffs(const glm::dvec3& x, int h = 128) const {
    sh::Coeffs c{};
    const int w = 2 * h;
    for (int j = 0; j < h; ++j) {
      const double omega = sh::latLongSolidAngle(j, w, h);
      for (int i = 0; i < w; ++i) {
        const glm::dvec3 d = sh::latLongDirection(i, j, w, h);
        const glm::dvec3 f = sky(d) * std::exp(-sigma * chord(x, d)) * omega;
        const auto y = sh::basis(d);
        for (int k = 0; k < sh::kCoeffs; ++k) c[k] += f * y[k];
      }
    }
    return c;
  }
  // The same by the cache's own quadrature: n Fibonacci directions of weight 4π/n.
  sh::Coeffs fibonacci(const glm::dvec3& x, int n) const {
    sh::Coeffs c{};
    for (int j = 0; j < n; ++j) {
      const double z = 1 - (2.0 * j + 1) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
      const double phi = j * 2.39996322972865;
      const glm::dvec3 d(r * std::cos(phi), r * std::sin(phi), z);
      const glm::dvec3 f = sky(d) * std::exp(-sigma * chord(x, d)) * (4 * kPi / n);
      const auto y = sh::basis(d);
      for (int k = 0; k < sh::kCoeffs; ++k) c[k] += f * y[k];
    }
    return c;
  }
  double transmission(const glm::dvec3& x, const glm::dvec3& a, int h = 128) const {
    return sh::convolve(coeffs(x, h), a, sh::phongBands(kQ)).x;
  }
};

struct Errors {
  double worst = 0, worstBound = 0, meanAbs = 0;
  int pixels = 0, overBound = 0;
};

// Renders the scene and compares every hit pixel with the brute force: the bound is the
// trilinear interpolation error (h²/8 Σ_a max|∂²f/∂x_a²|, the second derivatives by central
// differences of the brute force at the pixel's point, doubled for their variation across the
// cell), the cache's quadrature error (its Fibonacci set against the fine quadrature, at the
// point), and the march's: one trapezoid step across the ball's edge and the edge's position
// (the lookup table's 1/4096 in value and the trilinear field), σ · (step/2 + ½ voxel) · f.
Errors compare(int resolution, int directions) {
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(ballScene(resolution, directions), dir.path().string()));
  RunSettings rs;
  rs.outputDir = dir.path().string();
  exec.run(rs);
  const auto img = test::readBack(*exec.output("glow", "transmission"));
  auto hit = std::dynamic_pointer_cast<const HitResource>(exec.output("hit", "hit"));
  auto cache =
      std::dynamic_pointer_cast<const nodes::LightCacheResource>(exec.output("cache", "cache"));
  const auto pos = test::readTexture(*hit->position);
  reference::SphereVolume vol(kDims);
  Ball ball;
  ball.radius = (1 - 0.2 * 1 / vol.normalizeRaw(1.0)) / 2;  // normalized 0.2 = raw 0.2 · max
  const double voxel = 1.0 / kDims;
  ball.sigma = -std::log(1 - kOpacity) / voxel;
  const glm::dvec3 h = glm::dvec3(1.0) / glm::dvec3(cache->dims - 1);  // box side 1
  const double step = 0.25 * voxel;
  Errors e;
  for (int i = 0; i < kSize * kSize; ++i) {
    if (pos.rgba[4 * i + 3] < 0) continue;
    const glm::dvec3 p(pos.rgba[4 * i], pos.rgba[4 * i + 1], pos.rgba[4 * i + 2]);
    const glm::dvec3 a = glm::normalize(p - glm::dvec3(hit->camera->position));
    const double f = ball.transmission(p, a);
    double interp = 0;
    for (int ax = 0; ax < 3; ++ax) {
      glm::dvec3 o(0);
      o[ax] = h[ax];
      const double f2 = (ball.transmission(p + o, a, 48) - 2 * ball.transmission(p, a, 48) +
                         ball.transmission(p - o, a, 48)) /
                        (h[ax] * h[ax]);
      interp += h[ax] * h[ax] / 8 * 2 * std::fabs(f2);
    }
    const double quad =
        std::fabs(sh::convolve(ball.fibonacci(p, directions), a, sh::phongBands(kQ)).x - f);
    const double march = ball.sigma * (step / 2 + voxel / 2) * f;
    const double bound = interp + quad + march + 1e-4;
    const double err = std::fabs(img.rgba[4 * i] - f);
    e.worst = std::max(e.worst, err);
    e.worstBound = std::max(e.worstBound, bound);
    e.meanAbs += err;
    ++e.pixels;
    if (err > bound) ++e.overBound;
  }
  e.meanAbs /= std::max(1, e.pixels);
  std::cout << "cache resolution " << resolution << " (" << cache->dims.x << "^3), " << directions
            << " directions: " << e.pixels << " pixels, worst error " << e.worst << ", mean error "
            << e.meanAbs << ", largest bound " << e.worstBound << ", " << e.overBound
            << " over their bound\n";
  return e;
}

}  // namespace

TEST(LightCache, AgreesWithBruteForceWithinTheBoundItsResolutionGives) {
  const Errors coarse = compare(9, 128);
  const Errors fine = compare(17, 128);
  EXPECT_GT(coarse.pixels, 80);
  EXPECT_EQ(coarse.overBound, 0);
  EXPECT_EQ(fine.overBound, 0);
  // Trilinear interpolation: half the cell, about a quarter of the error (a grid off by half a
  // cell, an error of order h, would only halve it).
  EXPECT_LT(fine.meanAbs, 0.45 * coarse.meanAbs);
}

namespace {

const char* kCachedStack =
    "strata: 1\nname: cached\nnodes:\n"
    "  vol: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
    "  cam: {type: Camera, width: 16, height: 16, azimuth: 30, elevation: 10, distance: 1.4}\n"
    "  sky: {type: Environment, kind: gradient}\n"
    "  tf: {type: TransferFunction, opacity: [[0, 0], [0.2, 0], [0.3, 0.05], [1, 0.05]]}\n"
    "  surf: {type: Surfaces, iso: [0.3, 0.6]}\n"
    "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
    "  cache: {type: LightCache, volume: vol, transfer: tf, environment: sky, resolution: 6, "
    "directions: 32}\n"
    "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf, light_cache: cache, "
    "primary: 2, sampler: mis}\n"
    "  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf, light_cache: cache}\n"
    "  comp: {type: Composite, layers: [sc, {input: glow, gain: 0.5}]}\n"
    "  out: {type: Output, image: comp, path: o.exr}\n";

}  // namespace

TEST(LightCache, ExecutorKeepsItAcrossOrbitsGainsAndFrames) {
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  Graph g = test::graphFromText(kCachedStack, dir.path().string());
  RunSettings rs;
  rs.outputDir = dir.path().string();
  auto run = [&](const Graph& graph) {
    exec.setGraph(graph);
    exec.run(rs);
  };
  run(g);
  EXPECT_EQ(exec.executions("cache"), 1);
  for (int k = 1; k <= 3; ++k) {  // an orbit: the camera and what it reaches re-run
    g.find("cam")->setParam("azimuth", 30.0 + 10 * k);
    run(g);
  }
  EXPECT_EQ(exec.executions("hit"), 4);
  EXPECT_EQ(exec.executions("sc"), 4);
  EXPECT_EQ(exec.executions("cache"), 1);
  g.find("comp")->inputRef("layers").links[1].attrs[0].value = 0.9;
  run(g);  // a gain
  EXPECT_EQ(exec.executions("cache"), 1);
  EXPECT_EQ(exec.executions("sc"), 4);
  for (int f = 1; f <= 2; ++f) {  // progressive frames add samples, the cache stays
    rs.frame = f;
    run(g);
  }
  EXPECT_EQ(exec.executions("sc"), 6);
  EXPECT_EQ(exec.frames("sc"), 3);
  EXPECT_EQ(exec.executions("cache"), 1);
  // What it depends on does rebuild it: the transfer function, the environment.
  g.find("tf")->setParam("reference_step", 2.0);
  run(g);
  EXPECT_EQ(exec.executions("cache"), 2);
  g.find("sky")->setParam("intensity", 2.0);
  run(g);
  EXPECT_EQ(exec.executions("cache"), 3);
}

// Skipping in the cache's own marches: the same samples where they matter (FirstHit's integer
// step grid), so the cache and what reads it are the same bit for bit. The ball of extinction
// sits in clear air, so every grid point's rays cross empty bricks to skip. (llvmpipe
// guarantees the identical arithmetic; a GPU compiler may fuse differently.)
TEST(LightCache, SkippingGivesTheSameCacheBitForBit) {
  test::Pixels images[2];
  int64_t samplesPerRay[2] = {0, 0};
  for (int skip = 0; skip < 2; ++skip) {
    test::TempDir dir;
    Executor exec(test::gpu(), builtinRegistry());
    exec.setGraph(test::graphFromText(
        ballScene(9, 64, std::string(", skip_empty: ") + (skip ? "true" : "false")),
        dir.path().string()));
    RunSettings rs;
    rs.graphDir = rs.outputDir = dir.path().string();
    const RunReport report = exec.run(rs);
    samplesPerRay[skip] = report.samples.at("cache.volume_samples_per_ray");
    images[skip] = test::readBack(*exec.output("glow", "transmission"));
  }
  // It must skip, or the comparison says nothing: fewer volume samples per ray.
  EXPECT_LT(samplesPerRay[1], samplesPerRay[0]);
  ASSERT_EQ(images[0].rgba.size(), images[1].rgba.size());
  double sum = 0;
  for (float v : images[0].rgba) sum += v;
  EXPECT_GT(sum, 0.0);  // light arrives: the comparison is not of two black images
  EXPECT_EQ(std::memcmp(images[0].rgba.data(), images[1].rgba.data(),
                        images[0].rgba.size() * sizeof(float)),
            0);
}

TEST(LightCache, EverySettingIsInTheExrHeader) {
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  exec.setGraph(test::graphFromText(kCachedStack, dir.path().string()));
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  exec.run(rs);
  const io::Image exr = io::readImage(dir.file("o.exr"));
  const std::string samples = exr.attributes.at("strata:samples");
  for (const char* k :
       {"cache.resolution=6", "cache.directions=32", "cache.step_millivoxels=2000",
        "cache.skip_empty=0", "sc.sampler.mis=1", "sc.lobe.paper=1", "sc.light_cache=1",
        "sc.random.paper=1", "sc.primary=2", "glow.light_cache=1", "sc.skip_empty=0"})
    EXPECT_NE(samples.find(k), std::string::npos) << k << " in " << samples;
  // With the cache there are no secondary rays to count.
  EXPECT_EQ(samples.find("sc.secondary="), std::string::npos) << samples;
}

namespace {

std::string compileErrors(const std::string& yaml) {
  Diagnostics diags;
  Graph g = parseGraph(yaml, "bad.yaml", builtinRegistry(), diags);
  if (diags.ok()) compileGraph(g, builtinRegistry(), diags);
  return diags.ok() ? "" : diags.str();
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST(LightCache, ACacheOfAnotherSceneIsAClearErrorNamingTheNode) {
  ASSERT_EQ(compileErrors(kCachedStack), "");
  const std::string base = kCachedStack;
  const struct {
    std::string extraNode, from, to, expect;
  } cases[] = {
      {"  vol2: {type: Volume, procedural: sphere, dims: [16, 16, 16]}\n",
       "cache: {type: LightCache, volume: vol,", "cache: {type: LightCache, volume: vol2,",
       "light cache 'cache' was built from volume 'vol2', but this pass reads volume 'vol' "
       "(through 'hit')"},
      {"  tf2: {type: TransferFunction}\n", "volume: vol, transfer: tf, environment: sky, res",
       "volume: vol, transfer: tf2, environment: sky, res",
       "light cache 'cache' was built from transfer function 'tf2', but this pass reads "
       "transfer function 'tf'"},
      {"  sky2: {type: Environment, kind: uniform}\n", "transfer: tf, environment: sky, res",
       "transfer: tf, environment: sky2, res",
       "light cache 'cache' was built from environment 'sky2', but this pass reads environment "
       "'sky'"},
  };
  for (const auto& c : cases) {
    const std::string yaml = replaced(base, c.from, c.to) + c.extraNode;
    const std::string err = compileErrors(yaml);
    EXPECT_NE(err.find(c.expect), std::string::npos) << err;
    // Both passes that read the cache are named.
    EXPECT_NE(err.find("node 'sc'"), std::string::npos) << err;
    EXPECT_NE(err.find("node 'glow'"), std::string::npos) << err;
  }
}

TEST(LightCache, ResolutionsOutsideTheDeclaredRangeAreClearErrors) {
  for (const char* bad : {"resolution: 1", "resolution: 65", "directions: 8", "step: 0.1"}) {
    const std::string key = std::string(bad).substr(0, std::string(bad).find(':'));
    const std::string yaml = replaced(
        kCachedStack,
        key == "step" ? "directions: 32}" : (key + ": " + (key == "resolution" ? "6" : "32")),
        key == "step" ? "directions: 32, step: 0.1}" : bad);
    const std::string err = compileErrors(yaml);
    EXPECT_NE(err.find("node 'cache'"), std::string::npos) << err;
    EXPECT_NE(err.find("parameter '" + key + "'"), std::string::npos) << err;
    EXPECT_NE(err.find("out of range"), std::string::npos) << err;
  }
  // The command line says the same and exits 1.
  test::TempDir dir;
  test::writeText(dir.file("g.yaml"), replaced(kCachedStack, "resolution: 6", "resolution: 100"));
  std::string out;
  EXPECT_EQ(test::runStrata("validate " + dir.file("g.yaml"), &out), 1);
  EXPECT_NE(out.find("node 'cache'"), std::string::npos) << out;
  EXPECT_NE(out.find("resolution"), std::string::npos) << out;
}

TEST(LightCache, TradeoffShowsTheCachedCurvesBesideTheTraced) {
  // bench --tradeoff --light-cache: every curve of a scattering pass gets a twin that reads a
  // LightCache built from the pass's own inputs, measured against the same traced reference.
  test::TempDir dir;
  const std::string graph = dir.file("s.yaml");
  test::writeText(graph, replaced(replaced(kCachedStack, ", light_cache: cache,", ","),
                                  ", light_cache: cache}", "}"));
  std::string out;
  ASSERT_EQ(
      test::runStrata("bench " + graph +
                          " --tradeoff --only glow --light-cache --max-count 2 --seeds 2 -o " +
                          dir.file("t"),
                      &out),
      0)
      << out;
  std::ifstream csv(dir.file("t/tradeoff.csv"));
  std::string line, all;
  int cached = 0, traced = 0;
  while (std::getline(csv, line)) {
    all += line + "\n";
    if (line.rfind("glow.transmission [light cache],", 0) == 0) ++cached;
    if (line.rfind("glow.transmission,", 0) == 0) ++traced;
  }
  EXPECT_EQ(cached, 2) << all;  // counts 1 and 2
  EXPECT_EQ(traced, 2) << all;
}

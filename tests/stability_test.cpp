// Numerical sanity at extreme parameters: every output stays finite, whatever the sliders say,
// and light still arrives where it must: under a sky that is bright in every direction every
// hit is lit and every pixel of the composite too, AO and attenuation stay fractions, light
// passes a transparent medium and none passes an opaque one. (Issue 5's grid: the sampling
// exponents and thresholds, refraction and total internal reflection, opacity 0 and 1, tiny
// and huge steps, 1×1 images, NaN and Inf in the volume and the environment.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "exec/executor.h"
#include "io/image_io.h"
#include "nodes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

// What a render of the whole stack shows: non-finite values in any layer; hits whose diffuse is
// not positive and composite pixels that are black (both only mean something under a sky
// bright everywhere); AO or attenuation outside [0, 1]; the largest transmission.
struct Grid {
  int nonFinite = 0, darkHits = 0, blackPixels = 0, hits = 0, notFractions = 0;
  double maxTransmission = 0;
};

Grid render(const std::string& volume, const std::string& surfaces, const std::string& env,
            const std::string& tf, const std::string& passes, int size, const test::TempDir& dir,
            int height = 0) {
  Executor exec(test::gpu(), builtinRegistry());
  const std::string yaml =
      "strata: 1\nname: grid\nnodes:\n"
      "  vol: {type: Volume, " +
      volume +
      "}\n"
      "  cam: {type: Camera, width: " +
      std::to_string(size) + ", height: " + std::to_string(height > 0 ? height : size) +
      ", azimuth: 25, elevation: 15, distance: 1.3}\n"
      "  sky: {type: Environment, " +
      env +
      "}\n"
      "  tf: {type: TransferFunction, " +
      tf +
      "}\n"
      "  surf: {type: Surfaces, " +
      surfaces +
      "}\n"
      "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n" +
      passes +
      "  comp: {type: Composite, background: environment, environment: sky, camera: cam, layers: "
      "[beauty.diffuse, beauty.specular, {input: ao, mode: multiply}, sc, fast, glow]}\n"
      "  out: {type: Output, image: comp, path: o.exr}\n";
  exec.setGraph(test::graphFromText(yaml, dir.path().string()));
  RunSettings rs;
  rs.graphDir = rs.outputDir = dir.path().string();
  exec.run(rs);
  Grid g;
  for (const auto& [node, port] :
       std::vector<std::pair<std::string, std::string>>{{"beauty", "diffuse"},
                                                        {"beauty", "specular"},
                                                        {"ao", "ao"},
                                                        {"sc", "scatter"},
                                                        {"sc", "attenuation"},
                                                        {"fast", "scatter"},
                                                        {"glow", "transmission"},
                                                        {"comp", "image"}}) {
    const auto px = test::readBack(*exec.output(node, port));
    for (float v : px.rgba) g.nonFinite += !std::isfinite(v);
    for (size_t i = 0; i < px.rgba.size(); i += 4) {
      const float* p = &px.rgba[i];
      const bool hit = p[3] > 0;
      if (node == "beauty" && port == "diffuse" && hit) {
        ++g.hits;
        g.darkHits += !(p[0] > 0 && p[1] > 0 && p[2] > 0);
      }
      if (node == "comp") g.blackPixels += !(p[0] + p[1] + p[2] > 0);
      if (node == "ao" || port == "attenuation")
        for (int c = 0; c < 3; ++c) g.notFractions += !(p[c] >= 0 && p[c] <= 1 + 1e-6f);
      if (node == "glow")
        for (int c = 0; c < 3; ++c) g.maxTransmission = std::max(g.maxTransmission, double(p[c]));
    }
  }
  return g;
}

// Finite everywhere, and (bright: under the gradient sky, positive in every direction) every
// hit lit and no black pixel.
void expectSane(const Grid& g, bool bright, const std::string& what) {
  EXPECT_EQ(g.nonFinite, 0) << what;
  EXPECT_EQ(g.notFractions, 0) << what;
  if (bright) {
    EXPECT_EQ(g.darkHits, 0) << what << " (" << g.hits << " hits)";
    EXPECT_EQ(g.blackPixels, 0) << what;
  }
}

int nonFinite(const std::string& volume, const std::string& surfaces, const std::string& env,
              const std::string& tf, const std::string& passes, int size, const test::TempDir& dir,
              int height = 0) {
  return render(volume, surfaces, env, tf, passes, size, dir, height).nonFinite;
}

std::string passes(const std::string& beauty = "", const std::string& scatter = "",
                   const std::string& ao = "") {
  return "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: 4, "
         "specular_samples: 4" +
         beauty +
         "}\n"
         "  ao: {type: AmbientOcclusion, hit: hit, rays: 4, steps: 4" +
         ao +
         "}\n"
         "  sc: {type: Scatter, hit: hit, environment: sky, transfer: tf, primary: 2, secondary: "
         "2" +
         scatter +
         "}\n"
         "  fast: {type: FastScatter, hit: hit, environment: sky, transfer: tf, primary: 2" +
         scatter +
         "}\n"
         "  glow: {type: Transmission, hit: hit, environment: sky, transfer: tf, primary: 2}\n";
}

const char* kSphere = "procedural: sphere, dims: [24, 24, 24]";
const char* kSky = "kind: gradient";
const char* kTf = "opacity: [[0, 0], [1, 0.05]]";

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

TEST(Stability, LobeExponentsAndThresholds) {
  test::TempDir dir;
  for (double s : {0.0, 1e-6, 1.0, 1e3, 1e6})
    for (double T : {0.0, 1e-12, 0.5, 1 - 1e-7, 1.0}) {
      const std::string surf =
          "iso: [0.3, 0.6], shininess: " + num(s) + ", q: " + num(s) + ", threshold: " + num(T);
      const Grid g = render(kSphere, surf, kSky, kTf, passes(), 8, dir);
      expectSane(g, true, "s " + num(s) + " T " + num(T));
      EXPECT_GT(g.hits, 10);
    }
}

TEST(Stability, LobeExponentsUnderEverySamplerAndRandomSource) {
  // 5 exponents × 3 thresholds × 3 estimators × 3 random sources, the whole stack each time,
  // under a procedural sky and under a map whose one bright texel is all its light.
  test::TempDir dir;
  io::Image spike;
  spike.width = 16;
  spike.height = 8;
  spike.channels = {"R", "G", "B"};
  spike.floatChannel = {true, true, true};
  spike.pixels.assign(16 * 8 * 3, 0.0f);
  for (int c = 0; c < 3; ++c) spike.pixels[(3 * 16 + 5) * 3 + c] = 1e6f;
  io::writeImage(dir.file("spike.exr"), spike);
  const std::string spikeSky = "path: " + dir.file("spike.exr");
  for (const std::string& sky : {std::string(kSky), spikeSky})
    for (const char* sampler : {"paper", "importance", "mis"})
      for (const char* random : {"paper", "independent", "r2"})
        for (double s : {0.0, 1e-6, 1.0, 1e3, 1e6})
          for (double T : {0.0, 0.5, 1.0}) {
            const std::string surf = "iso: [0.3, 0.6], shininess: " + num(s) + ", q: " + num(s) +
                                     ", threshold: " + num(T);
            const std::string beauty = std::string(", sampler: ") + sampler + ", random: " + random;
            const std::string others = std::string(", random: ") + random;
            expectSane(
                render(kSphere, surf, sky, kTf, passes(beauty, others, others), 8, dir),
                sky == kSky,
                std::string(sampler) + "/" + random + " s " + num(s) + " T " + num(T) + " " + sky);
          }
}

TEST(Stability, RefractionAndTotalInternalReflection) {
  test::TempDir dir;
  for (double ior : {1.0, 1.0001, 1.5, 3.0, 0.5, 0.01})
    expectSane(render(kSphere, "iso: [0.3, 0.6], ior: " + num(ior), kSky, kTf, passes(), 8, dir),
               true, "ior " + num(ior));
}

TEST(Stability, OpacityExtremesAndTransmittanceUnderflow) {
  test::TempDir dir;
  for (const char* tf : {"opacity: [[0, 0], [1, 0]]", "opacity: [[0, 1], [1, 1]]",
                         "opacity: [[0, 0.999999], [1, 0.999999]]",
                         "opacity: [[0, 1], [1, 1]], reference_step: 1e-6",
                         "opacity: [[0, 0.5], [1, 0.5]], reference_step: 1e6"}) {
    const Grid g = render(kSphere, "iso: [0.3, 0.6]", kSky, tf, passes(), 8, dir);
    expectSane(g, true, tf);
    const std::string t = tf;
    // A transparent medium lets the sky through; an opaque one (opacity 1 per voxel, or per
    // 1e-6 voxel) lets nothing through: exp(−13.8 per voxel) over the whole box is below 1e-30.
    if (t == "opacity: [[0, 0], [1, 0]]") {
      EXPECT_GT(g.maxTransmission, 0.1) << tf;
    }
    if (t.find("[0, 1], [1, 1]") != std::string::npos) {
      EXPECT_LT(g.maxTransmission, 1e-4) << tf;
    }
  }
}

TEST(Stability, StepsTinyAndHugeAndOneByOneImages) {
  test::TempDir dir;
  expectSane(render(kSphere, "iso: [0.3, 0.6]", kSky, kTf,
                    passes("", ", step: 0.01", ", step_length: 0.001"), 4, dir),
             true, "tiny steps");
  expectSane(render(kSphere, "iso: [0.3, 0.6]", kSky, kTf,
                    passes("", ", step: 64", ", step_length: 10000"), 8, dir),
             true, "huge steps");
  const Grid one = render(kSphere, "iso: [0.3, 0.6]", kSky, kTf, passes(), 1, dir);
  expectSane(one, true, "1x1");
  EXPECT_EQ(one.hits, 1);  // the one pixel looks at the sphere
}

TEST(Stability, IsovaluesAtTheDataRangeEndsAndPlateaus) {
  test::TempDir dir;
  // Isovalues at the ends of the data range (normalized 0 and 1), a repeated isovalue, and a
  // constant volume whose gradient is zero everywhere.
  for (const char* surf :
       {"iso: [0, 0.5], units: normalized", "iso: [1, 0.5], units: normalized", "iso: [0.5, 0.5]"})
    expectSane(render(kSphere, surf, kSky, kTf, passes(), 8, dir), true, surf);
  std::vector<float> flat(8 * 8 * 8, 3.0f);
  std::ofstream(dir.file("flat.raw"), std::ios::binary)
      .write(reinterpret_cast<char*>(flat.data()), flat.size() * 4);
  EXPECT_EQ(nonFinite("path: flat.raw, dims: [8, 8, 8], voxel: float32", "iso: [3, 3]", kSky, kTf,
                      passes(), 8, dir),
            0);
}

TEST(Stability, NanAndInfInTheVolumeAndTheEnvironment) {
  test::TempDir dir;
  std::vector<float> v(16 * 16 * 16);
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const float r =
            std::sqrt(float((x - 7.5) * (x - 7.5) + (y - 7.5) * (y - 7.5) + (z - 7.5) * (z - 7.5)));
        float f = 10 - r;
        if ((x + y + z) % 7 == 0) f = std::nanf("");
        if ((x * y + z) % 11 == 0) f = (x % 2) ? INFINITY : -INFINITY;
        v[(z * 16 + y) * 16 + x] = f;
      }
  std::ofstream(dir.file("nan.raw"), std::ios::binary)
      .write(reinterpret_cast<char*>(v.data()), v.size() * 4);
  io::Image env;
  env.width = 16;
  env.height = 8;
  env.channels = {"R", "G", "B"};
  env.pixels.assign(16 * 8 * 3, 1.0f);
  env.pixels[5] = std::nanf("");
  env.pixels[40] = INFINITY;
  env.pixels[41] = -INFINITY;
  env.floatChannel = {true, true, true};
  io::writeImage(dir.file("nan.exr"), env);
  EXPECT_EQ(nonFinite("path: nan.raw, dims: [16, 16, 16], voxel: float32", "iso: [4, 7]",
                      "path: nan.exr", kTf, passes(), 8, dir),
            0);
}

TEST(Stability, FourThousandPixelWideImages) {
  test::TempDir dir;
  // The whole stack on a 4096 × 2 image: dispatch sizes, texture widths and index math.
  const Grid g = render(kSphere, "iso: [0.3, 0.6]", kSky, kTf, passes(), 4096, dir, 2);
  expectSane(g, true, "4096 x 2");
  EXPECT_GT(g.hits, 0);
}

TEST(Stability, AMillionSamplesPerPixelStayFiniteAndOnTheFurnace) {
  // One pixel looking at the sphere's centre, 65536 diffuse samples × 16 progressive frames
  // = 1,048,576; a uniform sky of radiance 1 and kd 1, so the estimate must be 1 within its
  // noise (σ = sqrt(1/(3N)) ≈ 0.0006 for the paper's estimator) — for every random source.
  for (const char* random : {"paper", "independent", "r2"}) {
    test::TempDir dir;
    Executor exec(test::gpu(), builtinRegistry());
    exec.setGraph(test::graphFromText(
        std::string("strata: 1\nname: m\nnodes:\n"
                    "  vol: {type: Volume, procedural: sphere, dims: [32, 32, 32]}\n"
                    "  cam: {type: Camera, width: 1, height: 1, distance: 1.5}\n"
                    "  sky: {type: Environment, kind: uniform, color: 1}\n"
                    "  surf: {type: Surfaces, iso: [0.5], kd: 1, ks: 0}\n"
                    "  hit: {type: FirstHit, volume: vol, camera: cam, surfaces: surf}\n"
                    "  beauty: {type: IsoBeauty, hit: hit, environment: sky, diffuse_samples: "
                    "65536, specular_samples: 1, random: ") +
            random +
            "}\n"
            "  comp: {type: Composite, layers: [beauty.diffuse]}\n"
            "  out: {type: Output, image: comp, path: o.exr}\n",
        dir.path().string()));
    RunSettings rs;
    rs.outputDir = dir.path().string();
    rs.writeOutputs = false;
    for (int f = 0; f < 16; ++f) {
      rs.frame = f;
      exec.run(rs);
    }
    EXPECT_EQ(exec.frames("beauty"), 16);
    const auto px = test::readBack(*exec.output("beauty", "diffuse"));
    ASSERT_TRUE(std::isfinite(px.rgba[0]));
    // The paper's 64³ vectors repeat long before 10⁶ samples, so its floor is looser.
    EXPECT_NEAR(px.rgba[0], 1.0, std::string(random) == "paper" ? 0.01 : 5 * 0.0006) << random;
  }
}

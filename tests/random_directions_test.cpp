// The random directions every stochastic pass draws (common/sample_source.glsl's
// sphereSample), read straight off the GPU by a shader of this test's own, for every random
// source: uniform on the sphere by a χ² test over equal-area bins, and by E[z⁴] = 1/5 — which,
// unlike E[z²] = 1/3, no cube-symmetric mistake keeps (normalized points of a cube give
// E[z⁴] ≈ 0.18).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "exec/gpu_services.h"
#include "gl/shader_library.h"
#include "shader_bindings.h"
#include "stats/student_t.h"
#include "support/test_support.h"

using namespace strata;

namespace {

const char* kDumpShader = R"(
#include "common/sample_source.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform writeonly image2D uOut;
uniform int uSamples;
uniform int uPixels;
// One row per pixel of a 64-wide image, one column per sample.
void main() {
  ivec2 g = ivec2(gl_GlobalInvocationID.xy);
  if (g.x >= uSamples || g.y >= uPixels) return;
  ivec2 px = ivec2(g.y % 64, g.y / 64);
  imageStore(uOut, g, vec4(sphereSample(px, g.x, uSamples, 5u), 0.0));
}
)";

// Directions from `random` for `pixels` pixels × `samples` samples, seed `seed`, frame 0.
std::vector<glm::dvec3> directions(const std::string& random, int samples, int pixels,
                                   uint32_t seed) {
  GpuServices& gpu = test::gpu();  // the GL context first
  // The test's shader beside a copy of the project's includes, in a library of its own.
  test::TempDir dir;
  namespace fs = std::filesystem;
  fs::copy(fs::path(STRATA_SOURCE_DIR) / "shaders" / "common", dir.path() / "common",
           fs::copy_options::recursive);
  test::writeText(dir.file("dump.comp"), kDumpShader);
  gl::ShaderLibrary lib(dir.path().string());
  auto prog = lib.compute("dump.comp", nodes::randomDefines(random), "random_directions_test");
  nodes::bindRandom(prog->id(), gpu, seed, 0);
  gl::setUniform(prog->id(), "uSamples", samples);
  gl::setUniform(prog->id(), "uPixels", pixels);
  auto out = gl::Texture::create2D(GL_RGBA32F, samples, pixels);
  nodes::bindStorage(0, out);
  gpu.dispatch2D(prog->id(), samples, pixels);
  const auto px = test::readTexture(out);
  std::vector<glm::dvec3> d;
  for (size_t i = 0; i < px.rgba.size(); i += 4)
    d.emplace_back(px.rgba[i], px.rgba[i + 1], px.rgba[i + 2]);
  return d;
}

}  // namespace

class RandomDirections : public ::testing::TestWithParam<const char*> {};

TEST_P(RandomDirections, AreUniformOnTheSphere) {
  const std::string random = GetParam();
  const int samples = 64, pixels = 512;
  const auto d = directions(random, samples, pixels, 17);
  const double n = double(d.size());
  // Equal-area bins: 12 bands of equal height in z (Archimedes) × 24 sectors in azimuth.
  const int bands = 12, sectors = 24, bins = bands * sectors;
  std::vector<double> count(bins, 0.0);
  double z4 = 0, z2 = 0;
  for (const auto& v : d) {
    ASSERT_NEAR(glm::length(v), 1.0, 1e-5) << random;
    const int b = std::min(bands - 1, int((v.z + 1) / 2 * bands));
    const double phi = std::atan2(v.y, v.x) + M_PI;
    const int s = std::min(sectors - 1, int(phi / (2 * M_PI) * sectors));
    count[size_t(b * sectors + s)] += 1;
    z2 += v.z * v.z;
    z4 += std::pow(v.z, 4);
  }
  double chi2 = 0;
  const double expect = n / bins;
  for (double c : count) chi2 += (c - expect) * (c - expect) / expect;
  // χ² with k = bins − 1 degrees of freedom, bounded by the Wilson–Hilferty normal
  // approximation of (χ²/k)^(1/3) at 4.5 standard deviations (odds about 3e-6). A
  // low-discrepancy source (r2) sits far below it: it only ever fails high.
  // The paper's source reads a 64³ texture: each pixel walks a whole column of it, and two
  // pixels whose walks start in the same column read the same directions. Counts of n reads
  // from N texels so shared spread by a factor of about 1 + n/N (1.125 here): the bound takes
  // it, and a broken index (every pixel reading the same texels) is still far beyond it.
  const double k = bins - 1, z = 4.5;
  const double shared = random == "paper" ? 1 + n / (64.0 * 64 * 64) : 1.0;
  const double bound = shared * k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3);
  // E[z⁴] = 1/5, Var[z⁴] = E[z⁸] − 1/25 = 1/9 − 1/25 = 16/225; 5 standard errors (widened
  // like the χ² bound where reads share texels).
  const double m4 = z4 / n, se4 = std::sqrt(shared * 16.0 / 225 / n);
  std::cout << random << ": chi2 " << chi2 << " on " << k << " (bound " << bound << "), E[z^2] "
            << z2 / n << ", E[z^4] " << m4 << " (1/5 within " << 5 * se4 << ")\n";
  EXPECT_LT(chi2, bound) << random;
  EXPECT_NEAR(m4, 0.2, 5 * se4) << random;
  EXPECT_NEAR(z2 / n, 1.0 / 3, 5 * std::sqrt(shared * 4.0 / 45 / n)) << random;
  // A seed changes the numbers.
  EXPECT_NE(directions(random, 4, 8, 18)[0], directions(random, 4, 8, 17)[0]) << random;
}

INSTANTIATE_TEST_SUITE_P(EverySource, RandomDirections,
                         ::testing::Values("paper", "independent", "r2"));

TEST(RandomVectors, AShotWithASeedPerFrameKeepsAFewTexturesAndTheSameVectorsPerSeed) {
  GpuServices& gpu = test::gpu();
  auto read = [&](uint32_t seed) {
    const gl::Texture& t = gpu.randomVectors(seed);
    std::vector<float> v(size_t(GpuServices::kRandomSize) * GpuServices::kRandomSize *
                         GpuServices::kRandomSize * 4);
    glGetTextureImage(t.id(), 0, GL_RGBA, GL_FLOAT, GLsizei(v.size() * sizeof(float)), v.data());
    return v;
  };
  const std::vector<float> first = read(1001);
  // 48 frames, a seed each: never more than kRandomKept textures (4 MiB each) at once.
  for (uint32_t s = 0; s < 48; ++s) {
    gpu.randomVectors(2000 + s);
    EXPECT_LE(gpu.randomTexturesKept(), GpuServices::kRandomKept);
  }
  // A seed's texture dropped and made again holds the same vectors.
  EXPECT_EQ(read(1001), first);
}

// Composite checks that need no reference image.
#include <gtest/gtest.h>

#include "exec/executor.h"
#include "nodes.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

test::Pixels composite(const std::string& layers, const std::string& extra = "") {
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  const std::string comp = "  comp: {type: Composite, " + extra + "layers: [" + layers + "]}\n";
  exec.setGraph(test::graphFromText(
      test::sphereScene("iso: [0.5], ks: 0.5", "kind: gradient", 32, comp, "", 4, 4),
      dir.path().string()));
  RunSettings rs;
  rs.outputDir = dir.path().string();
  exec.run(rs);
  return test::readBack(*exec.output("comp", "image"));
}

void expectEqual(const test::Pixels& a, const test::Pixels& b) {
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  for (size_t i = 0; i < a.rgba.size(); ++i) ASSERT_FLOAT_EQ(a.rgba[i], b.rgba[i]) << i;
}

}  // namespace

TEST(Composite, GainZeroEqualsTheLayerRemoved) {
  expectEqual(composite("beauty.diffuse, {input: beauty.specular, gain: 0}"),
              composite("beauty.diffuse"));
  expectEqual(composite("beauty.diffuse, {input: hit.mask, mode: multiply, gain: 0}"),
              composite("beauty.diffuse"));
}

TEST(Composite, GainTwoDoublesTheLayer) {
  const auto one = composite("beauty.specular");
  const auto two = composite("{input: beauty.specular, gain: 2}");
  for (size_t i = 0; i < one.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c) ASSERT_FLOAT_EQ(two.rgba[i + c], 2 * one.rgba[i + c]);
}

TEST(Composite, DisabledEqualsAbsent) {
  expectEqual(composite("beauty.diffuse, {input: beauty.specular, enabled: false}"),
              composite("beauty.diffuse"));
}

TEST(Composite, AddLayersCommute) {
  expectEqual(composite("beauty.diffuse, {input: beauty.specular, gain: [0.3, 0.6, 0.9]}"),
              composite("{input: beauty.specular, gain: [0.3, 0.6, 0.9]}, beauty.diffuse"));
}

TEST(Composite, RgbGainScalesEachChannel) {
  const auto one = composite("beauty.diffuse");
  const auto tinted = composite("{input: beauty.diffuse, gain: [1, 0.5, 0], color: [1, 1, 2]}");
  for (size_t i = 0; i < one.rgba.size(); i += 4) {
    ASSERT_FLOAT_EQ(tinted.rgba[i], one.rgba[i]);
    ASSERT_FLOAT_EQ(tinted.rgba[i + 1], 0.5f * one.rgba[i + 1]);
    ASSERT_FLOAT_EQ(tinted.rgba[i + 2], 0.0f);
  }
}

TEST(Composite, TransparentBackgroundKeepsCoverageInAlpha) {
  const auto img = composite("beauty.diffuse");
  int covered = 0, empty = 0;
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    if (img.rgba[i + 3] == 1.0f) ++covered;
    if (img.rgba[i + 3] == 0.0f) {
      ++empty;
      ASSERT_EQ(img.rgba[i], 0.0f);
    }
  }
  EXPECT_GT(covered, 50);
  EXPECT_GT(empty, 50);
  EXPECT_EQ(covered + empty, 32 * 32);
}

TEST(Composite, EnvironmentBackgroundFillsUncoveredPixels) {
  const auto img =
      composite("beauty.diffuse", "background: environment, environment: sky, camera: cam, ");
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    ASSERT_EQ(img.rgba[i + 3], 1.0f);
    ASSERT_GT(img.rgba[i] + img.rgba[i + 1] + img.rgba[i + 2], 0.0f);
  }
}

TEST(Composite, ItsVarianceIsTheLayersPropagatedThroughGainAndMultiply) {
  // comp = 0.5·diffuse + 2·specular, then × (1 + 0.8·(ao − 1)): per pixel and channel
  //   Var₁ = 0.25 Var_d + 4 Var_s,   Var = m² Var₁ + (0.8 · acc₁)² Var_ao,  m = 1 + 0.8 (ao − 1)
  // with acc₁ = 0.5 d + 2 s, from the layers' own values and variances read back here. A
  // dropped square on the gain, or a multiply layer's variance left out, is off by a factor.
  test::TempDir dir;
  Executor exec(test::gpu(), builtinRegistry());
  const std::string comp =
      "  ao: {type: AmbientOcclusion, hit: hit, rays: 8, steps: 6}\n"
      "  comp: {type: Composite, layers: [{input: beauty.diffuse, gain: 0.5}, "
      "{input: beauty.specular, gain: 2}, {input: ao, mode: multiply, gain: 0.8}]}\n";
  exec.setGraph(test::graphFromText(
      test::sphereScene("iso: [0.5], ks: 0.5", "kind: gradient", 32, comp, "", 4, 4),
      dir.path().string()));
  RunSettings rs;
  rs.outputDir = dir.path().string();
  exec.run(rs);
  auto image = [&](const char* node, const char* port) {
    return std::dynamic_pointer_cast<const ImageResource>(exec.output(node, port));
  };
  const auto c = image("comp", "image");
  ASSERT_TRUE(c->variance) << "the composite of estimates is an estimate";
  const test::Pixels var = test::readTexture(*c->variance);
  const test::Pixels d = test::readBack(*exec.output("beauty", "diffuse"));
  const test::Pixels s = test::readBack(*exec.output("beauty", "specular"));
  const test::Pixels ao = test::readBack(*exec.output("ao", "ao"));
  const test::Pixels vd = test::readTexture(*image("beauty", "diffuse")->variance);
  const test::Pixels vs = test::readTexture(*image("beauty", "specular")->variance);
  const test::Pixels vao = test::readTexture(*image("ao", "ao")->variance);
  int checked = 0;
  for (int y = 0; y < var.height; ++y)
    for (int x = 0; x < var.width; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        const double acc1 = 0.5 * d.at(x, y)[ch] + 2 * s.at(x, y)[ch];
        const double v1 = 0.25 * vd.at(x, y)[ch] + 4 * vs.at(x, y)[ch];
        // AO is a scalar layer: its one value stands for every channel.
        const double a = ao.at(x, y)[0], va = vao.at(x, y)[0];
        const double m = 1 + 0.8 * (a - 1);
        const double want = m * m * v1 + (0.8 * acc1) * (0.8 * acc1) * va;
        if (want <= 0) continue;
        EXPECT_NEAR(var.at(x, y)[ch], want, 1e-4 * want + 1e-9) << x << "," << y << " " << ch;
        ++checked;
      }
  EXPECT_GT(checked, 100);
}

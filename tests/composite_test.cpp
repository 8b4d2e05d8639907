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

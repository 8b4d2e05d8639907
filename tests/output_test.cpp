// Output files as Nuke and Blender read them, written atomically.
#include <gtest/gtest.h>

#include <filesystem>

#include "exec/executor.h"
#include "io/image_io.h"
#include "nodes.h"
#include "support/scenes.h"
#include "support/test_support.h"

using namespace strata;

namespace {

void render(const std::string& yaml, const test::TempDir& dir, uint32_t seed = 3) {
  Executor exec(test::gpu(), builtinRegistry());
  Graph g = test::graphFromText(yaml, dir.path().string());
  exec.setGraph(g);
  RunSettings rs;
  rs.seed = seed;
  rs.outputDir = dir.path().string();
  rs.graphName = "scene";
  exec.run(rs);
}

std::string scene(const std::string& outParams) {
  std::string y =
      test::sphereScene("iso: [0.5]", "kind: gradient", 24, test::kTwoLayerComposite,
                        "beauty.diffuse, beauty.specular, hit.depth, hit.normal, "
                        "{input: hit.position, name: world}, {input: hit.mask, name: alpha_hit}");
  y.replace(y.find("path: o.exr"), 11, outParams);
  return y;
}

}  // namespace

TEST(Output, ExrHasBeautyAndNamedLayers) {
  test::TempDir dir;
  render(scene("path: o.exr, png: o.png"), dir);
  EXPECT_EQ(dir.listing(), (std::vector<std::string>{"o.exr", "o.png"}));
  const io::Image exr = io::readImage(dir.file("o.exr"));
  EXPECT_EQ(exr.width, 24);
  for (const char* c :
       {"R", "G", "B", "A", "diffuse.R", "diffuse.G", "diffuse.B", "specular.R", "depth.Z", "N.X",
        "N.Y", "N.Z", "world.X", "world.Y", "world.Z", "alpha_hit.R"})
    EXPECT_GE(exr.channelIndex(c), 0) << c;
  EXPECT_EQ(exr.channelIndex("depth.R"), -1);
  // Half for colour, float for depth and vectors.
  EXPECT_FALSE(exr.floatChannel[exr.channelIndex("R")]);
  EXPECT_TRUE(exr.floatChannel[exr.channelIndex("depth.Z")]);
  EXPECT_TRUE(exr.floatChannel[exr.channelIndex("N.X")]);
  EXPECT_EQ(exr.attributes.at("strata:graph"), "scene");
  EXPECT_EQ(exr.attributes.at("strata:seed"), "3");
  const std::string samples = exr.attributes.at("strata:samples");
  EXPECT_NE(samples.find("beauty.diffuse_samples=16 beauty.passes=1 beauty.specular_samples=16"),
            std::string::npos)
      << samples;
  EXPECT_NE(samples.find("hit.volume_samples_per_ray="), std::string::npos) << samples;
  // The beauty equals the composite: diffuse + 0.5 specular (half precision).
  for (int y = 0; y < exr.height; ++y)
    for (int x = 0; x < exr.width; ++x) {
      const float expect = exr.at(x, y, exr.channelIndex("diffuse.R")) +
                           0.5f * exr.at(x, y, exr.channelIndex("specular.R"));
      EXPECT_NEAR(exr.at(x, y, exr.channelIndex("R")), expect, 2e-3f * std::max(1.0f, expect));
    }
  const io::Image png = io::readImage(dir.file("o.png"));
  EXPECT_EQ(png.channels.size(), 4u);
  EXPECT_EQ(png.width, 24);
}

TEST(Output, UnwritableDestinationLeavesNoFileAtAll) {
  test::TempDir dir;
  // The PNG's folder is missing: the EXR, which could be written, must not be either.
  EXPECT_THROW(render(scene("path: o.exr, png: missing/o.png"), dir), Error);
  EXPECT_TRUE(dir.listing().empty());
}

TEST(Output, RewritingReplacesTheFileWhole) {
  test::TempDir dir;
  render(scene("path: o.exr"), dir, 1);
  render(scene("path: o.exr"), dir, 2);
  EXPECT_EQ(dir.listing(), (std::vector<std::string>{"o.exr"}));
  EXPECT_EQ(io::readImage(dir.file("o.exr")).attributes.at("strata:seed"), "2");
}

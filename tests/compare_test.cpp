// Image comparison metrics, as `strata compare` prints them.
#include <gtest/gtest.h>

#include <cmath>

#include "io/image_compare.h"

using namespace strata::io;

namespace {

Image make(std::vector<std::string> channels, std::vector<float> px, int w = 2, int h = 1) {
  Image i;
  i.width = w;
  i.height = h;
  i.channels = std::move(channels);
  i.pixels = std::move(px);
  return i;
}

}  // namespace

TEST(Compare, GroupsChannelsIntoLayers) {
  const Image a = make({"R", "G", "B", "A", "diffuse.R", "diffuse.G", "diffuse.B", "depth.Z"},
                       std::vector<float>(16, 0.f));
  const auto l = layersOf(a);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].first, "beauty");
  EXPECT_EQ(l[1].first, "diffuse");
  EXPECT_EQ(l[2].first, "depth");
  EXPECT_EQ(l[1].second.size(), 3u);
}

TEST(Compare, MetricsHaveTheirClosedForms) {
  const Image ref = make({"Y"}, {1.0f, 0.0f});
  const Image a = make({"Y"}, {1.5f, 0.0f});
  const Comparison c = compareImages(a, ref);
  ASSERT_EQ(c.layers.size(), 1u);
  EXPECT_NEAR(c.layers[0].rmse, std::sqrt(0.25 / 2), 1e-7);
  EXPECT_NEAR(c.layers[0].maxAbs, 0.5, 1e-7);
  EXPECT_NEAR(c.layers[0].relMse, 0.25 / 1.01 / 2, 1e-7);
  EXPECT_NEAR(c.layers[0].psnr, 20 * std::log10(1.0 / std::sqrt(0.125)), 1e-6);
  EXPECT_TRUE(std::isinf(compareImages(ref, ref).layers[0].psnr));
}

TEST(Compare, NanIsNeverASilentPass) {
  const Image ref = make({"Y"}, {1.0f, 0.0f});
  const Image a = make({"Y"}, {std::nanf(""), 0.0f});
  EXPECT_FALSE(compareImages(a, ref).layers[0].rmse <= 1.0);
}

TEST(Compare, MissingLayersAndSizesAreReported) {
  const Image a = make({"R", "x.Z"}, {0, 0, 0, 0});
  const Image b = make({"R", "y.Z"}, {0, 0, 0, 0});
  const Comparison c = compareImages(a, b);
  EXPECT_EQ(c.onlyInA, (std::vector<std::string>{"x"}));
  EXPECT_EQ(c.onlyInB, (std::vector<std::string>{"y"}));
  const Image small = make({"R"}, {0}, 1, 1);
  EXPECT_FALSE(compareImages(small, b).sizeMismatch.empty());
}

// Flicker measured on sequences small enough to compute by hand (core/stats/temporal_error).
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "stats/temporal_error.h"

using namespace strata;

namespace {

// A 2 x 1 frame with one layer `x` of one channel (and, optionally, its variance).
io::Image frame(float p0, float p1, float variance = -1) {
  io::Image img;
  img.width = 2;
  img.height = 1;
  img.channels = {"x.R"};
  img.pixels = {p0, p1};
  if (variance >= 0) {
    img.channels.push_back("x_var.R");
    img.pixels = {p0, variance, p1, variance};
  }
  return img;
}

TEST(TemporalError, FrameAndTemporalRmseAndFlickerByHand) {
  // Frames 1 2 | 2 2 | 2 5 against a still reference 1 1 | 1 1 | 1 1:
  //   errors 0 1 | 1 1 | 1 4: squares 0 1 1 1 1 16, mean 20/6;
  //   differences (1, 0) then (0, 3) against none: squares 1 0 0 9, mean 10/4;
  //   flicker (1 + 0 + 0 + 3)/4 = 1; the reference's, 0.
  const std::vector<io::Image> a{frame(1, 2), frame(2, 2), frame(2, 5)};
  const std::vector<io::Image> r{frame(1, 1), frame(1, 1), frame(1, 1)};
  const auto s = stats::compareSequences(a, r);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].layer, "x");
  EXPECT_NEAR(s[0].frameRmse, std::sqrt(20.0 / 6), 1e-12);
  EXPECT_NEAR(s[0].temporalRmse, std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(s[0].flicker, 1.0, 1e-12);
  EXPECT_EQ(s[0].referenceFlicker, 0.0);
  EXPECT_FALSE(s[0].varianceSubtracted);
  // A sequence that follows its reference's motion exactly has no temporal error, whatever
  // its constant offset: the per-frame error sees the offset, the temporal one does not.
  const std::vector<io::Image> moving{frame(0, 0), frame(1, 3), frame(4, 2)};
  const std::vector<io::Image> shifted{frame(0.5f, 0.5f), frame(1.5f, 3.5f), frame(4.5f, 2.5f)};
  const auto m = stats::compareSequences(shifted, moving);
  EXPECT_NEAR(m[0].frameRmse, 0.5, 1e-7);
  EXPECT_NEAR(m[0].temporalRmse, 0, 1e-7);
  EXPECT_NEAR(m[0].referenceFlicker, (1 + 3 + 3 + 1) / 4.0, 1e-7);
}

TEST(TemporalError, TheReferencesOwnNoiseIsTakenOut) {
  // The same frames with a reference variance of 0.25 per pixel: each squared error loses
  // 0.25, each squared temporal difference 0.5 (both frames').
  const std::vector<io::Image> a{frame(1, 2), frame(2, 2), frame(2, 5)};
  const std::vector<io::Image> r{frame(1, 1, 0.25f), frame(1, 1, 0.25f), frame(1, 1, 0.25f)};
  const auto s = stats::compareSequences(a, r);
  ASSERT_EQ(s.size(), 1u);  // the _var layer is the reference's noise, not a layer of its own
  EXPECT_TRUE(s[0].varianceSubtracted);
  EXPECT_NEAR(s[0].frameRmse, std::sqrt(20.0 / 6 - 0.25), 1e-12);
  EXPECT_NEAR(s[0].temporalRmse, std::sqrt(2.5 - 0.5), 1e-12);
  // Noise larger than the error reads as none, not as a NaN.
  const std::vector<io::Image> same{frame(1, 1), frame(1, 1), frame(1, 1)};
  EXPECT_EQ(stats::compareSequences(same, r)[0].frameRmse, 0.0);
}

TEST(TemporalError, WithoutAReferenceTheFlickerAloneAndMismatchesRefused) {
  const auto s = stats::compareSequences({frame(1, 2), frame(2, 2), frame(2, 5)}, {});
  EXPECT_NEAR(s[0].flicker, 1.0, 1e-12);
  EXPECT_EQ(s[0].frameRmse, 0.0);
  EXPECT_THROW(stats::compareSequences({frame(1, 2)}, {}), Error);
  EXPECT_THROW(stats::compareSequences({frame(1, 2), frame(1, 2)}, {frame(1, 2)}), Error);
  io::Image wide = frame(1, 2);
  wide.width = 1;
  wide.pixels = {1};
  EXPECT_THROW(stats::compareSequences({frame(1, 2), wide}, {}), Error);
}

}  // namespace

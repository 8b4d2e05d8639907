// Animation curves against the test's own formulas: the Hermite/Bernstein values written out by
// hand, the eases' symmetry, auto-clamped handles that never leave their keys' range, constant
// holds, and the exact overshoot a Catmull-Rom spline reports. A handle at half instead of a
// third of its segment, an ease applied to the value instead of the time, or a clamp that lets a
// handle past its neighbour each turn one of these red.
#include <gtest/gtest.h>

#include <cmath>

#include "anim/curve.h"
#include "base/error.h"

using namespace strata::anim;

namespace {

Key key(double f, double v, Interp i = Interp::Bezier, Ease e = Ease::None) {
  return Key{f, v, i, e};
}

}  // namespace

TEST(AnimCurve, LinearPassesThroughKeysAndMidpoints) {
  const Curve c({key(0, 0, Interp::Linear), key(10, 10, Interp::Linear), key(20, 4)});
  EXPECT_DOUBLE_EQ(c.at(0), 0);
  EXPECT_DOUBLE_EQ(c.at(2.5), 2.5);
  EXPECT_DOUBLE_EQ(c.at(10), 10);
  EXPECT_DOUBLE_EQ(c.at(15), 7);  // halfway from 10 to 4
  EXPECT_DOUBLE_EQ(c.at(-5), 0);  // holds before the first key
  EXPECT_DOUBLE_EQ(c.at(99), 4);  // and after the last
}

TEST(AnimCurve, ConstantHoldsUpToTheNextKey) {
  const Curve c({key(1, 3, Interp::Constant), key(5, 8, Interp::Constant), key(9, -1)});
  EXPECT_DOUBLE_EQ(c.at(1), 3);
  EXPECT_DOUBLE_EQ(c.at(4.999), 3);
  EXPECT_DOUBLE_EQ(c.at(5), 8);
  EXPECT_DOUBLE_EQ(c.at(8.5), 8);
  EXPECT_DOUBLE_EQ(c.at(9), -1);
}

TEST(AnimCurve, BezierBetweenTwoKeysIsFlatAtBothEnds) {
  // Both handles flat: P = (v0, v0, v1, v1), so v(t) = v0 + (v1 - v0)(3t² - 2t³).
  const Curve c({key(0, 2), key(10, 12)});
  for (double f : {0.0, 2.5, 5.0, 7.5, 10.0}) {
    const double t = f / 10;
    EXPECT_NEAR(c.at(f), 2 + 10 * (3 * t * t - 2 * t * t * t), 1e-12) << f;
  }
  EXPECT_NEAR(c.at(2.5), 3.5625, 1e-12);  // by hand: 2 + 10 · 0.15625
}

TEST(AnimCurve, BezierInteriorSlopeIsTheNeighboursChordClamped) {
  // Keys (0,0), (1,1), (2,2): on a line the auto slope is 1, not clamped (limit 3), and the
  // end key's is 0, so segment [0,1] has P = (0, 0, 2/3, 1):
  // v(u) = 3(1-u)u²·(2/3) + u³ -> v(½) = 3·½·¼·(2/3) + ⅛ = 0.25 + 0.125.
  const Curve c({key(0, 0), key(1, 1), key(2, 2)});
  EXPECT_NEAR(c.at(0.5), 0.375, 1e-12);
  EXPECT_NEAR(c.at(1.5), 1.625, 1e-12);  // the mirror image: 2 - 0.375
  // A steep neighbour: keys (0,0), (1,1), (1.1,11). The chords' slopes are 1 and 100; the
  // neighbours' 11/1.1 = 10 exceeds 3·1, so the slope at key 1 is clamped to 3 and segment
  // [0,1] has P = (0, 0, 1 - 3/3, 1) = (0, 0, 0, 1): v(u) = u³.
  const Curve steep({key(0, 0), key(1, 1), key(1.1, 11)});
  EXPECT_NEAR(steep.at(0.5), 0.125, 1e-12);
}

TEST(AnimCurve, AutoClampedHandlesNeverLeaveTheirKeysRange) {
  const std::vector<Key> keys = {key(0, 0),   key(3, 10),  key(4, 10.5), key(5, 0),    key(9, -2),
                                 key(10, 30), key(11, 31), key(30, 31),  key(31, -40), key(40, 5)};
  const Curve c(keys);
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    const double lo = std::min(keys[i].value, keys[i + 1].value);
    const double hi = std::max(keys[i].value, keys[i + 1].value);
    for (int k = 0; k <= 200; ++k) {
      const double f = keys[i].frame + (keys[i + 1].frame - keys[i].frame) * k / 200.0;
      const double v = c.at(f);
      EXPECT_GE(v, lo - 1e-9) << "segment " << i << " frame " << f;
      EXPECT_LE(v, hi + 1e-9) << "segment " << i << " frame " << f;
    }
  }
  const ValueRange r = c.range();
  EXPECT_DOUBLE_EQ(r.min, -40);
  EXPECT_DOUBLE_EQ(r.max, 31);
}

TEST(AnimCurve, CatmullRomUsesTheNeighboursSlopesAndReportsItsOvershoot) {
  // Keys (0,0), (1,1), (2,4): slopes 1 (one-sided), 2 (= 4/2), 3 (one-sided). Hermite on
  // [0,1] at t = ½: h00 = ½, h10 = ⅛, h01 = ½, h11 = -⅛ -> 0 + ⅛·1 + ½·1 - ⅛·2 = 0.375.
  const Curve c({key(0, 0, Interp::CatmullRom), key(1, 1, Interp::CatmullRom), key(2, 4)});
  EXPECT_NEAR(c.at(0.5), 0.375, 1e-12);
  // Keys (0,0), (1,1), (2,1), (3,0): slopes ½ and -½ at the plateau's ends make the middle
  // segment rise to 1 + ⅛·½ + ⅛·½ = 1.125 at its middle, frame 1.5.
  const Curve over({key(0, 0, Interp::CatmullRom), key(1, 1, Interp::CatmullRom),
                    key(2, 1, Interp::CatmullRom), key(3, 0)});
  EXPECT_NEAR(over.at(1.5), 1.125, 1e-12);
  const ValueRange r = over.range();
  EXPECT_NEAR(r.max, 1.125, 1e-12);
  EXPECT_NEAR(r.maxFrame, 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(r.min, 0);
  // The same keys auto-clamped stay within [0, 1].
  const Curve clamped({key(0, 0), key(1, 1), key(2, 1), key(3, 0)});
  EXPECT_DOUBLE_EQ(clamped.range().max, 1);
}

TEST(AnimCurve, EasesWarpTimeSymmetricallyAndKeepTheKeys) {
  const Curve in({key(0, 0, Interp::Linear, Ease::In), key(10, 10)});
  const Curve out({key(0, 0, Interp::Linear, Ease::Out), key(10, 10)});
  const Curve both({key(0, 0, Interp::Linear, Ease::InOut), key(10, 10)});
  EXPECT_NEAR(in.at(5), 2.5, 1e-12);   // t² at ½
  EXPECT_NEAR(out.at(5), 7.5, 1e-12);  // t(2 - t) at ½
  EXPECT_NEAR(both.at(5), 5, 1e-12);   // t²(3 - 2t) at ½
  for (double d : {1.0, 2.5, 4.0}) {
    // In and out mirror each other; in-out is point-symmetric about the middle.
    EXPECT_NEAR(in.at(5 - d) + out.at(5 + d), 10, 1e-12) << d;
    EXPECT_NEAR(both.at(5 - d) + both.at(5 + d), 10, 1e-12) << d;
  }
  EXPECT_LT(in.at(1), 1);   // starts slow
  EXPECT_GT(out.at(1), 1);  // starts fast
  EXPECT_DOUBLE_EQ(in.at(10), 10);
  // An eased overshoot keeps its height and moves its frame: Catmull-Rom's 1.125 above.
  const Curve over({key(0, 0, Interp::CatmullRom), key(1, 1, Interp::CatmullRom, Ease::In),
                    key(2, 1, Interp::CatmullRom), key(3, 0)});
  EXPECT_NEAR(over.range().max, 1.125, 1e-12);
  EXPECT_NEAR(over.range().maxFrame, 1 + std::sqrt(0.5), 1e-9);  // t² = ½
}

TEST(AnimCurve, BadKeysAreRefusedNamingTheKey) {
  EXPECT_EQ(Curve::check({}), "a track needs at least one key");
  EXPECT_EQ(Curve::check({key(0, 1), key(5, 2), key(3, 0)}),
            "key 2 (frame 3) comes before key 1 (frame 5): keys are listed by strictly "
            "increasing frame");
  EXPECT_EQ(Curve::check({key(0, 1), key(0, 2)}),
            "key 1 (frame 0) repeats the frame of key 0 (frame 0): keys are listed by strictly "
            "increasing frame");
  EXPECT_EQ(Curve::check({key(0, 1), key(1, NAN)}),
            "key 1: frame and value must be finite numbers");
  EXPECT_THROW(Curve({key(2, 0), key(1, 0)}), strata::Error);
  // One key is a constant.
  const Curve one({key(7, 3)});
  EXPECT_DOUBLE_EQ(one.at(0), 3);
  EXPECT_DOUBLE_EQ(one.at(100), 3);
}

TEST(AnimCurve, NamesRoundTrip) {
  for (Interp i : {Interp::Constant, Interp::Linear, Interp::Bezier, Interp::CatmullRom}) {
    Interp back{};
    ASSERT_TRUE(parseInterp(interpName(i), back));
    EXPECT_EQ(back, i);
  }
  for (Ease e : {Ease::None, Ease::In, Ease::Out, Ease::InOut}) {
    Ease back{};
    ASSERT_TRUE(parseEase(easeName(e), back));
    EXPECT_EQ(back, e);
  }
  Interp i{};
  EXPECT_FALSE(parseInterp("cubic", i));
}

// planWork (exec/work_plan.h) without GL: chunks that cover every sample of every pixel once,
// in order, within both budgets, and the budget's own rules. Expected values are worked out
// by hand from the budgets, not read back from the planner.
#include <gtest/gtest.h>

#include <map>

#include "exec/work_plan.h"

using namespace strata;

namespace {

// How often each (pixel, sample) is covered, keyed by pixel; samples must come in order.
void expectEachSampleOnce(const WorkPlan& plan, const WorkShape& s) {
  std::map<std::pair<int, int>, int64_t> next;  // pixel → the next sample it must get
  for (const WorkChunk& c : plan.chunks) {
    ASSERT_LT(c.begin, c.end);
    ASSERT_GE(c.x0, 0);
    ASSERT_LE(c.x0 + c.width, s.width);
    ASSERT_LE(c.y0 + c.height, s.height);
    for (int y = c.y0; y < c.y0 + c.height; ++y)
      for (int x = c.x0; x < c.x0 + c.width; ++x) {
        int64_t& n = next[{x, y}];
        ASSERT_EQ(n, c.begin) << "pixel " << x << "," << y << " out of order";
        n = c.end;
      }
  }
  ASSERT_EQ(int64_t(next.size()), int64_t(s.width) * s.height);
  for (const auto& [px, n] : next) ASSERT_EQ(n, s.samples);
}

}  // namespace

TEST(WorkPlan, SamplesSplitByTheLoopBudget) {
  // 256 passes per invocation, 10 per sample: 25 samples a chunk, 100 samples in 4 chunks.
  const WorkShape s{4, 4, 100, 10, 0, ""};
  const WorkPlan p = planWork(s, {256, 1 << 20});
  EXPECT_TRUE(p.fits);
  EXPECT_EQ(p.samplesPerChunk, 25);
  EXPECT_EQ(p.passesPerInvocation, 250);
  ASSERT_EQ(p.chunks.size(), 4u);
  EXPECT_EQ(p.chunks[3].begin, 75);
  EXPECT_EQ(p.chunks[3].end, 100);
  expectEachSampleOnce(p, s);
}

TEST(WorkPlan, AChunksOwnCostComesOffTheBudget) {
  // (256 − 56) / 10 = 20 samples; 45 samples: 20, 20, 5.
  const WorkShape s{2, 2, 45, 10, 56, ""};
  const WorkPlan p = planWork(s, {256, 1 << 20});
  EXPECT_EQ(p.samplesPerChunk, 20);
  ASSERT_EQ(p.chunks.size(), 3u);
  EXPECT_EQ(p.chunks[2].begin, 40);
  EXPECT_EQ(p.chunks[2].end, 45);
  expectEachSampleOnce(p, s);
}

TEST(WorkPlan, TheBudgetMetExactlyIsOneChunk) {
  const WorkShape s{3, 5, 25, 10, 0, ""};
  const WorkPlan p = planWork(s, {250, 1 << 20});
  EXPECT_EQ(p.samplesPerChunk, 25);
  EXPECT_EQ(p.passesPerInvocation, 250);
  ASSERT_EQ(p.chunks.size(), 1u);
  expectEachSampleOnce(p, s);
  // One pass less and it takes two: 24 + 1.
  EXPECT_EQ(planWork(s, {249, 1 << 20}).chunks.size(), 2u);
}

TEST(WorkPlan, ASampleDearerThanTheBudgetStillGetsChunksOfOne) {
  const WorkShape s{2, 1, 3, 1000, 0, ""};
  const WorkPlan p = planWork(s, {256, 1 << 20});
  EXPECT_FALSE(p.fits);
  EXPECT_EQ(p.samplesPerChunk, 1);
  EXPECT_EQ(p.chunks.size(), 3u);
  expectEachSampleOnce(p, s);
}

TEST(WorkPlan, TilesAreWholeRowsWhileTheyFitTheDispatchBudget) {
  // 4096 passes per dispatch, one pass per invocation: 4096 invocations, 40 rows of 100.
  const WorkShape s{100, 100, 1, 1, 0, ""};
  const WorkPlan p = planWork(s, {16, 4096});
  EXPECT_EQ(p.tileWidth, 100);
  EXPECT_EQ(p.tileHeight, 40);
  ASSERT_EQ(p.chunks.size(), 3u);
  EXPECT_EQ(p.chunks[2].y0, 80);
  EXPECT_EQ(p.chunks[2].height, 20);
  expectEachSampleOnce(p, s);
}

TEST(WorkPlan, WideImagesGetPartsOfARowInWorkGroupMultiples) {
  // 4096 invocations < 8 rows of 1000: tiles of 512 × 8.
  const WorkShape s{1000, 20, 1, 1, 0, ""};
  const WorkPlan p = planWork(s, {16, 4096});
  EXPECT_EQ(p.tileWidth, 512);
  EXPECT_EQ(p.tileHeight, 8);
  EXPECT_EQ(p.chunks.size(), 6u);  // 2 across × 3 down
  expectEachSampleOnce(p, s);
}

TEST(WorkPlan, TheDispatchBudgetLimitsSamplesBeforeTiles) {
  // 64 pixels, 2^12 passes per dispatch: 64 passes per invocation, 6 samples of 10 + 4.
  const WorkShape s{8, 8, 20, 10, 4, ""};
  const WorkPlan p = planWork(s, {1 << 20, 1 << 12});
  EXPECT_EQ(p.samplesPerChunk, 6);
  EXPECT_EQ(p.tileWidth, 8);
  EXPECT_EQ(p.tileHeight, 8);
  EXPECT_EQ(p.chunks.size(), 4u);  // 6, 6, 6, 2
  expectEachSampleOnce(p, s);
}

TEST(WorkPlan, OnePixelAndOneSample) {
  const WorkShape s{1, 1, 1, 1, 0, ""};
  const WorkPlan p = planWork(s, {});
  EXPECT_EQ(p.tileWidth, 1);
  EXPECT_EQ(p.tileHeight, 1);
  ASSERT_EQ(p.chunks.size(), 1u);
  expectEachSampleOnce(p, s);
}

TEST(WorkPlan, TilesRunAllTheirChunksBeforeTheNextTile) {
  const WorkShape s{16, 16, 4, 100, 0, ""};
  // 100 passes per chunk of one sample; 8192 per dispatch: 81 invocations, an 8×8 tile... of
  // 16 wide: 81 / 8 = 10 → 8 wide, 8 high; 4 tiles of 4 chunks.
  const WorkPlan p = planWork(s, {100, 8192});
  EXPECT_EQ(p.tileWidth, 8);
  EXPECT_EQ(p.tileHeight, 8);
  ASSERT_EQ(p.chunks.size(), 16u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p.chunks[i].x0, 0);
    EXPECT_EQ(p.chunks[i].begin, i);
  }
  expectEachSampleOnce(p, s);
}

TEST(WorkBudget, TheDriversLimitBoundsTheLoopBudget) {
  EXPECT_EQ(effectiveBudget({32768, 1 << 27}, 65535).loopPasses, 32768);
  EXPECT_EQ(effectiveBudget({100000, 1 << 27}, 65535).loopPasses, 65535 - 64);
  EXPECT_EQ(effectiveBudget({100000, 1 << 27}, 0).loopPasses, 100000);
  EXPECT_EQ(effectiveBudget({100000, 1 << 27}, 65535).dispatchPasses, 1 << 27);
}

TEST(WorkBudget, BadBudgetsSayWhatIsValid) {
  EXPECT_EQ(checkWorkBudget({}), "");
  EXPECT_NE(checkWorkBudget({8, 1 << 20}).find("from 16 to 2^31"), std::string::npos);
  EXPECT_NE(checkWorkBudget({1024, 100}).find("from 2^12 to 2^40"), std::string::npos);
  EXPECT_NE(checkWorkBudget({1 << 20, 1 << 14}).find("at least the loop budget"),
            std::string::npos);
}

TEST(WorkPlan, ChunksHoldWholeGroupsOfSamplesThatShareWork) {
  // 16 samples share work (a primary's secondaries). The loop budget allows 25: 16 per chunk.
  const WorkShape s{4, 4, 64, 10, 0, "", 16};
  const WorkPlan p = planWork(s, {256, 1 << 20});
  EXPECT_EQ(p.samplesPerChunk, 16);
  EXPECT_EQ(p.chunks.size(), 4u);
  expectEachSampleOnce(p, s);
  // On the whole 64² image the dispatch budget (2^14) leaves 4 passes per invocation, not one
  // sample: chunks still hold a group of 16 (160 passes), and the tiles shrink instead:
  // 2^14 / 160 = 102 invocations, less than 8 rows of 64, so 8 × 8 tiles.
  const WorkShape wide{64, 64, 64, 10, 0, "", 16};
  const WorkPlan q = planWork(wide, {256, 1 << 14});
  EXPECT_EQ(q.samplesPerChunk, 16);
  EXPECT_EQ(q.passesPerInvocation, 160);
  EXPECT_EQ(q.tileWidth, 8);
  EXPECT_EQ(q.tileHeight, 8);
  expectEachSampleOnce(q, wide);
  // Where the loop budget cannot hold a group, chunks are as large as it allows.
  EXPECT_EQ(planWork(s, {100, 1 << 20}).samplesPerChunk, 10);
}

TEST(WorkPlan, LargeImagesAreTiledRatherThanCutIntoSmallerSampleRanges) {
  // 2048² pixels, 32 samples of 31 passes and 16 per chunk, the default budgets. Sized against
  // 2^18 invocations the dispatch budget leaves (2^30 / 2^18 − 16) / 31 = 131 samples: all 32
  // in one chunk (1008 passes), in tiles of 2^30 / 1008 = 1065220 invocations: 520 rows of 2048.
  const WorkShape s{2048, 2048, 32, 31, 16, ""};
  const WorkPlan p = planWork(s, {});
  EXPECT_EQ(p.samplesPerChunk, 32);
  EXPECT_EQ(p.passesPerInvocation, 1008);
  EXPECT_EQ(p.tileWidth, 2048);
  EXPECT_EQ(p.tileHeight, 520);
  EXPECT_EQ(p.chunks.size(), 4u);  // 520, 520, 520, 488 rows
  expectEachSampleOnce(p, s);
}

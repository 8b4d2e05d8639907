// The words of a Slurm submission, without Slurm: the --array spec a resubmission of missing
// shards sends, and the --sbatch text split as a shell would. A wrong range join (a gap merged,
// an end dropped) sends the wrong shards; a quote kept or an escape lost sends sbatch a flag it
// refuses.
#include <gtest/gtest.h>

#include "batch/slurm_args.h"

using strata::batch::arraySpec;
using strata::batch::splitWords;

TEST(SlurmArgs, ArraySpecJoinsRunsAndKeepsGaps) {
  EXPECT_EQ(arraySpec({}), "");
  EXPECT_EQ(arraySpec({3}), "3");
  EXPECT_EQ(arraySpec({0, 1, 2}), "0-2");
  EXPECT_EQ(arraySpec({1, 3}), "1,3");
  EXPECT_EQ(arraySpec({1, 4, 5, 6}), "1,4-6");
  EXPECT_EQ(arraySpec({0, 1, 3, 4, 9}), "0-1,3-4,9");
}

TEST(SlurmArgs, SplitWordsQuotesAndEscapesAsAShell) {
  std::vector<std::string> w;
  EXPECT_EQ(splitWords("  --gres=gpu:1\t-p  gpu\n", w), "");
  EXPECT_EQ(w, (std::vector<std::string>{"--gres=gpu:1", "-p", "gpu"}));
  EXPECT_EQ(splitWords(R"('a b' "c\"d" e\ f '' x'y'z)", w), "");
  EXPECT_EQ(w, (std::vector<std::string>{"a b", "c\"d", "e f", "", "xyz"}));
  // Inside single quotes a backslash is itself, as in sh.
  EXPECT_EQ(splitWords(R"('a\b')", w), "");
  EXPECT_EQ(w, (std::vector<std::string>{"a\\b"}));
  EXPECT_EQ(splitWords("", w), "");
  EXPECT_TRUE(w.empty());
}

TEST(SlurmArgs, AnUnterminatedQuoteIsAnErrorNamingIt) {
  std::vector<std::string> w;
  EXPECT_EQ(splitWords("-p 'gpu", w), "--sbatch: unterminated ' quote");
  EXPECT_EQ(splitWords("--comment=\"x", w), "--sbatch: unterminated \" quote");
}

// The editor's script parser, without a window: what each line becomes, and each mistake named
// at its line (the player's behaviour on screen is in editor_test.cpp).
#include <gtest/gtest.h>

#include "base/error.h"
#include "editor/script_parse.h"

using namespace strata;
using namespace strata::editor;

namespace {

std::string errorOf(const std::string& text) {
  try {
    parseScript(text, "s.txt");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ScriptParse, StepsCarryWhatTheirVerbNeeds) {
  const auto steps = parseScript(
      "# comment\n\ndrag out:hit.hit@0.25,1+3,-4 @10,20 right\nkey ctrl+shift+z\nwait 0\n"
      "scroll inspector -5\ntype  two words\n",
      "s.txt");
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_EQ(steps[0].line, 3);
  ASSERT_EQ(steps[0].targets.size(), 2u);
  EXPECT_EQ(steps[0].targets[0].name, "out:hit.hit");
  EXPECT_FLOAT_EQ(steps[0].targets[0].fx, 0.25f);
  EXPECT_FLOAT_EQ(steps[0].targets[0].fy, 1.0f);
  EXPECT_FLOAT_EQ(steps[0].targets[0].dx, 3.0f);
  EXPECT_FLOAT_EQ(steps[0].targets[0].dy, -4.0f);
  EXPECT_EQ(steps[0].targets[1].name, "");  // absolute
  EXPECT_FLOAT_EQ(steps[0].targets[1].fx, 10.0f);
  EXPECT_EQ(steps[0].button, 1);
  EXPECT_EQ(steps[1].keys.size(), 3u);
  EXPECT_EQ(steps[2].frames, 0);
  EXPECT_FLOAT_EQ(steps[3].amount, -5.0f);
  EXPECT_EQ(steps[4].text, " two words");
}

TEST(ScriptParse, MistakesNameTheirLine) {
  EXPECT_EQ(errorOf("settle\nclik x\n"), "s.txt:2: unknown command 'clik' — did you mean 'click'?");
  EXPECT_EQ(errorOf("wait 1e99\n"), "s.txt:1: '1e99' must be a whole number in [0, 100000]");
  EXPECT_EQ(errorOf("wait x\n"), "s.txt:1: 'x' is not a number");
  EXPECT_NE(errorOf("click a@2,0.5\n").find("s.txt:1: cannot read the target 'a@2,0.5'"),
            std::string::npos);
  EXPECT_NE(errorOf("key ctrl+\n").find("s.txt:1: cannot read the key chord"), std::string::npos);
  EXPECT_NE(errorOf("drag a\n").find("s.txt:1: 'drag' takes 2 to 3 argument(s)"),
            std::string::npos);
  EXPECT_NE(errorOf("click a sideways\n").find("button 'sideways'"), std::string::npos);
}

TEST(ScriptParse, FuzzFindingsStayFixed) {
  // A line of a form feed: blank to the word splitter, not to the comment check (fuzz_script
  // found the empty word list being indexed; tests/fuzz/regressions/script/form-feed-line).
  EXPECT_TRUE(parseScript("\f\n\v\n", "s.txt").empty());
}

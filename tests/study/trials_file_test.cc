// trials.jsonl: the one reader of the runner and the report.
#include "study/trials_file.h"

#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"

namespace cogrec::study {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseTrialLines(text, "t.jsonl");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TrialLinesTest, CompleteLinesInFileOrderAndACutLastLineLeftOut) {
  const std::string complete = "{\"trial\": 3, \"found\": true}\n{\"trial\": 1}\n";
  const TrialLines file = ParseTrialLines(complete + "{\"trial\": 2, \"fou", "t.jsonl");
  ASSERT_EQ(file.lines.size(), 2u);
  EXPECT_EQ(file.lines[0].line, 1);
  EXPECT_EQ(file.lines[0].trial["trial"], 3);
  EXPECT_EQ(file.lines[0].trial["found"], true);
  EXPECT_EQ(file.lines[1].line, 2);
  EXPECT_EQ(file.lines[1].trial["trial"], 1);
  EXPECT_TRUE(file.partial_last_line);
  EXPECT_EQ(file.complete_size, complete.size());

  const TrialLines whole = ParseTrialLines(complete, "t.jsonl");
  EXPECT_FALSE(whole.partial_last_line);
  EXPECT_EQ(whole.complete_size, complete.size());
  EXPECT_TRUE(ParseTrialLines("", "t.jsonl").lines.empty());
}

TEST(TrialLinesTest, BadLinesNameTheFileAndTheLine) {
  EXPECT_EQ(ErrorOf("{\"trial\": 0}\n{\"trial\": 1,\n"),
            "t.jsonl:2: not valid JSON (syntax error at byte 13)");
  EXPECT_EQ(ErrorOf("{\"trial\": 0}\n[1, 2]\n"),
            "t.jsonl:2: not a trial (a JSON object with an integer \"trial\")");
  EXPECT_EQ(ErrorOf("{\"trial\": \"0\"}\n"),
            "t.jsonl:1: not a trial (a JSON object with an integer \"trial\")");
  EXPECT_EQ(ErrorOf("{\"trial\": 4}\n{\"trial\": 5}\n{\"trial\": 4}\n"),
            "t.jsonl:3: trial 4 appears again (first at line 1)");
  EXPECT_EQ(ErrorOf("{\"trial\": 0}\n\n"), "t.jsonl:2: not valid JSON (syntax error at byte 1)");
}

}  // namespace
}  // namespace cogrec::study

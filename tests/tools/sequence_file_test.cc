#include "tools/report/sequence_file.h"

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace asmv::report {
namespace {

const std::vector<std::string> kParts = {"die_holder", "guidepost_a", "punch"};

TEST(SequenceFileTest, ReadsPlainAndJsonLines) {
  const auto candidates = ParseCandidateSequences(
      "# from the line planner\n"
      "die_holder guidepost_a punch\n"
      "\n"
      "  guidepost_a,die_holder, punch\n"
      "{\"sequence\": [\"punch\", \"die_holder\", \"guidepost_a\"], \"cost\": 3}\n",
      "cands.txt", kParts);
  ASSERT_EQ(candidates.size(), 3u);
  EXPECT_EQ(candidates[0].line, 2);
  EXPECT_EQ(candidates[0].parts, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(candidates[1].line, 4);
  EXPECT_EQ(candidates[1].parts, (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(candidates[2].line, 5);
  EXPECT_EQ(candidates[2].parts, (std::vector<int>{2, 0, 1}));
}

TEST(SequenceFileTest, BadCandidatesNameTheLineAndThePart) {
  using testing::ExpectError;
  ExpectError([] { ParseCandidateSequences("die_holder guidepost_b punch\n", "c.txt", kParts); },
              {"c.txt:1", "unknown part 'guidepost_b'", "did you mean 'guidepost_a'"});
  ExpectError([] { ParseCandidateSequences("\npunch punch die_holder\n", "c.txt", kParts); },
              {"c.txt:2", "part 'punch' appears twice"});
  ExpectError([] { ParseCandidateSequences("punch die_holder\n", "c.txt", kParts); },
              {"c.txt:1", "part 'guidepost_a' is missing"});
  ExpectError([] { ParseCandidateSequences("{\"sequence\": [1, 2]}\n", "c.txt", kParts); },
              {"c.txt:1", "part ids"});
  ExpectError([] { ParseCandidateSequences("{\"sequence\": [\n", "c.txt", kParts); },
              {"c.txt:1", "malformed JSON"});
  ExpectError([] { ParseCandidateSequences("# nothing\n\n", "c.txt", kParts); },
              {"c.txt", "no sequence"});
  ExpectError([] { ReadCandidateSequences("/nonexistent/c.txt", kParts); },
              {"/nonexistent/c.txt", "cannot open"});
}

}  // namespace
}  // namespace asmv::report

#include "planner/precedence_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <type_traits>

#include "tools/base/error.h"

namespace asmv::planner {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& text) {
  try {
    ParsePrecedence(text, "bad.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PrecedenceFileTest, ReadsPairsAndMaps) {
  const PrecedenceSpec spec = ParsePrecedence(
      "parts: [base, peg]\n"
      "direct:\n"
      "  - [workstation, base]\n"
      "  - {before: base, after: peg, reason: mate, detail: peg.tip -> base.hole}\n",
      "ok.yaml");
  ASSERT_EQ(spec.parts.size(), 2u);
  ASSERT_EQ(spec.direct.size(), 2u);
  EXPECT_EQ(spec.direct[0].before, kWorkstation);
  EXPECT_EQ(spec.direct[1].after, PartIndex(2));
  EXPECT_EQ(spec.Name(kWorkstation), "workstation");
  EXPECT_EQ(spec.Name(PartIndex(2)), "peg");
  EXPECT_EQ(spec.direct[1].reason, Reason::kMate);
  EXPECT_EQ(spec.direct[1].where, "ok.yaml:4:5");
  // Written and read back, the file says the same.
  const PrecedenceSpec again = ParsePrecedence(FormatPrecedence(spec), "again.yaml");
  EXPECT_EQ(again.parts, spec.parts);
  ASSERT_EQ(again.direct.size(), 2u);
  EXPECT_EQ(again.direct[1].detail, "peg.tip -> base.hole");
}

TEST(PrecedenceFileTest, BadInputNamesFileAndLine) {
  EXPECT_THAT(ErrorOf("parts: [a, b]\ndirect:\n  - [a, c]\n"),
              HasSubstr("bad.yaml:3:9: unknown part 'c'"));
  EXPECT_THAT(ErrorOf("parts: [a, b, a]\n"), HasSubstr("bad.yaml:1:15: duplicate part 'a'"));
  EXPECT_THAT(ErrorOf("parts: [a, b]\ndirect:\n  - [b, b]\n"),
              HasSubstr("bad.yaml:3:5: part 'b' cannot come before itself"));
  EXPECT_THAT(ErrorOf("parts: [a, b, c]\ndirect:\n  - [a, b]\n  - [b, c]\n  - [c, a]\n"),
              HasSubstr("bad.yaml:3:3: the constraints form a cycle: a -> b -> c -> a"));
  EXPECT_THAT(ErrorOf("parts: [a, b\ndirect: []\n"), HasSubstr("bad.yaml:2:"));
  EXPECT_THAT(ErrorOf("parts: [a, b]\ndirect:\n  - [a, workstation]\n"),
              HasSubstr("bad.yaml:3:9: the workstation can only come first"));
  EXPECT_THAT(ErrorOf("parts: [a]\ndirrect: []\n"),
              HasSubstr("unknown key 'dirrect' (did you mean 'direct'?)"));
  EXPECT_THAT(ErrorOf("direct: []\n"), HasSubstr("missing key 'parts'"));
  EXPECT_THAT(ErrorOf("parts: [a, b]\ndirect:\n  - [a]\n"),
              HasSubstr("bad.yaml:3:5: expected a pair"));
}

TEST(PrecedenceFileTest, TaughtOrderMustBeFeasibleForTheMatrix) {
  const PrecedenceSpec spec = ParsePrecedence("parts: [a, b]\ndirect:\n  - [b, a]\n", "order.yaml");
  try {
    spec.RequireTaughtOrderFeasible();
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("order.yaml:3:5: 'b' before 'a' contradicts the taught order"));
  }
}

// A reference member would let `StatedOracle oracle(ParsePrecedence(...))` dangle; it would
// also delete the copy assignment, so this fails to compile for an oracle that refers to a
// spec it does not own.
static_assert(std::is_copy_assignable_v<StatedOracle>,
              "StatedOracle must keep its own PrecedenceSpec");

TEST(PrecedenceFileTest, StatedOracleKeepsItsOwnSpec) {
  constexpr std::string_view kText = "parts: [base, peg]\ndirect:\n  - [base, peg]\n";
  // The spec ParsePrecedence returns is a temporary, gone after this statement.
  StatedOracle from_temporary(ParsePrecedence(kText, "temporary.yaml"));
  EXPECT_TRUE(from_temporary.Check(PartIndex(1), PartIndex(2)).holds);
  EXPECT_FALSE(from_temporary.Check(kWorkstation, PartIndex(2)).holds);

  // A spec that changes after the oracle was made does not change its answers.
  PrecedenceSpec spec = ParsePrecedence(kText, "changed.yaml");
  StatedOracle from_spec(spec);
  spec.direct.clear();
  EXPECT_TRUE(from_spec.Check(PartIndex(1), PartIndex(2)).holds);
  EXPECT_EQ(from_spec.spec().direct.size(), 1u);
}

}  // namespace
}  // namespace asmv::planner

// The planner commands end to end: `asmv matrix` and `asmv sequences` on precedence files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/test_support.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
using testing::RunAsmv;
using testing::SourceDir;

std::string Data(const std::string& name) { return SourceDir() + "/tests/data/precedence/" + name; }

TEST(PlannerCommandsTest, MatrixJsonHasTheDocumentedKeys) {
  const auto r = RunAsmv({"matrix", "--precedence", Data("die-set.yaml"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parts"].size(), 6u);
  EXPECT_EQ(j["matrix"][2], nlohmann::json::parse("[-9, -9, 0, 1, -1, 0]"));  // Table 1, row P2
  EXPECT_EQ(j["geometric_checks"], 11);
  EXPECT_EQ(j["inferred"], 9);
  EXPECT_EQ(j["sequence_count"], "10");
  int direct = 0;
  for (const auto& c : j["constraints"]) {
    ASSERT_TRUE(c.contains("before") && c.contains("after") && c.contains("kind") &&
                c.contains("reason"));
    direct += c["kind"] == "direct";
  }
  EXPECT_EQ(direct, 7);  // the 1-cells of Table 1
}

TEST(PlannerCommandsTest, MatrixTableLooksLikeThePaper) {
  const auto r = RunAsmv({"matrix", "--precedence", Data("pendulum.yaml")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("P6      -9   -9   -9   -9   -9   -9    0    1   -1\n"));  // Table 2
  EXPECT_THAT(r.out, HasSubstr("geometric checks: 30"));
  EXPECT_THAT(r.out, HasSubstr("feasible sequences: 840"));
}

TEST(PlannerCommandsTest, SequencesStreamWithOffsetAndLimit) {
  const auto all =
      RunAsmv({"sequences", "--precedence", Data("pendulum.yaml"), "--limit", "0", "--json"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const auto every = nlohmann::json::parse(all.out)["sequences"];
  ASSERT_EQ(every.size(), 840u);
  const auto part = RunAsmv({"sequences", "--precedence", Data("pendulum.yaml"), "--offset", "500",
                             "--limit", "7", "--json"});
  ASSERT_EQ(part.exit_code, 0) << part.err;
  const auto some = nlohmann::json::parse(part.out)["sequences"];
  ASSERT_EQ(some.size(), 7u);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(some[k], every[500 + k]);
}

TEST(PlannerCommandsTest, DieSetFirstSequenceAndCount) {
  const auto r = RunAsmv({"sequences", "--precedence", Data("die-set.yaml"), "--limit", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "feasible sequences: 10\n0  P1 P2 P3 P6 P4 P5\n");
  const auto c = RunAsmv({"sequences", "--precedence", Data("die-set.yaml"), "--count"});
  EXPECT_EQ(c.out, "feasible sequences: 10\n");
}

TEST(PlannerCommandsTest, SamplesAreSeeded) {
  const std::vector<std::string> args = {
      "sequences", "--precedence", Data("pendulum.yaml"), "--sample", "5", "--seed", "3"};
  const auto a = RunAsmv(args);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, RunAsmv(args).out);
}

TEST(PlannerCommandsTest, BadInputExitsNonZeroNamingFileAndLine) {
  const std::string dir = testing::MakeTempDir();
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"parts: [a, b]\ndirect:\n  - [a, x]\n", "bad.yaml:3:9: unknown part 'x'"},
      {"parts: [a, a]\n", "bad.yaml:1:12: duplicate part 'a'"},
      {"parts: [a, b]\ndirect:\n  - [a, a]\n", "bad.yaml:3:5: part 'a' cannot come before itself"},
      {"parts: [a, b]\ndirect:\n  - [a, b]\n  - [b, a]\n", "cycle: a -> b -> a"},
      {"parts: [a, b]\ndirect: [[a, b]\n", "bad.yaml:3:1: invalid YAML"},
  };
  for (const Case& c : cases) {
    const std::string path = testing::WriteFile(dir + "/bad.yaml", c.text);
    for (const char* command : {"matrix", "sequences"}) {
      const auto r = RunAsmv({command, "--precedence", path});
      EXPECT_EQ(r.exit_code, 1) << c.text;
      EXPECT_THAT(r.err, HasSubstr(std::string("asmv: error: ") + path.substr(0, path.size() - 8)));
      EXPECT_THAT(r.err, HasSubstr(c.message));
      EXPECT_EQ(r.out, "") << "no partial output on error";
    }
  }
  // More parts than a product may have: refused at the list, before any matrix is made.
  std::string many = "parts: [p0";
  for (int k = 1; k <= 4096; ++k) many += ", p" + std::to_string(k);
  const auto too_many = RunAsmv({"matrix", "--precedence", testing::WriteFile(dir + "/many.yaml", many + "]\n")});
  EXPECT_EQ(too_many.exit_code, 1);
  EXPECT_THAT(too_many.err, HasSubstr("many.yaml:1:8: 4097 parts, more than the 4096 a product may have"));
  const auto missing = RunAsmv({"matrix", "--precedence", dir + "/none.yaml"});
  EXPECT_EQ(missing.exit_code, 2);  // a usage error: the file does not exist
  EXPECT_THAT(missing.err, HasSubstr("none.yaml"));
  // Values that were accepted silently: -1 became 2^64 - 1; an offset past the count printed
  // nothing. The die-set has 10 sequences.
  for (const char* option : {"--limit", "--seed", "--memory-budget"}) {
    const auto r = RunAsmv({"sequences", "--precedence", Data("die-set.yaml"), option, "-1"});
    EXPECT_EQ(r.exit_code, 2) << option;
    EXPECT_THAT(r.err, HasSubstr(std::string(option) + ": must be 0 or more, got -1"));
  }
  const auto past = RunAsmv({"sequences", "--precedence", Data("die-set.yaml"), "--offset", "10"});
  EXPECT_EQ(past.exit_code, 1);
  EXPECT_THAT(past.err, HasSubstr("--offset: 10 is past the 10 feasible sequences (ranks 0 to 9)"));
  EXPECT_EQ(RunAsmv({"sequences", "--precedence", Data("die-set.yaml"), "--offset", "9"}).exit_code, 0);
  const auto offset =
      RunAsmv({"sequences", "--precedence", Data("die-set.yaml"), "--offset", "-3"});
  EXPECT_EQ(offset.exit_code, 1);
  EXPECT_THAT(offset.err, HasSubstr("--offset"));
}

}  // namespace
}  // namespace asmv

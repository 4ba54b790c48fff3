// asmv run and asmv report: the run folder of the die-set, its determinism, and bad folders.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <string>

#include "tests/test_support.h"

namespace asmv::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string DieSet() { return SourceDir() + "/scenes/die-set"; }

// Every file below `dir` by its path relative to it, with its bytes.
std::map<std::string, std::string> FolderFiles(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file())
      files[fs::relative(entry.path(), dir).string()] = ReadFile(entry.path());
  }
  return files;
}

// The part of index.html drawn from run.json (timings, jobs), which differs between runs.
std::string WithoutRunSection(const std::string& page) {
  static const std::regex section("<!-- run.json -->[\\s\\S]*<!-- /run.json -->");
  return std::regex_replace(page, section, "");
}

TEST(RunCommand, DieSetFolderLayoutSameBytesForAnyJobsAndReportRebuildsIt) {
  const std::string a = MakeTempDir() + "/run";
  const std::string b = MakeTempDir() + "/run";
  const CommandResult first = RunAsmv({"run", DieSet(), "-o", a, "--jobs", "1"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_THAT(first.out, HasSubstr("report: " + a + "/index.html"));
  EXPECT_THAT(first.out, HasSubstr("10 feasible sequences, 10 checked (all): 10 valid"));
  EXPECT_THAT(first.err, HasSubstr("checking 10 sequences"));

  // docs/formats.md, "Run folder". Of the die-set's direct constraints one comes from a
  // sweep (guidepost_b's path passes through the punch holder, constraint 8 in plan.json's
  // order: by column, then row), so one constraint picture; the first 3 valid sequences have
  // filmstrips of 6 steps each.
  const std::map<std::string, std::string> files = FolderFiles(a);
  for (const char* name : {"plan.json", "validation/sequences.jsonl", "validation/summary.json",
                           "validation/lattice.jsonl", "validation/run.json", "precedence.dot",
                           "precedence.svg", "index.html", "images/sequence_0_step_0.png",
                           "images/sequence_2_step_5.png", "images/constraint_8.png"}) {
    EXPECT_EQ(files.count(name), 1u) << name;
  }
  EXPECT_EQ(files.count("images/sequence_3_step_0.png"), 0u);
  int images = 0;
  for (const auto& [name, bytes] : files) images += name.rfind("images/", 0) == 0;
  EXPECT_EQ(images, 1 + 3 * 6);

  // index.html is written last: no file of the folder is newer.
  const auto index_time = fs::last_write_time(a + "/index.html");
  for (const auto& [name, bytes] : files) {
    EXPECT_LE(fs::last_write_time(a + "/" + name), index_time) << name;
  }

  const CommandResult second = RunAsmv({"run", DieSet(), "-o", b, "--jobs", "2"});
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const std::map<std::string, std::string> other = FolderFiles(b);
  ASSERT_EQ(other.size(), files.size());
  for (const auto& [name, bytes] : files) {
    if (name == "validation/run.json") continue;  // timings and jobs
    if (name == "index.html") {
      EXPECT_EQ(WithoutRunSection(other.at(name)), WithoutRunSection(bytes));
      continue;
    }
    EXPECT_TRUE(other.at(name) == bytes) << name << " differs between --jobs 1 and --jobs 2";
  }

  // asmv report makes the same page again from the folder.
  fs::remove(a + "/index.html");
  fs::remove_all(a + "/images");
  const CommandResult rebuilt = RunAsmv({"report", a});
  ASSERT_EQ(rebuilt.exit_code, 0) << rebuilt.err;
  EXPECT_THAT(rebuilt.out, HasSubstr("report: " + a + "/index.html"));
  EXPECT_TRUE(FolderFiles(a) == files) << "asmv report made other bytes";

  // Counted otherwise (as by a version that swept fewer pairs), the sweeps and casts do not
  // make the plan another; a constraint of its own does.
  const std::string plan_path = a + "/plan.json";
  const std::string plan = ReadFile(plan_path);
  WriteFile(plan_path, std::regex_replace(std::regex_replace(plan, std::regex("\"sweeps\": [0-9]+"),
                                                             "\"sweeps\": 5"),
                                          std::regex("\"casts\": [0-9]+"), "\"casts\": 7"));
  ASSERT_NE(ReadFile(plan_path), plan);
  const CommandResult recounted = RunAsmv({"report", a});
  EXPECT_EQ(recounted.exit_code, 0) << recounted.err;
  WriteFile(plan_path, std::regex_replace(plan, std::regex("\"sequence_count\": \"[0-9]+\""),
                                          "\"sequence_count\": \"11\""));
  ASSERT_NE(ReadFile(plan_path), plan);
  const CommandResult changed = RunAsmv({"report", a});
  EXPECT_EQ(changed.exit_code, 1);
  EXPECT_THAT(changed.err, HasSubstr("no longer gives this plan"));
}

TEST(RunCommand, AFailedRunLeavesNoIndexBehind) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/index.html", "an earlier report");
  const std::string scene = WriteFile(MakeTempDir() + "/scene.yaml", "version: 1\nparts: [\n");
  const CommandResult result = RunAsmv({"run", scene, "-o", dir});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_THAT(result.err, HasSubstr("scene.yaml"));
  EXPECT_FALSE(fs::exists(dir + "/index.html"));
}

TEST(ReportCommand, MissingOrBrokenRunFolderIsAClearError) {
  const std::string missing = MakeTempDir() + "/nothing";
  CommandResult result = RunAsmv({"report", missing});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr(missing + ": no such folder"));

  const std::string empty = MakeTempDir();
  result = RunAsmv({"report", empty});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("plan.json: missing"));
  EXPECT_THAT(result.err, HasSubstr("not the folder of a finished `asmv run`"));

  WriteFile(
      empty + "/plan.json",
      R"({"parts": [], "matrix": [], "constraints": [], "geometric_checks": 0, "inferred": 0})");
  WriteFile(empty + "/validation/summary.json", "{\"scene\": ");
  result = RunAsmv({"report", empty});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("validation/summary.json: not valid JSON"));

  WriteFile(empty + "/validation/summary.json", "{\"scene\": \"x\"}");
  result = RunAsmv({"report", empty});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("validation/summary.json: no \"selection\""));
  EXPECT_FALSE(fs::exists(empty + "/index.html"));
}

}  // namespace
}  // namespace asmv::testing

// asmv plan on the shipped scenes and on broken copies of the die-set, through the command
// line. Expected tables are the paper's (Tables 1 and 2), typed in from it.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/test_support.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
using testing::MakeTempDir;
using testing::RunAsmv;
using testing::SourceDir;
using Json = nlohmann::json;
constexpr int X = -9;

const std::vector<std::vector<int>> kTable1 = {
    {1, -1, -1, -1, -1, -1}, {X, 1, 1, -1, -1, 1}, {X, X, 0, 1, -1, 0},
    {X, X, X, 1, -1, 0},     {X, X, X, X, 1, 0},   {X, X, X, X, X, 0},
};
const std::vector<std::vector<int>> kTable2 = {
    {1, -1, -1, -1, -1, -1, -1, -1, -1}, {X, 1, 1, 1, 1, 1, -1, -1, -1}, {X, X, 0, 0, 0, 0, 1, 0, -1},
    {X, X, X, 0, 0, 0, 1, 0, -1},        {X, X, X, X, 0, 0, 0, 0, 1},    {X, X, X, X, X, 0, 0, 0, 1},
    {X, X, X, X, X, X, 0, 1, -1},        {X, X, X, X, X, X, X, 0, 1},    {X, X, X, X, X, X, X, X, 1},
};

Json PlanJson(const std::vector<std::string>& extra_args, const std::string& scene) {
  std::vector<std::string> args = {"plan", scene, "--json"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const auto result = RunAsmv(args);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return Json::parse(result.out);
}

TEST(PlanCommandTest, DieSetGivesTable1) {
  const Json out = PlanJson({}, SourceDir() + "/scenes/die-set");
  EXPECT_EQ(out["matrix"].get<std::vector<std::vector<int>>>(), kTable1);
  EXPECT_EQ(out["geometric_checks"], 11);
  EXPECT_EQ(out["sequence_count"], "10");
  const std::vector<std::string> parts = out["parts"];
  ASSERT_EQ(parts.size(), 6u);
  // The paper's first sequence in the tree: P1 P2 P3 P6 P4 P5.
  EXPECT_EQ(out["sequences"][0].get<std::vector<std::string>>(),
            (std::vector<std::string>{parts[0], parts[1], parts[2], parts[5], parts[3], parts[4]}));
  bool found = false;
  for (const Json& c : out["constraints"]) {
    if (c["before"] == parts[2] && c["after"] == parts[3]) {
      found = true;
      EXPECT_EQ(c["kind"], "direct");
      EXPECT_EQ(c["reason"], "part-sweep");  // P3 cannot be inserted once P4 is in place
      EXPECT_EQ(c["evidence"]["moving_body"], parts[2]);
      EXPECT_GT(c["evidence"]["depth_m"].get<double>(), 0.5e-3);  // beyond the scene's touch tolerance
      EXPECT_GE(c["evidence"]["sample"].get<int>(), 0);
      EXPECT_EQ(c["evidence"]["point_m"].size(), 3u);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(out["mates"].size(), 6u);
  EXPECT_TRUE(out["warnings"].is_array());
}

TEST(PlanCommandTest, PendulumGivesTable2) {
  const Json out = PlanJson({"--limit", "0"}, SourceDir() + "/scenes/pendulum");
  EXPECT_EQ(out["matrix"].get<std::vector<std::vector<int>>>(), kTable2);
  EXPECT_EQ(out["geometric_checks"], 30);
  EXPECT_EQ(out["sequence_count"], "840");
  EXPECT_EQ(out["sequences"].size(), 840u);
}

TEST(PlanCommandTest, CheckAllAsksEveryCellAndAgrees) {
  const Json out = PlanJson({"--check-all"}, SourceDir() + "/scenes/die-set");
  EXPECT_EQ(out["geometric_checks"], 21);  // every cell of the upper triangle, m(0,1) too
  const auto cells = out["matrix"].get<std::vector<std::vector<int>>>();
  for (size_t i = 0; i < kTable1.size(); ++i) {
    for (size_t j = 0; j < kTable1[i].size(); ++j) {
      if (kTable1[i][j] == 1 || kTable1[i][j] == 0) {
        EXPECT_EQ(cells[i][j], kTable1[i][j]) << i << "," << j + 1;
      }
    }
  }
  EXPECT_EQ(out["sequence_count"], "10");
}

TEST(PlanCommandTest, SameOutputWhateverTheThreadCount) {
  const std::string scene = SourceDir() + "/scenes/pendulum";
  const auto one = RunAsmv({"plan", scene, "--json", "--threads", "1", "--robot-sweeps"});
  const auto two = RunAsmv({"plan", scene, "--json", "--threads", "2", "--robot-sweeps"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out, two.out);
}

TEST(PlanCommandTest, ExportedPrecedenceGivesTheSameSequences) {
  const std::string dir = MakeTempDir();
  const auto plan = RunAsmv({"plan", SourceDir() + "/scenes/die-set", "--export-precedence", dir + "/p.yaml"});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const auto count = RunAsmv({"sequences", "--precedence", dir + "/p.yaml", "--count"});
  EXPECT_EQ(count.exit_code, 0) << count.err;
  EXPECT_THAT(count.out, HasSubstr("10"));
}

// A copy of the die-set whose files the test may break.
class BrokenDieSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir() + "/die-set";
    std::filesystem::copy(SourceDir() + "/scenes/die-set", dir_, std::filesystem::copy_options::recursive);
    std::string scene = Read(dir_ + "/scene.yaml");
    scene = std::regex_replace(scene, std::regex("\\.\\./\\.\\./robots/"), SourceDir() + "/robots/");
    Write(dir_ + "/scene.yaml", scene);
    // The tests edit the CSVs by hand, so the trace keeps no record of the CSVs written.
    const std::string trace = Read(dir_ + "/trace.yaml");
    Write(dir_ + "/trace.yaml",
          std::regex_replace(trace, std::regex(" *samples_(bytes|fnv1a):[^\n]*\n"), ""));
  }
  static std::string Read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  static void Write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
  // Replaces line `line` (1-based) of a file.
  void ReplaceLine(const std::string& file, int line, const std::string& text) {
    std::istringstream in(Read(dir_ + "/" + file));
    std::string out, current;
    for (int k = 1; std::getline(in, current); ++k) out += (k == line ? text : current) + "\n";
    Write(dir_ + "/" + file, out);
  }
  std::vector<std::string> Line(const std::string& file, int line) {
    std::istringstream in(Read(dir_ + "/" + file));
    std::string current;
    for (int k = 1; std::getline(in, current) && k < line; ++k) {
    }
    std::vector<std::string> fields;
    std::stringstream s(current);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    return fields;
  }
  static std::string Join(const std::vector<std::string>& fields) {
    std::string text;
    for (const std::string& f : fields) text += (text.empty() ? "" : ",") + f;
    return text;
  }
  testing::CommandResult Plan() { return RunAsmv({"plan", dir_}); }
  std::string dir_;
};

TEST_F(BrokenDieSetTest, CopyPlansCleanly) { EXPECT_EQ(Plan().exit_code, 0) << Plan().err; }

TEST_F(BrokenDieSetTest, UnknownPart) {
  Write(dir_ + "/trace.yaml", std::regex_replace(Read(dir_ + "/trace.yaml"), std::regex("part: punch\n"), "part: hammer\n"));
  const auto r = Plan();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("trace.yaml:"));
  EXPECT_THAT(r.err, HasSubstr("unknown part 'hammer'"));
}

TEST_F(BrokenDieSetTest, TimeNotIncreasing) {
  std::vector<std::string> row = Line("trace_punch.csv", 10);
  row[0] = Line("trace_punch.csv", 9)[0];
  ReplaceLine("trace_punch.csv", 10, Join(row));
  const auto r = Plan();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("trace_punch.csv:10:"));
  EXPECT_THAT(r.err, HasSubstr("times must increase"));
}

TEST_F(BrokenDieSetTest, NanSample) {
  std::vector<std::string> row = Line("trace_guidepost_a.csv", 50);
  row[2] = "nan";
  ReplaceLine("trace_guidepost_a.csv", 50, Join(row));
  const auto r = Plan();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("trace_guidepost_a.csv:50:"));
  EXPECT_THAT(r.err, HasSubstr("not finite"));
}

TEST_F(BrokenDieSetTest, QuaternionFarFromUnitLength) {
  std::vector<std::string> row = Line("trace_die_holder.csv", 7);
  row[4] = "0.5";
  row[5] = "0.5";
  row[6] = "0";
  row[7] = "0";
  ReplaceLine("trace_die_holder.csv", 7, Join(row));
  const auto r = Plan();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("trace_die_holder.csv:7:"));
  EXPECT_THAT(r.err, HasSubstr("quaternion"));
}

TEST_F(BrokenDieSetTest, ReleaseFarFromAnyReferenceFrame) {
  // The punch's release sample (the CSV's last line) moved 40 mm sideways.
  std::istringstream in(Read(dir_ + "/trace_punch.csv"));
  int lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  std::vector<std::string> row = Line("trace_punch.csv", lines);
  row[1] = std::to_string(std::stod(row[1]) + 0.04);
  ReplaceLine("trace_punch.csv", lines, Join(row));
  const auto r = Plan();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("(punch)"));
  EXPECT_THAT(r.err, HasSubstr("lines up with no free reference frame"));
  EXPECT_THAT(r.err, HasSubstr("nearest: punch.head to punch_holder.punch_hole"));
}

TEST_F(BrokenDieSetTest, UnreachableSample) {
  // Sample 60 of the guidepost_b task (CSV line 62) 3 m away: beyond the arm's reach.
  std::vector<std::string> row = Line("trace_guidepost_b.csv", 62);
  row[1] = std::to_string(std::stod(row[1]) + 3.0);
  ReplaceLine("trace_guidepost_b.csv", 62, Join(row));
  const auto r = Plan();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("task 3 (guidepost_b)"));
  EXPECT_THAT(r.err, HasSubstr("unreachable by the robot: 60 (t = 0.667 s)"));
}

}  // namespace
}  // namespace asmv

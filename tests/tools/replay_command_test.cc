// asmv replay on the shipped bridge: the timeline for people and as JSON, the result files
// (one CSV row per record, finite, the joints equal to the kinematic replay's), the
// unstable order of scenes/bridge/README.md, determinism, bad input, a scene without robot.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "sim/plan_pipeline.h"
#include "tests/test_support.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
using testing::MakeTempDir;
using ::testing::Not;
using testing::ReadFile;
using testing::RunAsmv;
namespace fs = std::filesystem;

std::string Bridge() { return testing::SourceDir() + "/scenes/bridge"; }

// The rows of a CSV file, each split at commas; the header first.
std::vector<std::vector<std::string>> Csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    rows.push_back(std::move(fields));
  }
  return rows;
}

double Number(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << text;
  return value;
}

// A copy of the bridge with its paths made absolute, for tests that change its scene file.
std::string BridgeCopy() {
  const std::string dir = MakeTempDir() + "/bridge";
  fs::copy(Bridge(), dir, fs::copy_options::recursive);
  std::string scene = ReadFile(dir + "/scene.yaml");
  scene = std::regex_replace(scene, std::regex("\\.\\./\\.\\./robots/"),
                             testing::SourceDir() + "/robots/");
  testing::WriteFile(dir + "/scene.yaml", scene);
  return dir;
}

// The taught order: one line per event (grasp, release, snap, settle for each of the four
// tasks, and post_b touching the table where it is set down and slid in), every settle
// stable; the files hold one row per record, finite, with the kinematic replay's joints.
TEST(ReplayCommandTest, TaughtBridgeWritesTheTimelineAndTheRecords) {
  const std::string out = MakeTempDir() + "/run";
  const auto r = RunAsmv({"replay", Bridge(), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("post_a post_b beam tower (the taught order)"));
  EXPECT_THAT(r.out, HasSubstr("4 of 4 tasks, 4 settle(s) stable"));
  std::istringstream lines(r.out);
  int events = 0;
  for (std::string line; std::getline(lines, line);) {
    events += std::regex_search(line, std::regex("^ +[0-9]+\\.[0-9]{3}  [0-3] "));
  }
  EXPECT_EQ(events, 4 * 4 + 1);
  EXPECT_THAT(r.out, HasSubstr("post_b touches workstation"));

  const nlohmann::json timeline = nlohmann::json::parse(ReadFile(out + "/timeline.json"));
  EXPECT_EQ(timeline["sequence"], nlohmann::json({"post_a", "post_b", "beam", "tower"}));
  EXPECT_TRUE(timeline["taught_order"].get<bool>());
  ASSERT_EQ(timeline["tasks"].size(), 4u);
  for (const auto& task : timeline["tasks"]) {
    const auto& events_json = task["events"];
    EXPECT_EQ(events_json.front()["event"], "grasp");
    EXPECT_EQ(events_json.back()["event"], "settle");
    EXPECT_EQ(events_json.back()["verdict"], "stable");
    double time = 0;
    for (const auto& e : events_json) {  // in time order
      EXPECT_GE(e["time_s"].get<double>(), time);
      time = e["time_s"].get<double>();
    }
  }
  const size_t records = timeline["records"].get<size_t>();

  // joints.csv: the header names the joints; one row per record; the rows at the trace's
  // samples hold the kinematic replay's joint values exactly (shortest round-trip text).
  const auto joints = Csv(out + "/joints.csv");
  ASSERT_EQ(joints.size(), records + 1);
  EXPECT_EQ(joints[0], (std::vector<std::string>{
                           "time_s", "task", "part", "shoulder_pan_joint", "shoulder_lift_joint",
                           "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
  for (size_t k = 1; k < joints.size(); ++k) {
    ASSERT_EQ(joints[k].size(), 9u);
    for (size_t c : {0, 3, 4, 5, 6, 7, 8}) EXPECT_TRUE(std::isfinite(Number(joints[k][c])));
  }
  sim::PlanRequest request;
  request.scene_path = Bridge();
  const sim::PlanResult plan = sim::RunPlanPipeline(request);
  size_t row = 1;
  for (const sim::TaskReplay& task : plan.replay.tasks) {
    for (size_t s = 0; s + 1 < task.X_WP.size(); ++s, ++row) {  // grasp to release
      ASSERT_LT(row, joints.size());
      EXPECT_EQ(joints[row][2], task.part);
      for (int j = 0; j < 6; ++j)
        EXPECT_EQ(Number(joints[row][3 + j]), task.q[s][j]) << task.part << " " << s;
    }
    while (row < joints.size() && joints[row][2] == task.part) ++row;  // its settle
  }
  EXPECT_EQ(row, joints.size());

  // poses.csv: one row per part in the world per record (1, 2, 3, then 4 parts), unit
  // quaternions.
  const auto poses = Csv(out + "/poses.csv");
  EXPECT_EQ(poses[0],
            (std::vector<std::string>{"time_s", "part", "x", "y", "z", "qw", "qx", "qy", "qz"}));
  size_t expected_rows = 0;
  for (size_t k = 1; k < joints.size(); ++k) expected_rows += std::stoul(joints[k][1]) + 1;
  ASSERT_EQ(poses.size(), expected_rows + 1);
  constexpr double kUnitTolerance = 1e-12;  // a normalized quaternion, rounded
  for (size_t k = 1; k < poses.size(); ++k) {
    ASSERT_EQ(poses[k].size(), 9u);
    double norm2 = 0;
    for (size_t c = 2; c < 9; ++c) EXPECT_TRUE(std::isfinite(Number(poses[k][c])));
    for (size_t c = 5; c < 9; ++c) norm2 += Number(poses[k][c]) * Number(poses[k][c]);
    EXPECT_NEAR(norm2, 1.0, kUnitTolerance);
    EXPECT_GE(Number(poses[k][5]), 0.0);
  }
}

// scenes/bridge/README.md, rank 4: post_a beam post_b tower fails at step 1, the beam on post_a
// alone tipping. The replay says so at step 1 and goes on with post_b and the tower.
TEST(ReplayCommandTest, UnstableOrderShowsTheBeamTippingAtStepOne) {
  const auto r = RunAsmv({"replay", Bridge(), "--sequence", "post_a beam post_b tower"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, Not(HasSubstr("taught order")));
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex("  1    beam +settle +unstable after [0-9.]+ s: 'beam' moved first")))
      << r.out;
  EXPECT_THAT(r.out, HasSubstr("3    tower             settle"));
  EXPECT_THAT(r.out, HasSubstr("4 of 4 tasks, 1 settle(s) stable"));
}

// The JSON printed is timeline.json; the same bytes on every run; a candidate breaking the
// extracted constraint names it.
TEST(ReplayCommandTest, JsonIsTheTimelineAndTheSameOnEveryRun) {
  const std::string dir = MakeTempDir();
  const auto one = RunAsmv({"replay", Bridge(), "--sequence", "beam post_a post_b tower", "--json",
                            "--out", dir + "/one"});
  const auto two = RunAsmv({"replay", Bridge(), "--sequence", "beam post_a post_b tower", "--json",
                            "--out", dir + "/two"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(one.out, ReadFile(dir + "/one/timeline.json"));
  for (const char* file : {"joints.csv", "poses.csv"})
    EXPECT_EQ(ReadFile(dir + "/one/" + file), ReadFile(dir + "/two/" + file));
  const nlohmann::json timeline = nlohmann::json::parse(one.out);
  EXPECT_EQ(timeline["violates"], nlohmann::json::array({"post_a before beam"}));
  // The beam first, alone in the air where the posts will be: it falls.
  EXPECT_EQ(timeline["tasks"][0]["events"].back()["verdict"], "unstable");
}

// --rate: a record every 1/rate s of simulated time (and one at the end).
TEST(ReplayCommandTest, RateSetsTheRecordGrid) {
  const std::string out = MakeTempDir() + "/run";
  const auto r = RunAsmv({"replay", Bridge(), "--rate", "20", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto joints = Csv(out + "/joints.csv");
  const nlohmann::json timeline = nlohmann::json::parse(ReadFile(out + "/timeline.json"));
  EXPECT_EQ(timeline["record_rate_hz"], 20.0);
  ASSERT_GT(joints.size(), 3u);
  for (size_t k = 1; k + 1 < joints.size(); ++k) EXPECT_EQ(Number(joints[k][0]), (k - 1) / 20.0);
  EXPECT_EQ(Number(joints.back()[0]), timeline["simulated_s"].get<double>());
}

TEST(ReplayCommandTest, BadSequencesAreRejectedWithTheName) {
  const auto unknown = RunAsmv({"replay", Bridge(), "--sequence", "post_a post_b beam towr"});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_THAT(unknown.err, HasSubstr("--sequence:1:"));
  EXPECT_THAT(unknown.err, HasSubstr("towr"));
  const auto twice = RunAsmv({"replay", Bridge(), "--sequence", "post_a post_b beam beam"});
  EXPECT_EQ(twice.exit_code, 1);
  EXPECT_THAT(twice.err, HasSubstr("part 'beam' appears twice"));
  const auto missing = RunAsmv({"replay", Bridge(), "--sequence", "post_a post_b beam"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, HasSubstr("part 'tower' is missing"));
}

TEST(ReplayCommandTest, NonPositiveRateIsAUsageError) {
  for (const char* rate : {"0", "-5"}) {
    const std::string out = MakeTempDir() + "/run";
    const auto r = RunAsmv({"replay", Bridge(), "--rate", rate, "--out", out});
    EXPECT_EQ(r.exit_code, 2) << rate;
    EXPECT_THAT(r.err, HasSubstr("--rate: must be more than 0"))
        << rate;
    EXPECT_FALSE(fs::exists(out)) << rate;
  }
}

TEST(ReplayCommandTest, SceneWithoutATraceIsRejected) {
  const std::string dir = BridgeCopy();
  const std::string scene =
      std::regex_replace(ReadFile(dir + "/scene.yaml"), std::regex("trace: trace.yaml\n"), "");
  testing::WriteFile(dir + "/scene.yaml", scene);
  const std::string out = MakeTempDir() + "/run";
  const auto r = RunAsmv({"replay", dir, "--out", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("scene.yaml: the scene names no trace"));
  EXPECT_FALSE(fs::exists(out + "/timeline.json"));
}

// Without a robot the parts move alone, held at the taught TCP: the output says so, and there
// are no joints to write.
TEST(ReplayCommandTest, SceneWithoutARobotReplaysThePartsAlone) {
  const std::string dir = BridgeCopy();
  std::string scene = ReadFile(dir + "/scene.yaml");
  scene = std::regex_replace(scene, std::regex("robot:\n(  .*\n)+"), "");
  testing::WriteFile(dir + "/scene.yaml", scene);
  const std::string out = MakeTempDir() + "/run";
  const auto r = RunAsmv({"replay", dir, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("no robot in the scene: the parts move alone"));
  EXPECT_THAT(r.out, HasSubstr("4 of 4 tasks, 4 settle(s) stable"));
  EXPECT_FALSE(fs::exists(out + "/joints.csv"));
  const nlohmann::json timeline = nlohmann::json::parse(ReadFile(out + "/timeline.json"));
  EXPECT_FALSE(timeline["robot"].get<bool>());
  EXPECT_TRUE(timeline["joints"].empty());
  // Every record has at least the part being carried.
  EXPECT_GE(Csv(out + "/poses.csv").size() - 1, timeline["records"].get<size_t>());
}

}  // namespace
}  // namespace asmv

// asmv validate on the shipped bridge: the hand-worked verdicts of scenes/bridge/README.md
// from the simulation, the result files, determinism over --jobs, resuming, bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/test_support.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
using testing::RunAsmv;
namespace fs = std::filesystem;

std::string Bridge() { return testing::SourceDir() + "/scenes/bridge"; }

std::vector<nlohmann::json> Rows(const std::string& path) {
  std::vector<nlohmann::json> rows;
  std::istringstream in(testing::ReadFile(path));
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

// scenes/bridge/README.md, worked out by hand: letters a = post_a, b = post_b, m = beam,
// t = tower; the beam tips when placed before post_b (a cantilever on post_a), post_b is
// blocked once the tower stands (the gripper's palm passes through it).
const std::map<std::string, std::pair<std::string, int>> kBridgeVerdicts = {
    {"post_a post_b tower beam", {"valid", -1}},    {"post_a post_b beam tower", {"valid", -1}},
    {"post_b post_a tower beam", {"valid", -1}},    {"post_b post_a beam tower", {"valid", -1}},
    {"post_b tower post_a beam", {"valid", -1}},    {"post_a tower beam post_b", {"unstable", 2}},
    {"post_a beam post_b tower", {"unstable", 1}},  {"post_a beam tower post_b", {"unstable", 1}},
    {"tower post_a beam post_b", {"unstable", 2}},  {"post_a tower post_b beam", {"blocked", 2}},
    {"tower post_a post_b beam", {"blocked", 2}},   {"tower post_b post_a beam", {"blocked", 1}},
};

std::string Joined(const nlohmann::json& ids) {
  std::string text;
  for (const auto& id : ids) {
    if (!text.empty()) text += ' ';
    text += id.get<std::string>();
  }
  return text;
}

TEST(ValidateCommandTest, BridgeVerdictsAreTheHandWorkedOnes) {
  const std::string out = testing::MakeTempDir() + "/run";
  const auto r = RunAsmv({"validate", Bridge(), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("taught sequence: valid"));
  const auto rows = Rows(out + "/sequences.jsonl");
  ASSERT_EQ(rows.size(), 12u);
  for (size_t k = 0; k < rows.size(); ++k) {
    const nlohmann::json& row = rows[k];
    EXPECT_EQ(row["rank"], std::to_string(k));
    const std::string sequence = Joined(row["sequence"]);
    ASSERT_TRUE(kBridgeVerdicts.count(sequence)) << sequence;
    const auto& [verdict, step] = kBridgeVerdicts.at(sequence);
    EXPECT_EQ(row["verdict"], verdict) << sequence;
    if (step < 0) {
      EXPECT_TRUE(row["step"].is_null());
      continue;
    }
    EXPECT_EQ(row["step"], step) << sequence;
    if (verdict == "unstable") {
      EXPECT_EQ(row["part"], "beam");
      EXPECT_EQ(row["evidence"]["first_moved"], "beam");
      EXPECT_GT(row["evidence"]["moved"][0]["tilt_deg"].get<double>(), 1.0);
    } else {
      EXPECT_EQ(row["part"], "post_b");
      EXPECT_EQ(row["evidence"]["obstacle"], "tower");
      EXPECT_EQ(row["evidence"]["by"], "robot");
    }
  }
  const nlohmann::json summary = nlohmann::json::parse(testing::ReadFile(out + "/summary.json"));
  EXPECT_EQ(summary["all_feasible_counts"]["valid"], "5");
  EXPECT_EQ(summary["all_feasible_counts"]["unstable"], "4");
  EXPECT_EQ(summary["all_feasible_counts"]["blocked"], "3");
  EXPECT_EQ(summary["feasible_sequences"], "12");
  EXPECT_FALSE(fs::exists(out + "/settled.journal.jsonl"));
}

// The same bytes with two workers, and after resuming a run that was cut short: the journal
// holds five finished settles and a last line cut in half, the result files are gone.
TEST(ValidateCommandTest, SameFilesForAnyJobsAndAfterResume) {
  const std::string dir = testing::MakeTempDir();
  ASSERT_EQ(RunAsmv({"validate", Bridge(), "--out", dir + "/one"}).exit_code, 0);
  const auto two = RunAsmv({"validate", Bridge(), "--jobs", "2", "--out", dir + "/two"});
  ASSERT_EQ(two.exit_code, 0) << two.err;
  for (const char* file : {"sequences.jsonl", "summary.json", "lattice.jsonl"}) {
    EXPECT_EQ(testing::ReadFile(dir + "/one/" + file), testing::ReadFile(dir + "/two/" + file)) << file;
  }
  fs::create_directories(dir + "/cut");
  std::istringstream lattice(testing::ReadFile(dir + "/one/lattice.jsonl"));
  std::string journal, line;
  for (int k = 0; k < 5 && std::getline(lattice, line); ++k) journal += line + "\n";
  std::getline(lattice, line);
  journal += line.substr(0, line.size() / 2);  // killed while writing
  testing::WriteFile(dir + "/cut/settled.journal.jsonl", journal);
  const auto resumed = RunAsmv({"validate", Bridge(), "--out", dir + "/cut", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  for (const char* file : {"sequences.jsonl", "summary.json", "lattice.jsonl"}) {
    EXPECT_EQ(testing::ReadFile(dir + "/one/" + file), testing::ReadFile(dir + "/cut/" + file)) << file;
  }
  const nlohmann::json run = nlohmann::json::parse(testing::ReadFile(dir + "/cut/run.json"));
  const nlohmann::json full = nlohmann::json::parse(testing::ReadFile(dir + "/one/summary.json"));
  EXPECT_EQ(run["resumed_subassemblies"], 5);
  EXPECT_EQ(run["settled_this_run"].get<int>() + 5, full["subassemblies_settled"].get<int>());
  // Resuming a finished run settles nothing again.
  ASSERT_EQ(RunAsmv({"validate", Bridge(), "--out", dir + "/one", "--resume"}).exit_code, 0);
  const nlohmann::json again = nlohmann::json::parse(testing::ReadFile(dir + "/one/run.json"));
  EXPECT_EQ(again["settled_this_run"], 0);
  EXPECT_EQ(again["resumed_subassemblies"], full["subassemblies_settled"]);
}

// A real interruption: the die-set's run is killed (SIGKILL, no chance to clean up) once a few
// of its 12 settles are journalled; --resume then finishes it with the same files as a run
// never interrupted, recomputing none of the settles the journal holds.
TEST(ValidateCommandTest, KilledRunResumesToTheSameFiles) {
  const std::string dir = testing::MakeTempDir();
  const std::string die_set = testing::SourceDir() + "/scenes/die-set";
  ASSERT_EQ(RunAsmv({"validate", die_set, "--out", dir + "/whole"}).exit_code, 0);
  const std::string journal = dir + "/cut/settled.journal.jsonl";
  const int pid = testing::StartAsmv({"validate", die_set, "--out", dir + "/cut"});
  ASSERT_GT(pid, 0);
  // Poll until three settles are on disk (a line is written whole, with its newline).
  const auto lines = [&journal] {
    const std::string text = testing::ReadFile(journal);
    return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  };
  int status = 0;
  bool exited = false;
  while (lines() < 3 && !exited) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    exited = waitpid(pid, &status, WNOHANG) == pid;
  }
  ASSERT_FALSE(exited) << "the run ended before it could be interrupted";
  kill(pid, SIGKILL);
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(dir + "/cut/summary.json"));  // nothing looks finished
  const int journalled = lines();
  const auto resumed = RunAsmv({"validate", die_set, "--out", dir + "/cut", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  for (const char* file : {"sequences.jsonl", "summary.json", "lattice.jsonl"}) {
    EXPECT_EQ(testing::ReadFile(dir + "/whole/" + file), testing::ReadFile(dir + "/cut/" + file)) << file;
  }
  EXPECT_FALSE(fs::exists(journal));
  const nlohmann::json run = nlohmann::json::parse(testing::ReadFile(dir + "/cut/run.json"));
  const nlohmann::json whole = nlohmann::json::parse(testing::ReadFile(dir + "/whole/summary.json"));
  EXPECT_GE(run["resumed_subassemblies"].get<int>(), journalled);
  EXPECT_EQ(run["settled_this_run"].get<int>() + run["resumed_subassemblies"].get<int>(),
            whole["subassemblies_settled"].get<int>());
}

// A candidate from elsewhere that breaks the mate constraint is checked physically: the beam
// first lies in the air where the posts will be, and falls.
TEST(ValidateCommandTest, CandidatesAreCheckedAndNameTheBrokenConstraint) {
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/candidates.txt",
                     "# from the line planner\n"
                     "post_a post_b beam tower\n"
                     "{\"sequence\": [\"beam\", \"post_a\", \"post_b\", \"tower\"]}\n");
  const auto r = RunAsmv({"validate", Bridge(), "--sequences", dir + "/candidates.txt", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  ASSERT_EQ(out["sequences"].size(), 2u);
  EXPECT_EQ(out["sequences"][0]["verdict"], "valid");
  EXPECT_TRUE(out["sequences"][0]["violates"].empty());
  EXPECT_EQ(out["sequences"][1]["verdict"], "unstable");
  EXPECT_EQ(out["sequences"][1]["step"], 0);
  EXPECT_TRUE(out["sequences"][1]["rank"].is_null());
  EXPECT_EQ(out["sequences"][1]["violates"], nlohmann::json::array({"post_a before beam"}));
}

// The pendulum's 840 sequences (the paper's Table 2) past a list limit of 100: no rows, but
// every subassembly settled and every placement judged, so the exact counts by verdict and
// lattice.jsonl are those of the listed run, whose rows, tallied one by one, give the same
// counts (enumeration against the lattice's dynamic programming). Summary and terminal say
// the rows were not listed.
TEST(ValidateCommandTest, PastTheListLimitTheCountsStayExactWithoutRows) {
  const std::string dir = testing::MakeTempDir();
  const std::string pendulum = testing::SourceDir() + "/scenes/pendulum";
  const auto listed = RunAsmv({"validate", pendulum, "--jobs", "2", "--out", dir + "/listed"});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  const auto unlisted = RunAsmv(
      {"validate", pendulum, "--jobs", "2", "--list-limit", "100", "--out", dir + "/unlisted"});
  ASSERT_EQ(unlisted.exit_code, 0) << unlisted.err;

  const auto rows = Rows(dir + "/listed/sequences.jsonl");
  ASSERT_EQ(rows.size(), 840u);
  std::map<std::string, long> tally;
  for (const nlohmann::json& row : rows) ++tally[row["verdict"].get<std::string>()];
  const nlohmann::json summary =
      nlohmann::json::parse(testing::ReadFile(dir + "/listed/summary.json"));
  EXPECT_FALSE(summary.contains("not_listed"));
  for (const auto& [verdict, count] : summary["all_feasible_counts"].items()) {
    EXPECT_EQ(count.get<std::string>(), std::to_string(tally[verdict])) << verdict;
  }

  EXPECT_EQ(testing::ReadFile(dir + "/unlisted/sequences.jsonl"), "");
  EXPECT_EQ(testing::ReadFile(dir + "/listed/lattice.jsonl"),
            testing::ReadFile(dir + "/unlisted/lattice.jsonl"));
  const nlohmann::json counted =
      nlohmann::json::parse(testing::ReadFile(dir + "/unlisted/summary.json"));
  EXPECT_EQ(counted["all_feasible_counts"], summary["all_feasible_counts"]);
  EXPECT_EQ(counted["lattice_transitions"], summary["lattice_transitions"]);
  EXPECT_EQ(counted["subassemblies_settled"], summary["subassemblies_settled"]);
  EXPECT_EQ(counted["taught"], summary["taught"]);
  EXPECT_EQ(counted["sequences_checked"], 0);
  EXPECT_EQ(counted["list_limit"], 100);
  EXPECT_THAT(counted["not_listed"].get<std::string>(),
              HasSubstr("840 feasible sequences are more than the list limit of 100"));
  EXPECT_THAT(counted["not_listed"].get<std::string>(), HasSubstr("exact over all 840"));
  EXPECT_THAT(unlisted.out, HasSubstr("not listed: 840 feasible sequences"));
  EXPECT_THAT(unlisted.out, HasSubstr("sequences.jsonl has no rows"));
  EXPECT_THAT(unlisted.out, ::testing::Not(HasSubstr("rank      verdict")));
}

TEST(ValidateCommandTest, BadInputIsRefusedWithThePlace) {
  const std::string dir = testing::MakeTempDir();
  const auto expect_error = [](const std::vector<std::string>& args, const std::string& text) {
    const auto r = RunAsmv(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(text));
  };
  expect_error({"validate", Bridge(), "--sequence", "post_a post_c beam tower"},
               "--sequence:1: unknown part 'post_c' (did you mean 'post_a'?)");
  expect_error({"validate", Bridge(), "--sequence", "post_a post_a beam tower"}, "appears twice");
  expect_error({"validate", Bridge(), "--sequence", "post_a beam tower"}, "part 'post_b' is missing");
  testing::WriteFile(dir + "/empty.txt", "# nothing yet\n");
  expect_error({"validate", Bridge(), "--sequences", dir + "/empty.txt"}, "empty.txt: no sequence");
  expect_error({"validate", Bridge(), "--range", "10:13"}, "goes past the 12 feasible sequences");
  expect_error({"validate", Bridge(), "--range", "5"}, "expected K:M");
  // Usage errors: exit 2.
  for (const auto& [args, text] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"validate", Bridge(), "--all", "--sample", "3"}, "choose one of"},
           {{"validate", Bridge(), "--resume"}, "--resume needs --out"},
           {{"validate", Bridge(), "--sample", "0"}, "--sample: must be more than 0, got 0"},
           {{"validate", Bridge(), "--list-limit", "-1"},
            "--list-limit: must be 0 or more, got -1"}}) {
    const auto r = RunAsmv(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(text));
  }
  // A scene without a trace: the bridge's file with its trace line dropped and its robot
  // file named from where the copy is.
  fs::copy(Bridge(), dir + "/bridge", fs::copy_options::recursive);
  std::string scene = testing::ReadFile(dir + "/bridge/scene.yaml");
  const size_t trace = scene.find("trace: trace.yaml\n");
  ASSERT_NE(trace, std::string::npos);
  scene.erase(trace, std::string("trace: trace.yaml\n").size());
  const std::string urdf = "../../robots/ur5e/ur5e_gripper.urdf";
  scene.replace(scene.find(urdf), urdf.size(), testing::SourceDir() + "/robots/ur5e/ur5e_gripper.urdf");
  testing::WriteFile(dir + "/bridge/scene.yaml", scene);
  expect_error({"validate", dir + "/bridge"}, "names no trace");
}

}  // namespace
}  // namespace asmv
